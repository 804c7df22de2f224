"""Robustness panel of a study's profiles: set-up tolerances, conicity shape, wear
concentration, stability against LM and the loaded wagon (docs/robustness.md).

A tread is judged as a wheel engineer judges it: not on one nominal set-up of
the empty wagon but over the tolerances it meets in service, in both load
states, against the reference tread on the same seeds.  Every study's final
evaluation computes, for each compared profile, the figures of
:class:`RobustnessFigures` and judges them by the rules of
:func:`robustness_rules` (each rule with its reasoning in docs/robustness.md):

* ``conicity_tolerance``: the EN 15302 equivalent conicity at 3 mm stays in
  the study's admissible band (g3) at every set-up of the tolerance set
  (gauge 1435/1438/1441 mm, back-to-back 1350/1353/1356 mm, rail cant 1:20
  and 1:40, CHN60 and 60N rails: 36 set-ups);
* ``contact_band``: the widest +-3 mm contact band over the set-ups is no
  wider than twice the reference's nominal band (a wide band at +-3 mm is a
  conformal, set-up-sensitive contact; Polach & Nicklisch 2016);
* ``conicity_shape``: the conicity function does not fall between 2 and 4 mm
  amplitude (a falling function goes with a subcritical Hopf bifurcation, a
  jump to large-amplitude hunting: Polach 2010, Polach & Nicklisch 2016);
* ``wear_concentration``: the largest share of wear work (T-gamma) in any
  5 mm strip of the tread over the duty's runs is no larger than the
  reference's plus five percentage points;
* ``stability``: the conservative critical speed is no lower than the
  reference's minus the resolution of the search, and at least 1.1 x 120 km/h
  (the 转K2's service speed empty);
* ``loaded_gbt5599``: every GB/T 5599-2019 criterion of the paper's
  objective passes with the loaded wagon;
* ``loaded_objective``: the loaded wagon's f is no worse than the
  reference's by more than two paired standard errors;
* ``wear_life``: the mileage to the first re-profiling limit on the freight
  duty (:mod:`treadopt.study.wear_life`, USFD law) is no shorter than the
  reference's by more than :data:`WEAR_LIFE_TOLERANCE` (the resolution of the
  panel's coarse wear evolution);
* ``worn_conicity``: the equivalent conicity at 3 mm at 100 000 km (median of
  the states of the last 20 000 km) is no higher than the reference's plus
  :data:`WORN_CONICITY_MARGIN` (a high worn conicity lowers the critical
  speed: the tread hunts once worn).

References
----------
.. [1] EN 15302:2008+A1:2010, Railway applications - Method for determining
   the equivalent conicity.
.. [2] O. Polach, "Characteristic parameters of nonlinear wheel/rail contact
   geometry", Vehicle System Dynamics 48 (S1) (2010) 19-36.
.. [3] O. Polach, D. Nicklisch, "Wheel/rail contact geometry parameters in
   regard to vehicle behaviour and their alteration with wear", Wear 366-367
   (2016) 200-208.
.. [4] GB/T 5599-2019 (derailment coefficient, wheel unloading ratio, axle
   lateral force, ride index of freight wagons).
.. [5] T. G. Pearce, N. D. Sherratt, "Prediction of wheel profile wear", Wear
   144 (1991) 343-351 (the wear number T-gamma as the wear work per metre).
"""

from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from treadopt.assess.wear_index import (
    WearWorkHistogram,
)
from treadopt.contact.geometry import WheelsetGeometry
from treadopt.contact.table import build_contact_table
from treadopt.errors import ContactError, InfeasibleProfileError, InputError
from treadopt.profiles import library
from treadopt.profiles.core import Profile
from treadopt.study.band import NO_BAND
from treadopt.study.wear_life import PanelWearSettings, WearLifeFigures, panel_wear_life

__all__ = [
    "GAUGES_MM",
    "BACK_TO_BACKS_MM",
    "CANTS",
    "RAILS",
    "SHAPE_AMPLITUDES",
    "STRIP_WIDTH",
    "SetUp",
    "GeometryRobustness",
    "RobustnessFigures",
    "Rule",
    "tolerance_setups",
    "geometry_robustness",
    "robustness_rules",
]

