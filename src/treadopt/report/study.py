"""The paper's whole study as one pipeline (``treadopt optimize``).

:func:`run_study` follows the flow chart of the paper (Fig. 5):

a. **optimal equivalent conicity** (paper §3): critical hunting speed of a
   set of conical treads, best conicity = highest critical speed, contact
   points Z1, Z2 of the best tread at -/+3 mm
   (:func:`treadopt.assess.conicity_study.run_conicity_study`); cached in
   ``conicity_study.json`` and reused while the settings match;
b. **profile optimisation** (paper §4.2, Table 3): the MPGA (or NSGA-II) on
   the design problem of each case (:mod:`treadopt.optimize.problem`), one
   checkpoint per generation under ``ga/<case>/`` so a stopped run resumes
   exactly;
c. **evaluation** of LM, Des1 (case-1 optimum) and Des2 (case-2 optimum) on
   the straight and curve scenarios (paper Table 1) plus their critical
   hunting speed: profiles, contact tables, simulation results and
   ``summary.json``;
d. the HTML **report** (:func:`treadopt.report.paper_report.build_report`).

The output folder is the run-folder layout of
:mod:`treadopt.report.paper_report`; in addition ``ga/<case>/checkpoint.pkl``
(the GA state), ``ga/<case>/result.json``, ``ga/<case>/pareto.csv``
(NSGA-II only), ``conicity_study.config.json`` (what the cached study was
computed with) and ``timings.json`` (wall times, kept out of
``summary.json`` so that a resumed run gives the same summary).  Every file
is written atomically.

The two scenarios are the vehicle layer's (:mod:`treadopt.vehicle.scenarios`,
run by :class:`treadopt.optimize.problem.VehicleScenarios`, see
:func:`paper_scenarios`): the paper's 600 m straight and the 600 m +
100 m transition + 500 m R800 (100 mm cant) + 100 m line at 90 km/h with
the US class-5 spectrum, 200 Hz output; ``length_scale`` shortens every
section for quick runs.  The curve terms f3-f5 are taken from the start of
the first transition to the end of the line (curve running, paper Eq. 20).
The critical speed (:class:`VehicleCriticalSpeed`) is the paper's method:
excited track, then ideal track, the speed lowered from the top until the
wheelset oscillation decays (``ConicitySettings.search``).

References
----------
.. [1] Wheel Profile Optimization of Speed-up Freight Train Based on
   Multi-population Genetic Algorithm (shared/paper): §2.2 (Table 1,
   Eqs. 20-21), §2.3 (g1-g3), §3 (optimal conicity, Fig. 4), §4.2 (Fig. 5),
   §5 (Table 3; Des1, Des2 vs LM).
.. [2] Handbook optimization.md §2 (MPGA loop, 100 + 90 gen evaluations)
   and §4.5 (cost planning, cache).
.. [3] O. Polach, Proc. IMechE F 220 (2006) 13-27 (perturbed-then-ideal
   track method of the nonlinear critical speed).
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
import tomllib
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from treadopt import __version__
from treadopt._atomic import atomic_write_text
from treadopt.assess.conicity_study import (
    NOMINAL_AMPLITUDE,
    ConicityStudyResult,
    run_conicity_study,
)
from treadopt.assess.hunting import HuntingResult, critical_speed
from treadopt.assess.objective import paper_objective
from treadopt.contact.table import build_contact_table
from treadopt.errors import ConfigError, InfeasibleProfileError, InputError
from treadopt.optimize.backends import Backend, SerialBackend
from treadopt.optimize.base import EvaluationBatch, Problem
from treadopt.optimize.mpga import MPGA, MPGAConfig, MPGAResult
from treadopt.optimize.problem import (
    CASE_VARIABLES,
    DEFAULT_CONICITY_BAND,
    ProfileDesignConfig,
    ProfileDesignProblem,
    VehicleScenarios,
    design_profile,
)
from treadopt.profiles import library
from treadopt.profiles.core import Profile
from treadopt.profiles.io import read_profile, write_csv, write_simpack
from treadopt.profiles.parametric import case1_construction, case2_construction
from treadopt.track import (
    Circular,
    Line,
    Transition,
    presets,
)
from treadopt.vehicle.config import load_wagon as load_wagon_file
from treadopt.vehicle.parameters import WagonParameters
from treadopt.vehicle.scenarios import get_scenario, scaled_line

__all__ = [
    "STRAIGHT",
    "CURVE",
    "ConicitySettings",
    "NSGA2Settings",
    "StudyConfig",
    "StudyProgress",
    "CaseOutcome",
    "ProfileOutcome",
    "StudySummary",
    "paper_scenarios",
    "VehicleCriticalSpeed",
    "load_wagon",
    "run_study",
]

#: Scenario names (paper Table 1).
STRAIGHT = "paper-straight"
CURVE = "paper-curve"
#: Shortest straight run [s]: the GB/T 5599 ride index uses 5 s windows.
MIN_STRAIGHT_DURATION = 6.0
SUMMARY_FORMAT = "treadopt.run/1"
_STUDY_CONFIG_FORMAT = "treadopt.conicity_study_config/1"
_METHODS = ("mpga", "nsga2")
logger = logging.getLogger("treadopt.report")
#: Irregularity of the scenarios and of the hunting excitation (paper §2.2: US class 5).
_SPECTRUM = get_scenario(STRAIGHT).spectrum
_KMH = 1.0 / 3.6


def _case_dir(case: int) -> str:
    return f"case{case}"


# --------------------------------------------------------------------------
# configuration
# --------------------------------------------------------------------------
def _from_table(cls, data: dict, where: str):
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: must be a table")
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(f"{where}: unknown setting(s) {unknown}; known: {sorted(known)}")
    try:
        return cls(**data)
    except TypeError as exc:
        raise ConfigError(f"{where}: {exc}") from exc


def _check_number(name: str, value: Any, low: float, high: float, integer: bool = False):
    ok = isinstance(value, int | float) and not isinstance(value, bool)
    if integer:
        ok = ok and float(value).is_integer()
    if not ok or not math.isfinite(value) or not low <= value <= high:
        kind = "integer" if integer else "number"
        raise InputError(name, value, f"{kind} in [{low:g}, {high:g}]")


@dataclass(frozen=True)
class ConicitySettings:
    """Settings of the optimal-conicity study and of every critical-speed search.

    Attributes
    ----------
    run : bool, default True
        Run the study (paper §3).  False: take the paper's best conicity
        ``paper_best_conicity`` and the Z1, Z2 of that cone without the
        hunting runs (no ``conicity_study.json`` is written).
    n_treads : int, default 13
        Number of conical treads (paper §3: 13).
    conicity_min, conicity_max : float, default 0.032, 0.16
        Range of their equivalent conicities at 3 mm (paper §3).
    paper_best_conicity : float, default 0.107
        Best conicity used when ``run`` is False (paper §3, Fig. 4).
    speed_min_kmh, speed_max_kmh : float, default 60, 250
        Search range of the critical speed [km/h] (paper §5.3: 135-142 km/h).
    speed_tolerance_kmh : float, default 1
        Final bracket width of the speed search [km/h].
    search : str, default "descending"
        Speed search (:func:`~treadopt.assess.hunting.find_critical_speed`):
        "descending" is the paper's procedure (§3: lower the speed from the
        top until the wagon neither derails nor keeps hunting), robust to
        isolated unstable speeds below the stability boundary; "bisection"
        finds the lowest unstable speed of a monotone model faster.
    search_step_kmh : float, default 10
        Speed step of the descending search [km/h].
    excited_length : float, default 800
        Length of the excited track before the ideal track [m] (paper §3:
        "an 800 m long line with excitation").
    ideal_length : float, default 400
        Length of the ideal straight track on which the oscillation is
        judged [m] (enough for the detector's 6 cycles at 2-3 Hz hunting).
    """

    run: bool = True
    n_treads: int = 13
    conicity_min: float = 0.032
    conicity_max: float = 0.16
    paper_best_conicity: float = 0.107
    speed_min_kmh: float = 60.0
    speed_max_kmh: float = 250.0
    speed_tolerance_kmh: float = 1.0
    excited_length: float = 800.0
    ideal_length: float = 400.0
    search: str = "descending"
    search_step_kmh: float = 10.0

    def __post_init__(self) -> None:
        if self.search not in ("descending", "bisection"):
            raise InputError("conicity_study.search", self.search, "descending | bisection")
        _check_number("conicity_study.search_step_kmh", self.search_step_kmh, 0.1, 100.0)
        if not isinstance(self.run, bool):
            raise InputError("conicity_study.run", self.run, "true or false")
        _check_number("conicity_study.n_treads", self.n_treads, 3, 100, integer=True)
        object.__setattr__(self, "n_treads", int(self.n_treads))
        _check_number("conicity_study.conicity_min", self.conicity_min, 0.01, 0.5)
        _check_number("conicity_study.conicity_max", self.conicity_max, 0.01, 0.5)
        if not self.conicity_min < self.conicity_max:
            raise InputError("conicity_study.conicity_max", self.conicity_max,
                             f"> conicity_min = {self.conicity_min}")
        _check_number("conicity_study.paper_best_conicity", self.paper_best_conicity, 0.01, 0.5)
        _check_number("conicity_study.speed_min_kmh", self.speed_min_kmh, 5.0, 490.0)
        _check_number("conicity_study.speed_max_kmh", self.speed_max_kmh, 10.0, 500.0)
        if not self.speed_min_kmh < self.speed_max_kmh:
            raise InputError("conicity_study.speed_max_kmh", self.speed_max_kmh,
                             f"> speed_min_kmh = {self.speed_min_kmh}")
        _check_number("conicity_study.speed_tolerance_kmh", self.speed_tolerance_kmh, 0.01,
                      self.speed_max_kmh - self.speed_min_kmh)
        _check_number("conicity_study.excited_length", self.excited_length, 10.0, 1e4)
        _check_number("conicity_study.ideal_length", self.ideal_length, 50.0, 1e4)

    @property
    def conicities(self) -> np.ndarray:
        """Target conicities of the treads, evenly spaced."""
        return np.linspace(self.conicity_min, self.conicity_max, self.n_treads)


@dataclass(frozen=True)
class NSGA2Settings:
    """Settings of ``--method nsga2`` (:func:`treadopt.optimize.nsga2.run_nsga2`).

    Attributes
    ----------
    pop_size : int, default 40
        Population size (also offspring per generation).
    n_gen : int, default 30
        Generations including the initial population.
    """

    pop_size: int = 40
    n_gen: int = 30

    def __post_init__(self) -> None:
        _check_number("nsga2.pop_size", self.pop_size, 4, 10000, integer=True)
        _check_number("nsga2.n_gen", self.n_gen, 1, 10000, integer=True)
        object.__setattr__(self, "pop_size", int(self.pop_size))
        object.__setattr__(self, "n_gen", int(self.n_gen))


@dataclass(frozen=True)
class StudyConfig:
    """Everything the study depends on; defaults are the paper's study.

    Load from TOML with :meth:`from_toml` (top-level keys as below, tables
    ``[conicity_study]``, ``[mpga]``, ``[nsga2]``); :meth:`quick` is a
    reduced set-up that runs every stage in a few minutes on 2 cores.

    Attributes
    ----------
    wheel : str, default "LM"
        Baseline wheel profile: a :mod:`treadopt.profiles.library` name or
        a profile file (paper: LM).
    rail : str, default "CN60"
        Rail profile (library name or file; paper: CN60).
    wagon : str or None, default None
        TOML file of wagon parameter overrides (format of
        :func:`treadopt.vehicle.config.load_wagon`); None = the paper's
        wagon (Table 2).
    speed_kmh : float, default 90
        Running speed of both scenarios [km/h] (paper Table 1).
    irregularity_seed : int, default 1
        Seed of the irregularity samples (the same for every profile).
    seed : int, default 1
        Seed of the optimiser (case 2 uses ``seed + 1``).
    length_scale : float, default 1.0
        Scale of the scenario track lengths (1.0 = the paper's 600 m
        straight and R800 line of Table 1).
    output_rate : float, default 200
        Output sample rate of the simulations [Hz] (paper Table 1).
    creep_law : str, default "she"
        Creep law of the vehicle model.
    cases : tuple of int, default (1, 2)
        Design cases to optimise (paper §2.1.1 / §2.1.2).
    method : str, default "mpga"
        ``"mpga"`` (the paper) or ``"nsga2"``.
    conicity_band : float, default 0.01
        g3 half-width: lambda_min, lambda_max = best -/+ band (paper Eq. 25
        gives no number; see :data:`treadopt.optimize.problem.DEFAULT_CONICITY_BAND`).
    guide_infeasible : bool, default False
        Rank g3 near misses by their distance to the band (not the paper).
    case1_bounds_mm, case2_bounds_mm : tuple or None, default None
        ``((lower...), (upper...))`` design bounds [mm]; None = paper Tables 4, 5.
    critical_speeds : bool, default True
        Compute the critical hunting speed of LM, Des1 and Des2 (paper §5.3).
    conicity_study : ConicitySettings
    mpga : MPGAConfig, default paper Table 3
    nsga2 : NSGA2Settings
    """

    wheel: str = "LM"
    rail: str = "CN60"
    wagon: str | None = None
    speed_kmh: float = 90.0
    irregularity_seed: int = 1
    seed: int = 1
    length_scale: float = 1.0
    output_rate: float = 200.0
    creep_law: str = "she"
    cases: tuple[int, ...] = (1, 2)
    method: str = "mpga"
    conicity_band: float = DEFAULT_CONICITY_BAND
    guide_infeasible: bool = False
    case1_bounds_mm: tuple | None = None
    case2_bounds_mm: tuple | None = None
    critical_speeds: bool = True
    conicity_study: ConicitySettings = field(default_factory=ConicitySettings)
    mpga: MPGAConfig = field(default_factory=MPGAConfig)
    nsga2: NSGA2Settings = field(default_factory=NSGA2Settings)

    def __post_init__(self) -> None:
        for name in ("wheel", "rail", "creep_law"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise InputError(name, getattr(self, name), "a non-empty string")
        if self.wagon is not None and not isinstance(self.wagon, str | os.PathLike):
            raise InputError("wagon", self.wagon, "a TOML file path or None")
        _check_number("speed_kmh", self.speed_kmh, 1.0, 400.0)
        for name in ("irregularity_seed", "seed"):
            _check_number(name, getattr(self, name), 0, 2**63 - 1, integer=True)
            object.__setattr__(self, name, int(getattr(self, name)))
        _check_number("length_scale", self.length_scale, 0.05, 1.0)
        _check_number("output_rate", self.output_rate, 50.0, 5000.0)
        # the ride index (GB/T 5599) needs at least one 5 s window of the straight run
        low = MIN_STRAIGHT_DURATION * self.speed_kmh * _KMH / 600.0
        if self.length_scale < low:
            raise InputError("length_scale", self.length_scale,
                             f">= {low:.3f} at {self.speed_kmh:g} km/h (straight run of at "
                             f"least {MIN_STRAIGHT_DURATION:g} s for the ride index)")
        cases = tuple(self.cases) if isinstance(self.cases, list | tuple) else (self.cases,)
        cases = tuple(int(c) if str(c) in ("1", "2") else c for c in cases)
        if not cases or any(c not in CASE_VARIABLES for c in cases) or len(set(cases)) != len(
                cases):
            raise InputError("cases", self.cases, "a non-empty subset of (1, 2)")
        object.__setattr__(self, "cases", tuple(sorted(cases)))
        if self.method not in _METHODS:
            raise InputError("method", self.method, " | ".join(_METHODS))
        _check_number("conicity_band", self.conicity_band, 1e-4, 0.1)
        for name in ("guide_infeasible", "critical_speeds"):
            if not isinstance(getattr(self, name), bool):
                raise InputError(name, getattr(self, name), "true or false")
        for case in (1, 2):
            name = f"case{case}_bounds_mm"
            b = getattr(self, name)
            if b is None:
                continue
            arr = np.asarray(b, dtype=float) if _is_numeric(b) else None
            if arr is None or arr.shape != (2, 3) or not np.all(np.isfinite(arr)) or np.any(
                    arr[1] <= arr[0]):
                raise InputError(name, b, "((3 lower), (3 upper)) in mm with upper > lower")
            object.__setattr__(self, name, tuple(tuple(float(v) for v in row) for row in arr))
        for name, cls in (("conicity_study", ConicitySettings), ("mpga", MPGAConfig),
                          ("nsga2", NSGA2Settings)):
            value = getattr(self, name)
            if isinstance(value, dict):
                value = (cls.from_dict(value) if cls is MPGAConfig
                         else _from_table(cls, value, f"[{name}]"))
                object.__setattr__(self, name, value)
            if not isinstance(value, cls):
                raise InputError(name, value, f"a {cls.__name__}")

    # -- presets / files
    @classmethod
    def quick(cls, **changes: Any) -> StudyConfig:
        """Reduced study that exercises every stage in a few minutes on 2 cores.

        2 populations x 6 individuals, MG 2, at most 3 generations
        (NSGA-II: 8 x 3); tracks at 0.25 of the paper's lengths (150 m
        straight: 6 s at 90 km/h, enough for the ride index); 5 treads,
        20 km/h descending steps, 10 km/h speed tolerance and 200 m + 200 m
        hunting track; a g3 band
        of +-0.03 so that the tiny populations meet feasible treads.
        """
        base = cls(
            length_scale=0.25,
            conicity_band=0.03,
            conicity_study=ConicitySettings(
                n_treads=5, speed_min_kmh=60.0, speed_max_kmh=220.0, speed_tolerance_kmh=10.0,
                search_step_kmh=20.0, excited_length=200.0, ideal_length=200.0),
            mpga=MPGAConfig(n_populations=2, population_size=6, mg=2, max_generations=3),
            nsga2=NSGA2Settings(pop_size=8, n_gen=3),
        )
        return replace(base, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain (TOML/JSON-serialisable) form; the inverse of :meth:`from_dict`."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("conicity_study", "mpga", "nsga2")}
        d["cases"] = list(self.cases)
        for name in ("case1_bounds_mm", "case2_bounds_mm"):
            if d[name] is not None:
                d[name] = [list(row) for row in d[name]]
        if d["wagon"] is not None:
            d["wagon"] = os.fspath(d["wagon"])
        d["conicity_study"] = asdict(self.conicity_study)
        d["mpga"] = self.mpga.to_dict()
        d["nsga2"] = asdict(self.nsga2)
        return d

    @classmethod
    def from_dict(cls, data: dict[str, Any], base: StudyConfig | None = None) -> StudyConfig:
        """Settings from a dict (e.g. parsed TOML) on top of ``base`` (default paper).

        Unknown keys raise :class:`~treadopt.errors.ConfigError`; nested
        tables override only the keys they give.
        """
        base = base or cls()
        if not isinstance(data, dict):
            raise ConfigError("study configuration must be a table")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ConfigError(f"unknown study setting(s) {unknown}; known: {sorted(known)}")
        changes = dict(data)
        for name in ("conicity_study", "nsga2"):
            if name in changes:
                table = changes[name]
                if not isinstance(table, dict):
                    raise ConfigError(f"[{name}] must be a table")
                changes[name] = _from_table(type(getattr(base, name)),
                                            {**asdict(getattr(base, name)), **table}, f"[{name}]")
        if "mpga" in changes:
            if not isinstance(changes["mpga"], dict):
                raise ConfigError("[mpga] must be a table")
            changes["mpga"] = MPGAConfig.from_dict({**base.mpga.to_dict(), **changes["mpga"]})
        for name in ("cases", "case1_bounds_mm", "case2_bounds_mm"):
            if isinstance(changes.get(name), list):
                changes[name] = tuple(tuple(v) if isinstance(v, list) else v
                                      for v in changes[name])
        try:
            return replace(base, **changes)
        except TypeError as exc:
            raise ConfigError(str(exc)) from exc

    @classmethod
    def from_toml(cls, path: str | os.PathLike, base: StudyConfig | None = None) -> StudyConfig:
        """Read a TOML file (see the class docstring); relative ``wagon`` paths
        are taken relative to the file."""
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ConfigError(f"{path}: cannot read ({exc})") from exc
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{path}: invalid TOML ({exc})") from exc
        wagon = data.get("wagon")
        if isinstance(wagon, str) and not Path(wagon).is_absolute():
            data["wagon"] = os.fspath(path.parent / wagon)
        return cls.from_dict(data, base)


def _is_numeric(obj: Any) -> bool:
    try:
        np.asarray(obj, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def load_wagon(path: str | os.PathLike | None) -> WagonParameters:
    """Wagon parameters of the study: the paper's (Table 2) or a TOML file of
    overrides (:func:`treadopt.vehicle.config.load_wagon` format).

    Parameters
    ----------
    path : path-like or None
        File; None gives the paper's wagon.

    Returns
    -------
    WagonParameters
    """
    return WagonParameters() if path is None else load_wagon_file(path)


def _profile(spec: str, kind: str) -> Profile:
    """A library profile by name, else a profile file."""
    if spec in library.names():
        return library.get(spec)
    path = Path(spec)
    if path.is_file():
        return read_profile(path, kind)
    raise InputError(f"{kind} profile", spec,
                     f"one of {library.names()} or an existing profile file")


# --------------------------------------------------------------------------
# the paper's scenarios and the critical-speed model
# --------------------------------------------------------------------------
def scenario_line(name: str, length_scale: float = 1.0) -> Line:
    """Track line of a vehicle scenario, every section scaled by ``length_scale``.

    ``"paper-straight"``: 600 m straight (paper §2.2, §5.3); ``"paper-curve"``:
    600 m straight, 100 m clothoid, 500 m left-hand R800 with 100 mm cant,
    100 m clothoid (paper Table 1).  The definitions are the vehicle
    layer's (:mod:`treadopt.vehicle.scenarios`).

    References
    ----------
    .. [1] The paper, §2.2, Table 1.
    """
    _check_number("length_scale", length_scale, 0.05, 1.0)
    return scaled_line(presets.get(get_scenario(name).line), length_scale)


def _section_range(line: Line, kinds: tuple) -> tuple[float, float]:
    starts = list(line.section_starts) + [line.length]
    ks = [k for k, sec in enumerate(line.sections) if isinstance(sec, kinds)]
    if not ks:
        raise InputError("line", line.name, f"a line with {kinds} sections")
    return float(starts[ks[0]]), float(starts[ks[-1] + 1])


def circular_section(length_scale: float = 1.0) -> tuple[float, float]:
    """Distance range [m] of the circular curve of the (scaled) curve scenario."""
    return _section_range(scenario_line(CURVE, length_scale), (Circular,))


def curving_section(length_scale: float = 1.0) -> tuple[float, float]:
    """Distance range [m] from the first transition to the end of the curve
    scenario: the part assessed for f3-f5 ("curve running", paper Eq. 20)."""
    return _section_range(scenario_line(CURVE, length_scale), (Transition, Circular))


def paper_scenarios(config: StudyConfig) -> VehicleScenarios:
    """The runner of the paper's two scenarios for ``config`` (picklable).

    :class:`treadopt.optimize.problem.VehicleScenarios`: contact data built
    once per wheel, then :func:`treadopt.vehicle.scenarios.run_scenario`
    for ``"paper-straight"`` and ``"paper-curve"`` (US class-5 irregularity
    from ``irregularity_seed``, common to every profile) at ``speed_kmh``
    with tracks scaled by ``length_scale``.

    References
    ----------
    .. [1] The paper, §2.2, Table 1.
    """
    options = {"seed": config.irregularity_seed, "length_scale": config.length_scale,
               "speed": config.speed_kmh * _KMH, "output_rate": config.output_rate,
               "creep_law": config.creep_law}
    if config.wagon is not None:
        options["wagon"] = load_wagon(config.wagon)
    return VehicleScenarios(options=tuple(options.items()))


@dataclass(frozen=True)
class VehicleCriticalSpeed:
    """Nonlinear critical hunting speed of a wheel profile (picklable, ``fn(wheel)``).

    The paper's method (§3) with the assess layer's
    :class:`~treadopt.assess.hunting.VehicleHuntingRun`: ``excited_length``
    of excited track, then ``ideal_length`` of ideal straight track; a speed
    is unstable when the wheelset oscillation on the ideal part does not
    decay (or the wagon derails); the speed is searched between
    ``speed_min`` and ``speed_max`` to ``tolerance``, by default descending
    from ``speed_max`` (the paper's procedure; serial: the speeds tried do
    not depend on the number of workers; :func:`run_study` runs profiles in
    parallel).

    Attributes
    ----------
    wagon : WagonParameters or None
    rail : str
    spectrum : str
        Spectrum of the excitation (paper: US class 5).
    seed : int
    speed_min, speed_max, tolerance : float
        [m/s].
    excited_length, ideal_length : float
        [m].
    creep_law : str
    search, step : str, float
        Speed search and its step [m/s] (:func:`find_critical_speed`).

    References
    ----------
    .. [1] The paper, §3 and §5.3 (LM 135, Des1 142, Des2 140 km/h).
    .. [2] Polach 2006 (perturbed-then-ideal track method).
    """

    wagon: WagonParameters | None = None
    rail: str = "CN60"
    spectrum: str = "fra5"
    seed: int = 1
    speed_min: float = 60.0 * _KMH
    speed_max: float = 250.0 * _KMH
    tolerance: float = 1.0 * _KMH
    excited_length: float = 800.0
    ideal_length: float = 400.0
    creep_law: str = "she"
    search: str = "descending"
    step: float = 10.0 * _KMH

    @classmethod
    def from_settings(cls, s: ConicitySettings, wagon: WagonParameters | None, rail: str,
                      spectrum: str, seed: int, creep_law: str) -> VehicleCriticalSpeed:
        """Build from the study's :class:`ConicitySettings`."""
        return cls(wagon, rail, spectrum, seed, s.speed_min_kmh * _KMH, s.speed_max_kmh * _KMH,
                   s.speed_tolerance_kmh * _KMH, s.excited_length, s.ideal_length, creep_law,
                   s.search, s.search_step_kmh * _KMH)  # fmt: skip

    def __call__(self, wheel: Profile) -> HuntingResult:
        return critical_speed(
            wheel, _profile(self.rail, "rail"), self.wagon, self.speed_min, self.speed_max,
            self.tolerance, self.excited_length, self.ideal_length, self.seed,
            search=self.search, step=self.step, spectrum=self.spectrum, creep_law=self.creep_law,
        )  # fmt: skip


