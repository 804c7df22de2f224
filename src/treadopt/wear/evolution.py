"""The wear loop: run the duty, scale to a step, smooth, update, repeat.

Each step (docs/wear-evolution.md §3):

1. :func:`treadopt.wear.step.wear_rate` runs the duty with the current
   profiles (the rail stays new, or a given worn rail) and returns the radial
   wear-rate profile of each wheel [m per m run];
2. the rate is smoothed by a Gaussian filter of standard deviation
   ``settings.smoothing`` (zero padding beyond the profile ends, so the worn
   area is kept: the filter's weights sum to one);
3. the step mileage is the one at which the largest smoothed depth reaches
   ``settings.max_depth_step`` (fixed-depth step control), at most
   ``settings.max_mileage_step`` and the mileage left;
4. the profiles lose ``rate x step`` radially on the grid and are rebuilt
   (PCHIP through the grid points, :meth:`Profile.from_points`), which
   checks them (finite, monotone s); the flange measures are taken;
5. a checkpoint (profiles, history) is written atomically; ``resume``
   continues from it and, every step being deterministic (fixed seeds), ends
   with the same result as an uninterrupted run.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.ndimage import gaussian_filter1d

from treadopt._atomic import atomic_write, atomic_write_text
from treadopt.assess._io import json_default
from treadopt.errors import ContactError, InputError, ProfileError, RunNotOkError
from treadopt.profiles.core import Profile
from treadopt.vehicle import contact_for_profiles
from treadopt.wear.duty import Duty, duty_to_dict
from treadopt.wear.measures import conicity_3mm, profile_measures, reprofiling
from treadopt.wear.step import WearSettings, wear_rate

__all__ = ["WearHistory", "WearStopped", "run_wear", "smooth_rate", "profile_grid", "CHECKPOINT"]

CHECKPOINT = "wear-checkpoint.npz"
_FORMAT = "treadopt.wear_checkpoint/1"


class WearStopped(RunNotOkError):
    """The evolution could not go on (a run derailed or lifted a wheel, or the contact
    geometry of the worn profile failed); ``history`` holds the states reached (also
    in the checkpoint).  The command exits with status 1."""

    def __init__(self, message: str, history: WearHistory):
        super().__init__(f"wear evolution stopped {message}; the states up to "
                         f"{history.mileage_km:.0f} km are kept")
        self.history = history


def profile_grid(profile: Profile, step: float) -> np.ndarray:
    """Uniform grid [m] over the profile, ``step`` apart, ends inside it."""
    n = int(math.floor((profile.s_max - profile.s_min) / step + 1e-9))
    return profile.s_min + step * np.arange(n + 1)


def smooth_rate(rate: np.ndarray, sigma: float, ds: float) -> np.ndarray:
    """Gaussian filter (std ``sigma`` [m]) along the last axis of a rate on a grid of
    step ``ds`` [m]; zero padding, so the area under the rate is kept while the
    rate vanishes near the ends (truncated at 4 sigma)."""
    if sigma <= 0.0:
        return np.array(rate, dtype=float)
    return gaussian_filter1d(np.asarray(rate, float), sigma / ds, axis=-1, mode="constant",
                             cval=0.0, truncate=4.0)


@dataclass
class WearHistory:
    """Result of a wear evolution.

    Attributes
    ----------
    grid : (n_g,) profile grid [m].
    z_new : (2, n_g) new wheel profiles (left, right) on the grid [m].
    profiles : list of (2, n_g) worn profiles after each step (index 0 = new).
    rates : list of (2, n_g) smoothed wear rates of each step [m/m].
    records : list of dict, one per state (index 0 = new): mileage_km and the
        measures of :func:`treadopt.wear.measures.profile_measures` of each
        wheel (``left`` / ``right``), conicity, step size, volume balance.
    done : True when the target mileage was reached.
    """

    grid: np.ndarray
    z_new: np.ndarray
    profiles: list = field(default_factory=list)
    rates: list = field(default_factory=list)
    records: list = field(default_factory=list)
    done: bool = False
    key: str = ""

    @property
    def mileage_km(self) -> float:
        return float(self.records[-1]["mileage_km"]) if self.records else 0.0

    def profile(self, k: int = -1, side: int = 0, name: str = "") -> Profile:
        z = self.profiles[k][side]
        return Profile.from_points(self.grid, z, "wheel",
                                   name or f"worn {self.records[k]['mileage_km']:.0f} km",
                                   provenance="treadopt wear evolution")

    def save(self, path) -> Path:
        meta = {"format": _FORMAT, "records": self.records, "done": self.done, "key": self.key}

        def writer(fh):
            np.savez_compressed(fh, meta=np.array(json.dumps(meta, default=json_default)),
                                grid=self.grid, z_new=self.z_new,
                                profiles=np.array(self.profiles), rates=np.array(self.rates)
                                if self.rates else np.zeros((0, 2, self.grid.size)))

        return atomic_write(Path(path), writer)

    @classmethod
    def load(cls, path) -> WearHistory:
        path = Path(path)
        if not path.is_file():
            raise InputError("--resume", str(path), "an existing wear checkpoint")
        try:
            with np.load(path, allow_pickle=False) as d:
                meta = json.loads(str(d["meta"]))
                if meta.get("format") != _FORMAT:
                    raise InputError("--resume", str(path), f"a checkpoint of format {_FORMAT}")
                return cls(grid=np.array(d["grid"]), z_new=np.array(d["z_new"]),
                           profiles=list(np.array(d["profiles"])),
                           rates=list(np.array(d["rates"])), records=meta["records"],
                           done=bool(meta["done"]), key=meta["key"])
        except InputError:
            raise
        except Exception as exc:  # not an npz, truncated, missing arrays, bad JSON
            raise InputError("--resume", str(path), "a wear checkpoint written by treadopt wear",
                             detail=f"({type(exc).__name__}: {exc})") from None


def run_key(wheel_left, wheel_right, rail, rail_right, duty, settings, mileage, wagons=None):
    """Hash of everything that decides the result (a resumed run must match it)."""
    h = hashlib.sha256()
    for p in (wheel_left, wheel_right, rail, rail_right):
        s, z = p.sample(1e-4)
        h.update(np.round(s, 12).tobytes())
        h.update(np.round(z, 12).tobytes())
    h.update(json.dumps(duty_to_dict(duty), sort_keys=True).encode())
    h.update(json.dumps(settings.to_dict(), sort_keys=True).encode())
    h.update(repr(float(mileage)).encode())
    return h.hexdigest()[:16]


def _measure(history: WearHistory, k: int, profiles, new_profiles, rail, rail_right) -> dict:
    rec = {}
    for side, name in ((0, "left"), (1, "right")):
        m = profile_measures(profiles[side], new_profiles[side], history.grid)
        m.update(reprofiling(profiles[side], new_profiles[side], history.grid))
        rec[name] = m
    contact = contact_for_profiles(profiles[0], rail, profiles[1], rail_right)
    rec["conicity_3mm"] = conicity_3mm(contact)
    y = contact.y0 + contact.dy * np.arange(contact.delta_r.size)
    rec["conicity_curve"] = [[float(a), float(equiv)] for a, equiv in _conicity_curve(y, contact)]
    return rec


def _conicity_curve(y, contact):
    from treadopt.contact.conicity import equivalent_conicity

    keep = np.abs(y) <= 0.015
    amps = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e-3
    out = []
    for a in amps:
        try:
            out.append((a * 1e3, float(equivalent_conicity(y[keep], contact.delta_r[keep], a))))
        except InputError:
            out.append((a * 1e3, math.nan))
    return out


def run_wear(wheel_left, rail, duty: Duty, settings: WearSettings, mileage: float, *,
             wheel_right=None, rail_right=None, checkpoint=None, resume: bool = False,
             progress=None, stop_at_limit: bool = False, map_fn=None) -> WearHistory:
    """Evolve the wheel profiles over ``mileage`` [m] of the duty.

    Parameters
    ----------
    wheel_left : Profile (new wheel, right-side frame; both wheels unless
        ``wheel_right``).
    rail : Profile (new rail, or a worn rail; it stays as given).
    duty : Duty.
    settings : WearSettings.
    mileage : target mileage [m], (0, 2e9].
    checkpoint : path of the checkpoint file (written after every step).
    resume : continue from ``checkpoint`` (its run key must match).
    progress : called as progress(kind, info dict) ("step" after each step,
        "run" after each simulation).
    map_fn : ``map``-like callable that runs a step's simulations (e.g. the
        ``map`` of a process pool, :func:`treadopt.wear.step.wear_rate`); the
        result does not depend on it.

    Returns
    -------
    WearHistory
    """
    if not (math.isfinite(mileage) and 0.0 < mileage <= 2e9):
        raise InputError("mileage", mileage, "(0, 2e9] m")
    wheel_right = wheel_left if wheel_right is None else wheel_right
    rail_right = rail if rail_right is None else rail_right
    key = run_key(wheel_left, wheel_right, rail, rail_right, duty, settings, mileage)
    new_profiles = (wheel_left, wheel_right)
    if resume:
        hist = WearHistory.load(checkpoint)
        if hist.key != key:
            raise InputError("--resume", str(checkpoint),
                             "a checkpoint of the same wheel, rail, duty, settings and mileage",
                             detail=f"(checkpoint key {hist.key}, this run {key})")
    else:
        lo = max(wheel_left.s_min, wheel_right.s_min)
        hi = min(wheel_left.s_max, wheel_right.s_max)
        grid = lo + settings.grid_step * np.arange(
            int(math.floor((hi - lo) / settings.grid_step + 1e-9)) + 1)
        z_new = np.vstack([wheel_left.height(grid), wheel_right.height(grid)])
        hist = WearHistory(grid=grid, z_new=z_new, profiles=[z_new.copy()], key=key)
        rec = {"step": 0, "mileage_km": 0.0, "step_km": 0.0}
        rec.update(_measure(hist, 0, new_profiles, new_profiles, rail, rail_right))
        hist.records.append(rec)
        if checkpoint is not None:
            hist.save(checkpoint)
    grid = hist.grid
    ds = float(grid[1] - grid[0])
    wagons: dict = {}
    while not hist.done:
        t0 = time.perf_counter()
        k = len(hist.records) - 1
        if k == 0:
            current = new_profiles
        else:
            current = tuple(hist.profile(k, side, f"{p.name} worn") for side, p
                            in enumerate(new_profiles))

        def on_run(done, total, step=k + 1):  # the step number of this iteration
            if progress is not None:
                progress("run", {"step": step, "done": done, "total": total})

        try:
            wr = wear_rate(current[0], current[1], rail, duty, settings, grid,
                           rail_right=rail_right, progress=on_run, wagons=wagons,
                           map_fn=map_fn)
        except ContactError as exc:
            raise WearStopped(f"the contact geometry of the worn profile at "
                              f"{hist.mileage_km:.0f} km failed ({exc})", hist) from None
        except RunNotOkError as exc:
            raise WearStopped(f"at {hist.mileage_km:.0f} km: {exc}", hist) from None
        smooth = smooth_rate(wr.rate, settings.smoothing, ds)
        peak = float(smooth.max())
        left = mileage - hist.mileage_km * 1e3
        step = left if peak <= 0.0 else min(settings.max_depth_step / peak,
                                             settings.max_mileage_step, left)
        if left - step < 1.0:  # do not leave a sliver of a step
            step = left
        z = hist.profiles[-1] - smooth * step
        try:
            worn = tuple(Profile.from_points(grid, z[side], "wheel", f"{p.name} worn")
                         for side, p in enumerate(new_profiles))
        except ProfileError as exc:
            raise ProfileError(f"the worn profile after {hist.mileage_km + step / 1e3:.0f} km "
                               f"is not valid: {exc}") from None
        peak_raw, se = wr.max_rate_se()
        r0 = next(iter(wagons.values())).wheel_radius
        r_grid = r0 + hist.profiles[-1]
        vol_grid = [2 * math.pi * float(np.trapezoid(r_grid[s] * wr.rate[s], grid))
                    for s in range(2)]
        vol_smooth = [2 * math.pi * float(np.trapezoid(r_grid[s] * smooth[s], grid))
                      for s in range(2)]
        rec = {
            "step": k + 1, "mileage_km": hist.mileage_km + step / 1e3, "step_km": step / 1e3,
            "max_rate_mm_per_10000km": peak * 1e10,
            "max_rate_raw_mm_per_10000km": peak_raw * 1e10,
            "max_rate_se_mm_per_10000km": se * 1e10,
            "volume_rate_cells_mm3_per_m": [float(v) * 1e9 for v in wr.volume_rate],
            "volume_rate_grid_mm3_per_m": [v * 1e9 for v in vol_grid],
            "volume_rate_smoothed_mm3_per_m": [v * 1e9 for v in vol_smooth],
            "wheelset_spread": [float(v) for v in wr.wheelset_spread],
            "per_case_max_mm_per_10000km": {n: float(v.max()) * 1e10
                                            for n, v in wr.per_case.items()},
            "runs": wr.n_runs, "wall_s": 0.0,
        }
        try:
            rec.update(_measure(hist, k + 1, worn, new_profiles, rail, rail_right))
        except ContactError as exc:
            raise WearStopped(f"the contact geometry of the worn profile at "
                              f"{rec['mileage_km']:.0f} km failed ({exc})", hist) from None
        rec["wall_s"] = time.perf_counter() - t0
        hist.profiles.append(z)
        hist.rates.append(smooth)
        hist.records.append(rec)
        hist.done = hist.mileage_km * 1e3 >= mileage - 1.0
        if stop_at_limit:
            from treadopt.wear.measures import first_limits

            if any(first_limits(hist.records).values()):
                hist.done = True
        if checkpoint is not None:
            hist.save(checkpoint)
        if progress is not None:
            progress("step", rec)
    return hist


def write_summary(path, history: WearHistory, extra: dict | None = None) -> Path:
    data = {"records": history.records, "done": history.done, **(extra or {})}
    return atomic_write_text(Path(path), json.dumps(data, indent=2, default=json_default))
