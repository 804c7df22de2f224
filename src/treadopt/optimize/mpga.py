"""Multi-population genetic algorithm (MPGA) of the paper and the textbook.

The loop is the Chinese-textbook MPGA built on the Sheffield GA Toolbox
([2], [3]; docs/mpga.md section 3), for minimisation:

1. N populations of P Gray-coded chromosomes (Pr bits per variable, decoded
   linearly with both bounds included); Pc ~ U(pc_range) and
   Pm ~ U(pm_range) drawn once per population; every individual evaluated.
2. Each generation, per population: linear ranking (SP = 2), SUS of
   ``NSel = max(floor(P * GGAP + 0.5), 2)`` parents with the shuffle,
   single-point crossover of row pairs, bit mutation; the offspring of all
   populations are evaluated as one batch (cached by chromosome; the
   textbook evaluates population by population, which is equivalent because
   nothing crosses populations before immigration); fitness based
   reinsertion replacing the worst parents.
3. Ring immigration (best of i replaces worst of i + 1, sequential in place),
   then the elite record of each population's best-ever (+inf initially,
   never re-injected).
4. Stop when the overall best has not improved for MG generations, or at
   ``max_generations``.  With ``tolerance`` > 0 an improvement counts only
   when it exceeds ``tolerance`` (a noisy objective: gains below its
   resolution do not restart the count; docs/mpga.md section 3).

Two documented textbook behaviours are options (:class:`MPGAConfig`):
``reinsertion = "textbook"`` reproduces the textbook's call of ``reins`` with
the raw maximisation objective, which overwrites the *best* parents
([3]; docs/mpga.md section 3); ``stop_rule = "textbook"`` reproduces
``while gen0 <= MAXGEN``, which stops after MG + 1 stagnant generations.

Infeasible or failed individuals (status other than ``"ok"``) get the finite
objective ``infeasible_objective + violation``: below every feasible one,
ordered among themselves by constraint violation (Deb's feasibility rule);
never NaN.

Racing (a problem with ``with_race_reference``, e.g. the profile problem with
``config.race``; :mod:`treadopt.optimize.racing`): the offspring of each
generation are evaluated against the best feasible individual so far (the
elites and the current populations, before the generation), whose cached
outputs give the reference's per-seed f.  A raced-out individual (status
``"raced"``) keeps its objective (its partial mean, strictly above the
reference's mean) for ranking and selection, but never enters the elite record
nor :attr:`MPGAResult.ranking_x`: it is known to be worse than the reference,
which (or a better design) stays in the elite record.  The reference depends
only on the GA state, so racing is identical on every backend and on resume.

The run is seeded by one integer and is bit-identical on every backend.  A
checkpoint after every generation allows an exact ``resume``.

References
----------
.. [1] Wheel Profile Optimization of Speed-up Freight Train Based on
   Multi-population Genetic Algorithm, §4 and Table 3 (N = 5, P = 20,
   Pr = 20, MG = 20, GGAP = 0.9, Pc 0.7-0.9, Pm 0.001-0.05).
.. [2] Chipperfield, A. et al., Genetic Algorithm Toolbox User's Guide,
   University of Sheffield, 1994.
.. [3] MATLAB 智能算法30个案例分析, "多种群遗传算法的函数优化" (MPGA.m).
.. [4] Deb, K., Comput. Methods Appl. Mech. Eng. 186 (2000) 311-338.
"""

from __future__ import annotations

import contextlib
import copy
import logging
import os
import signal
import threading
import time
import tomllib
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from treadopt.errors import ConfigError, InputError
from treadopt.optimize import operators as ops
from treadopt.optimize.backends import Backend, SerialBackend
from treadopt.optimize.base import OK, EvaluationBatch, Problem, check_bounds
from treadopt.optimize.cache import EvaluationCache, chromosome_keys
from treadopt.optimize.checkpoint import read_checkpoint, write_checkpoint, write_csv_rows
from treadopt.optimize.racing import RACED

__all__ = [
    "MPGAConfig",
    "GenerationRecord",
    "History",
    "Progress",
    "MPGAResult",
    "MPGA",
    "minimize",
    "resume",
]

logger = logging.getLogger("treadopt.optimize")

_REINSERTION = ("corrected", "textbook")
_STOP_RULES = ("mg", "textbook")


