"""Multi-objective profile design with NSGA-II (``--method nsga2``).

Instead of the paper's weighted sum (Eq. 21) the five dynamic objectives are
minimised as a vector, giving a Pareto front of tread designs; the point that
minimises the paper's weighted sum can then be picked from the front and
compared with the MPGA optimum (:meth:`ParetoResult.choose`).

The objective vector is the **normalised** one, ``F = (f1/5, f2/3.5, f3/1,
f4/0.65, f5/35 kN)``: every component is the dynamic index divided by its
limit (so ``F_i = 1`` is the limit), the weighted sum of ``F`` with the
paper's weights is exactly Eq. 21, and the hypervolume is measured against
the limit point ``(1, ..., 1)``.  Normalisation does not change Pareto
dominance, only the crowding distances (which become scale-free).

Constraints are handled the pymoo way (``G <= 0`` feasible, constrained
domination: every feasible design beats every infeasible one, infeasible ones
are ordered by their violation sum).  Individuals the problem does not
simulate (status other than ``"ok"``) get a finite dummy objective vector
and ``G > 0`` in one of three columns:

* ``g1_g2`` - profile geometry (tangency order, radius ranges):
  ``1 + violation`` (a flag; the problem's violation, if any, orders them);
* ``g3`` - equivalent conicity outside the band ``(lambda_min,
  lambda_max)``: ``max(lambda_min - lambda_e, lambda_e - lambda_max)`` when
  the problem reports ``conicity`` and its band is known (the profile
  problem's ``config.conicity_limits``), else the problem's violation, else 1;
  so the search is pulled towards the band instead of seeing a flat penalty;
* ``failed`` - the simulation failed (derailed, blew up, error) or returned a
  non-finite objective: 1.

Whole populations are evaluated through an evaluation backend
(:mod:`treadopt.optimize.backends`) with the memo cache of
:mod:`treadopt.optimize.cache` (the chromosome of a real-coded individual is
the IEEE-754 bit pattern of its design vector).  The run is driven by
pymoo's ask-and-tell interface from one seed (pymoo 0.6 keeps its random
stream in the algorithm object), so a seeded run gives the same front on
every backend, and the complete state (pymoo algorithm object, cache,
history) is pickled atomically after every generation for an exact resume.

References
----------
.. [1] Deb, K., Pratap, A., Agarwal, S., Meyarivan, T., "A fast and elitist
   multiobjective genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput.
   6 (2002) 182-197.
.. [2] Blank, J., Deb, K., "pymoo: Multi-objective optimization in Python",
   IEEE Access 8 (2020) 89497-89509 (pymoo 0.6.2: NSGA2, SBX, PM, ask/tell).
.. [3] The paper, §2.2 (objectives f1..f5, Eqs. 20-21) and §2.3 (constraints
   g1-g3).
.. [4] Zitzler, E., Thiele, L., "Multiobjective evolutionary algorithms: a
   comparative case study and the strength Pareto approach", IEEE Trans.
   Evol. Comput. 3 (1999) 257-271 (hypervolume).
.. [5] Zitzler, E., Deb, K., Thiele, L., "Comparison of multiobjective
   evolutionary algorithms: empirical results", Evol. Comput. 8 (2000)
   173-195 (ZDT1).
.. [6] Deb, K., Multi-Objective Optimization using Evolutionary Algorithms,
   Wiley, 2001, §14 (test problem CONSTR).
"""

from __future__ import annotations

import io
import logging
import os
import pickle
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from treadopt._atomic import atomic_write_bytes, atomic_write_text
from treadopt.errors import InputError
from treadopt.optimize.backends import Backend, SerialBackend
from treadopt.optimize.base import OK, EvaluationBatch, Problem, check_bounds
from treadopt.optimize.cache import EvaluationCache, chromosome_keys
from treadopt.optimize.checkpoint import restricted_loads

__all__ = [
    "CONSTRAINT_NAMES",
    "ObjectiveSpec",
    "paper_objectives",
    "objectives_and_constraints",
    "NSGA2Progress",
    "ParetoHistory",
    "ParetoPoint",
    "ParetoTable",
    "ParetoResult",
    "run_nsga2",
    "resume_nsga2",
    "hypervolume",
    "igd",
    "zdt1",
    "zdt1_front",
    "constr",
    "constr_constraints",
    "constr_front",
    "MultiObjectiveVectorProblem",
]

logger = logging.getLogger("treadopt.optimize")

#: Columns of the pymoo constraint matrix G (see the module docstring).
CONSTRAINT_NAMES = ("g1_g2", "g3", "failed")

#: Finite objective given to every component of an individual that was not
#: evaluated (pymoo ranks infeasible individuals by G only; F must be finite).
DUMMY_OBJECTIVE = 1.0e10

_MAGIC = b"TREADOPT-NSGA2-CHECKPOINT\n"
_CHECKPOINT_VERSION = 1


def _pymoo() -> Any:
    """Import the pymoo pieces lazily (pymoo is the optional ``moo`` extra)."""
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem as PymooProblem
        from pymoo.operators.crossover.sbx import SBX
        from pymoo.operators.mutation.pm import PM
        from pymoo.operators.sampling.rnd import FloatRandomSampling
        from pymoo.problems.static import StaticProblem
        from pymoo.termination.max_gen import MaximumGenerationTermination
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise InputError("method", "nsga2", "install the extra: pip install 'treadopt[moo]'",
                         detail=str(exc)) from exc
    return {
        "NSGA2": NSGA2, "Problem": PymooProblem, "SBX": SBX, "PM": PM,
        "FloatRandomSampling": FloatRandomSampling, "StaticProblem": StaticProblem,
        "MaximumGenerationTermination": MaximumGenerationTermination,
    }