MM = 1e-3
#: Track gauge of the tolerance set [mm]: nominal and the wide gauge of worn track.
GAUGES_MM = (1435.0, 1438.0, 1441.0)
#: Wheelset back-to-back distance [mm]: 1353 +-3 mm (the Chinese tolerance band).
BACK_TO_BACKS_MM = (1350.0, 1353.0, 1356.0)
#: Rail inclinations of the set (1:n): the Chinese 1:40 and the 1:20 of other lines.
CANTS = (40.0, 20.0)
#: Rails of the set: CHN60 and its successor 60N.
RAILS = ("CN60", "CN60N")
#: Amplitudes of the conicity function [m].
SHAPE_AMPLITUDES = tuple(a * MM for a in range(1, 9))
#: Width of the strip of the wear-concentration figure [m].
STRIP_WIDTH = 5 * MM
#: Lateral grid of the tables [m]: +-9 mm for the 8 mm amplitude, 0.05 mm steps.
_Y = np.arange(-180, 181) * 0.05e-3
#: Service speed of the empty 转K2 wagon [km/h]; the stability rule asks 1.1 times it.
SERVICE_SPEED_KMH = 120.0
#: Margin of the wear-concentration rule over the reference (share, -).
WEAR_SHARE_MARGIN = 0.05
#: Relative shortfall of the first-limit mileage against the reference's that the
#: wear-life rule tolerates (the resolution of the panel's 0.5 mm steps and one
#: seed, docs/robustness.md "Wear life").
WEAR_LIFE_TOLERANCE = 0.10
#: Margin of the worn-conicity rule over the reference's worn conicity (-): about
#: 20 km/h of conservative critical speed near LM's conicity (docs/robustness.md).
WORN_CONICITY_MARGIN = 0.05


@dataclass(frozen=True)
class SetUp:
    """One set-up of the tolerance set: a rail and a wheelset/track geometry."""

    rail: str
    geometry: WheelsetGeometry

    @property
    def label(self) -> str:
        g = self.geometry
        return (f"{self.rail} gauge {g.gauge / MM:.0f} b2b {g.back_to_back / MM:.0f} "
                f"cant 1:{1.0 / math.tan(g.cant):.0f}")


def tolerance_setups(gauges_mm=GAUGES_MM, back_to_backs_mm=BACK_TO_BACKS_MM, cants=CANTS,
                     rails=RAILS, base: WheelsetGeometry | None = None) -> tuple[SetUp, ...]:
    """Full factorial tolerance set (default 3 x 3 x 2 x 2 = 36 set-ups).

    Parameters
    ----------
    gauges_mm, back_to_backs_mm : sequence of float, mm
    cants : sequence of float, the n of a 1:n rail inclination
    rails : sequence of str, built-in rail names
    base : WheelsetGeometry, optional
        Every other field (gauge depth, radii); default the Chinese set-up.
    """
    base = WheelsetGeometry() if base is None else base
    for name, values in (("gauges_mm", gauges_mm), ("back_to_backs_mm", back_to_backs_mm),
                         ("cants", cants), ("rails", rails)):
        if len(values) == 0:
            raise InputError(name, values, "at least one value")
    for n in cants:
        if not (math.isfinite(n) and n >= 5):
            raise InputError("cants", n, "n >= 5 of a 1:n inclination")
    out = []
    for rail in rails:
        library.get(rail)  # unknown name: the library's error
        for cant in cants:
            for gauge in gauges_mm:
                for b2b in back_to_backs_mm:
                    geo = replace(base, gauge=gauge * MM, back_to_back=b2b * MM,
                                  cant=math.atan(1.0 / cant))
                    out.append(SetUp(rail, geo))
    return tuple(out)