@dataclass(frozen=True)
class MPGAConfig:
    """Control parameters of the MPGA; defaults are the paper's Table 3.

    The number of variables D is the problem's (``len(problem.names)``).

    Attributes
    ----------
    n_populations : int
        N, number of populations (>= 1).
    population_size : int
        P, individuals per population (>= 2).
    precision_bits : int
        Pr, bits per variable (1 ... 52).
    mg : int
        MG, generations the best must persist unchanged to stop (>= 1).
    ggap : float
        Generation gap GGAP (0, 1]; NSel = max(floor(P * GGAP + 0.5), 2) <= P.
    pc_range, pm_range : tuple of float
        Ranges of the per-population crossover and per-bit mutation
        probabilities, drawn once per population (subsets of [0, 1]).
    max_generations : int
        Generation cap (the textbook loop has none).
    tolerance : float
        Least improvement of the overall best (objective units, >= 0) that
        resets the stagnation count; smaller gains still update the best but
        count as stagnant generations.  0 (default): any strict improvement,
        the textbook's rule.  For an objective estimated from a sample (e.g.
        a seed ensemble) set it below the estimate's standard error.
    reinsertion : str
        ``"corrected"`` (offspring replace the worst parents) or
        ``"textbook"`` (replace the best: the textbook's min/max slip).
    stop_rule : str
        ``"mg"`` stops after MG generations without improvement; ``"textbook"``
        after MG + 1 (``while gen0 <= MAXGEN``).
    gray : bool
        Gray coding (the textbook's FieldD); False for plain binary.
    selective_pressure : float
        Linear-ranking SP in [1, 2].
    insertion_rate : float
        Fraction of offspring reinserted, (0, 1].
    infeasible_objective : float
        Finite objective of inferior individuals (plus their violation); must
        exceed every feasible objective.
    use_cache : bool
        Serve repeated chromosomes from the evaluation cache.
    resolution : float or None
        Grid step of the decoded design variables (problem units, > 0), or
        None (default: the encoding's own step, the textbook's).  With a step
        the decoded vector is snapped to ``lower + k * resolution`` (inside
        the box) before it is evaluated or reported, and the cache is keyed
        by the snapped vector: chromosomes that differ only below the step are
        one design, evaluated once.  For a design whose objective comes from
        chaotic simulations, differences far below what can be made or
        measured only re-draw the simulations' scatter (docs/mpga.md).
    """

    n_populations: int = 5
    population_size: int = 20
    precision_bits: int = 20
    mg: int = 20
    ggap: float = 0.9
    pc_range: tuple[float, float] = (0.7, 0.9)
    pm_range: tuple[float, float] = (0.001, 0.05)
    max_generations: int = 500
    tolerance: float = 0.0
    reinsertion: str = "corrected"
    stop_rule: str = "mg"
    gray: bool = True
    selective_pressure: float = 2.0
    insertion_rate: float = 1.0
    infeasible_objective: float = 1.0e10
    use_cache: bool = True
    resolution: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "pc_range", tuple(float(v) for v in self.pc_range))
        object.__setattr__(self, "pm_range", tuple(float(v) for v in self.pm_range))
        _check_int("n_populations", self.n_populations, 1)
        _check_int("population_size", self.population_size, 2)
        _check_int("precision_bits", self.precision_bits, 1, 52)
        _check_int("mg", self.mg, 1)
        _check_int("max_generations", self.max_generations, 1)
        if not (np.isfinite(self.tolerance) and self.tolerance >= 0.0):
            raise InputError("tolerance", self.tolerance, "finite, >= 0 (objective units)")
        if not 0.0 < self.ggap <= 1.0:
            raise InputError("ggap", self.ggap, "(0, 1]")
        if ops.n_selected(self.population_size, self.ggap) > self.population_size:
            raise InputError("ggap", self.ggap, "NSel = max(floor(P*GGAP+0.5), 2) <= P")
        for name in ("pc_range", "pm_range"):
            lo_hi = getattr(self, name)
            if len(lo_hi) != 2 or not 0.0 <= lo_hi[0] <= lo_hi[1] <= 1.0:
                raise InputError(name, lo_hi, "(low, high) with 0 <= low <= high <= 1")
        if self.reinsertion not in _REINSERTION:
            raise InputError("reinsertion", self.reinsertion, " | ".join(_REINSERTION))
        if self.stop_rule not in _STOP_RULES:
            raise InputError("stop_rule", self.stop_rule, " | ".join(_STOP_RULES))
        if not 1.0 <= self.selective_pressure <= 2.0:
            raise InputError("selective_pressure", self.selective_pressure, "[1, 2]")
        if not 0.0 < self.insertion_rate <= 1.0:
            raise InputError("insertion_rate", self.insertion_rate, "(0, 1]")
        if self.resolution is not None:
            if isinstance(self.resolution, bool) or not isinstance(self.resolution,
                                                                   int | float):
                raise InputError("resolution", self.resolution, "None or a number > 0")
            if not (np.isfinite(self.resolution) and self.resolution > 0.0):
                raise InputError("resolution", self.resolution, "None or finite > 0")
            object.__setattr__(self, "resolution", float(self.resolution))
        if not (np.isfinite(self.infeasible_objective) and self.infeasible_objective < 1e300):
            raise InputError("infeasible_objective", self.infeasible_objective,
                             "finite, < 1e300")

    @classmethod
    def textbook(cls, **kwargs: Any) -> MPGAConfig:
        """Both textbook behaviours: reins on the maximisation objective, MG + 1 stop."""
        return cls(reinsertion="textbook", stop_rule="textbook", **kwargs)

    @property
    def n_selected(self) -> int:
        """Offspring per population per generation (NSel)."""
        return ops.n_selected(self.population_size, self.ggap)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (TOML-serialisable) of the settings."""
        d = asdict(self)
        d["pc_range"] = list(self.pc_range)
        d["pm_range"] = list(self.pm_range)
        if d["resolution"] is None:  # unset: records (and GA keys) of older runs stay equal
            del d["resolution"]
        return d

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MPGAConfig:
        """Build from a dict; unknown keys raise :class:`ConfigError`."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ConfigError(f"unknown MPGA setting(s) {unknown}; known: {sorted(known)}")
        return cls(**data)

    @classmethod
    def from_toml(cls, path: str | os.PathLike, table: str = "mpga") -> MPGAConfig:
        """Load from a TOML file: the ``[mpga]`` table if present, else the top level.

        Parameters
        ----------
        path : path-like
            TOML file.
        table : str, default "mpga"
            Name of the table holding the settings.
        """
        try:
            with open(path, "rb") as fh:
                data = tomllib.load(fh)
        except OSError as exc:
            raise ConfigError(f"{path}: cannot read ({exc})") from exc
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{path}: invalid TOML ({exc})") from exc
        section = data.get(table, data)
        if not isinstance(section, dict):
            raise ConfigError(f"{path}: [{table}] must be a table")
        return cls.from_dict(section)


