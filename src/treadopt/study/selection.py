"""Which candidate of a case becomes Des1 / Des2.

The GA ranks designs by the objective f alone.  A design is presented as
Des1 / Des2 only if it is also usable:

1. better than LM on f (seed-ensemble means on the same seeds), and
2. stable at least up to ``stability_margin x speed`` (1.1 x 90 km/h =
   99 km/h on the defaults; EN 14363 assesses running stability at 1.1
   times the admissible speed) by the seed-ensemble critical-speed method
   with its conservative figure: at no speed of the grid up to that speed
   may any seed end unstable (``VehicleCriticalSpeed.check``).

:func:`select_design` goes down the GA's ranking (best distinct feasible
designs, :attr:`treadopt.optimize.mpga.MPGAResult.ranking_x`) until a
candidate passes, at most ``max_candidates`` deep, and records every
candidate it rejected and why; the summary and the report say so.  A case
with no passing candidate has no Des: its best design is never presented
as one.

References
----------
.. [1] EN 14363:2016, running stability at 1.1 x the admissible speed.
.. [2] The paper, §5 (Des1, Des2 compared with LM).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from treadopt.errors import InfeasibleProfileError
from treadopt.optimize.problem import ProfileDesignConfig, design_profile

__all__ = ["Candidate", "Selection", "select_design"]


@dataclass(frozen=True)
class Candidate:
    """One design tried for a case.

    ``rank`` 1 = the best of the ranking (the GA optimum, or the best on the
    selection seeds); ``ga_f`` the GA's f when ``f`` is the re-evaluated one;
    ``verdict`` "chosen", "unstable",
    "not better than LM" or "no profile"; ``unstable_speed`` [m/s] the top
    speed of the check at which a seed was unstable, with the classes seen
    there; ``critical`` the check's JSON.
    """

    rank: int
    x: np.ndarray
    f: float
    values: dict
    verdict: str
    unstable_speed: float | None = None
    classes: dict | None = None
    critical: dict | None = None
    ga_f: float | None = None

    def to_json(self) -> dict:
        return {"rank": self.rank, "design_mm": [float(v) * 1e3 for v in self.x],
                "f": None if not math.isfinite(self.f) else float(self.f),
                "ga_f": self.ga_f,
                "verdict": self.verdict,
                "unstable_speed_kmh": (None if self.unstable_speed is None
                                       else self.unstable_speed * 3.6),
                "classes": self.classes}


@dataclass(frozen=True)
class Selection:
    """Outcome of :func:`select_design` for one case."""

    case: int
    chosen: Candidate | None
    tried: tuple[Candidate, ...]
    required_speed: float
    lm_f: float
    note: str

    @property
    def presented(self) -> bool:
        return self.chosen is not None

    def to_json(self) -> dict:
        return {"case": f"case{self.case}", "required_speed_kmh": self.required_speed * 3.6,
                "lm_f": None if not math.isfinite(self.lm_f) else self.lm_f,
                "chosen_rank": None if self.chosen is None else self.chosen.rank,
                "candidates": [c.to_json() for c in self.tried], "note": self.note}


def select_design(case: int, ranking: Sequence[tuple[np.ndarray, float, dict]],
                  design: ProfileDesignConfig, lm_f: float,
                  check: Callable[[object, float], object] | None, required_speed: float,
                  max_candidates: int = 20,
                  ga_f: Sequence[float] | None = None) -> Selection:
    """Go down ``ranking`` to the first usable design (module docstring).

    Parameters
    ----------
    case : int
    ranking : sequence of (x [m], f, values), best first (feasible designs).
    design : ProfileDesignConfig of the case (builds the profiles).
    lm_f : float, LM's objective on the same seeds (inf: LM failed a run).
    check : callable ``check(wheel, speed) -> SeedCriticalSpeed`` or None
        (no stability check).
    required_speed : float, m/s (<= 0: no stability check).
    max_candidates : int.
    ga_f : the GA's f of each ranking entry when ``ranking`` holds
        re-evaluated f (selection seeds), for the record.

    Returns
    -------
    Selection
    """
    tried: list[Candidate] = []
    for rank, (x, f, values) in enumerate(ranking[:max_candidates], start=1):
        x = np.asarray(x, dtype=float)
        extra = {} if ga_f is None else {"ga_f": float(ga_f[rank - 1])}
        if not f < lm_f:
            tried.append(Candidate(rank, x, float(f), dict(values), "not better than LM", **extra))
            break  # the ranking is sorted: no later candidate is better
        try:
            wheel = design_profile(x, design)
        except InfeasibleProfileError:
            tried.append(Candidate(rank, x, float(f), dict(values), "no profile", **extra))
            continue
        if check is None or required_speed <= 0:
            tried.append(Candidate(rank, x, float(f), dict(values), "chosen", **extra))
            break
        res = check(wheel, required_speed)
        if res.v_any_bound == "above_range":
            tried.append(Candidate(rank, x, float(f), dict(values), "chosen",
                                   critical=res.to_dict(), **extra))
            break
        level = next(lv for lv in reversed(res.levels) if lv.n_unstable)
        tried.append(Candidate(rank, x, float(f), dict(values), "unstable", level.speed,
                               level.classes, res.to_dict(), **extra))
    chosen = next((c for c in tried if c.verdict == "chosen"), None)
    v = required_speed * 3.6
    if chosen is None:
        if not ranking:
            note = "no feasible design: nothing to present"
        elif tried and tried[-1].verdict == "not better than LM":
            note = (f"no candidate better than LM (f = {lm_f:.4f}) and stable to {v:.0f} km/h "
                    f"among the {len(tried)} tried: Des{case} is not presented")
        else:
            note = (f"none of the {len(tried)} best candidates is stable to {v:.0f} km/h: "
                    f"Des{case} is not presented")
    elif chosen.rank == 1:
        note = f"the GA optimum is better than LM and stable to {v:.0f} km/h"
    else:
        rejected = ", ".join(f"#{c.rank} ({c.verdict}"
                             + (f" at {c.unstable_speed * 3.6:.0f} km/h" if c.unstable_speed
                                else "") + ")" for c in tried if c is not chosen)
        note = (f"the GA optimum failed the check; Des{case} is candidate #{chosen.rank} "
                f"(f = {chosen.f:.4f}), the best one stable to {v:.0f} km/h; rejected: "
                f"{rejected}")
    return Selection(case, chosen, tuple(tried), float(required_speed), float(lm_f), note)
