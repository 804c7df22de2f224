"""The wear life of a profile for the robustness panel (docs/robustness.md, "Wear life").

One wear evolution per profile (:func:`treadopt.wear.evolution.run_wear`) on
the built-in freight duty (:func:`treadopt.wear.duty.default_duty`), run to
``mileage_km`` (100 000 km by default) *without* stopping at the first
re-profiling limit, so that one run gives both figures of the panel:

* the mileage to the first re-profiling limit of either wheel
  (:func:`treadopt.wear.measures.first_limit`, interpolated between steps;
  the limits of :data:`treadopt.wear.measures.LIMITS`), with the limit and the
  side, or "not reached by X km";
* the equivalent conicity at 3 mm at ``mileage_km``, taken as the **median**
  of the states in the last ``window_km`` before it (with the range and the
  number of states): the worn tread's conicity jumps between neighbouring
  steps (0.0-0.33 for LM, docs/wear-evolution.md §7.2: contact-point jumps on
  a flat-worn tread), so a single state is no figure to rank treads by.

The wear law is USFD (Lewis & Dwyer-Joyce 2004, Proc. IMechE J 218,
467-478) by default, not the Archard/KTH main law of ``treadopt wear``: with
KTH the LM flange runs away from about 25 000 km and an empty wagon derails at
42 210 km before any limit (docs/wear-evolution.md §7.2 and §7.4), so its
first-limit mileage is not a figure; USFD takes LM to its first limit (Sh
36 mm) at 81 606 km, a tread-limited wheel of the order of service.

References
----------
.. [1] R. Lewis, R. S. Dwyer-Joyce, "Wear mechanisms and transitions in railway
   wheel steels", Proc. IMechE Part J 218 (2004) 467-478.
.. [2] O. Polach, D. Nicklisch, "Wheel/rail contact geometry parameters in
   regard to vehicle behaviour and their alteration with wear", Wear 366-367
   (2016) 200-208.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from treadopt.errors import InputError
from treadopt.limits import check_range
from treadopt.profiles.core import Profile
from treadopt.wear.duty import Duty, default_duty
from treadopt.wear.evolution import WearStopped, run_wear
from treadopt.wear.measures import first_limits
from treadopt.wear.patch import LAWS
from treadopt.wear.step import WearSettings

__all__ = ["PanelWearSettings", "WearLifeFigures", "panel_wear_life", "wear_life_from_records"]


@dataclass(frozen=True)
class PanelWearSettings:
    """Settings of the panel's wear evolution (docs/robustness.md, "Wear life").

    Attributes
    ----------
    law : {"usfd", "archard"}, default "usfd"
        Local wear law (module docstring: why USFD).
    mileage_km : float, default 100 000
        Mileage of the run [km], (1 000, 1 000 000]; the worn conicity is
        the one at this mileage.
    window_km : float, default 20 000
        The worn conicity is the median of the states in the last
        ``window_km`` before ``mileage_km`` [km], (0, mileage_km].
    max_depth_step_mm : float, default 0.5
        Largest radial depth added in one step [mm], [0.05, 2]
        (``treadopt wear``'s default is 0.2: the panel's step is coarser to
        keep the study's cost, docs/robustness.md gives the measured effect).
    seeds : int, default 1
        Irregularity seeds of the duty (1 ... seeds), [1, 20].
    """

    law: str = "usfd"
    mileage_km: float = 100_000.0
    window_km: float = 20_000.0
    max_depth_step_mm: float = 0.5
    seeds: int = 1

    def __post_init__(self) -> None:
        if self.law not in LAWS:
            raise InputError("panel_wear_life.law", self.law, " | ".join(LAWS))
        check_range("panel_wear_life.mileage_km", self.mileage_km, 1000.0, 1e6, "km",
                    low_open=True)
        check_range("panel_wear_life.window_km", self.window_km, 0.0, self.mileage_km, "km",
                    low_open=True)
        check_range("panel_wear_life.max_depth_step_mm", self.max_depth_step_mm, 0.05, 2.0,
                    "mm")
        check_range("panel_wear_life.seeds", self.seeds, 1, 20, integer=True)
        object.__setattr__(self, "seeds", int(self.seeds))
        for name in ("mileage_km", "window_km", "max_depth_step_mm"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def wear_settings(self) -> WearSettings:
        """The :class:`WearSettings` of the run (every other setting at its default)."""
        return WearSettings(law=self.law, max_depth_step=self.max_depth_step_mm * 1e-3)

    def duty(self, base: Duty | None = None) -> Duty:
        """``base`` (default the built-in duty) on the seeds 1 ... ``seeds``."""
        return (default_duty() if base is None else base).with_seeds(range(1, self.seeds + 1))

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> PanelWearSettings:
        """From a TOML table; unknown keys are an InputError naming them."""
        if not isinstance(data, dict):
            raise InputError("panel_wear_life", data, "a table of settings, or false")
        known = set(cls.__dataclass_fields__)
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError("panel_wear_life", unknown, f"keys of {sorted(known)}")
        return cls(**data)


def _finite(v) -> float | None:
    return None if v is None or not math.isfinite(v) else float(v)


@dataclass(frozen=True)
class WearLifeFigures:
    """What the panel's wear evolution of one profile tells (km, mm).

    Attributes
    ----------
    limit_km : float or None
        Mileage of the first re-profiling limit of either wheel; None when
        none is reached in the run.
    limit_measure, limit_kind, limit_side, limit_source : str or None
        The limit reached (``"Sh_mm"``, ``"max"``, ``"left"``, its source).
    limit_bound_mm : float or None
    reached_km : float
        Mileage the run reached.
    target_km : float
        Mileage asked for.
    stopped : str or None
        Why the run ended before ``target_km`` (a run derailed or lifted a
        wheel, the worn profile's contact failed), else None.
    conicity, conicity_min, conicity_max : float or None
        Median, least and largest equivalent conicity at 3 mm of the states
        in the window; None when the run did not reach ``target_km``.
    conicity_states : int
        Number of states in the window.
    window_km : float
    end_sd_mm, end_sh_mm, end_qr_mm : float or None
        Sd (least), Sh (largest), qR (least) of the two wheels at the end
        of the run (None: the measure does not exist on the worn shape).
    steps : int
    wall_s : float
    """

    limit_km: float | None
    limit_measure: str | None
    limit_kind: str | None
    limit_bound_mm: float | None
    limit_side: str | None
    limit_source: str | None
    reached_km: float
    target_km: float
    stopped: str | None
    conicity: float | None
    conicity_min: float | None
    conicity_max: float | None
    conicity_states: int
    window_km: float
    end_sd_mm: float | None
    end_sh_mm: float | None
    end_qr_mm: float | None
    steps: int
    wall_s: float = 0.0

    @property
    def life_km(self) -> float | None:
        """Mileage the tread lasts in this run: the first limit, or where the run
        stopped before one (a worn wheel that derails is worn out); None when
        it outlasts the run (longer than ``reached_km``)."""
        if self.limit_km is not None:
            return self.limit_km
        return self.reached_km if self.stopped is not None else None

    def life_text(self) -> str:
        """The first-limit figure in words."""
        if self.limit_km is not None:
            return (f"{self.limit_km:.0f} km ({self.limit_measure} {self.limit_kind} "
                    f"{self.limit_bound_mm:g} mm, {self.limit_side} wheel)")
        if self.stopped is not None:
            return f"stopped at {self.reached_km:.0f} km before a limit"
        return f"not reached by {self.reached_km:.0f} km"

    def conicity_text(self) -> str:
        """The worn conicity in words (median, range, states)."""
        if self.conicity is None:
            return (f"n/a (the run stopped at {self.reached_km:.0f} km)" if self.stopped
                    else "n/a")
        lo = self.target_km - self.window_km
        states = f"{self.conicity_states} state" + ("s" if self.conicity_states != 1 else "")
        return (f"{self.conicity:.3f} (median of {states} "
                f"{lo:.0f}-{self.target_km:.0f} km, range {self.conicity_min:.3f}-"
                f"{self.conicity_max:.3f})")

    def to_dict(self) -> dict:
        d = asdict(self)
        d["life_km"] = self.life_km
        d["life_text"] = self.life_text()
        d["conicity_text"] = self.conicity_text()
        return d


def wear_life_from_records(records: list[dict], target_km: float, window_km: float,
                           stopped: str | None = None, wall_s: float = 0.0
                           ) -> WearLifeFigures:
    """The panel's figures from a wear history's records (``WearHistory.records``).

    Parameters
    ----------
    records : list of dict
        One per state (index 0 = new): ``mileage_km``, ``conicity_3mm`` and per
        wheel (``left``, ``right``) the measures.
    target_km, window_km : float
        The run's target mileage and the conicity window before it [km].
    stopped : str, optional
        Why the run ended early.
    """
    if not records:
        raise InputError("records", records, "one or more states of a wear history")
    if not (math.isfinite(window_km) and 0.0 < window_km <= target_km):
        raise InputError("window_km", window_km, f"(0, {target_km:g}] km")
    hits = [(hit[0], name, hit[1]) for name, hit in first_limits(records).items()
            if hit is not None]
    limit = min(hits, key=lambda h: h[0]) if hits else None
    reached = float(records[-1]["mileage_km"])
    done = reached >= target_km - 1e-3
    con = con_lo = con_hi = None
    n = 0
    if done:
        values = np.array([r["conicity_3mm"] for r in records
                           if r["mileage_km"] >= target_km - window_km - 1e-6
                           and r["conicity_3mm"] is not None], dtype=float)
        values = values[np.isfinite(values)]
        n = int(values.size)
        if n:
            con, con_lo, con_hi = (float(np.median(values)), float(values.min()),
                                   float(values.max()))
    last = records[-1]

    def side_values(key):
        return [v for v in (_finite(last[s].get(key)) for s in ("left", "right"))
                if v is not None]

    sd, sh, qr = side_values("Sd_mm"), side_values("Sh_mm"), side_values("qR_mm")
    return WearLifeFigures(
        limit_km=None if limit is None else float(limit[0]),
        limit_measure=None if limit is None else limit[2].key,
        limit_kind=None if limit is None else limit[2].kind,
        limit_bound_mm=None if limit is None else float(limit[2].bound),
        limit_side=None if limit is None else limit[1],
        limit_source=None if limit is None else limit[2].source,
        reached_km=reached, target_km=float(target_km),
        stopped=None if done else (stopped or "the run ended early"),
        conicity=con, conicity_min=con_lo, conicity_max=con_hi, conicity_states=n,
        window_km=float(window_km),
        end_sd_mm=min(sd) if sd else None, end_sh_mm=max(sh) if sh else None,
        end_qr_mm=min(qr) if qr else None,
        steps=len(records) - 1, wall_s=float(wall_s))


def panel_wear_life(wheel: Profile, rail: Profile, settings: PanelWearSettings | None = None,
                    *, duty: Duty | None = None, map_fn=None) -> WearLifeFigures:
    """Run the panel's wear evolution of ``wheel`` and return its figures.

    Parameters
    ----------
    wheel : Profile
        The new tread (both wheels).
    rail : Profile
        The rail (kept new).
    settings : PanelWearSettings, optional
        Default :class:`PanelWearSettings`.
    duty : Duty, optional
        Running cases (default the built-in freight duty); its seeds are
        replaced by 1 ... ``settings.seeds``.
    map_fn : callable, optional
        ``map``-like callable for a step's runs (a process pool's); the result
        does not depend on it.

    Returns
    -------
    WearLifeFigures
        A run that stops early (a worn state derails or lifts a wheel, or its
        contact geometry fails) keeps the states reached: the first limit is
        read from them, the worn conicity is None and ``stopped`` says why.
    """
    settings = PanelWearSettings() if settings is None else settings
    if not isinstance(settings, PanelWearSettings):
        raise InputError("settings", settings, "a PanelWearSettings")
    t0 = time.perf_counter()
    stopped = None
    try:
        history = run_wear(wheel, rail, settings.duty(duty), settings.wear_settings(),
                           settings.mileage_km * 1e3, stop_at_limit=False, map_fn=map_fn)
        records = history.records
    except WearStopped as exc:
        records, stopped = exc.history.records, str(exc)
    return wear_life_from_records(records, settings.mileage_km, settings.window_km, stopped,
                                  time.perf_counter() - t0)
