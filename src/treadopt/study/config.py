"""Configuration of the main job (``treadopt optimize``): plain dataclasses loaded from TOML.

:class:`StudyConfig` holds every setting the study depends on (defaults: the
paper's study); :class:`ConicitySettings` and :class:`NSGA2Settings` are its
``[conicity_study]`` and ``[nsga2]`` tables, ``[mpga]`` is
:class:`treadopt.optimize.mpga.MPGAConfig`.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from treadopt.errors import ConfigError, InputError
from treadopt.limits import check_range, check_speed_kmh
from treadopt.optimize.mpga import MPGAConfig
from treadopt.optimize.problem import (
    CASE_VARIABLES,
    DEFAULT_CONICITY_BAND,
)
from treadopt.profiles import library
from treadopt.profiles.core import Profile
from treadopt.profiles.io import read_profile
from treadopt.study.wear_life import PanelWearSettings
from treadopt.vehicle.parameters import WagonParameters
from treadopt.vehicle.wagons import get_wagon, wagon_names

MIN_STRAIGHT_DURATION = 6.0
#: Least gain of the GA's best f that restarts its MG stop count: a fifth of the
#: standard error of a design's f at the default N = 5 and 1/28 of the LM - best
#: design difference (docs/objective-seeds.md section 3).
GA_STOP_TOLERANCE = 1e-3
#: Design resolution of the robust study's GA [m]: designs closer than 0.01 mm in every
#: variable are one design (MPGAConfig.resolution; docs/robustness.md "Design resolution").
ROBUST_DESIGN_RESOLUTION = 1e-5
#: Study presets: the paper's and the robust, life-aware one (docs/robustness.md).
PRESETS = ("paper", "robust")
_METHODS = ("mpga", "nsga2")
_KMH = 1.0 / 3.6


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


def check_number(name: str, value: Any, low: float, high: float, integer: bool = False,
                 unit: str = "", low_open: bool = False):
    """Raise an InputError naming the setting unless ``low <= value <= high`` (in ``unit``)."""
    check_range(name, value, low, high, unit, low_open=low_open, integer=integer,
                kind="integer" if integer else "number")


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
    speed_tolerance_kmh : float, default 5
        Final bracket width of the speed search [km/h]: the 10 km/h grid
        bisected once.  The ensemble's own resolution is coarser than a
        finer bracket: halving the step or a 1e-9 change of the excitation
        moved the median critical speed of LM and the cones by up to 3.1
        km/h with N = 10 (docs/critical-speed.md), and each halving costs
        N + 1 runs per boundary.
    search : str, default "descending"
        Speed search (:func:`~treadopt.stability.hunting.find_critical_speed`):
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
        judged [m] (the classifier judges its last 200 m; enough for the
        detector's 6 cycles at 2-3 Hz hunting).
    method : str, default "seeds"
        "seeds": the seed-ensemble critical speed
        (:func:`treadopt.stability.hunting_seeds.seed_critical_speed`, runs
        classified by :class:`treadopt.stability.instability.HuntingClassifier`);
        "paper": one irregularity sample and the speed search ``search``
        (the paper's §3 procedure, kept for comparison).
    seeds : int, default 10
        Irregularity seeds N of the ensemble (``irregularity_seed`` ...
        ``irregularity_seed + N - 1``; docs/critical-speed.md: the Wilson
        interval of a share at N = 10 is about +-0.25; re-measure with
        ``benchmarks/bench_critical_speed_seeds.py``).
    grid_step_kmh : float, default 10
        Speed grid of the ensemble scan [km/h] (the boundaries are then
        bisected to ``speed_tolerance_kmh``).
    statistic : str, default "median"
        The critical speed reported and used to pick the best conicity:
        "median" (where the unstable share crosses 0.5, robust to the step
        and to round-off) or "conservative" (lowest speed with any unstable
        run, failures included; one chaotic seed can move it by 17 km/h).
        The admissible cones of the g3 band rule and the Des check always
        use the conservative figure.
    kink : bool, default True
        Add a run excited by a single 15 mm lateral kink (the large initial
        offset of the recommended protocol, which reaches a co-existing
        flange-contact limit cycle that small excitations miss) to the
        ensemble of every speed.
    """

    run: bool = True
    n_treads: int = 13
    conicity_min: float = 0.032
    conicity_max: float = 0.16
    paper_best_conicity: float = 0.107
    speed_min_kmh: float = 60.0
    speed_max_kmh: float = 250.0
    speed_tolerance_kmh: float = 5.0
    excited_length: float = 800.0
    ideal_length: float = 400.0
    search: str = "descending"
    search_step_kmh: float = 10.0
    method: str = "seeds"
    seeds: int = 10
    grid_step_kmh: float = 10.0
    statistic: str = "median"
    kink: bool = True

    def __post_init__(self) -> None:
        if self.method not in ("seeds", "paper"):
            raise InputError("conicity_study.method", self.method, "seeds | paper")
        check_number("conicity_study.seeds", self.seeds, 1, 1000, integer=True)
        object.__setattr__(self, "seeds", int(self.seeds))
        check_number("conicity_study.grid_step_kmh", self.grid_step_kmh, 0.5, 100.0)
        if self.statistic not in ("conservative", "median"):
            raise InputError("conicity_study.statistic", self.statistic, "conservative | median")
        if self.search not in ("descending", "bisection"):
            raise InputError("conicity_study.search", self.search, "descending | bisection")
        check_number("conicity_study.search_step_kmh", self.search_step_kmh, 0.1, 100.0,
                     unit="km/h")
        for name in ("run", "kink"):
            if not isinstance(getattr(self, name), bool):
                raise InputError(f"conicity_study.{name}", getattr(self, name), "true or false")
        check_number("conicity_study.n_treads", self.n_treads, 3, 100, integer=True)
        object.__setattr__(self, "n_treads", int(self.n_treads))
        check_number("conicity_study.conicity_min", self.conicity_min, 0.01, 0.5)
        check_number("conicity_study.conicity_max", self.conicity_max, 0.01, 0.5)
        if not self.conicity_min < self.conicity_max:
            raise InputError("conicity_study.conicity_max", self.conicity_max,
                             f"> conicity_min = {self.conicity_min}")
        check_number("conicity_study.paper_best_conicity", self.paper_best_conicity, 0.01, 0.5)
        check_speed_kmh("conicity_study.speed_min_kmh", self.speed_min_kmh)
        check_speed_kmh("conicity_study.speed_max_kmh", self.speed_max_kmh)
        if not self.speed_min_kmh < self.speed_max_kmh:
            raise InputError("conicity_study.speed_max_kmh", self.speed_max_kmh,
                             f"> speed_min_kmh = {self.speed_min_kmh:g} km/h", unit="km/h")
        check_number("conicity_study.speed_tolerance_kmh", self.speed_tolerance_kmh, 0.01,
                     self.speed_max_kmh - self.speed_min_kmh, unit="km/h")
        check_number("conicity_study.excited_length", self.excited_length, 10.0, 1e4, unit="m")
        check_number("conicity_study.ideal_length", self.ideal_length, 50.0, 1e4, unit="m")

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
        check_number("nsga2.pop_size", self.pop_size, 4, 10000, integer=True)
        check_number("nsga2.n_gen", self.n_gen, 1, 10000, integer=True)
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
        A built-in wagon ("k2-empty", "k2-loaded";
        :mod:`treadopt.vehicle.wagons`) or a TOML file of wagon parameter
        overrides (format of :func:`treadopt.vehicle.config.load_wagon`;
        relative to the study file); None = "k2-empty", the paper's empty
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
    objective_seeds : int, default 5
        Irregularity seeds N of the GA objective: f is the mean over the
        seeds ``irregularity_seed`` ... ``irregularity_seed + N - 1``, the
        same for every design (common random numbers).  Chosen by the
        measured seed spread (docs/objective-seeds.md section 3): at N = 5
        the paired standard error of LM - best design is 0.0065 and the
        standard error of a design's f 0.0047, both at most a quarter of
        the LM - best-design difference of 0.028.
    selection_seeds : int, default 15
        Seeds of the decision: LM and each case's best
        ``selection_candidates`` of the GA ranking are re-evaluated on the
        seeds ``irregularity_seed`` ... + ``selection_seeds`` - 1 (the GA's
        seeds first), re-ranked, and Des1 / Des2 are chosen and reported
        on them.  15 makes the standard error of f at most a quarter of the
        LM - design differences, including the smaller one of case 2
        (paired standard error 0.0030 against 0.016;
        ``benchmarks/bench_objective_seeds.py`` re-measures it); 0: decide
        on the GA's f.
    selection_candidates : int, default 5
        How many of the GA's best designs per case are re-evaluated.
    lift_limit_mm : float or None, default None
        Wheel lift that stops a scenario run [mm]; None: the wheel's flange
        height (a lift above 5 mm, the vehicle model's default stop, is a
        safety event, not a derailment).
    stability_margin : float, default 1.1
        Des1 / Des2 must be stable up to ``stability_margin x speed_kmh`` on
        the critical-speed method's conservative figure (EN 14363 tests
        running stability at 1.1 times the admissible speed); 0 switches the
        check off.
    max_candidates : int, default 20
        How far down the GA's ranking the check goes before a case is
        reported without a usable design.
    band_rule : str, default "auto"
        g3 band: "paper" (best conicity +- ``conicity_band`` always) or
        "auto" (the paper's band when the study's optimum is interior and a
        tread of the case can reach it; otherwise the stability-admissible
        band, docs/objective-seeds.md "g3 band").
    conicity_study : ConicitySettings
    mpga : MPGAConfig, default paper Table 3, stop tolerance :data:`GA_STOP_TOLERANCE`
        The MG stop rule counts only gains of the best f larger than the
        tolerance: smaller ones are below the seed ensemble's resolution
        (docs/objective-seeds.md section 3).
    nsga2 : NSGA2Settings
    preset : str, default "paper"
        Which study this is: "paper" (the paper's) or "robust"
        (:meth:`robust`, docs/robustness.md); a label, the settings below
        make the difference.
    loaded_share : float, default 0
        Share of the objective given to the other load state (the loaded
        转K2, k2-loaded; the empty one when ``wagon`` is k2-loaded) on the
        same seeds: f = (1 - share) f(wagon) + share f(other).  0: the paper's
        one wagon.
    tolerance_constraint : bool, default False
        g3 must hold at every set-up of the robustness panel's tolerance set
        (gauge 1435-1441, back-to-back 1350-1356, cant 1:20/1:40, CHN60/60N),
        checked on the geometry before any run.
    wear_share_margin : float or None, default None
        The largest share of wear work in any 5 mm strip of a design, over
        its curve runs, may exceed LM's (measured on the same seeds before the
        GA) by at most this margin; None: no limit.
    stability_rule : str, default "margin"
        "margin": Des1 / Des2 must be stable to ``stability_margin x
        speed_kmh``; "lm": also to LM's conservative critical speed minus the
        search tolerance and to 1.1 x 120 km/h (the 转K2's service speed).
    unseen_seeds : int, default 0
        After the final evaluation, LM and the designs are compared on this
        many irregularity seeds from 1001 on (none of the GA's or the
        selection's), in both load states and at corner set-ups of the
        tolerance set, with paired differences and t intervals
        (:mod:`treadopt.study.unseen`); 0: not done.
    race_alpha : float or None, default None
        Statistical racing of the MPGA's offspring against its best design
        (:mod:`treadopt.optimize.racing`, from 3 seeds): a candidate stops
        running seeds once it is worse beyond the paired resolution; the
        false-elimination rate is at most ``race_alpha``.  None: every seed
        of every candidate (the paper's study; docs/robustness.md "Racing").
    panel_wear_life : PanelWearSettings or None, default PanelWearSettings()
        The robustness panel's wear evolution of LM and the designs
        (:mod:`treadopt.study.wear_life`: USFD law, the built-in freight duty
        on 1 seed, 0.5 mm steps, to 100 000 km), which gives the ``wear_life``
        and ``worn_conicity`` rules; TOML ``[panel_wear_life]`` changes its
        settings, ``panel_wear_life = false`` turns it off (the rules are then
        n/a).  Off in :meth:`quick` (it would not fit the quick study's 3 min).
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
    objective_seeds: int = 5
    selection_seeds: int = 15
    selection_candidates: int = 5
    lift_limit_mm: float | None = None
    stability_margin: float = 1.1
    max_candidates: int = 20
    band_rule: str = "auto"
    conicity_study: ConicitySettings = field(default_factory=ConicitySettings)
    mpga: MPGAConfig = field(default_factory=lambda: MPGAConfig(tolerance=GA_STOP_TOLERANCE))
    nsga2: NSGA2Settings = field(default_factory=NSGA2Settings)
    preset: str = "paper"
    loaded_share: float = 0.0
    tolerance_constraint: bool = False
    wear_share_margin: float | None = None
    stability_rule: str = "margin"
    unseen_seeds: int = 0
    race_alpha: float | None = None
    panel_wear_life: PanelWearSettings | None = field(default_factory=PanelWearSettings)

    def __post_init__(self) -> None:
        for name in ("wheel", "rail", "creep_law"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise InputError(name, getattr(self, name), "a non-empty string")
        if self.wagon is not None and not isinstance(self.wagon, str | os.PathLike):
            raise InputError("wagon", self.wagon, "a built-in wagon name, a TOML file path or None")
        check_speed_kmh("speed_kmh", self.speed_kmh)
        for name in ("irregularity_seed", "seed"):
            check_number(name, getattr(self, name), 0, 2**63 - 1, integer=True)
            object.__setattr__(self, name, int(getattr(self, name)))
        check_number("length_scale", self.length_scale, 0.05, 1.0)
        check_number("output_rate", self.output_rate, 50.0, 5000.0)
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
        check_number("conicity_band", self.conicity_band, 1e-4, 0.1)
        check_number("objective_seeds", self.objective_seeds, 1, 1000, integer=True)
        object.__setattr__(self, "objective_seeds", int(self.objective_seeds))
        check_number("selection_seeds", self.selection_seeds, 0, 1000, integer=True)
        object.__setattr__(self, "selection_seeds", int(self.selection_seeds))
        check_number("selection_candidates", self.selection_candidates, 1, 1000, integer=True)
        object.__setattr__(self, "selection_candidates", int(self.selection_candidates))
        if self.lift_limit_mm is not None:
            check_number("lift_limit_mm", self.lift_limit_mm, 0.1, 50.0)
        check_number("stability_margin", self.stability_margin, 0.0, 3.0)
        check_number("max_candidates", self.max_candidates, 1, 10000, integer=True)
        object.__setattr__(self, "max_candidates", int(self.max_candidates))
        if self.band_rule not in ("auto", "paper"):
            raise InputError("band_rule", self.band_rule, "auto | paper")
        if self.preset not in PRESETS:
            raise InputError("preset", self.preset, " | ".join(PRESETS))
        check_number("loaded_share", self.loaded_share, 0.0, 0.9)
        if self.wear_share_margin is not None:
            check_number("wear_share_margin", self.wear_share_margin, 0.0, 1.0)
        check_number("unseen_seeds", self.unseen_seeds, 0, 1000, integer=True)
        object.__setattr__(self, "unseen_seeds", int(self.unseen_seeds))
        if self.unseen_seeds == 1:
            raise InputError("unseen_seeds", 1, "0 or at least 2 (a paired interval)")
        if self.race_alpha is not None:
            check_number("race_alpha", self.race_alpha, 1e-6, 0.49)
            object.__setattr__(self, "race_alpha", float(self.race_alpha))
        if self.stability_rule not in ("margin", "lm"):
            raise InputError("stability_rule", self.stability_rule, "margin | lm")
        for name in ("guide_infeasible", "critical_speeds", "tolerance_constraint"):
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
            _check_box(name, case, arr)
            object.__setattr__(self, name, tuple(tuple(float(v) for v in row) for row in arr))
        wl = self.panel_wear_life
        if wl is False:
            wl = None
        elif wl is True:
            wl = PanelWearSettings()
        elif isinstance(wl, dict):
            wl = PanelWearSettings.from_dict(wl)
        if wl is not None and not isinstance(wl, PanelWearSettings):
            raise InputError("panel_wear_life", wl, "a table of settings, or false")
        object.__setattr__(self, "panel_wear_life", wl)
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
        2 hunting seeds and the kink run on a 20 km/h grid (70-210 km/h)
        bisected to 10 km/h, 150 m + 230 m hunting track; the objective over 2 seeds, the
        best 3 designs per case re-evaluated on 6 for the choice; a g3 band of
        +-0.03 so that the tiny populations meet feasible treads; the
        stability check goes at most 5 candidates down the ranking; no wear
        evolution in the panel (``panel_wear_life`` None: its rules are n/a).
        """
        base = cls(
            length_scale=0.25,
            conicity_band=0.03,
            max_candidates=5,
            objective_seeds=2,
            selection_seeds=6,
            selection_candidates=3,
            conicity_study=ConicitySettings(
                n_treads=5, speed_min_kmh=70.0, speed_max_kmh=210.0, speed_tolerance_kmh=10.0,
                search_step_kmh=20.0, excited_length=150.0, ideal_length=230.0, seeds=2,
                grid_step_kmh=20.0),
            mpga=MPGAConfig(n_populations=2, population_size=6, mg=2, max_generations=3),
            nsga2=NSGA2Settings(pop_size=8, n_gen=3),
            panel_wear_life=None,
        )
        return replace(base, **changes)

    @classmethod
    def robust(cls, quick: bool = False, **changes: Any) -> StudyConfig:
        """The robust, life-aware design study (docs/robustness.md).

        The paper's study (or :meth:`quick`) with: the objective the mean of
        f over the empty and the loaded wagon on common seeds
        (``loaded_share`` 0.5: freight wagons run loaded about half their
        mileage), g3 at every set-up of the tolerance set, a wear-concentration
        limit of LM's share + 0.05, the stability check against LM's
        conservative critical speed and 1.1 x 120 km/h, and the comparison on
        30 unseen seeds (2 with ``quick``); the GA's candidates raced against
        its best design (``race_alpha`` 0.05; quick's 2 seeds are too few to race);
        designs within :data:`ROBUST_DESIGN_RESOLUTION` of each other are one design
        of the GA (its cache serves them).
        """
        base = cls.quick() if quick else cls()
        settings = {"preset": "robust", "loaded_share": 0.5, "tolerance_constraint": True,
                    "wear_share_margin": 0.05, "stability_rule": "lm",
                    "unseen_seeds": 2 if quick else 30, "race_alpha": 0.05,
                    "mpga": replace(base.mpga, resolution=ROBUST_DESIGN_RESOLUTION)}
        return replace(base, **{**settings, **changes})

    def to_dict(self) -> dict[str, Any]:
        """Plain (TOML/JSON-serialisable) form; the inverse of :meth:`from_dict`."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("conicity_study", "mpga", "nsga2", "panel_wear_life")}
        d["cases"] = list(self.cases)
        for name in ("case1_bounds_mm", "case2_bounds_mm"):
            if d[name] is not None:
                d[name] = [list(row) for row in d[name]]
        if d["wagon"] is not None:
            d["wagon"] = os.fspath(d["wagon"])
        d["conicity_study"] = asdict(self.conicity_study)
        d["mpga"] = self.mpga.to_dict()
        if "resolution" in d["mpga"]:  # the profile problem's design variables are lengths
            d["mpga"]["resolution_mm"] = d["mpga"].pop("resolution") * 1e3
        d["nsga2"] = asdict(self.nsga2)
        d["panel_wear_life"] = (None if self.panel_wear_life is None
                                else self.panel_wear_life.to_dict())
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
        wl = changes.get("panel_wear_life")
        if isinstance(wl, dict) and base.panel_wear_life is not None:
            changes["panel_wear_life"] = {**base.panel_wear_life.to_dict(), **wl}
        if "mpga" in changes:
            if not isinstance(changes["mpga"], dict):
                raise ConfigError("[mpga] must be a table")
            changes["mpga"] = MPGAConfig.from_dict({**base.mpga.to_dict(),
                                                    **_mpga_table(changes["mpga"])})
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
        if (isinstance(wagon, str) and wagon not in wagon_names()
                and not Path(wagon).is_absolute()):
            data["wagon"] = os.fspath(path.parent / wagon)
        return cls.from_dict(data, base)


def _mpga_table(table: dict) -> dict:
    """The study's [mpga] table in MPGAConfig's units: ``resolution_mm`` [mm] to
    ``resolution`` [m] (0: none, the encoding's own step)."""
    if "resolution" in table:
        raise ConfigError("[mpga] resolution: give resolution_mm, the design resolution in mm")
    if "resolution_mm" not in table:
        return table
    out = {k: v for k, v in table.items() if k != "resolution_mm"}
    v = table["resolution_mm"]
    if isinstance(v, bool) or not isinstance(v, int | float) or not (v >= 0 and v < 1e3):
        raise InputError("[mpga] resolution_mm", v, "a number in [0, 1000) mm (0: none)")
    out["resolution"] = None if v == 0 else float(v) * 1e-3
    return out


#: Largest |coordinate| [mm] of a design point: the tread region of a wheel profile (LM:
#: -70 ... +65 mm from the taping line); a box beyond it cannot give a profile.
_DESIGN_COORDINATE_MM = 100.0


def _check_box(name: str, case: int, box: np.ndarray) -> None:
    """Physical sense of a design box [mm]: radii > 0, coordinates on the tread."""
    for k, var in enumerate(CASE_VARIABLES[case]):
        low, high = float(box[0, k]), float(box[1, k])
        if var.startswith("R"):
            if not low > 0:
                raise InputError(f"{name} lower {var}", low, "> 0 mm (a radius)", unit="mm")
        elif not (-_DESIGN_COORDINATE_MM <= low and high <= _DESIGN_COORDINATE_MM):
            bad = low if low < -_DESIGN_COORDINATE_MM else high
            raise InputError(f"{name} {var}", bad,
                             f"[{-_DESIGN_COORDINATE_MM:g}, {_DESIGN_COORDINATE_MM:g}] mm "
                             "(a point of the tread)", unit="mm")


def _is_numeric(obj: Any) -> bool:
    try:
        np.asarray(obj, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def load_wagon(spec: str | os.PathLike | None) -> WagonParameters:
    """Wagon of the study: a built-in wagon (:mod:`treadopt.vehicle.wagons`) or a
    TOML file of overrides (:func:`treadopt.vehicle.config.load_wagon` format).

    Parameters
    ----------
    spec : str, path-like or None
        Built-in name ("k2-empty", "k2-loaded") or file; None gives the
        paper's empty wagon ("k2-empty").

    Returns
    -------
    WagonParameters
    """
    return get_wagon(spec)


def resolve_profile(spec: str, kind: str, name: str | None = None) -> Profile:
    """A library profile by name, else a profile file.

    ``name`` is the setting that gave ``spec`` (e.g. ``"wheel"``), named in the error.
    """
    if spec in library.names():
        return library.get(spec)
    path = Path(spec)
    if path.is_file():
        return read_profile(path, kind)
    raise InputError(name or f"{kind} profile", spec,
                     f"a {kind} profile: one of {library.names()} or an existing profile file")