def _check_int(name: str, value: Any, low: int, high: int | None = None) -> None:
    ok = isinstance(value, int | np.integer) and not isinstance(value, bool)
    if not ok or value < low or (high is not None and value > high):
        rng = f"integer >= {low}" if high is None else f"integer {low} ... {high}"
        raise InputError(name, value, rng)


@dataclass(frozen=True)
class GenerationRecord:
    """Statistics of one completed generation (after immigration).

    ``pop_best``/``pop_mean`` are the best and mean objective of each
    population (inferior individuals counted with their worst objective);
    ``overall_best`` is the best elite objective; ``evaluations`` and
    ``cache_hits`` are cumulative; ``feasible_share`` is the share of this
    generation's offspring with status "ok"; ``wall_time`` cumulative [s].
    """

    generation: int
    pop_best: np.ndarray
    pop_mean: np.ndarray
    overall_best: float
    evaluations: int
    cache_hits: int
    feasible_share: float
    wall_time: float


@dataclass(frozen=True)
class History:
    """Per-generation history as arrays (one row per generation 1 ... G).

    Attributes
    ----------
    generation : numpy.ndarray
        ``(G,)`` generation numbers.
    pop_best, pop_mean : numpy.ndarray
        ``(G, N)`` best and mean objective of each population.
    overall_best : numpy.ndarray
        ``(G,)`` overall best-ever objective.
    evaluations, cache_hits : numpy.ndarray
        ``(G,)`` cumulative counts.
    feasible_share : numpy.ndarray
        ``(G,)`` share of feasible offspring.
    wall_time : numpy.ndarray
        ``(G,)`` cumulative wall time [s] (not reproducible across runs).
    """

    generation: np.ndarray
    pop_best: np.ndarray
    pop_mean: np.ndarray
    overall_best: np.ndarray
    evaluations: np.ndarray
    cache_hits: np.ndarray
    feasible_share: np.ndarray
    wall_time: np.ndarray

    @classmethod
    def from_records(cls, records: list[GenerationRecord], n_pop: int) -> History:
        """Stack :class:`GenerationRecord` rows."""
        def col(name: str, dtype: type) -> np.ndarray:
            return np.array([getattr(r, name) for r in records], dtype=dtype)

        return cls(
            generation=col("generation", int),
            pop_best=np.array([r.pop_best for r in records], dtype=float).reshape(-1, n_pop),
            pop_mean=np.array([r.pop_mean for r in records], dtype=float).reshape(-1, n_pop),
            overall_best=col("overall_best", float),
            evaluations=col("evaluations", int),
            cache_hits=col("cache_hits", int),
            feasible_share=col("feasible_share", float),
            wall_time=col("wall_time", float),
        )


@dataclass(frozen=True)
class Progress:
    """What a progress callback receives after each completed generation.

    ``eta`` [s] is the time to the earliest possible stop (the stagnation
    rule), estimated from the mean time per generation of this session.
    """

    generation: int
    max_generations: int
    evaluations: int
    cache_hits: int
    best_f: float
    feasible_share: float
    stagnation: int
    mg: int
    elapsed: float
    eta: float