@dataclass(frozen=True, eq=False)
class GeometryRobustness:
    """Conicity and contact band of a wheel over a tolerance set, and its conicity function.

    Attributes
    ----------
    setups : tuple of SetUp
    conicity : numpy.ndarray
        tan(gamma_e) at 3 mm per set-up (nan where the pair has no contact table).
    band : numpy.ndarray
        Width of the right wheel's +-3 mm contact band per set-up [m] (nan likewise).
    failures : tuple of str
        ``"<set-up>: <reason>"`` of the set-ups that could not be computed.
    amplitudes : numpy.ndarray
        [m] of ``curve``.
    curve : numpy.ndarray
        tan(gamma_e) at ``amplitudes`` on the nominal set-up.
    nominal_conicity, nominal_band : float
        At 3 mm on the nominal set-up [-, m].
    """

    setups: tuple[SetUp, ...]
    conicity: np.ndarray = field(repr=False)
    band: np.ndarray = field(repr=False)
    failures: tuple[str, ...]
    amplitudes: np.ndarray = field(repr=False)
    curve: np.ndarray = field(repr=False)
    nominal_conicity: float
    nominal_band: float

    @property
    def conicity_range(self) -> tuple[float, float]:
        """(min, max) of tan(gamma_e)(3 mm) over the set-ups (nan if any failed)."""
        if self.failures:
            return float("nan"), float("nan")
        return float(self.conicity.min()), float(self.conicity.max())

    @property
    def widest_band(self) -> float:
        """Widest +-3 mm contact band over the set-ups [m] (nan if any failed)."""
        return float("nan") if self.failures else float(self.band.max())

    @property
    def shape_slope(self) -> float:
        """Slope of tan(gamma_e) between 2 and 4 mm amplitude [1/m]."""
        a = self.amplitudes
        return float((np.interp(4 * MM, a, self.curve) - np.interp(2 * MM, a, self.curve))
                     / (2 * MM))

    def to_dict(self) -> dict:
        """JSON form (mm at this boundary; nan as None)."""
        def num(v):
            return None if not math.isfinite(v) else float(v)
        return {"setups": [s.label for s in self.setups],
                "conicity_3mm": [num(v) for v in self.conicity],
                "band_mm": [num(v / MM) for v in self.band],
                "failures": list(self.failures),
                "amplitudes_mm": [float(a / MM) for a in self.amplitudes],
                "conicity_curve": [num(v) for v in self.curve],
                "nominal_conicity_3mm": num(self.nominal_conicity),
                "nominal_band_mm": num(self.nominal_band / MM),
                "conicity_range": [num(v) for v in self.conicity_range],
                "widest_band_mm": num(self.widest_band / MM),
                "shape_slope_per_mm": num(self.shape_slope * MM)}


def _measure(wheel: Profile, rail: Profile, geometry: WheelsetGeometry,
             amplitudes) -> tuple[np.ndarray, float]:
    table = build_contact_table(wheel, wheel, rail, rail, geometry, y=_Y)
    con = np.atleast_1d(np.asarray(table.equivalent_conicity(list(amplitudes)), dtype=float))
    return con, float(table.band_width(3 * MM)[1])


def geometry_robustness(wheel: Profile, setups: tuple[SetUp, ...] | None = None, *,
                        rail: str = "CN60", nominal: WheelsetGeometry | None = None
                        ) -> GeometryRobustness:
    """Conicity at 3 mm and contact band of ``wheel`` over ``setups``, and its
    conicity function on the nominal set-up (:data:`SHAPE_AMPLITUDES`).

    A set-up at which the pair has no contact table (the contact leaves the
    profiles, a flange contact outside the table) is recorded in ``failures``
    with its reason, never dropped silently.
    """
    setups = tolerance_setups() if setups is None else tuple(setups)
    nominal = WheelsetGeometry() if nominal is None else nominal
    rails = {name: library.get(name) for name in {s.rail for s in setups} | {rail}}
    con = np.full(len(setups), np.nan)
    band = np.full(len(setups), np.nan)
    failures = []
    for k, s in enumerate(setups):
        try:
            c, b = _measure(wheel, rails[s.rail], s.geometry, [3 * MM])
            con[k], band[k] = c[0], b
        except (ContactError, InfeasibleProfileError, InputError) as exc:
            failures.append(f"{s.label}: {exc}")
    amps = np.asarray(SHAPE_AMPLITUDES)
    curve, nominal_band = _measure(wheel, rails[rail], nominal, amps)
    nominal_con = float(np.interp(3 * MM, amps, curve))
    return GeometryRobustness(setups, con, band, tuple(failures), amps, curve, nominal_con,
                              nominal_band)