# -- objectives -------------------------------------------------------------


@dataclass(frozen=True)
class ObjectiveSpec:
    """Which outputs of a problem are minimised, and how they are scaled.

    The minimised vector is ``F_i = values[name_i] / normaliser_i``.

    Attributes
    ----------
    names : tuple of str
        Columns of ``EvaluationBatch.values`` (the problem's ``value_names``)
        holding the raw objectives.
    normalisers : tuple of float
        Divisors (> 0, in the units of each raw objective).
    weights : tuple of float
        Default weights (>= 0, not all 0) of the weighted sum
        ``sum_i w_i F_i`` used by :meth:`ParetoResult.choose`.
    units : tuple of str
        Units of the raw objectives (for tables).
    hv_reference : tuple of float
        Reference point of the hypervolume in ``F`` space.
    """

    names: tuple[str, ...]
    normalisers: tuple[float, ...]
    weights: tuple[float, ...]
    units: tuple[str, ...] = ()
    hv_reference: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        names = tuple(str(n) for n in self.names)
        m = len(names)
        if m < 2 or len(set(names)) != m:
            raise InputError("objective names", names, "at least 2 distinct names")
        normalisers = _float_tuple("normalisers", self.normalisers, m)
        if any(not (np.isfinite(v) and v > 0) for v in normalisers):
            raise InputError("normalisers", normalisers, f"{m} finite numbers > 0")
        weights = _check_weights(self.weights, m)
        units = tuple(self.units) if self.units else ("-",) * m
        if len(units) != m:
            raise InputError("units", units, f"{m} strings, one per objective")
        ref = _float_tuple("hv_reference", self.hv_reference or (1.0,) * m, m)
        if not all(np.isfinite(ref)):
            raise InputError("hv_reference", ref, f"{m} finite numbers")
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "normalisers", normalisers)
        object.__setattr__(self, "weights", tuple(float(w) for w in weights))
        object.__setattr__(self, "units", units)
        object.__setattr__(self, "hv_reference", ref)

    @property
    def n_obj(self) -> int:
        """Number of objectives."""
        return len(self.names)

    def columns(self, value_names: Sequence[str]) -> np.ndarray:
        """Indices of the objectives in a batch's ``value_names``."""
        value_names = tuple(value_names)
        missing = [n for n in self.names if n not in value_names]
        if missing:
            raise InputError("objective names", missing,
                             f"outputs of the problem: {value_names}")
        return np.array([value_names.index(n) for n in self.names], dtype=int)


def _float_tuple(name: str, values: Any, m: int) -> tuple[float, ...]:
    v = tuple(float(x) for x in np.atleast_1d(np.asarray(values, dtype=float)))
    if len(v) != m:
        raise InputError(name, values, f"{m} numbers, one per objective")
    return v


