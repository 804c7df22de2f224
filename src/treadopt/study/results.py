"""Progress records and result dataclasses of the main job."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from treadopt._atomic import atomic_write_text
from treadopt.assess.assessment import objective_criteria

__all__ = ["OBJECTIVE_UNITS", "objective_criteria", "verdicts", "load_case", "wagon_label",
           "StudyProgress", "CaseOutcome", "ProfileOutcome", "StudySummary", "case_dir",
           "finite_or_none", "write_json"]


def case_dir(case: int) -> str:
    """Folder / summary key of a design case (``"case1"``)."""
    return f"case{case}"


@dataclass(frozen=True)
class StudyProgress:
    """What the progress callback of :func:`run_study` receives.

    Attributes
    ----------
    stage : str
        ``"conicity study"``, ``"optimise case1"`` / ``"optimise case2"``,
        ``"evaluate"``, ``"report"`` or ``"done"``.
    message : str
        Human-readable detail.
    done, total : int
        Work done / total in this stage (generations for the GA, treads,
        profiles); total 0 = unknown.
    evaluations, cache_hits : int
        Cumulative requested evaluations and cache hits (GA stages).
    best_f : float
        Best objective so far (GA stages; inf if none feasible yet).
    feasible_share : float
        Share of the last generation's offspring that were feasible.
    eta : float
        Estimated seconds to the earliest end of the stage (nan = unknown).
    """

    stage: str
    message: str = ""
    done: int = 0
    total: int = 0
    evaluations: int = 0
    cache_hits: int = 0
    best_f: float = float("inf")
    feasible_share: float = float("nan")
    eta: float = float("nan")


ProgressFn = Callable[[StudyProgress], None]


@dataclass(frozen=True)
class CaseOutcome:
    """Optimum of one design case.

    Attributes
    ----------
    case : int
    names : tuple of str
        Design variables (paper Table 4 / 5).
    x : numpy.ndarray
        Best design vector [m].
    f : float
        Its objective (paper Eq. 21); inf if no feasible design was found.
    feasible : bool
    status : str
        Evaluation status of the best design.
    values : dict of str -> float
        f1..f5 (SI) and the conicity of the best design.
    best_generation, generations : int
        Generation of the last improvement and generations run (paper Fig. 6:
        47/66 and 53/74).
    n_evaluations, cache_hits : int
        Requested evaluations and how many came from the cache.
    stop_reason : str
    method : str
    ranking : tuple of (x, f, values)
        Best distinct feasible designs of the run, best first (for the
        Des selection; not written to JSON).
    """

    case: int
    names: tuple[str, ...]
    x: np.ndarray
    f: float
    feasible: bool
    status: str
    values: dict
    best_generation: int
    generations: int
    n_evaluations: int
    cache_hits: int
    stop_reason: str
    method: str
    ranking: tuple = field(default=(), compare=False, repr=False)

    @property
    def outcome(self) -> str:
        """What happened, in words (also when nothing feasible was found)."""
        ga = {"converged": "the best value did not improve within the stagnation limit",
              "max_generations": "the generation limit was reached",
              "stalled": "no new design could be generated"}.get(self.stop_reason,
                                                                  self.stop_reason)
        if not self.feasible:
            return (f"no feasible design in {self.n_evaluations} evaluations (best individual "
                    f"{self.status}); the GA stopped after {self.generations} generations "
                    f"because {ga}")
        return (f"best design at generation {self.best_generation} of {self.generations}; "
                f"the GA stopped because {ga}")

    def to_json(self) -> dict:
        """JSON form (design in mm).

        ``stop_reason`` is ``"no_feasible_design"`` when nothing feasible was
        found, whatever stopped the GA (that is ``ga_stop_reason``:
        ``"converged"``, ``"max_generations"``, ``"stalled"``).
        """
        return {
            "case": case_dir(self.case),
            "method": self.method,
            "design_names": list(self.names),
            "design_mm": [float(v) * 1e3 for v in self.x],
            "f": finite_or_none(self.f),
            "feasible": self.feasible,
            "status": self.status,
            "values": {k: finite_or_none(v) for k, v in self.values.items()},
            "best_generation": self.best_generation,
            "generations": self.generations,
            "n_evaluations": self.n_evaluations,
            "cache_hits": self.cache_hits,
            "stop_reason": self.stop_reason if self.feasible else "no_feasible_design",
            "ga_stop_reason": self.stop_reason,
            "outcome": self.outcome,
            "units": {"design_mm": "mm", **{k: OBJECTIVE_UNITS[k] for k in self.values
                                            if k in OBJECTIVE_UNITS}},
        }


@dataclass(frozen=True)
class ProfileOutcome:
    """Evaluation of one compared profile (LM, Des1, Des2).

    Attributes
    ----------
    name : str
    case : int or None
    objective : dict
        ``f``, ``f1`` ... ``f5`` (SI, f5 in N) and ``status``.
    conicity_3mm : float
        EN 15302 equivalent conicity at 3 mm.
    band_width : float
        Contact band width of the right wheel at +-3 mm [m].
    critical_speed : float or None
        [m/s] (None if not computed).
    critical_bound : str or None
        ``HuntingResult.bound``.
    critical : dict or None
        Seed-ensemble figures of the critical speed (statistic, conservative
        and median speeds, failures, seeds) [km/h]; None for a single-sample
        search or without hunting runs.
    """

    name: str
    case: int | None
    objective: dict
    conicity_3mm: float
    band_width: float
    critical_speed: float | None
    critical_bound: str | None
    critical: dict | None = None


@dataclass(frozen=True)
class StudySummary:
    """Outcome of :func:`run_study` (also written as ``summary.json``).

    Attributes
    ----------
    out_dir : pathlib.Path
    best_conicity : float
    z1, z2 : (float, float)
        Fixed contact points [m].
    conicity_source : str
        ``"study"``, ``"cache"`` or ``"paper"``.
    cases : dict of int -> CaseOutcome
    profiles : dict of str -> ProfileOutcome
    summary : dict
        The ``summary.json`` content.
    report : pathlib.Path or None
    """

    out_dir: Path
    best_conicity: float
    z1: tuple[float, float]
    z2: tuple[float, float]
    conicity_source: str
    cases: dict
    profiles: dict
    summary: dict
    report: Path | None


#: Units of the objective terms wherever they are stored (summary.json, result.json): SI.
OBJECTIVE_UNITS = {"f": "-", "f1": "m/s^2", "f2": "-", "f3": "-", "f4": "-", "f5": "N"}


def verdicts(objective: dict | None, criteria: dict) -> dict:
    """``{"f1": "pass" | "fail" | None, ...}``: each term against its limit (None = no value
    or no limit)."""
    out = {}
    for key, c in criteria.items():
        v = (objective or {}).get(key)
        lim = c.get("limit")
        out[key] = None if v is None or lim is None else ("pass" if v <= lim else "fail")
    return out


def load_case(wagon_label: str, total_mass: float, static_wheel_load: float) -> dict:
    """The wagon load case of a run: label, total mass, static wheel and axle load."""
    return {"wagon": wagon_label, "total_mass_kg": float(total_mass),
            "static_wheel_load_kN": float(static_wheel_load) / 1e3,
            "axle_load_kN": 2.0 * float(static_wheel_load) / 1e3}


#: How the built-in wagons are named for the user.
_WAGON_LABELS = {
    "k2-empty": "paper wagon (Table 2), empty (k2-empty)",
    "k2-loaded": "paper wagon loaded to 21 t per axle (k2-loaded)",
}


def wagon_label(wagon: object) -> str:
    """How a run's wagon is named for the user (None = the paper's empty wagon)."""
    if wagon is None:
        return _WAGON_LABELS["k2-empty"]
    return _WAGON_LABELS.get(str(wagon), f"wagon {wagon}")


def finite_or_none(v: Any) -> float | None:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def write_json(path: Path, data: Any) -> Path:
    return atomic_write_text(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