@dataclass(frozen=True, eq=False)
class RobustnessFigures:
    """What the panel knows of one profile (SI; km/h where named so).

    Attributes
    ----------
    name : str
    geometry : GeometryRobustness
    wear_share : float or None
        Largest share of wear work in any 5 mm strip over the duty's runs.
    wear_strip_start : float or None, m
    conservative_kmh, median_kmh : float or None
        Critical speeds of the final evaluation.
    loaded : dict or None
        The loaded wagon's objective on the evaluation seeds (``f``, ``f_std``,
        ``f_seeds``, ``f1`` ... ``f5``, ``status``).
    loaded_verdicts : dict or None
        ``{"f1": "pass" | "fail" | None, ...}`` against the loaded criteria.
    wear_life : WearLifeFigures or None
        The panel's wear evolution (:func:`treadopt.study.wear_life.panel_wear_life`).
    wear_life_note : str or None
        Why ``wear_life`` is None (not asked for, or the evolution failed).
    """

    name: str
    geometry: GeometryRobustness
    wear_share: float | None = None
    wear_strip_start: float | None = None
    conservative_kmh: float | None = None
    median_kmh: float | None = None
    loaded: dict | None = None
    loaded_verdicts: dict | None = None
    wear_life: WearLifeFigures | None = None
    wear_life_note: str | None = None


@dataclass(frozen=True)
class Rule:
    """One rule of the panel applied to one profile.

    ``verdict`` is ``"pass"``, ``"fail"`` or ``"n/a"`` (a figure that was not
    computed, e.g. no critical speed in a run without hunting runs).
    """

    key: str
    name: str
    value: str
    limit: str
    verdict: str

    def to_dict(self) -> dict:
        return {"key": self.key, "name": self.name, "value": self.value, "limit": self.limit,
                "verdict": self.verdict}


def _verdict(ok: bool | None) -> str:
    return "n/a" if ok is None else ("pass" if ok else "fail")


def _paired_se(a: list[float], b: list[float]) -> float | None:
    if len(a) != len(b) or len(a) < 2:
        return None
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return float(d.std(ddof=1) / math.sqrt(d.size))


def robustness_rules(figures: RobustnessFigures, reference: RobustnessFigures,
                     band: tuple[float, float], resolution_kmh: float = 5.0) -> tuple[Rule, ...]:
    """Apply the panel's rules (module docstring) to ``figures`` against ``reference``.

    Parameters
    ----------
    figures, reference : RobustnessFigures
        The profile and the reference tread (LM), on the same seeds.
    band : (lo, hi)
        The design case's conicity band (g3), or ``NO_BAND`` (0, 0.999) of a
        case whose g3 the direct stability check replaced (study/band.py rule
        3c): its ``conicity_tolerance`` rule is then n/a, the figures shown.
    resolution_kmh : float
        Resolution of the critical-speed search [km/h] (its bracket tolerance).
    """
    lo, hi = (float(v) for v in band)
    no_band = (lo, hi) == tuple(NO_BAND)
    if not no_band and not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise InputError("band", band, f"0 < lo < hi, or {NO_BAND} (no band)")
    if not (math.isfinite(resolution_kmh) and resolution_kmh >= 0):
        raise InputError("resolution_kmh", resolution_kmh, ">= 0 km/h")
    g, gr = figures.geometry, reference.geometry
    rules = []
    cmin, cmax = g.conicity_range
    n_fail = len(g.failures)
    ok = None if not g.setups or no_band else (n_fail == 0 and lo <= cmin and cmax <= hi)
    value = (f"{n_fail} of {len(g.setups)} set-ups without contact table" if n_fail
             else f"{cmin:.3f}-{cmax:.3f} over {len(g.setups)} set-ups")
    limit = ("none: the case has no g3 band (its g3 is the direct stability check)"
             if no_band else f"inside {lo:.3f}-{hi:.3f}")
    rules.append(Rule("conicity_tolerance", "conicity at 3 mm over the tolerance set", value,
                      limit, _verdict(ok)))
    wide, ref_band = g.widest_band, gr.nominal_band
    ok = None if not (math.isfinite(ref_band) and g.setups) else (
        math.isfinite(wide) and wide <= 2.0 * ref_band)
    rules.append(Rule("contact_band", "widest +-3 mm contact band over the tolerance set",
                      "n/a" if not math.isfinite(wide) else f"{wide / MM:.1f} mm",
                      f"<= 2 x {reference.name}'s {ref_band / MM:.1f} mm", _verdict(ok)))
    slope = g.shape_slope
    rules.append(Rule("conicity_shape", "slope of the conicity function, 2-4 mm",
                      f"{slope * MM:+.4f} per mm", ">= 0 (not falling)", _verdict(slope >= 0)))
    ws, wr = figures.wear_share, reference.wear_share
    ok = None if ws is None or wr is None else ws <= wr + WEAR_SHARE_MARGIN
    rules.append(Rule("wear_concentration", "largest share of wear work in a 5 mm strip",
                      "n/a" if ws is None else f"{100 * ws:.0f} %",
                      "n/a" if wr is None else
                      f"<= {reference.name}'s {100 * wr:.0f} % + {100 * WEAR_SHARE_MARGIN:.0f} points",
                      _verdict(ok)))
    v, vr = figures.conservative_kmh, reference.conservative_kmh
    need = 1.1 * SERVICE_SPEED_KMH
    ok = None if v is None or vr is None else (v >= vr - resolution_kmh and v >= need)
    rules.append(Rule("stability", "conservative critical speed",
                      "n/a" if v is None else f"{v:.0f} km/h",
                      "n/a" if vr is None else
                      f">= {reference.name}'s {vr:.0f} - {resolution_kmh:g} km/h and >= {need:.0f} km/h",
                      _verdict(ok)))
    lv = figures.loaded_verdicts
    if lv is None or (figures.loaded or {}).get("status") not in ("ok", None):
        ok = None if lv is None else False
        value = "n/a" if lv is None else f"run {figures.loaded.get('status')}"
    else:
        bad = [k for k, x in lv.items() if x == "fail"]
        ok, value = not bad, ("all pass" if not bad else "fails " + ", ".join(bad))
    rules.append(Rule("loaded_gbt5599", "GB/T 5599-2019 criteria, loaded wagon", value,
                      "every criterion passes", _verdict(ok)))
    fl, flr = (figures.loaded or {}).get("f"), (reference.loaded or {}).get("f")
    ok, limit = None, "n/a"
    if fl is not None and flr is not None:
        se = _paired_se(figures.loaded.get("f_seeds", []), reference.loaded.get("f_seeds", []))
        se = 0.0 if se is None else se
        ok, limit = fl <= flr + 2.0 * se, f"<= {reference.name}'s {flr:.3f} + 2 SE ({2 * se:.3f})"
    rules.append(Rule("loaded_objective", "objective f, loaded wagon",
                      "n/a" if fl is None else f"{fl:.3f}", limit, _verdict(ok)))
    rules += _wear_life_rules(figures, reference)
    return tuple(rules)