def weighted_sums(F: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``(n,)`` weighted sums ``sum_i w_i F_i`` of the rows of ``F`` ``(n, m)``.

    The one place where the weighted sum is formed: :meth:`ParetoResult.choose`
    and :meth:`ParetoResult.pareto_front_table` both take their values from
    one call of it, so the chosen point's value is the table's value bit for
    bit.  (``F @ w`` and ``F[i] @ w`` may round differently: BLAS picks other
    kernels for a matrix and a single row.)  An explicit elementwise product
    and row sum is used rather than a BLAS call.
    """
    F = np.asarray(F, dtype=float)
    return np.sum(F * np.asarray(w, dtype=float)[None, :], axis=1)


def _check_weights(weights: Any, m: int) -> np.ndarray:
    w = np.atleast_1d(np.asarray(weights, dtype=float))
    if w.shape != (m,) or not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise InputError("weights", weights, f"{m} finite numbers >= 0, not all 0")
    return w


def paper_objectives() -> ObjectiveSpec:
    """The paper's five objectives f1..f5, normalised by their limits.

    ``F = (f1/5 m/s^2, f2/3.5, f3/1, f4/0.65, f5/35 kN)`` with the weights
    0.25, 0.15, 0.2, 0.2, 0.2, so ``sum w_i F_i`` is the paper's Eq. 21.
    The problem must report f1..f5 (SI, f5 in N) as outputs named
    ``"f1"`` ... ``"f5"``.

    Returns
    -------
    ObjectiveSpec

    References
    ----------
    .. [1] The paper, §2.2, Eqs. (20)-(21); normalisers and weights from
       :mod:`treadopt.assess.objective`.
    """
    from treadopt.assess.objective import PAPER_NORMALISERS, PAPER_WEIGHTS

    return ObjectiveSpec(
        names=("f1", "f2", "f3", "f4", "f5"),
        normalisers=PAPER_NORMALISERS,
        weights=PAPER_WEIGHTS,
        units=("m/s^2", "-", "-", "-", "N"),
        hv_reference=(1.0,) * 5,
    )


def objectives_and_constraints(
    batch: EvaluationBatch,
    spec: ObjectiveSpec,
    conicity_limits: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """pymoo's ``F`` and ``G`` of a batch of evaluations.

    Parameters
    ----------
    batch : EvaluationBatch
        Evaluations (statuses, violations, outputs with ``spec.names``).
    spec : ObjectiveSpec
        Objectives and their normalisers.
    conicity_limits : tuple of float, optional
        ``(lambda_min, lambda_max)`` of constraint g3 (paper Eq. 25); with an
        output named ``"conicity"`` it gives the g3 distance.

    Returns
    -------
    tuple of numpy.ndarray
        ``F`` ``(n, m)``: normalised objectives of the individuals with status
        ``"ok"`` and finite objectives, :data:`DUMMY_OBJECTIVE` for the rest;
        ``G`` ``(n, 3)`` (columns :data:`CONSTRAINT_NAMES`), 0 for evaluated
        individuals and > 0 for the others (see the module docstring).

    References
    ----------
    .. [1] Deb et al. 2002, constrained domination; pymoo 0.6 ``G <= 0``.
    """
    n = len(batch)
    F = np.full((n, spec.n_obj), DUMMY_OBJECTIVE)
    G = np.zeros((n, len(CONSTRAINT_NAMES)))
    status = np.array([str(s) for s in batch.status], dtype=object)
    ok = status == OK
    if ok.any():
        raw = batch.values[:, spec.columns(batch.value_names)]
        finite = np.all(np.isfinite(raw), axis=1)
        good = ok & finite
        F[good] = raw[good] / np.asarray(spec.normalisers)
        ok = good
    violation = np.clip(np.nan_to_num(batch.violation, nan=0.0, posinf=1e300), 0.0, 1e300)
    infeasible = np.array([s.startswith("infeasible") for s in status], dtype=bool)
    conicity = infeasible & np.array(["g3" in s for s in status], dtype=bool)
    geometry = infeasible & ~conicity
    failed = ~ok & ~infeasible
    G[geometry, 0] = 1.0 + violation[geometry]
    g3 = np.where(violation > 0, violation, 1.0)
    if conicity_limits is not None and "conicity" in batch.value_names:
        lo, hi = (float(v) for v in conicity_limits)
        lam = batch.values[:, batch.value_names.index("conicity")]
        distance = np.maximum(lo - lam, lam - hi)
        usable = np.isfinite(distance) & (distance >= 0)
        g3 = np.where(usable, np.maximum(distance, 1e-12), g3)
    G[conicity, 1] = g3[conicity]
    G[failed, 2] = 1.0
    return F, G


def hypervolume(F: np.ndarray, reference: Sequence[float]) -> float:
    """Hypervolume dominated by the points ``F`` up to ``reference``.

    Points that do not dominate the reference contribute nothing.

    Parameters
    ----------
    F : numpy.ndarray
        ``(n, m)`` objective vectors (minimised, dimensionless).
    reference : sequence of float
        ``(m,)`` reference point.

    Returns
    -------
    float
        Hypervolume (units of the product of the objectives); 0 for no points.

    References
    ----------
    .. [1] Zitzler & Thiele 1999; computed by moocore (pymoo's HV backend).
    """
    from moocore import hypervolume as _hv

    ref = np.asarray(reference, dtype=float)
    F = np.asarray(F, dtype=float).reshape(-1, ref.size)
    inside = np.all(F < ref, axis=1)
    if not inside.any():
        return 0.0
    return float(_hv(F[inside], ref=ref))


def igd(F: np.ndarray, front: np.ndarray) -> float:
    """Inverted generational distance of ``F`` to a reference front.

    ``IGD = mean over reference points of the distance to the nearest F``.

    Parameters
    ----------
    F : numpy.ndarray
        ``(n, m)`` approximation of the front.
    front : numpy.ndarray
        ``(k, m)`` points sampled densely on the true front.

    Returns
    -------
    float
        IGD in the units of the objectives.

    References
    ----------
    .. [1] Coello Coello, C. A., Reyes Sierra, M., "A study of the
       parallelization of a coevolutionary multi-objective evolutionary
       algorithm", MICAI 2004, LNAI 2972, 688-697.
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    front = np.atleast_2d(np.asarray(front, dtype=float))
    if F.shape[0] == 0 or F.shape[1] != front.shape[1]:
        raise InputError("F", f"shape {F.shape}", f"(n >= 1, {front.shape[1]})")
    d = np.sqrt(((front[:, None, :] - F[None, :, :]) ** 2).sum(axis=2))
    return float(d.min(axis=1).mean())


# -- results ----------------------------------------------------------------


@dataclass(frozen=True)
class GenerationRecord:
    """Statistics of one completed generation (generation 1 = initial population)."""

    generation: int
    front_size: int
    hypervolume: float
    evaluations: int
    cache_hits: int
    feasible_share: float
    wall_time: float


@dataclass(frozen=True)
class ParetoHistory:
    """Per-generation history (one entry per generation 1 ... G).

    Attributes
    ----------
    generation : numpy.ndarray
        ``(G,)`` generation numbers (1 = the evaluated initial population).
    front_size : numpy.ndarray
        ``(G,)`` feasible non-dominated individuals in the population.
    hypervolume : numpy.ndarray
        ``(G,)`` hypervolume of that front in normalised objective space up to
        ``ObjectiveSpec.hv_reference`` (0 if no feasible point dominates it).
    evaluations, cache_hits : numpy.ndarray
        ``(G,)`` cumulative requested evaluations and cache hits.
    feasible_share : numpy.ndarray
        ``(G,)`` share of this generation's new individuals that were feasible.
    wall_time : numpy.ndarray
        ``(G,)`` cumulative wall time [s] (not reproducible).
    """

    generation: np.ndarray
    front_size: np.ndarray
    hypervolume: np.ndarray
    evaluations: np.ndarray
    cache_hits: np.ndarray
    feasible_share: np.ndarray
    wall_time: np.ndarray

    @classmethod
    def from_records(cls, records: Sequence[GenerationRecord]) -> ParetoHistory:
        """Stack :class:`GenerationRecord` rows."""
        def col(name: str, dtype: type) -> np.ndarray:
            return np.array([getattr(r, name) for r in records], dtype=dtype)

        return cls(
            generation=col("generation", int), front_size=col("front_size", int),
            hypervolume=col("hypervolume", float), evaluations=col("evaluations", int),
            cache_hits=col("cache_hits", int), feasible_share=col("feasible_share", float),
            wall_time=col("wall_time", float),
        )


@dataclass(frozen=True)
class NSGA2Progress:
    """What a progress callback receives after each completed generation."""

    generation: int
    n_gen: int
    evaluations: int
    cache_hits: int
    front_size: int
    hypervolume: float
    feasible_share: float
    elapsed: float
    eta: float


@dataclass(frozen=True)
class ParetoPoint:
    """One point chosen from a Pareto front.

    Attributes
    ----------
    index : int
        Row of the point in :class:`ParetoResult`.
    x : numpy.ndarray
        ``(D,)`` design vector (SI).
    F : numpy.ndarray
        ``(m,)`` normalised objectives.
    values : numpy.ndarray
        Raw outputs of the problem (``value_names``), e.g. f1..f5 in SI.
    weights : numpy.ndarray
        Weights used for ``weighted``.
    weighted : float
        ``sum_i w_i F_i``; with the paper's spec and weights this is Eq. 21,
        comparable with the MPGA's ``best_f``.
    feasible : bool
        False only if the run found no feasible design at all.
    """

    index: int
    x: np.ndarray
    F: np.ndarray
    values: np.ndarray
    weights: np.ndarray
    weighted: float
    feasible: bool


@dataclass(frozen=True)
class ParetoTable:
    """The Pareto front as a table (rows sorted by the default weighted sum).

    Attributes
    ----------
    columns : tuple of str
        Design variables, raw objectives, normalised objectives (``<name>_n``)
        and the weighted sum ``f``.
    units : tuple of str
        Unit of each column (SI; normalised columns "-").
    data : numpy.ndarray
        ``(n, len(columns))`` values.
    """

    columns: tuple[str, ...]
    units: tuple[str, ...]
    data: np.ndarray

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Write the table (header ``name [unit]``) atomically; floats round-trip."""
        header = ",".join(f"{c} [{u}]" for c, u in zip(self.columns, self.units, strict=True))
        lines = [header] + [",".join(repr(float(v)) for v in row) for row in self.data]
        return atomic_write_text(path, "\n".join(lines) + "\n")


@dataclass(frozen=True)
class ParetoResult:
    """Outcome of an NSGA-II run: the feasible non-dominated designs.

    Rows are sorted lexicographically by ``F``.  If no feasible design was
    found, the front holds the least infeasible individual(s) with
    ``feasible`` False.

    Attributes
    ----------
    X : numpy.ndarray
        ``(n, D)`` design vectors (SI units, order of ``names``).
    F : numpy.ndarray
        ``(n, m)`` normalised objectives (``spec.names`` / ``spec.normalisers``).
    feasible : numpy.ndarray
        ``(n,)`` bool.
    status : numpy.ndarray
        ``(n,)`` evaluation statuses.
    values : numpy.ndarray
        ``(n, len(value_names))`` raw outputs of the problem.
    value_names : tuple of str
        Names of the columns of ``values``.
    names : tuple of str
        Design variable names.
    spec : ObjectiveSpec
        Objectives, normalisers, default weights, HV reference.
    history : ParetoHistory
        Front size and hypervolume per generation.
    generations : int
        Generations completed (1 = initial population only).
    n_evaluations, cache_hits : int
        Requested evaluations (``pop_size * generations``) and how many came
        from the cache.
    stop_reason : str
        ``"max_generations"``, ``"interrupted"`` or ``"stalled"`` (duplicate
        elimination left no new design: the population has collapsed).
    seed : int
        Seed of the run.
    """

    X: np.ndarray
    F: np.ndarray
    feasible: np.ndarray
    status: np.ndarray
    values: np.ndarray
    value_names: tuple[str, ...]
    names: tuple[str, ...]
    spec: ObjectiveSpec
    history: ParetoHistory
    generations: int
    n_evaluations: int
    cache_hits: int
    stop_reason: str
    seed: int

    def __len__(self) -> int:
        return self.X.shape[0]

    def weighted(self, weights: Sequence[float] | None = None) -> np.ndarray:
        """``(n,)`` weighted sums ``sum_i w_i F_i`` (default ``spec.weights``)."""
        w = _check_weights(self.spec.weights if weights is None else weights, self.spec.n_obj)
        return weighted_sums(self.F, w)

    def choose(
        self, weights: Sequence[float] | None = None, index: int | None = None
    ) -> ParetoPoint:
        """Pick one Pareto point.

        Parameters
        ----------
        weights : sequence of float, optional
            ``m`` weights >= 0 of the normalised objectives; the point with
            the smallest ``sum w_i F_i`` is returned (first row on ties).
            Default ``spec.weights`` (the paper's: 0.25, 0.15, 0.2, 0.2, 0.2,
            i.e. the minimiser of Eq. 21 on the front).
        index : int, optional
            Row to return instead (not together with ``weights``).

        Returns
        -------
        ParetoPoint

        References
        ----------
        .. [1] The paper, Eq. (21).
        """
        if len(self) == 0:
            raise InputError("front", "empty", "a run that evaluated at least one design")
        w = _check_weights(self.spec.weights if weights is None else weights, self.spec.n_obj)
        if index is not None:
            if weights is not None:
                raise InputError("index", index, "None when weights are given (one or other)")
            ok = isinstance(index, int | np.integer) and not isinstance(index, bool)
            if not ok or not -len(self) <= index < len(self):
                raise InputError("index", index, f"integer in [0, {len(self) - 1}]")
            i = int(index) % len(self)
        f = self.weighted(w)  # the same values as the table's column f
        if index is None:
            i = int(np.argmin(f))
        return ParetoPoint(index=i, x=self.X[i].copy(), F=self.F[i].copy(),
                           values=self.values[i].copy(), weights=w,
                           weighted=float(f[i]), feasible=bool(self.feasible[i]))

    def pareto_front_table(self) -> ParetoTable:
        """The front as a :class:`ParetoTable`, best weighted sum first.

        Columns: the design variables [m], the raw objectives in their units,
        the normalised objectives ``<name>_n``, the weighted sum ``f``
        (default weights; Eq. 21 for the paper's spec), then the problem's
        other outputs (e.g. ``conicity``, unit "-").
        """
        spec = self.spec
        cols = self.spec.columns(self.value_names) if self.value_names else None
        raw = (self.values[:, cols] if cols is not None
               else np.full((len(self), spec.n_obj), np.nan))
        extra = [i for i, n in enumerate(self.value_names) if n not in spec.names]
        f = self.weighted()
        order = np.argsort(f, kind="stable")
        data = np.column_stack([self.X, raw, self.F, f, self.values[:, extra]])[order]
        columns = (*self.names, *spec.names, *(f"{n}_n" for n in spec.names), "f",
                   *(self.value_names[i] for i in extra))
        units = (("m",) * len(self.names) + spec.units + ("-",) * (spec.n_obj + 1)
                 + ("-",) * len(extra))
        return ParetoTable(columns=columns, units=units, data=data)


# -- the run ------------------------------------------------------------------


def _float_keys(X: np.ndarray) -> np.ndarray:
    """0/1 'chromosomes' of real vectors: the bits of their float64 values."""
    X = np.ascontiguousarray(X, dtype=np.float64)
    return np.unpackbits(X.view(np.uint8).reshape(X.shape[0], -1), axis=1)


@dataclass
class _State:
    """Complete run state after a finished generation (what a checkpoint holds)."""

    seed: int
    pop_size: int
    n_gen: int
    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    spec: ObjectiveSpec
    algorithm: Any
    cache: EvaluationCache
    records: list[GenerationRecord] = field(default_factory=list)
    n_evaluations: int = 0
    cache_hits: int = 0
    elapsed: float = 0.0
    stop_reason: str = ""

    @property
    def generation(self) -> int:
        return len(self.records)


def _dump_state(state: _State) -> bytes:
    buf = io.BytesIO()
    buf.write(_MAGIC)
    pickle.dump({"version": _CHECKPOINT_VERSION, "state": state}, buf,
                protocol=pickle.HIGHEST_PROTOCOL)
    return buf.getvalue()


def _load_state(data: bytes, where: str) -> _State:
    if not data.startswith(_MAGIC):
        raise InputError("checkpoint", where, "a treadopt NSGA-II checkpoint file")
    try:  # pymoo's algorithm objects are part of the state
        payload = restricted_loads(data[len(_MAGIC):], ("treadopt.",), ("pymoo.",))
    except pickle.UnpicklingError as exc:
        raise InputError("checkpoint", where, "a treadopt NSGA-II checkpoint file",
                         f"unreadable: {exc}") from exc
    version = payload.get("version") if isinstance(payload, dict) else None
    if version != _CHECKPOINT_VERSION:
        raise InputError("checkpoint version", version, str(_CHECKPOINT_VERSION))
    return payload["state"]


def _conicity_limits(problem: Problem) -> tuple[float, float] | None:
    """g3 band of a profile-design problem (``problem.config.conicity_limits``), if any."""
    limits = getattr(getattr(problem, "config", None), "conicity_limits", None)
    if limits is None:
        return None
    lo, hi = (float(v) for v in limits)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise InputError("conicity_limits", limits, "finite (lambda_min, lambda_max), min < max")
    return lo, hi


ProgressCallback = Callable[[NSGA2Progress], None]


class _Run:
    """Drives pymoo's NSGA-II by ask/tell with batch evaluation on a backend."""

    def __init__(self, problem: Problem, state: _State, backend: Backend | None,
                 checkpoint: str | os.PathLike | None,
                 progress: ProgressCallback | None) -> None:
        self.problem = problem
        self.state = state
        self.backend = backend or SerialBackend()
        self.checkpoint = Path(checkpoint) if checkpoint is not None else None
        self.progress = progress
        self.conicity_limits = _conicity_limits(problem)
        self._snapshot = b""

    def _evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """F, G, feasible mask of the rows of ``X``, and the cache hits."""
        def compute(rows: np.ndarray) -> EvaluationBatch:
            batch = self.backend.evaluate(self.problem, X[rows])
            if len(batch) != rows.size:
                raise InputError("problem.evaluate_batch", f"{len(batch)} results",
                                 f"{rows.size} (one per row)")
            return batch

        batch, hits = self.state.cache.lookup(_float_keys(X), compute)
        F, G = objectives_and_constraints(batch, self.state.spec, self.conicity_limits)
        for x, s in zip(X, batch.status, strict=True):
            if s != OK:
                level = logging.DEBUG if str(s).startswith("infeasible") else logging.WARNING
                logger.log(level, "inferior individual %s at x=%s", s, x.tolist())
        return F, G, ~np.any(G > 0, axis=1), hits

    def _front(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """X, F, feasible mask of the algorithm's current optimum set."""
        opt = self.state.algorithm.opt
        X, F, CV = (np.asarray(a, dtype=float) for a in opt.get("X", "F", "CV"))
        feasible = CV.reshape(-1) <= 0.0
        if feasible.any():
            X, F, feasible = X[feasible], F[feasible], feasible[feasible]
        order = np.lexsort(F.T[::-1])
        return X[order], F[order], feasible[order]

    def _generation(self) -> tuple[int, int, float] | None:
        """Ask, evaluate and tell one generation; returns hits, new rows, feasible share.

        None if pymoo could create no new (non-duplicate) design.
        """
        mods = _pymoo()
        alg = self.state.algorithm
        pop = alg.ask()
        if pop is None or len(pop) == 0:
            return None
        X = np.asarray(pop.get("X"), dtype=float)
        F, G, feasible, hits = self._evaluate(X)
        alg.evaluator.eval(mods["StaticProblem"](alg.problem, F=F, G=G), pop)
        alg.tell(infills=pop)
        return hits, X.shape[0], float(feasible.mean())

    def _commit(self, n_new: int, hits: int, share: float, wall: float) -> None:
        s = self.state
        s.n_evaluations += n_new
        s.cache_hits += hits
        _, F, feasible = self._front()
        hv = hypervolume(F[feasible], s.spec.hv_reference) if feasible.any() else 0.0
        s.records.append(GenerationRecord(
            generation=s.generation + 1, front_size=int(feasible.sum()), hypervolume=hv,
            evaluations=s.n_evaluations, cache_hits=s.cache_hits, feasible_share=share,
            wall_time=wall,
        ))
        s.cache.commit()
        if s.generation >= s.n_gen:
            s.stop_reason = "max_generations"

    def _save(self) -> None:
        self._snapshot = _dump_state(self.state)
        if self.checkpoint is not None:
            atomic_write_bytes(self.checkpoint, self._snapshot)

    def _report(self, session_start: float, session_gens: int) -> None:
        if self.progress is None or not self.state.records:
            return
        s = self.state
        last = s.records[-1]
        per_gen = (time.perf_counter() - session_start) / max(session_gens, 1)
        self.progress(NSGA2Progress(
            generation=s.generation, n_gen=s.n_gen, evaluations=s.n_evaluations,
            cache_hits=s.cache_hits, front_size=last.front_size,
            hypervolume=last.hypervolume, feasible_share=last.feasible_share,
            elapsed=s.elapsed, eta=per_gen * (s.n_gen - s.generation),
        ))

    def run(self) -> ParetoResult:
        """Run until ``n_gen`` generations or Ctrl-C (partial generation discarded)."""
        session_start = time.perf_counter()
        base_elapsed = self.state.elapsed
        self._snapshot = _dump_state(self.state)
        session_gens = 0
        try:
            while self.state.generation < self.state.n_gen:
                try:
                    out = self._generation()
                except KeyboardInterrupt:
                    self.state = _load_state(self._snapshot, "memory")
                    raise
                if out is None:
                    logger.warning("no new non-duplicate design after generation %d; stopped",
                                   self.state.generation)
                    self.state = _load_state(self._snapshot, "memory")
                    self.state.stop_reason = "stalled"
                    self._save()
                    break
                hits, n_new, share = out
                session_gens += 1
                self.state.elapsed = base_elapsed + time.perf_counter() - session_start
                self._commit(n_new, hits, share, self.state.elapsed)
                self._save()
                self._report(session_start, session_gens)
        except KeyboardInterrupt:
            logger.warning("interrupted; last complete generation %d kept",
                           self.state.generation)
            self.state.stop_reason = "interrupted"
            if self.checkpoint is not None:
                atomic_write_bytes(self.checkpoint, _dump_state(self.state))
        self.state.stop_reason = self.state.stop_reason or "max_generations"
        return self._result()

    def _result(self) -> ParetoResult:
        s = self.state
        names = s.cache.value_names
        if s.generation == 0:  # interrupted before the initial population was told
            m, d = s.spec.n_obj, len(s.names)
            X, F, feasible = np.zeros((0, d)), np.zeros((0, m)), np.zeros(0, dtype=bool)
        else:
            X, F, feasible = self._front()
        entries = [s.cache.get(k) for k in _cache_keys(X)]
        values = np.array([e.values if e else (np.nan,) * len(names) for e in entries],
                          dtype=float).reshape(X.shape[0], len(names))
        status = np.array([e.status if e else "unknown" for e in entries], dtype=object)
        return ParetoResult(
            X=X, F=F, feasible=feasible, status=status, values=values, value_names=names,
            names=s.names, spec=s.spec, history=ParetoHistory.from_records(s.records),
            generations=s.generation, n_evaluations=s.n_evaluations, cache_hits=s.cache_hits,
            stop_reason=s.stop_reason, seed=s.seed,
        )


def _cache_keys(X: np.ndarray) -> list[bytes]:
    return chromosome_keys(_float_keys(X)) if X.shape[0] else []


def _check_int(name: str, value: Any, low: int) -> int:
    if not isinstance(value, int | np.integer) or isinstance(value, bool) or value < low:
        raise InputError(name, value, f"integer >= {low}")
    return int(value)


def _initial_sample(initial: Any, lower: np.ndarray, upper: np.ndarray, pop_size: int,
                    seed: int) -> np.ndarray | None:
    """Initial population with the designs ``initial`` in its first rows, the
    others uniform in the bounds (from ``seed``); None without designs."""
    if initial is None:
        return None
    x = np.asarray(initial, dtype=float)
    if x.size == 0:
        return None
    if x.ndim != 2 or x.shape[1] != lower.size or x.shape[0] > pop_size:
        raise InputError("initial", f"shape {x.shape}",
                         f"(k, {lower.size}) with k <= pop_size = {pop_size}")
    outside = ~np.isfinite(x) | (x < lower) | (x > upper)
    if outside.any():
        i, j = np.argwhere(outside)[0]
        raise InputError(f"initial[{i}, {j}]", float(x[i, j]),
                         f"[{lower[j]:g}, {upper[j]:g}] (the bounds)")
    rng = np.random.default_rng([int(seed), 0x5EED])
    sample = lower + rng.random((pop_size, lower.size)) * (upper - lower)
    sample[: x.shape[0]] = x
    return sample


def _new_algorithm(spec: ObjectiveSpec, lower: np.ndarray, upper: np.ndarray,
                   pop_size: int, n_gen: int, seed: int, initial: Any = None) -> Any:
    mods = _pymoo()
    bounds = mods["Problem"](n_var=lower.size, n_obj=spec.n_obj,
                             n_ieq_constr=len(CONSTRAINT_NAMES), xl=lower, xu=upper)
    sample = _initial_sample(initial, lower, upper, pop_size, seed)
    # Fresh operator objects: pymoo's defaults are shared module-level instances.
    algorithm = mods["NSGA2"](
        pop_size=pop_size,
        sampling=mods["FloatRandomSampling"]() if sample is None else sample,
        crossover=mods["SBX"](eta=15, prob=0.9), mutation=mods["PM"](prob=0.9, eta=20),
        eliminate_duplicates=True, seed=seed,
    )
    algorithm.setup(bounds, termination=mods["MaximumGenerationTermination"](n_gen))
    return algorithm


def run_nsga2(
    problem: Problem,
    *,
    pop_size: int = 40,
    n_gen: int = 30,
    seed: int = 1,
    backend: Backend | None = None,
    checkpoint: str | os.PathLike | None = None,
    progress: ProgressCallback | None = None,
    objectives: ObjectiveSpec | None = None,
    initial: np.ndarray | None = None,
) -> ParetoResult:
    """Minimise the objective vector of ``problem`` with NSGA-II.

    pymoo's NSGA2 with its standard operators (random initial sampling in
    the bounds, binary tournament by constrained domination and crowding,
    SBX crossover eta 15 with probability 0.9, polynomial mutation eta 20
    on 90 % of the offspring with per-variable probability min(0.5, 1/D),
    duplicate elimination, rank-and-crowding survival).

    Parameters
    ----------
    problem : Problem
        Bounded problem whose ``evaluate_batch`` reports the objectives as
        named outputs (``value_names``); for the profile design problem f1..f5
        in SI.  Individuals with a status other than "ok" are treated as
        infeasible (module docstring).  Must be picklable for parallel backends.
    pop_size : int, default 40
        Population size (>= 4); also offspring per generation.
    n_gen : int, default 30
        Generations including the initial population (>= 1); the run requests
        ``pop_size * n_gen`` evaluations.
    seed : int, default 1
        Seed (>= 0) of the run's only random stream; same seed, same front on
        every backend.
    backend : Backend, optional
        Where the populations are evaluated; default serial.
    checkpoint : path-like, optional
        File rewritten atomically after every generation (see
        :func:`resume_nsga2`).  Load checkpoints only from trusted sources.
    progress : callable, optional
        ``progress(NSGA2Progress)`` after each generation; raising
        ``KeyboardInterrupt`` stops cleanly after that generation.
    objectives : ObjectiveSpec, optional
        Objectives and normalisers; default :func:`paper_objectives`.
    initial : numpy.ndarray, optional
        ``(k, D)`` designs (within the bounds, k <= ``pop_size``) that form
        the first k individuals of the initial population; the others are
        then drawn uniformly in the bounds from ``seed``.  Gives a problem
        whose feasible set is a sliver of the box (design case 2) feasible
        parents from the start.

    Returns
    -------
    ParetoResult

    References
    ----------
    .. [1] Deb et al. 2002 (NSGA-II); Blank & Deb 2020 (pymoo).
    .. [2] The paper, §2.2-§2.3.
    """
    seed = _check_int("seed", seed, 0)
    pop_size = _check_int("pop_size", pop_size, 4)
    n_gen = _check_int("n_gen", n_gen, 1)
    spec = paper_objectives() if objectives is None else objectives
    if not isinstance(spec, ObjectiveSpec):
        raise InputError("objectives", type(spec).__name__, "an ObjectiveSpec or None")
    names = tuple(problem.names)
    lower, upper = check_bounds(problem.lower, problem.upper, names)
    state = _State(
        seed=seed, pop_size=pop_size, n_gen=n_gen, names=names, lower=lower, upper=upper,
        spec=spec, algorithm=_new_algorithm(spec, lower, upper, pop_size, n_gen, seed, initial),
        cache=EvaluationCache(enabled=True),
    )
    return _Run(problem, state, backend, checkpoint, progress).run()


def resume_nsga2(
    checkpoint: str | os.PathLike,
    problem: Problem,
    *,
    backend: Backend | None = None,
    progress: ProgressCallback | None = None,
    n_gen: int | None = None,
) -> ParetoResult:
    """Continue a checkpointed NSGA-II run exactly (the checkpoint keeps being updated).

    Parameters
    ----------
    checkpoint : path-like
        File written by :func:`run_nsga2` (trusted source only: unpickling
        can run code).
    problem : Problem
        The same problem (names and bounds are checked; its evaluations must
        be the same function for an exact resume).
    backend, progress
        As for :func:`run_nsga2`.
    n_gen : int, optional
        New total number of generations (>= those done) to extend a run;
        default the checkpointed one.  Extending gives the same front as a
        run started with this ``n_gen``.

    Returns
    -------
    ParetoResult
        Identical to the uninterrupted run's.
    """
    path = Path(checkpoint)
    if not path.is_file():
        raise InputError("checkpoint", os.fspath(path), "an existing checkpoint file")
    state = _load_state(path.read_bytes(), os.fspath(path))
    if not isinstance(state, _State):
        raise InputError("checkpoint", os.fspath(path), "an NSGA-II checkpoint")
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
    if n_gen is not None:
        n_gen = _check_int("n_gen", n_gen, max(state.generation, 1))
        state.n_gen = n_gen
        state.algorithm.termination = _pymoo()["MaximumGenerationTermination"](n_gen)
    state.stop_reason = ""
    return _Run(problem, state, backend, path, progress).run()


# -- analytic test problems ---------------------------------------------------


def zdt1(X: np.ndarray) -> np.ndarray:
    """ZDT1: ``f1 = x1``, ``f2 = g (1 - sqrt(f1/g))``, ``g = 1 + 9 mean(x2..xn)``.

    Pareto front ``f2 = 1 - sqrt(f1)``, ``f1`` in [0, 1] (at x2..xn = 0).

    Parameters
    ----------
    X : numpy.ndarray
        ``(n, D)`` points in [0, 1]^D, D >= 2 (dimensionless).

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` objectives.

    References
    ----------
    .. [1] Zitzler, Deb & Thiele 2000.
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.shape[1] < 2:
        raise InputError("X", f"shape {X.shape}", "(n, D) with D >= 2")
    f1 = X[:, 0]
    g = 1.0 + 9.0 * X[:, 1:].mean(axis=1)
    return np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])


def zdt1_front(n: int = 1001) -> np.ndarray:
    """``(n, 2)`` points of the ZDT1 Pareto front, evenly spaced in ``f1``."""
    f1 = np.linspace(0.0, 1.0, n)
    return np.column_stack([f1, 1.0 - np.sqrt(f1)])


def constr(X: np.ndarray) -> np.ndarray:
    """Deb's CONSTR: ``f1 = x1``, ``f2 = (1 + x2) / x1``, x1 in [0.1, 1], x2 in [0, 5].

    Parameters
    ----------
    X : numpy.ndarray
        ``(n, 2)`` points (dimensionless).

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` objectives.

    References
    ----------
    .. [1] Deb 2001, §14.1.1 (CONSTR).
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.shape[1] != 2 or np.any(X[:, 0] <= 0):
        raise InputError("X", f"shape {X.shape}", "(n, 2) with x1 > 0")
    return np.column_stack([X[:, 0], (1.0 + X[:, 1]) / X[:, 0]])


def constr_constraints(X: np.ndarray) -> np.ndarray:
    """CONSTR constraints ``g1 = 6 - (x2 + 9 x1)``, ``g2 = 1 + x2 - 9 x1`` (<= 0 feasible).

    Parameters
    ----------
    X : numpy.ndarray
        ``(n, 2)`` points.

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` constraint values.

    References
    ----------
    .. [1] Deb 2001, §14.1.1 (CONSTR).
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    x1, x2 = X[:, 0], X[:, 1]
    return np.column_stack([6.0 - (x2 + 9.0 * x1), 1.0 + x2 - 9.0 * x1])


def constr_front(n: int = 1001) -> np.ndarray:
    """``(n, 2)`` points of the CONSTR Pareto front.

    For ``7/18 <= x1 <= 2/3`` the front lies on g1 = 0 (``x2 = 6 - 9 x1``,
    ``f2 = (7 - 9 f1) / f1``); for ``2/3 <= x1 <= 1`` on ``x2 = 0``
    (``f2 = 1 / f1``).  Derived from Deb 2001, §14.1.1 (computed: g1 active
    while ``6 - 9 x1 >= 0``, else the bound x2 = 0).
    """
    f1 = np.linspace(7.0 / 18.0, 1.0, n)
    f2 = np.where(f1 < 2.0 / 3.0, (7.0 - 9.0 * f1) / f1, 1.0 / f1)
    return np.column_stack([f1, f2])


@dataclass(frozen=True)
class MultiObjectiveVectorProblem:
    """A vectorised multi-objective problem with the treadopt problem interface.

    Points violating a constraint are reported like the profile problem
    reports unsimulated designs: status ``infeasible_status``, violation
    ``sum max(g, 0)`` and NaN outputs (they are never evaluated).

    Attributes
    ----------
    objectives : callable
        ``objectives(X) -> (n, m)`` (top-level, picklable).
    lower, upper : numpy.ndarray
        ``(D,)`` bounds.
    names : tuple of str
        Variable names.
    value_names : tuple of str
        Names of the ``m`` objectives (outputs).
    constraints : callable or None
        ``constraints(X) -> (n, k)``, ``g <= 0`` feasible.
    infeasible_status : str
        Status given to violating points.
    """

    objectives: Callable[[np.ndarray], np.ndarray]
    lower: np.ndarray
    upper: np.ndarray
    names: tuple[str, ...]
    value_names: tuple[str, ...]
    constraints: Callable[[np.ndarray], np.ndarray] | None = None
    infeasible_status: str = "infeasible:g"

    def __post_init__(self) -> None:
        names = tuple(self.names)
        lower, upper = check_bounds(self.lower, self.upper, names)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)
        object.__setattr__(self, "value_names", tuple(self.value_names))

    def evaluate_batch(self, X: np.ndarray) -> EvaluationBatch:
        """Evaluate the feasible rows of ``X``; NaN outputs for the others."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        n, m = X.shape[0], len(self.value_names)
        status = np.full(n, OK, dtype=object)
        violation = np.zeros(n)
        if self.constraints is not None:
            g = np.asarray(self.constraints(X), dtype=float).reshape(n, -1)
            violation = np.maximum(g, 0.0).sum(axis=1)
            status[violation > 0] = self.infeasible_status
        values = np.full((n, m), np.nan)
        ok = status == OK
        if ok.any():
            values[ok] = np.asarray(self.objectives(X[ok]), dtype=float).reshape(-1, m)
        # scalar objective (unweighted sum) only so single-objective tools can run it too
        objective = np.where(ok, values.sum(axis=1), np.inf)
        return EvaluationBatch(objective=objective, status=status, violation=violation,
                               values=values, value_names=self.value_names)