@dataclass(frozen=True)
class MPGAResult:
    """Outcome of an MPGA run.

    Attributes
    ----------
    best_x : numpy.ndarray
        ``(D,)`` best design vector (decoded).
    best_f : float
        Its objective (``>= infeasible_objective`` if nothing feasible found).
    feasible : bool
        Whether ``best_x`` is feasible.
    best_status : str
        Status of the best individual.
    best_values : numpy.ndarray
        Its extra outputs (``value_names``, e.g. f1 ... f5, conicity).
    value_names : tuple of str
        Names of ``best_values``.
    best_generation : int
        Generation in which the overall best was last improved.
    generations : int
        Generations run.
    n_evaluations : int
        Evaluations requested, ``N*P + N*NSel*generations`` (cache hits included).
    cache_hits : int
        Requests served from the cache; ``n_evaluations - cache_hits`` were
        computed.
    history : History
        Per-generation statistics.
    elite_x : numpy.ndarray
        ``(N, D)`` elite record (best-ever of each population), decoded.
    elite_f : numpy.ndarray
        ``(N,)`` their objectives.
    pc, pm : numpy.ndarray
        ``(N,)`` crossover / mutation probabilities of each population.
    stop_reason : str
        ``"converged"`` (stagnation rule), ``"max_generations"`` or
        ``"interrupted"``.
    seed : int
        Seed of the run.
    ranking_x, ranking_f, ranking_values : numpy.ndarray
        The best distinct feasible designs evaluated in the whole run (up to
        :data:`RANKING_SIZE`), best first: ``(k, D)`` decoded designs, their
        objectives and extra outputs.  A caller that must reject the optimum
        for a reason outside the objective (e.g. a stability check) goes
        down this ranking.
    """

    best_x: np.ndarray
    best_f: float
    feasible: bool
    best_status: str
    best_values: np.ndarray
    value_names: tuple[str, ...]
    best_generation: int
    generations: int
    n_evaluations: int
    cache_hits: int
    history: History
    elite_x: np.ndarray
    elite_f: np.ndarray
    pc: np.ndarray
    pm: np.ndarray
    stop_reason: str
    seed: int
    ranking_x: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    ranking_f: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ranking_values: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


#: Length of :attr:`MPGAResult.ranking_x` (best distinct feasible designs kept).
RANKING_SIZE = 50


@dataclass
class _State:
    """Complete GA state after a finished generation (what a checkpoint holds)."""

    config: MPGAConfig
    seed: int
    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    rng: np.random.Generator
    chrom: np.ndarray  # (N, P, L) uint8
    objv: np.ndarray  # (N, P)
    pc: np.ndarray
    pm: np.ndarray
    elite_f: np.ndarray
    elite_chrom: np.ndarray  # (N, L)
    best_f: float
    best_generation: int
    generation: int
    stagnation: int
    n_evaluations: int
    cache_hits: int
    cache: EvaluationCache
    records: list[GenerationRecord] = field(default_factory=list)
    elapsed: float = 0.0
    stop_reason: str = ""
    feasible_share: float = 0.0  # of the last evaluated batch (initial population or offspring)
    # best at the last improvement larger than config.tolerance (the stagnation reference)
    reference_f: float = np.inf


ProgressCallback = Callable[[Progress], None]