def _wear_life_rules(figures: RobustnessFigures, reference: RobustnessFigures
                     ) -> list[Rule]:
    """The ``wear_life`` and ``worn_conicity`` rules (module docstring)."""
    w, wr = figures.wear_life, reference.wear_life
    tol = WEAR_LIFE_TOLERANCE
    note = figures.wear_life_note or "not computed"
    ok, limit = None, "n/a"
    if w is not None and wr is not None:
        life, ref_life = w.life_km, wr.life_km
        if ref_life is not None:
            need = (1.0 - tol) * ref_life
            limit = (f">= {reference.name}'s {ref_life:.0f} km - {100 * tol:.0f} % "
                     f"({need:.0f} km)")
            # a tread that outlasts its run lasts at least reached_km
            ok = (life if life is not None else w.reached_km) >= need
            if life is None and w.reached_km < need:
                ok = None  # the run was too short to tell
        else:  # the reference outlasts its run: only a clearly shorter life is known
            need = (1.0 - tol) * wr.reached_km
            limit = (f">= {reference.name}'s (> {wr.reached_km:.0f} km, not reached) "
                     f"- {100 * tol:.0f} %")
            ok = False if (life is not None and life < need) else None
    rules = [Rule("wear_life", "mileage to the first re-profiling limit",
                  f"n/a ({note})" if w is None else w.life_text(), limit, _verdict(ok))]
    c = None if w is None else w.conicity
    cr = None if wr is None else wr.conicity
    ok, limit = None, "n/a"
    if cr is not None:
        limit = f"<= {reference.name}'s {cr:.3f} + {WORN_CONICITY_MARGIN:g}"
        if c is not None:
            ok = c <= cr + WORN_CONICITY_MARGIN
    target = (w or wr).target_km if (w or wr) is not None else None
    name = ("conicity at 3 mm, worn" if target is None
            else f"conicity at 3 mm at {target:.0f} km")
    rules.append(Rule("worn_conicity", name,
                      f"n/a ({note})" if w is None else w.conicity_text(), limit,
                      _verdict(ok)))
    return rules