# --------------------------------------------------------------------------
# progress and results
# --------------------------------------------------------------------------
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

    def to_json(self) -> dict:
        """JSON form (design in mm)."""
        return {
            "case": _case_dir(self.case),
            "method": self.method,
            "design_names": list(self.names),
            "design_mm": [float(v) * 1e3 for v in self.x],
            "f": _finite_or_none(self.f),
            "feasible": self.feasible,
            "status": self.status,
            "values": {k: _finite_or_none(v) for k, v in self.values.items()},
            "best_generation": self.best_generation,
            "generations": self.generations,
            "n_evaluations": self.n_evaluations,
            "cache_hits": self.cache_hits,
            "stop_reason": self.stop_reason,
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
    """

    name: str
    case: int | None
    objective: dict
    conicity_3mm: float
    band_width: float
    critical_speed: float | None
    critical_bound: str | None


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


def _finite_or_none(v: Any) -> float | None:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _write_json(path: Path, data: Any) -> Path:
    return atomic_write_text(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


# --------------------------------------------------------------------------
# stage a: optimal conicity
# --------------------------------------------------------------------------
def _study_key(config: StudyConfig) -> dict:
    """What the cached conicity study depends on."""
    wagon = load_wagon(config.wagon)
    return {
        "format": _STUDY_CONFIG_FORMAT,
        "settings": asdict(config.conicity_study),
        "rail": config.rail,
        "spectrum": _SPECTRUM,
        "irregularity_seed": config.irregularity_seed,
        "creep_law": config.creep_law,
        "wagon": {f.name: getattr(wagon, f.name) for f in fields(wagon)},
        "amplitude": NOMINAL_AMPLITUDE,
    }


def _conicity_stage(config: StudyConfig, out_dir: Path, workers: int,
                    report: ProgressFn) -> tuple[ConicityStudyResult | None, str]:
    settings = config.conicity_study
    if not settings.run:
        return None, "paper"
    path = out_dir / "conicity_study.json"
    key_path = out_dir / "conicity_study.config.json"
    key = _study_key(config)
    if path.is_file() and key_path.is_file():
        try:
            cached_key = json.loads(key_path.read_text())
        except json.JSONDecodeError:
            cached_key = None
        if cached_key == key:
            report(StudyProgress("conicity study", "reusing conicity_study.json", 1, 1))
            return ConicityStudyResult.load_json(path), "cache"
    wagon = load_wagon(config.wagon)
    fn = VehicleCriticalSpeed.from_settings(settings, wagon, config.rail, _SPECTRUM,
                                            config.irregularity_seed, config.creep_law)
    n = settings.n_treads
    report(StudyProgress("conicity study", f"critical speed of {n} conical treads", 0, n))
    done = [0]

    def tread_done(i: int, res: HuntingResult) -> None:
        done[0] += 1
        report(StudyProgress("conicity study", f"tread {i + 1}: {res.critical_speed_kmh:.0f} "
                             f"km/h ({res.bound})", done[0], n))

    result = run_conicity_study(fn, settings.conicities, _profile(config.rail, "rail"),
                                max_workers=max(1, min(workers, n)), progress=tread_done)
    result.save_json(path)
    _write_json(key_path, key)
    return result, "study"


# --------------------------------------------------------------------------
# stage b: optimisation
# --------------------------------------------------------------------------
def _design_config(config: StudyConfig, case: int, study: ConicityStudyResult | None,
                   runner: VehicleScenarios) -> ProfileDesignConfig:
    bounds = getattr(config, f"case{case}_bounds_mm")
    kwargs: dict[str, Any] = {"runner": runner, "conicity_band": config.conicity_band,
                              "guide_infeasible": config.guide_infeasible,
                              "curve_section": curving_section(config.length_scale)}
    if bounds is not None:
        kwargs["lower"] = tuple(v * 1e-3 for v in bounds[0])
        kwargs["upper"] = tuple(v * 1e-3 for v in bounds[1])
    if study is not None:
        return ProfileDesignConfig.from_conicity_study(study, case, **kwargs)
    return ProfileDesignConfig.from_best_conicity(
        case, config.conicity_study.paper_best_conicity, rail=config.rail, **kwargs)


def _plain(value: Any) -> Any:
    """JSON-comparable form of settings (dataclasses, tuples, numpy scalars)."""
    if hasattr(value, "__dataclass_fields__"):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _ga_key(design: ProfileDesignConfig, config: StudyConfig, case: int) -> dict:
    """What a GA checkpoint depends on (a resume with other settings is refused)."""
    d = {f.name: getattr(design, f.name) for f in fields(design) if f.name != "runner"}
    return _plain({
        "method": config.method,
        "seed": config.seed + case - 1,
        "optimiser": config.mpga if config.method == "mpga" else config.nsga2,
        "design": d,
        "scenarios": dict(getattr(design.runner, "options", ())),
    })


def _changed(old: Any, new: Any, prefix: str = "") -> list[str]:
    """Dotted names of the settings that differ."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for k in sorted(set(old) | set(new)):
            out += _changed(old.get(k), new.get(k), f"{prefix}{k}.")
        return out
    return [] if old == new else [prefix.rstrip(".")]


def _check_resume(ga_dir: Path, key: dict, resume: bool) -> bool:
    """True if the case continues from its checkpoint; writes the key of a fresh start."""
    key_path = ga_dir / "problem.json"
    if resume and (ga_dir / "checkpoint.pkl").is_file():
        if key_path.is_file():
            old = json.loads(key_path.read_text())
            if old != key:
                changed = _changed(old, key)
                raise ConfigError(
                    f"--resume: {ga_dir} was started with other settings (changed: "
                    f"{', '.join(changed)}); run without --resume to start it afresh")
        return True
    _write_json(key_path, key)
    return False


class _BestTracker:
    """Backend wrapper that records the best feasible objective seen (parent side)."""

    def __init__(self, inner: Backend, best: float = float("inf")) -> None:
        self.inner = inner
        self.best = best

    def evaluate(self, problem: Problem, X: np.ndarray) -> EvaluationBatch:
        batch = self.inner.evaluate(problem, X)
        ok = batch.feasible
        if ok.any():
            self.best = min(self.best, float(batch.objective[ok].min()))
        return batch

    def close(self) -> None:
        """The wrapped backend is closed by its owner."""


def _run_mpga(problem: ProfileDesignProblem, config: StudyConfig, case: int, ga_dir: Path,
              backend: Backend, resume: bool, report: ProgressFn) -> CaseOutcome:
    """MPGA of one case; ``resume``: continue its checkpoint (checked by the caller)."""
    stage = f"optimise {_case_dir(case)}"
    checkpoint = ga_dir / "checkpoint.pkl"
    log_csv = ga_dir / "generations.csv"
    seed = config.seed + case - 1

    def progress(p) -> None:
        report(StudyProgress(stage, f"generation {p.generation} (stagnant {p.stagnation}/{p.mg})",
                             p.generation, p.max_generations, p.evaluations, p.cache_hits,
                             p.best_f, p.feasible_share, p.eta))

    if resume:
        run = MPGA.from_checkpoint(checkpoint, problem, backend=backend, log_csv=log_csv,
                                   progress=progress)
    else:
        for stale in (checkpoint, log_csv, ga_dir / "result.json"):
            stale.unlink(missing_ok=True)
        run = MPGA(problem, config.mpga, seed=seed, backend=backend, checkpoint=checkpoint,
                   log_csv=log_csv, progress=progress)
    res: MPGAResult = run.run()
    if res.stop_reason == "interrupted":
        raise KeyboardInterrupt(f"{stage} interrupted after generation {res.generations}")
    values = dict(zip(res.value_names, map(float, res.best_values), strict=True))
    return CaseOutcome(case, problem.names, np.asarray(res.best_x, dtype=float),
                       float(res.best_f) if res.feasible else float("inf"), res.feasible,
                       str(res.best_status), values, int(res.best_generation),
                       int(res.generations), int(res.n_evaluations), int(res.cache_hits),
                       res.stop_reason, "mpga")


def _nsga2_log(path: Path, rows: list[list]) -> None:
    from treadopt.optimize.checkpoint import write_csv_rows

    write_csv_rows(path, ["generation", "overall_best", "front_size", "hypervolume",
                          "evaluations", "cache_hits", "feasible_share", "wall_time_s"], rows)


def _read_rows(path: Path) -> list[list]:
    if not path.is_file():
        return []
    lines = path.read_text().splitlines()[1:]
    return [[int(p[0]), float(p[1]), int(p[2]), float(p[3]), int(p[4]), int(p[5]),
             float(p[6]), float(p[7])] for p in (line.split(",") for line in lines if line)]


def _run_nsga2(problem: ProfileDesignProblem, config: StudyConfig, case: int, ga_dir: Path,
               backend: Backend, resume: bool, report: ProgressFn) -> CaseOutcome:
    from treadopt.optimize.nsga2 import resume_nsga2, run_nsga2

    stage = f"optimise {_case_dir(case)}"
    checkpoint = ga_dir / "checkpoint.pkl"
    log_csv = ga_dir / "generations.csv"
    rows = _read_rows(log_csv) if resume else []
    tracker = _BestTracker(backend, min((r[1] for r in rows), default=float("inf")))

    def progress(p) -> None:
        del rows[p.generation - 1:]  # a resumed run rewrites the rows it repeats
        rows.append([p.generation, tracker.best, p.front_size, p.hypervolume, p.evaluations,
                     p.cache_hits, p.feasible_share, p.elapsed])
        _nsga2_log(log_csv, rows)
        report(StudyProgress(stage, f"generation {p.generation}, front {p.front_size}",
                             p.generation, p.n_gen, p.evaluations, p.cache_hits, tracker.best,
                             p.feasible_share, p.eta))

    if resume:
        res = resume_nsga2(checkpoint, problem, backend=tracker, progress=progress)
    else:
        for stale in (checkpoint, log_csv, ga_dir / "result.json", ga_dir / "pareto.csv"):
            stale.unlink(missing_ok=True)
        res = run_nsga2(problem, pop_size=config.nsga2.pop_size, n_gen=config.nsga2.n_gen,
                        seed=config.seed + case - 1, backend=tracker, checkpoint=checkpoint,
                        progress=progress)
    if res.stop_reason == "interrupted":
        raise KeyboardInterrupt(f"{stage} interrupted after generation {res.generations}")
    res.pareto_front_table().to_csv(ga_dir / "pareto.csv")
    point = res.choose()
    values = dict(zip(res.value_names, map(float, point.values), strict=True))
    status = str(res.status[point.index])
    best = np.asarray([r[1] for r in rows]) if rows else np.array([np.inf])
    finite = np.isfinite(best)
    best_gen = int(rows[int(np.argmax(best == best[finite].min()))][0]) if finite.any() else 0
    return CaseOutcome(case, problem.names, np.asarray(point.x, dtype=float),
                       float(point.weighted) if point.feasible else float("inf"),
                       bool(point.feasible), status, values, best_gen, int(res.generations),
                       int(res.n_evaluations), int(res.cache_hits), res.stop_reason, "nsga2")


# --------------------------------------------------------------------------
# stage c: evaluation of LM, Des1, Des2
# --------------------------------------------------------------------------
def _design_wheel(case: int, x: np.ndarray, design: ProfileDesignConfig):
    """(profile, construction points) of a design vector, or (None, {}) if it has none."""
    build = case1_construction if case == 1 else case2_construction
    try:
        con = build(float(x[0]), float(x[1]), float(x[2]), design.z1, design.z2)
        return design_profile(x, design), con.points
    except InfeasibleProfileError:
        return None, {}


def evaluate_profile(name: str, wheel: Profile, design: ProfileDesignConfig, out_dir: str,
                     critical: VehicleCriticalSpeed | None, case: int | None = None
                     ) -> ProfileOutcome:
    """Evaluate one profile as in paper §5 and write its files (top-level: picklable).

    Writes ``profiles/<name>.csv`` and ``.prw``, ``tables/<name>.npz`` and
    ``sim/<name>_straight.npz`` / ``_curve.npz`` under ``out_dir``.

    Parameters
    ----------
    name : str
        File stem.
    wheel : Profile
    design : ProfileDesignConfig
        Scenario runner, rail, geometry, objective settings and curve
        section, as used by the GA (so Des1/Des2 get the GA's values).
    out_dir : str
        Run folder.
    critical : VehicleCriticalSpeed or None
        Critical-speed search (paper §5.3), None to skip.
    case : int, optional
        Design case that produced the profile.

    Returns
    -------
    ProfileOutcome

    References
    ----------
    .. [1] The paper, §5.2-§5.4 (contact, conicity, straight and curve runs,
       critical speed); EN 15302 (conicity at 3 mm).
    """
    out = Path(out_dir)
    for sub in ("profiles", "tables", "sim"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    write_csv(wheel, out / "profiles" / f"{name}.csv")
    write_simpack(wheel, out / "profiles" / f"{name}.prw")
    rail = _profile(design.rail, "rail")
    table = build_contact_table(wheel, wheel, rail, rail, design.geometry)
    table.save(out / "tables" / f"{name}.npz")
    conicity = float(np.atleast_1d(table.equivalent_conicity([NOMINAL_AMPLITUDE]))[0])
    band = float(table.band_width(NOMINAL_AMPLITUDE)[1])
    runs = dict(zip(("straight", "curve"),
                    design.runner(design.scenarios, wheel, rail, design.geometry), strict=True))
    for tag, result in runs.items():
        result.save_npz(out / "sim" / f"{name}_{tag}.npz")
    value = paper_objective(runs["straight"], runs["curve"], design.weights,
                            design.normalisers, design.processing, design.curve_section)
    objective = {"f": _finite_or_none(value.f),
                 **{f"f{i + 1}": _finite_or_none(t) for i, t in enumerate(value.terms)},
                 "status": value.status}
    speed = bound = None
    if critical is not None:
        hunting = critical(wheel)
        speed, bound = float(hunting.critical_speed), hunting.bound
        hunting.save_json(out / "sim" / f"{name}_hunting.json")
    return ProfileOutcome(name, case, objective, conicity, band, speed, bound)


def _evaluate_all(jobs: list[tuple], workers: int, report: ProgressFn) -> list[ProfileOutcome]:
    """Run :func:`evaluate_profile` for every job (in local processes if workers > 1)."""
    names = [job[0] for job in jobs]

    def done(k: int) -> None:
        report(StudyProgress("evaluate", f"{k}/{len(jobs)} of " + ", ".join(names), k,
                             len(jobs)))

    if workers <= 1 or len(jobs) <= 1:
        out = []
        for job in jobs:
            out.append(evaluate_profile(*job))
            done(len(out))
        return out
    import multiprocessing
    from concurrent.futures import as_completed

    ctx = multiprocessing.get_context("spawn")  # safe next to threads (rich, dask)
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=ctx) as pool:
        futures = [pool.submit(evaluate_profile, *job) for job in jobs]
        for k, _ in enumerate(as_completed(futures), start=1):
            done(k)
        return [f.result() for f in futures]


# --------------------------------------------------------------------------
# summary and the pipeline
# --------------------------------------------------------------------------
def _profile_entry(p: ProfileOutcome, case: CaseOutcome | None, points: dict) -> dict:
    entry: dict[str, Any] = {
        "name": p.name,
        "paper_name": p.name if p.name in ("LM", "Des1", "Des2") else None,
        "case": None if case is None else _case_dir(case.case),
        "objective": p.objective,
        "conicity_3mm": _finite_or_none(p.conicity_3mm),
        "band_width_mm": _finite_or_none(p.band_width * 1e3),
        "critical_speed_kmh": None if p.critical_speed is None else p.critical_speed * 3.6,
        "critical_speed_bound": p.critical_bound,
        "best_generation": None,
        "generations": None,
    }
    if case is not None:
        entry.update(design_names=list(case.names), design_mm=[v * 1e3 for v in case.x],
                     points_mm={k: [v[0] * 1e3, v[1] * 1e3] for k, v in points.items()},
                     best_generation=case.best_generation, generations=case.generations,
                     feasible=case.feasible)
    return entry


def _warnings(config: StudyConfig, study: ConicityStudyResult | None,
              outcomes: dict[int, CaseOutcome]) -> list[str]:
    """Results a user must not take at face value."""
    out = []
    if study is not None and not study.has_interior_maximum:
        out.append(
            f"conicity study: the critical speed peaks at the edge of the studied range "
            f"(best conicity {study.best_conicity:.3f} of {study.conicities.min():.3f}-"
            f"{study.conicities.max():.3f}; the paper finds an interior optimum at 0.107); "
            "Z1, Z2 and the g3 band follow that edge value "
            "(set conicity_study.run = false to use the paper's 0.107)")
    for case, res in outcomes.items():
        if not res.feasible:
            out.append(
                f"{_case_dir(case)}: no feasible design in {res.n_evaluations} evaluations "
                f"(best individual {res.status}); Des{case} is not an optimum")
    return out


def _backend_workers(backend: Backend) -> int:
    return int(getattr(backend, "max_workers", 1) or 1)


def run_study(
    config: StudyConfig,
    out_dir: str | os.PathLike,
    *,
    backend: Backend | None = None,
    resume: bool = False,
    progress: ProgressFn | None = None,
    workers: int | None = None,
) -> StudySummary:
    """Run the paper's study (Fig. 5) and write the run folder.

    Parameters
    ----------
    config : StudyConfig
        Settings (default the paper's; :meth:`StudyConfig.quick` for a
        reduced run).
    out_dir : path-like
        Output folder (layout in :mod:`treadopt.report.paper_report` plus
        the files listed in this module's docstring).
    backend : Backend, optional
        Where the GA evaluations run (serial, processes, Dask); default
        serial.  Results do not depend on it.
    resume : bool, default False
        Continue the GA of every case from its checkpoint (finished cases
        are not re-run).  Without it, an existing checkpoint is discarded.
    progress : callable, optional
        ``progress(StudyProgress)``; raising ``KeyboardInterrupt`` inside a
        GA stage stops after the generation just saved.
    workers : int, optional
        Local processes for the conicity study and the final evaluations;
        default the backend's ``max_workers`` (1 for serial / Dask).

    Returns
    -------
    StudySummary

    Raises
    ------
    KeyboardInterrupt
        If a GA stage was interrupted (its last complete generation is
        checkpointed; rerun with ``resume=True``).

    References
    ----------
    .. [1] The paper, §3, §4.2 (Fig. 5) and §5.
    """
    if not isinstance(config, StudyConfig):
        raise InputError("config", type(config).__name__, "a StudyConfig")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    backend = backend or SerialBackend()
    workers = _backend_workers(backend) if workers is None else int(workers)
    if workers < 1:
        raise InputError("workers", workers, ">= 1")
    report = progress or (lambda p: None)
    timings: dict[str, float] = {}
    wagon = load_wagon(config.wagon)
    rail = _profile(config.rail, "rail")
    baseline = _profile(config.wheel, "wheel")

    t0 = time.perf_counter()
    study, source = _conicity_stage(config, out, workers, report)
    timings["conicity_study_s"] = time.perf_counter() - t0

    runner = paper_scenarios(config)
    designs = {case: _design_config(config, case, study, runner) for case in config.cases}
    reference = next(iter(designs.values()))
    outcomes: dict[int, CaseOutcome] = {}
    for case, design in designs.items():
        t0 = time.perf_counter()
        ga_dir = out / "ga" / _case_dir(case)
        ga_dir.mkdir(parents=True, exist_ok=True)
        problem = ProfileDesignProblem(design)
        cont = _check_resume(ga_dir, _ga_key(design, config, case), resume)
        run = _run_mpga if config.method == "mpga" else _run_nsga2
        outcomes[case] = run(problem, config, case, ga_dir, backend, cont, report)
        _write_json(ga_dir / "result.json", outcomes[case].to_json())
        timings[f"{_case_dir(case)}_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    critical = (VehicleCriticalSpeed.from_settings(config.conicity_study, wagon, config.rail,
                                                   _SPECTRUM, config.irregularity_seed,
                                                   config.creep_law)
                if config.critical_speeds else None)
    jobs = [("LM" if config.wheel == "LM" else Path(config.wheel).stem, baseline, reference,
             os.fspath(out), critical, None)]
    points: dict[str, dict] = {jobs[0][0]: {}}
    cases_of: dict[str, CaseOutcome | None] = {jobs[0][0]: None}
    for case, res in outcomes.items():
        wheel, pts = _design_wheel(case, res.x, designs[case])
        if wheel is None:  # no profile at all (g1/g2): nothing to simulate
            continue
        name = f"Des{case}"
        jobs.append((name, wheel, designs[case], os.fspath(out), critical, case))
        points[name], cases_of[name] = pts, res
    report(StudyProgress("evaluate", "profiles " + ", ".join(j[0] for j in jobs), 0, len(jobs)))
    evaluated = _evaluate_all(jobs, workers, report)
    write_csv(rail, out / "rail.csv")
    timings["evaluate_s"] = time.perf_counter() - t0

    if study is not None:
        best_conicity, z1, z2 = study.best_conicity, study.z1, study.z2
    else:
        best_conicity, z1, z2 = reference.best_conicity, reference.z1, reference.z2
    lo = best_conicity - config.conicity_band
    warnings = _warnings(config, study, outcomes)
    for text in warnings:
        logger.warning(text)
    summary = {
        "format": SUMMARY_FORMAT,
        "title": "LM vs Des1 vs Des2 (treadopt optimize)",
        "treadopt_version": __version__,
        "rail": config.rail,
        "speed_kmh": config.speed_kmh,
        "seed": config.seed,
        "reference": evaluated[0].name,
        "curve_section_m": list(circular_section(config.length_scale)),
        "assessed_curve_section_m": list(curving_section(config.length_scale)),
        "method": config.method,
        "conicity_study": {
            "source": source,
            "best_conicity": best_conicity,
            "z1_mm": [v * 1e3 for v in z1],
            "z2_mm": [v * 1e3 for v in z2],
            "g3_band": [lo, best_conicity + config.conicity_band],
        },
        "cases": {_case_dir(c): o.to_json() for c, o in outcomes.items()},
        "profiles": [_profile_entry(p, cases_of[p.name], points[p.name]) for p in evaluated],
        "warnings": warnings,
        "config": config.to_dict(),
    }
    _write_json(out / "summary.json", summary)

    t0 = time.perf_counter()
    report(StudyProgress("report", "building report.html"))
    from treadopt.report.paper_report import build_report

    report_path = build_report(out)
    timings["report_s"] = time.perf_counter() - t0
    _write_json(out / "timings.json", timings)
    report(StudyProgress("done", os.fspath(out)))
    return StudySummary(out, float(best_conicity), tuple(z1), tuple(z2), source, outcomes,
                        {p.name: p for p in evaluated}, summary, report_path)