class MPGA:
    """A seeded MPGA run on a :class:`~treadopt.optimize.base.Problem`.

    Parameters
    ----------
    problem : Problem
        Bounded minimisation problem (picklable for parallel backends).
    config : MPGAConfig, optional
        Control parameters; default the paper's Table 3.
    seed : int
        Seed of the single ``numpy.random.Generator`` driving the run.
    backend : Backend, optional
        Where evaluations run; default :class:`SerialBackend`.
    checkpoint : path-like, optional
        File rewritten atomically after every generation.
    log_csv : path-like, optional
        Per-generation log, rewritten atomically after every generation.
    progress : callable, optional
        ``progress(Progress)`` after every generation (may raise
        ``KeyboardInterrupt`` to stop cleanly).
    initial : numpy.ndarray, optional
        ``(k, n_var)`` known designs inside the bounds placed into the
        initial populations (design ``j`` replaces individual ``j // N`` of
        population ``j % N``, so each population gets its share), the rest
        random.  At most the ``N * P`` individuals; the encoding rounds each
        value to the nearest level of its variable.  Seeding a constrained GA
        with feasible points helps where the feasible set is a small part of
        the box (Coello Coello, "Theoretical and numerical constraint-handling
        techniques used with evolutionary algorithms: a survey of the state of
        the art", Comput. Methods Appl. Mech. Eng. 191 (2002) 1245-1287).
    """

    def __init__(
        self,
        problem: Problem,
        config: MPGAConfig | None = None,
        *,
        seed: int,
        backend: Backend | None = None,
        checkpoint: str | os.PathLike | None = None,
        log_csv: str | os.PathLike | None = None,
        progress: ProgressCallback | None = None,
        initial: np.ndarray | None = None,
    ) -> None:
        if not isinstance(seed, int | np.integer) or isinstance(seed, bool) or seed < 0:
            raise InputError("seed", seed, "integer >= 0")
        self.problem = problem
        self.config = config or MPGAConfig()
        self.seed = int(seed)
        self.backend = backend or SerialBackend()
        self.checkpoint = Path(checkpoint) if checkpoint is not None else None
        self.log_csv = Path(log_csv) if log_csv is not None else None
        self.progress = progress
        if not callable(getattr(problem, "evaluate_batch", None)):
            raise InputError("problem", type(problem).__name__,
                             "an object with names, lower, upper and evaluate_batch(X)")
        self.names = tuple(problem.names)
        self.lower, self.upper = check_bounds(problem.lower, problem.upper, self.names)
        self.initial = self._check_initial(initial)
        self._state: _State | None = None

    def _check_initial(self, initial: np.ndarray | None) -> np.ndarray | None:
        if initial is None:
            return None
        x = np.asarray(initial, dtype=float)
        if x.size == 0:
            return None
        cfg = self.config
        if x.ndim != 2 or x.shape[1] != len(self.names) \
                or x.shape[0] > cfg.n_populations * cfg.population_size:
            raise InputError("initial", f"shape {x.shape}",
                             f"(k, {len(self.names)}) with k <= "
                             f"{cfg.n_populations * cfg.population_size} (N x P)")
        # validates the bounds and encodes (bs2rv of it is what gets evaluated)
        ops.rv2bs(x, self.lower, self.upper, cfg.precision_bits, cfg.gray)
        return x

    @classmethod
    def from_checkpoint(
        cls,
        path: str | os.PathLike,
        problem: Problem,
        *,
        backend: Backend | None = None,
        checkpoint: str | os.PathLike | None = None,
        log_csv: str | os.PathLike | None = None,
        progress: ProgressCallback | None = None,
    ) -> MPGA:
        """Continue a run from a checkpoint (by default writing back to it).

        The problem must have the same names and bounds as the checkpointed
        run; its evaluations must be the same function for an exact resume.
        """
        state = read_checkpoint(path)
        if not isinstance(state, _State):
            raise InputError("checkpoint", os.fspath(path), "an MPGA checkpoint")
        names = tuple(problem.names)
        if names != state.names or not (
            np.array_equal(np.asarray(problem.lower, float), state.lower)
            and np.array_equal(np.asarray(problem.upper, float), state.upper)
        ):
            raise InputError(
                "problem", f"names {names}",
                f"the checkpointed problem: names {state.names}, lower {state.lower.tolist()}, "
                f"upper {state.upper.tolist()}",
            )
        run = cls(problem, state.config, seed=state.seed, backend=backend,
                  checkpoint=path if checkpoint is None else checkpoint,
                  log_csv=log_csv, progress=progress)
        if state.stop_reason == "interrupted":
            state.stop_reason = ""
        if "reference_f" not in vars(state):  # written before the tolerance: any gain counted
            state.reference_f = state.best_f
        run._state = state
        return run

    # -- evaluation -------------------------------------------------------

    def _decode(self, chrom: np.ndarray) -> np.ndarray:
        X = ops.bs2rv(chrom, self.lower, self.upper, self.config.precision_bits,
                      self.config.gray)
        return ops.snap(X, self.lower, self.upper, self.config.resolution)

    def _evaluate(
        self, chrom: np.ndarray, cache: EvaluationCache, problem: Problem | None = None
    ) -> tuple[np.ndarray, EvaluationBatch, int]:
        """Effective objectives of the rows of ``chrom``, the batch, cache hits."""
        problem = self.problem if problem is None else problem

        def compute(rows: np.ndarray) -> EvaluationBatch:
            X = self._decode(chrom[rows])
            batch = self.backend.evaluate(problem, X)
            if len(batch) != rows.size:
                raise InputError("problem.evaluate_batch", f"{len(batch)} results",
                                 f"{rows.size} (one per row)")
            self._log_inferior(X, batch)
            return batch

        batch, hits = cache.lookup(chrom, compute, keys=self._cache_keys(chrom))
        return self._effective(batch), batch, hits

    def _cache_keys(self, chrom: np.ndarray) -> list[bytes]:
        """Cache keys of the rows of ``chrom``: the packed chromosomes, or with a
        design resolution the snapped design vectors (one design per grid point)."""
        if self.config.resolution is None:
            return chromosome_keys(chrom)
        return [row.tobytes() for row in np.ascontiguousarray(self._decode(chrom))]

    def _effective(self, batch: EvaluationBatch) -> np.ndarray:
        worst = self.config.infeasible_objective
        # raced-out individuals keep their (finite) objective for the ranking
        ok = batch.feasible | ((batch.status == RACED) & np.isfinite(batch.objective))
        if ok.any() and batch.objective[ok].max() >= worst:
            raise InputError(
                "infeasible_objective", worst,
                f"> every feasible objective (found {batch.objective[ok].max()!r})",
            )
        violation = np.nan_to_num(batch.violation, nan=0.0, posinf=1e300)
        violation = np.clip(violation, 0.0, 1e300)
        return np.where(ok, batch.objective, worst + violation)

    def _race_problem(self, s: _State) -> Problem:
        """The problem racing the next offspring against the best feasible design so far."""
        race = getattr(self.problem, "with_race_reference", None)
        if not callable(race):
            return self.problem
        worst = self.config.infeasible_objective
        chrom = np.concatenate([s.elite_chrom, s.chrom.reshape(-1, s.chrom.shape[2])])
        objv = np.concatenate([s.elite_f, s.objv.reshape(-1)])
        entries = [s.cache.get(k) for k in self._cache_keys(chrom)]
        usable = np.array([e is not None and e.status == OK for e in entries]) & (objv < worst)
        if not usable.any():
            return self.problem
        best = int(np.argmin(np.where(usable, objv, np.inf)))
        return race(np.asarray(entries[best].values, dtype=float))

    def _raced(self, chrom: np.ndarray, cache: EvaluationCache) -> np.ndarray:
        """``(N, P)`` True where the individual was raced out (never an elite)."""
        n_pop, size, n_bits = chrom.shape
        entries = [cache.get(k) for k in self._cache_keys(chrom.reshape(-1, n_bits))]
        return np.array([e is not None and e.status == RACED for e in entries],
                        dtype=bool).reshape(n_pop, size)

    @staticmethod
    def _log_inferior(X: np.ndarray, batch: EvaluationBatch) -> None:
        for x, status in zip(X, batch.status, strict=True):
            if status in ("ok", RACED):
                continue
            level = logging.DEBUG if str(status).startswith("infeasible") else logging.WARNING
            logger.log(level, "inferior individual %s at x=%s", status, x.tolist())

    # -- state ------------------------------------------------------------

    def _initial_state(self) -> _State:
        cfg = self.config
        n_pop, size = cfg.n_populations, cfg.population_size
        n_bits = cfg.precision_bits * len(self.names)
        rng = np.random.default_rng(self.seed)
        chrom = np.stack([ops.crtbp(size, n_bits, rng) for _ in range(n_pop)])
        if self.initial is not None:
            seeded = ops.rv2bs(self.initial, self.lower, self.upper, cfg.precision_bits,
                               cfg.gray)
            for j, row in enumerate(seeded):
                chrom[j % n_pop, j // n_pop] = row
        pc = cfg.pc_range[0] + (cfg.pc_range[1] - cfg.pc_range[0]) * rng.random(n_pop)
        pm = cfg.pm_range[0] + (cfg.pm_range[1] - cfg.pm_range[0]) * rng.random(n_pop)
        cache = EvaluationCache(enabled=cfg.use_cache)
        objv, batch, hits = self._evaluate(chrom.reshape(n_pop * size, n_bits), cache)
        cache.commit()
        return _State(
            config=cfg, seed=self.seed, names=self.names, lower=self.lower.copy(),
            upper=self.upper.copy(), rng=rng, chrom=chrom, objv=objv.reshape(n_pop, size),
            pc=pc, pm=pm, elite_f=np.full(n_pop, np.inf),
            elite_chrom=np.zeros((n_pop, n_bits), dtype=np.uint8),
            best_f=np.inf, best_generation=0, generation=0, stagnation=0,
            n_evaluations=n_pop * size, cache_hits=hits, cache=cache,
            feasible_share=float(np.mean(batch.feasible)),
        )

    def _next_generation(self, s: _State) -> tuple[dict[str, Any], int, float]:
        """Compute one generation from ``s`` without modifying it (except its RNG)."""
        cfg = self.config
        n_pop, n_sel = cfg.n_populations, cfg.n_selected
        n_bits = s.chrom.shape[2]
        offspring = np.empty((n_pop, n_sel, n_bits), dtype=np.uint8)
        for i in range(n_pop):
            fitness = ops.ranking(s.objv[i], cfg.selective_pressure)
            sel = ops.select(s.chrom[i], fitness, cfg.ggap, s.rng)
            sel = ops.xovsp(sel, s.pc[i], s.rng)
            offspring[i] = ops.mut(sel, s.pm[i], s.rng)
        objv_off, batch, hits = self._evaluate(offspring.reshape(-1, n_bits), s.cache,
                                               self._race_problem(s))
        objv_off = objv_off.reshape(n_pop, n_sel)
        chrom = np.empty_like(s.chrom)
        objv = np.empty_like(s.objv)
        sign = -1.0 if cfg.reinsertion == "textbook" else 1.0
        for i in range(n_pop):
            # textbook: reins on the maximisation objective -f, i.e. best parents replaced
            chrom[i], o = ops.reins(s.chrom[i], sign * s.objv[i], offspring[i],
                                    sign * objv_off[i], cfg.insertion_rate)
            objv[i] = sign * o
        chrom, objv = ops.immigrant(chrom, objv)
        candidates = np.where(self._raced(chrom, s.cache), np.inf, objv)  # raced: never elite
        current = candidates.min(axis=1)
        better = current < s.elite_f
        elite_f = np.where(better, current, s.elite_f)
        elite_chrom = s.elite_chrom.copy()
        for i in np.flatnonzero(better):
            elite_chrom[i] = chrom[i, int(np.argmin(candidates[i]))]
        new = {"chrom": chrom, "objv": objv, "elite_f": elite_f, "elite_chrom": elite_chrom}
        # a raced-out design is feasible (it passed the constraints), only worse
        return new, hits, float(np.mean(batch.feasible | (batch.status == RACED)))

    def _commit(self, s: _State, new: dict[str, Any], hits: int, feasible_share: float,
                wall: float) -> None:
        for key, value in new.items():
            setattr(s, key, value)
        s.generation += 1
        s.n_evaluations += self.config.n_populations * self.config.n_selected
        s.cache_hits += hits
        s.feasible_share = feasible_share
        overall = float(s.elite_f.min())
        if overall < s.best_f:  # strict, as the textbook's YY(gen) > maxY
            s.best_f, s.best_generation = overall, s.generation
        if overall < s.reference_f - self.config.tolerance:
            s.reference_f, s.stagnation = overall, 0
        else:
            s.stagnation += 1
        s.records.append(GenerationRecord(
            generation=s.generation, pop_best=s.objv.min(axis=1), pop_mean=s.objv.mean(axis=1),
            overall_best=overall, evaluations=s.n_evaluations, cache_hits=s.cache_hits,
            feasible_share=feasible_share, wall_time=wall,
        ))
        s.cache.commit()

    def _stop_reason(self, s: _State) -> str:
        limit = self.config.mg + (1 if self.config.stop_rule == "textbook" else 0)
        if s.generation >= 1 and s.stagnation >= limit:
            return "converged"
        if s.generation >= self.config.max_generations:
            return "max_generations"
        return ""

    # -- output -----------------------------------------------------------

    def _save(self, s: _State) -> None:
        if self.checkpoint is not None:
            write_checkpoint(self.checkpoint, s)
        if self.log_csv is not None:
            n_pop = self.config.n_populations
            header = (["generation"] + [f"best_{i}" for i in range(n_pop)]
                      + [f"mean_{i}" for i in range(n_pop)]
                      + ["overall_best", "evaluations", "cache_hits", "feasible_share",
                         "wall_time_s"])
            rows = [[r.generation, *map(float, r.pop_best), *map(float, r.pop_mean),
                     float(r.overall_best), r.evaluations, r.cache_hits,
                     float(r.feasible_share), float(r.wall_time)] for r in s.records]
            write_csv_rows(self.log_csv, header, rows)

    def _report(self, s: _State, session_start: float, session_gens: int) -> None:
        if self.progress is None:
            return
        per_gen = (time.perf_counter() - session_start) / max(session_gens, 1)
        limit = self.config.mg + (1 if self.config.stop_rule == "textbook" else 0)
        remaining = min(max(limit - s.stagnation, 0),
                        self.config.max_generations - s.generation)
        self.progress(Progress(
            generation=s.generation, max_generations=self.config.max_generations,
            evaluations=s.n_evaluations, cache_hits=s.cache_hits,
            best_f=float(s.best_f if s.records else s.objv.min()),
            feasible_share=s.feasible_share,
            stagnation=s.stagnation, mg=self.config.mg, elapsed=s.elapsed,
            eta=per_gen * remaining,
        ))

    def _result(self, s: _State) -> MPGAResult:
        if s.generation >= 1:
            elite_f, elite_chrom = s.elite_f, s.elite_chrom
        else:  # interrupted before the first generation: current population bests
            idx = np.argmin(s.objv, axis=1)
            elite_f = s.objv[np.arange(s.objv.shape[0]), idx]
            elite_chrom = s.chrom[np.arange(s.objv.shape[0]), idx]
        best = int(np.argmin(elite_f))
        entry = s.cache.get(self._cache_keys(elite_chrom[best : best + 1])[0])
        names = s.cache.value_names
        values = np.array(entry.values if entry else (np.nan,) * len(names), dtype=float)
        status = entry.status if entry else "unknown"
        return MPGAResult(
            best_x=self._decode(elite_chrom[best : best + 1])[0],
            best_f=float(elite_f[best]),
            feasible=bool(elite_f[best] < self.config.infeasible_objective),
            best_status=status, best_values=values, value_names=names,
            best_generation=s.best_generation, generations=s.generation,
            n_evaluations=s.n_evaluations, cache_hits=s.cache_hits,
            history=History.from_records(s.records, self.config.n_populations),
            elite_x=self._decode(elite_chrom), elite_f=np.array(elite_f, dtype=float),
            pc=s.pc.copy(), pm=s.pm.copy(), stop_reason=s.stop_reason, seed=s.seed,
            **self._ranking(s),
        )

    def _ranking(self, s: _State) -> dict:
        """The best distinct feasible designs of the cache, best first."""
        n_bits = s.chrom.shape[2]
        feasible = [(e.objective, k, e) for k, e in s.cache.items()
                    if e.status == OK and e.violation <= 0 and np.isfinite(e.objective)]
        feasible.sort(key=lambda t: (t[0], t[1]))
        top = feasible[:RANKING_SIZE]
        if not top:
            return {}
        if self.config.resolution is None:
            chrom = np.stack([np.unpackbits(np.frombuffer(k, dtype=np.uint8))[:n_bits]
                              for _, k, _ in top])
            ranking_x = self._decode(chrom)
        else:  # the keys are the snapped design vectors themselves (_cache_keys)
            ranking_x = np.stack([np.frombuffer(k, dtype=float) for _, k, _ in top])
        return {"ranking_x": ranking_x,
                "ranking_f": np.array([f for f, _, _ in top], dtype=float),
                "ranking_values": np.array([e.values for _, _, e in top], dtype=float)}

    # -- main loop --------------------------------------------------------

    def run(self) -> MPGAResult:
        """Run (or continue) until the stop rule, the cap or Ctrl-C.

        On ``KeyboardInterrupt`` the partial generation is discarded (RNG and
        cache rolled back), the last complete generation is checkpointed and a
        result with ``stop_reason == "interrupted"`` is returned; ``run`` (or
        :func:`resume` on the checkpoint) continues exactly.  An interrupt
        while the initial population is evaluated propagates (nothing to
        keep).  Ctrl-C during the commit of a generation is held back until
        its checkpoint is written.
        """
        session_start = time.perf_counter()
        if self._state is None:
            self._state = self._initial_state()
            self._state.elapsed = time.perf_counter() - session_start
            self._save(self._state)
        s = self._state
        base_elapsed = s.elapsed
        s.stop_reason = self._stop_reason(s) if s.stop_reason != "interrupted" else ""
        session_gens = 0
        try:
            self._report(s, session_start, 1)
            while not s.stop_reason:
                rng_state = copy.deepcopy(s.rng.bit_generator.state)
                try:
                    new, hits, share = self._next_generation(s)
                except BaseException:  # keep the last complete generation consistent
                    s.rng.bit_generator.state = rng_state
                    s.cache.rollback()
                    raise
                session_gens += 1
                with _deferred_sigint():  # a half-committed generation must never be saved
                    s.elapsed = base_elapsed + time.perf_counter() - session_start
                    self._commit(s, new, hits, share, s.elapsed)
                    s.stop_reason = self._stop_reason(s)
                    self._save(s)
                self._report(s, session_start, session_gens)
        except KeyboardInterrupt:
            logger.warning("interrupted; last complete generation %d kept", s.generation)
            s.stop_reason = "interrupted"
            self._save(s)
        self._log_summary(s)
        return self._result(s)

    @staticmethod
    def _log_summary(s: _State) -> None:
        counts = s.cache.status_counts()
        logger.info(
            "MPGA %s after %d generations: best %.6g (gen %d), %d evaluations, %d cache hits, "
            "statuses %s", s.stop_reason, s.generation, s.best_f, s.best_generation,
            s.n_evaluations, s.cache_hits, counts,
        )


@contextlib.contextmanager
def _deferred_sigint() -> Iterator[None]:
    """Hold Ctrl-C back until the block is done, then raise KeyboardInterrupt."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt


def minimize(
    problem: Problem,
    config: MPGAConfig | None = None,
    *,
    seed: int,
    backend: Backend | None = None,
    checkpoint: str | os.PathLike | None = None,
    log_csv: str | os.PathLike | None = None,
    progress: ProgressCallback | None = None,
) -> MPGAResult:
    """Minimise ``problem`` with the MPGA (see :class:`MPGA` for the parameters).

    References
    ----------
    .. [1] Paper §4, Table 3; MATLAB 智能算法30个案例分析, "多种群遗传算法的函数优化"
       (MPGA.m, the textbook loop); docs/mpga.md section 3.
    """
    return MPGA(problem, config, seed=seed, backend=backend, checkpoint=checkpoint,
                log_csv=log_csv, progress=progress).run()


def resume(
    checkpoint: str | os.PathLike,
    problem: Problem,
    *,
    backend: Backend | None = None,
    log_csv: str | os.PathLike | None = None,
    progress: ProgressCallback | None = None,
) -> MPGAResult:
    """Continue a checkpointed run exactly; the checkpoint keeps being updated."""
    return MPGA.from_checkpoint(checkpoint, problem, backend=backend, log_csv=log_csv,
                                progress=progress).run()