def _runner_with(runner, drop: tuple[str, ...] = (), **changes):
    """``runner`` (VehicleScenarios) with options ``drop`` removed and ``changes`` set."""
    options = {k: v for k, v in runner.options if k not in drop}
    options.update(changes)
    return replace(runner, options=tuple(options.items()))


def with_wagon(design, wagon):
    """``design`` (ProfileDesignConfig) whose runner runs ``wagon`` (WagonParameters)."""
    return replace(design, runner=_runner_with(design.runner, wagon=wagon))


def with_seeds(design, seeds):
    """``design`` whose runner, and every load state's, runs the irregularity ``seeds``
    (common seeds for every state)."""
    seeds = tuple(int(v) for v in seeds)
    return replace(design, runner=_runner_with(design.runner, ("seed",), seeds=seeds),
                   extra_runners=tuple((w, _runner_with(r, ("seed",), seeds=seeds))
                                       for w, r in design.extra_runners))


def evaluate_robustness(name: str, wheel: Profile, design, loaded_design, criteria_loaded: dict,
                        critical: dict | None = None) -> RobustnessFigures:
    """The panel's figures of one profile (top-level: picklable for a process pool).

    Parameters
    ----------
    name : str
    wheel : Profile
    design, loaded_design : ProfileDesignConfig
        The final evaluation's scenarios and seeds with the empty and the
        loaded wagon (:func:`with_wagon`).
    criteria_loaded : dict
        :func:`treadopt.assess.assessment.objective_criteria` of the loaded wagon.
    critical : dict, optional
        The final evaluation's critical-speed figures (``conservative_kmh``,
        ``median_kmh``), km/h.

    Returns
    -------
    RobustnessFigures
        The wear concentration is taken over every run of both load states
        (each seed's straight and curve, empty and loaded: freight wagons run
        loaded about half their mileage).
    """
    from treadopt.study.evaluate import seed_objective
    from treadopt.study.results import verdicts

    # the states one by one: the robust study's design carries the other state too
    design = replace(design, extra_runners=())
    loaded_design = replace(loaded_design, extra_runners=())
    geometry = geometry_robustness(wheel, rail=design.rail, nominal=design.geometry)
    work = WearWorkHistogram(design.scenarios[-1])
    seed_objective(wheel, design, keep_also=work)
    loaded = seed_objective(wheel, loaded_design, keep_also=work)
    share, start = work.strip(STRIP_WIDTH)
    critical = critical or {}
    return RobustnessFigures(
        name, geometry,
        None if not math.isfinite(share) else share,
        None if not math.isfinite(start) else start,
        critical.get("conservative_kmh"), critical.get("median_kmh"),
        loaded, verdicts(loaded, criteria_loaded) if loaded.get("status") == "ok" else None,
        wear_life_note="wear life not asked for")  # robustness_stage adds it (wear_lives)


def robustness_panel(figures: dict[str, RobustnessFigures], reference: str,
                     band: tuple[float, float] | dict[str, tuple[float, float]], *,
                     resolution_kmh: float = 5.0, seeds=(), loaded_wagon: str = "k2-loaded",
                     wear_life: PanelWearSettings | None = None, wear_life_s: float | None = None
                     ) -> dict:
    """The panel of every profile against ``reference`` (the ``summary.json`` entry).

    ``band`` is one (lo, hi) for all, or one per profile name (a design is
    judged against its own case's g3 band; profiles not named take the
    first band given).  A profile ``passed`` when none of its rules fails
    (``n/a`` is not a failure: a figure the run did not compute is shown as
    such).  ``wear_life`` (the settings of the wear evolution, None when it
    was not run) and ``wear_life_s`` (its wall time) are recorded.
    """
    if reference not in figures:
        raise InputError("reference", reference, f"one of {sorted(figures)}")
    bands = band if isinstance(band, dict) else {}
    default = next(iter(bands.values())) if bands else band
    ref = figures[reference]
    profiles = {}
    for name, fig in figures.items():
        own = tuple(bands.get(name, default))
        rules = robustness_rules(fig, ref, own, resolution_kmh)
        profiles[name] = {
            "rules": [r.to_dict() for r in rules],
            "passed": not any(r.verdict == "fail" for r in rules),
            "failed_rules": [r.key for r in rules if r.verdict == "fail"],
            "geometry": fig.geometry.to_dict(),
            "wear_share": fig.wear_share,
            "wear_strip_start_mm": None if fig.wear_strip_start is None
            else fig.wear_strip_start / MM,
            "loaded": fig.loaded, "loaded_verdicts": fig.loaded_verdicts,
            "wear_life": None if fig.wear_life is None else fig.wear_life.to_dict(),
            "wear_life_note": fig.wear_life_note,
            "band": [float(own[0]), float(own[1])]}
    seeds = [int(s) for s in seeds]
    return {"reference": reference, "band": [float(default[0]), float(default[1])],
            "resolution_kmh": float(resolution_kmh), "loaded_wagon": loaded_wagon,
            "seeds": seeds, "seeds_text": f"irregularity seeds {seeds}" if seeds else "",
            "wear_life": None if wear_life is None else wear_life.to_dict(),
            "wear_life_s": wear_life_s,
            "profiles": profiles}


def panel_lines(panel: dict) -> list[str]:
    """Lines for the terminal: per profile passed, or the rules it fails; then per
    profile its wear life (first limit, worn conicity, each with its verdict)."""
    out = []
    profiles = panel.get("profiles", {})
    for name, entry in profiles.items():
        if entry["passed"]:
            na = [r["name"] for r in entry["rules"] if r["verdict"] == "n/a"
                  and r["key"] not in ("wear_life", "worn_conicity")]  # those: own lines
            out.append(f"robustness {name}: passes every rule"
                       + (f" (not judged: {'; '.join(na)})" if na else ""))
        else:
            bad = [r for r in entry["rules"] if r["verdict"] == "fail"]
            out.append(f"robustness {name}: FAILS " + "; ".join(
                f"{r['name']} {r['value']} (limit {r['limit']})" for r in bad))
    if panel.get("wear_life") is None:  # not run for any profile: say so once
        notes = {e.get("wear_life_note") for e in profiles.values() if e.get("wear_life_note")}
        if notes:
            out.append("wear life: " + "; ".join(sorted(notes)))
        return out
    for name, entry in profiles.items():
        rules = {r["key"]: r for r in entry["rules"]}
        if "wear_life" not in rules:
            continue
        parts = []
        for key, label in (("wear_life", "first re-profiling limit"),
                           ("worn_conicity", rules.get("worn_conicity", {}).get("name", ""))):
            r = rules.get(key)
            if r is not None:
                verdict = r["verdict"].upper() if r["verdict"] == "fail" else r["verdict"]
                parts.append(f"{label} {r['value']}: {verdict}")
        out.append(f"wear life {name}: " + "; ".join(parts))
    return out


def robustness_stage(config, jobs: list[tuple], outcomes: list, bands: dict[str, tuple],
                     workers: int, curve_radius: float = 800.0, processing: str = "gbt5599"
                     ) -> dict:
    """The panel of the final evaluation's profiles (the study's stage after it).

    Parameters
    ----------
    config : StudyConfig
    jobs : list of tuple
        The final evaluation's jobs ``(name, wheel, design, out_dir, critical, case)``,
        the reference (LM) first.
    outcomes : list of ProfileOutcome
        Their outcomes, in the same order (critical speeds).
    bands : dict
        Profile name -> its case's g3 band (lo, hi).
    workers : int
        Local processes.

    Returns
    -------
    dict
        :func:`robustness_panel`; the other load state is the loaded 转K2
        (``k2-loaded``), or the empty one when the study's wagon is ``k2-loaded``.
        With ``config.panel_wear_life`` set, every profile's wear evolution
        (:func:`wear_lives`) adds the wear-life rules; None: they are n/a.
    """
    from treadopt.assess.assessment import objective_criteria
    from treadopt.study.config import load_wagon
    from treadopt.study.evaluate import parallel_map

    other = "k2-empty" if str(config.wagon) == "k2-loaded" else "k2-loaded"
    wagon = load_wagon(other)
    criteria = objective_criteria(config.speed_kmh, 2.0 * wagon.static_wheel_load,
                                  curve_radius, processing)
    panel_jobs = [(job[0], job[1], job[2], with_wagon(job[2], wagon), criteria, out.critical)
                  for job, out in zip(jobs, outcomes, strict=True)]
    figures = parallel_map(evaluate_robustness, panel_jobs, workers)
    settings = config.panel_wear_life
    wall = None
    if settings is None:
        note = "not computed: panel_wear_life is off (always in --quick)"
        figures = [replace(f, wear_life_note=note) for f in figures]
    else:
        t0 = time.perf_counter()
        lives = wear_lives([(job[0], job[1], job[2].rail) for job in jobs], settings, workers)
        wall = time.perf_counter() - t0
        figures = [replace(f, wear_life=life, wear_life_note=note)
                   for f, (life, note) in zip(figures, lives, strict=True)]
    reference = jobs[0][0]
    seeds = dict(jobs[0][2].runner.options).get("seeds", ())
    return robustness_panel({f.name: f for f in figures}, reference, bands,
                            resolution_kmh=config.conicity_study.speed_tolerance_kmh,
                            seeds=seeds, loaded_wagon=other, wear_life=settings,
                            wear_life_s=wall)


def wear_lives(profiles: list[tuple[str, Profile, str]], settings: PanelWearSettings,
               workers: int) -> list[tuple[WearLifeFigures | None, str | None]]:
    """The panel's wear evolution of every ``(name, wheel, rail name)``, one after
    the other, each step's runs spread over ``workers`` processes (16 runs a
    step on 2 seeds, 8 on 1: better balanced than one profile per process).

    Returns ``(figures, None)`` per profile, or ``(None, reason)`` when its
    evolution failed outright (a worn profile that cannot be rebuilt, bad
    input): the other profiles keep theirs.
    """
    from treadopt.errors import TreadoptError

    backend = None
    if workers > 1:
        from treadopt.optimize.backends import ProcessBackend

        backend = ProcessBackend(workers)
    out = []
    with backend or contextlib.nullcontext():
        for name, wheel, rail in profiles:
            try:
                out.append((panel_wear_life(wheel, library.get(rail), settings,
                                            map_fn=None if backend is None else backend.map),
                            None))
            except TreadoptError as exc:
                out.append((None, f"the wear evolution of {name} failed: {exc}"))
    return out


def other_load_state(config) -> str:
    """The built-in wagon of the panel's and the robust objective's other load state."""
    return "k2-empty" if str(config.wagon) == "k2-loaded" else "k2-loaded"


def wear_share_of(wheel: Profile, design, loaded_design=None) -> float:
    """Largest share of wear work in a 5 mm strip over ``design``'s curve runs
    (and ``loaded_design``'s, if given): the figure of the wear-concentration
    rule, as the robust objective measures it."""
    from treadopt.optimize.problem import seed_objectives

    work = WearWorkHistogram(design.scenarios[-1])
    for d in (design,) if loaded_design is None else (design, loaded_design):
        _, status = seed_objectives(wheel, d, work)
        if status != "ok":
            raise InputError("wheel", wheel.name, f"a tread that finishes the runs ({status})")
    return work.share()


def robust_design(design, config, reference_share: float | None = None):
    """The robust study's design configuration of a case (:meth:`StudyConfig.robust`).

    Adds to ``design`` the other load state with weight ``config.loaded_share``,
    the tolerance set as g3 set-ups (``config.tolerance_constraint``) and the
    wear-concentration limit ``reference_share + config.wear_share_margin``.
    """
    from treadopt.study.config import load_wagon

    changes = {}
    if config.loaded_share > 0:
        other = with_wagon(design, load_wagon(other_load_state(config))).runner
        changes["extra_runners"] = ((float(config.loaded_share), other),)
    if config.tolerance_constraint:
        changes["tolerance_setups"] = tuple((s.rail, s.geometry) for s in tolerance_setups(
            base=design.geometry))
    if config.wear_share_margin is not None:
        if reference_share is None or not math.isfinite(reference_share):
            raise InputError("reference_share", reference_share,
                             "LM's measured wear share (0-1) for the wear-concentration limit")
        changes["wear_share_limit"] = min(1.0, reference_share + config.wear_share_margin)
    return replace(design, **changes)


def required_speed(config, reference_conservative_kmh: float | None) -> float:
    """Speed [km/h] Des1 / Des2 must be stable to (the study's stability check).

    ``stability_margin x speed_kmh``; with ``stability_rule = "lm"`` also LM's
    conservative critical speed minus the search tolerance and 1.1 x 120 km/h.
    """
    need = config.stability_margin * config.speed_kmh
    if config.stability_rule == "lm":
        need = max(need, 1.1 * SERVICE_SPEED_KMH)
        if reference_conservative_kmh is not None:
            need = max(need, reference_conservative_kmh
                       - config.conicity_study.speed_tolerance_kmh)
    return need
