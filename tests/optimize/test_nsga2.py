"""NSGA-II multi-objective mode: fronts, constraints, determinism, backends, resume."""

from __future__ import annotations

import os
import pickle
from dataclasses import dataclass, field

import numpy as np
import pytest

from treadopt.assess.objective import PAPER_NORMALISERS, PAPER_WEIGHTS, weighted_objective
from treadopt.errors import InputError
from treadopt.optimize import ProcessBackend, SerialBackend
from treadopt.optimize.base import EvaluationBatch
from treadopt.optimize.nsga2 import (
    CONSTRAINT_NAMES,
    DUMMY_OBJECTIVE,
    MultiObjectiveVectorProblem,
    ObjectiveSpec,
    constr,
    constr_constraints,
    constr_front,
    hypervolume,
    igd,
    objectives_and_constraints,
    paper_objectives,
    resume_nsga2,
    run_nsga2,
    zdt1,
    zdt1_front,
)

TWO = ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.5, 0.5))
# CONSTR: f2 spans 1 ... 9 on the front (computed: (7 - 9 f1) / f1 at f1 = 7/18 is 9);
# the HV reference is just beyond the front's nadir (1, 9).
CONSTR_SPEC = ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.5, 0.5), hv_reference=(1.1, 10.0))


def zdt1_problem() -> MultiObjectiveVectorProblem:
    return MultiObjectiveVectorProblem(zdt1, np.zeros(3), np.ones(3), ("x1", "x2", "x3"),
                                       ("f1", "f2"))


def constr_problem() -> MultiObjectiveVectorProblem:
    return MultiObjectiveVectorProblem(constr, np.array([0.1, 0.0]), np.array([1.0, 5.0]),
                                       ("x1", "x2"), ("f1", "f2"), constr_constraints,
                                       infeasible_status="infeasible:g1")


def paper_like(X):
    """Five SI outputs shaped like f1..f5 (m/s^2, W, Q/P, dP/P, N), conflicting in x1."""
    x1, x2, x3 = X[:, 0], X[:, 1], X[:, 2]
    return np.column_stack([
        1.0 + 2.0 * x1 + x2**2, 2.0 + (1.0 - x1) + x3**2, 0.2 + 0.4 * (1.0 - x1) ** 2,
        0.1 + 0.3 * x1**2 + x2, 20e3 + 10e3 * (1.0 - x1) + 5e3 * x3,
    ])


def paper_like_problem() -> MultiObjectiveVectorProblem:
    return MultiObjectiveVectorProblem(paper_like, np.zeros(3), np.ones(3), ("a", "b", "c"),
                                       ("f1", "f2", "f3", "f4", "f5"))


def assert_same_front(a, b):
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.F, b.F)
    np.testing.assert_array_equal(a.history.front_size, b.history.front_size)
    np.testing.assert_array_equal(a.history.hypervolume, b.history.hypervolume)
    np.testing.assert_array_equal(a.history.feasible_share, b.history.feasible_share)
    assert (a.generations, a.n_evaluations, a.cache_hits) == (
        b.generations, b.n_evaluations, b.cache_hits)


@pytest.fixture(scope="module")
def zdt1_run():
    return run_nsga2(zdt1_problem(), pop_size=40, n_gen=40, seed=1, objectives=TWO)


@pytest.fixture(scope="module")
def constr_run():
    return run_nsga2(constr_problem(), pop_size=40, n_gen=40, seed=3, objectives=CONSTR_SPEC)


# -- helpers with hand-checkable values ------------------------------------------


def test_hypervolume_of_rectangles():
    # computed: one point (0.5, 0.5) to (1, 1) is a 0.5 x 0.5 square; two points
    # (0.25, 0.75), (0.75, 0.25) cover 2 * 0.75 * 0.25 - 0.25^2 = 0.3125
    assert hypervolume(np.array([[0.5, 0.5]]), (1.0, 1.0)) == pytest.approx(0.25)
    two = np.array([[0.25, 0.75], [0.75, 0.25]])
    assert hypervolume(two, (1.0, 1.0)) == pytest.approx(0.3125)
    # a point beyond the reference adds nothing; no point gives 0
    assert hypervolume(np.vstack([two, [[2.0, 0.1]]]), (1.0, 1.0)) == pytest.approx(0.3125)
    assert hypervolume(np.zeros((0, 2)), (1.0, 1.0)) == 0.0


def test_igd_of_front_to_itself_and_shifted():
    front = zdt1_front(201)
    assert igd(front, front) == 0.0
    # computed: shifting every point by (0.03, 0.04) moves each nearest distance <= 0.05
    assert 0.0 < igd(front + [0.03, 0.04], front) <= 0.05 + 1e-12


def test_analytic_fronts():
    # Zitzler, Deb & Thiele 2000: with x2 = x3 = 0 ZDT1 lies on f2 = 1 - sqrt(f1)
    x1 = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(zdt1(np.column_stack([x1, 0 * x1, 0 * x1])),
                               zdt1_front(11), atol=1e-15)
    # Deb 2001 §14.1.1 (computed): CONSTR's front runs from g1 = g2 = 0 at x = (7/18, 5/2)
    # to (1, 0); both pieces meet at x1 = 2/3 with f2 = 1.5
    front = constr_front(19)
    np.testing.assert_allclose(front[0], constr(np.array([[7 / 18, 2.5]]))[0])
    np.testing.assert_allclose(constr_constraints(np.array([[7 / 18, 2.5]])), 0.0, atol=1e-14)
    np.testing.assert_allclose(front[-1], [1.0, 1.0])
    knee = np.array([[2.0 / 3.0, 0.0]])
    assert constr_constraints(knee)[0, 0] == pytest.approx(0.0, abs=1e-14)
    f = constr_front(30001)  # f1 step 2e-5: f2 moves < 4e-4 per step near the knee
    i = np.searchsorted(f[:, 0], 2.0 / 3.0)
    np.testing.assert_allclose(f[i - 1 : i + 1, 1], constr(knee)[0, 1], rtol=1e-3)


def test_constraint_matrix_of_every_status():
    names = ("f1", "f2", "f3", "f4", "f5", "conicity")
    nan = np.nan
    values = np.array([
        [1.0, 2.0, 0.5, 0.3, 20e3, 0.10],   # ok
        [nan] * 5 + [nan],                   # infeasible:g1 (no profile)
        [nan] * 5 + [nan],                   # infeasible:g2
        [nan] * 5 + [0.125],                 # infeasible:g3, above the band
        [nan] * 5 + [0.090],                 # infeasible:g3, below the band
        [nan] * 5 + [0.10],                  # failed:paper-curve:derailed
        [1.0, nan, 0.5, 0.3, 20e3, 0.10],    # "ok" but a NaN objective
    ])
    status = ["ok", "infeasible:g1", "infeasible:g2", "infeasible:g3", "infeasible:g3",
              "failed:paper-curve:derailed", "ok"]
    batch = EvaluationBatch(objective=np.zeros(7), status=status,
                            violation=[0, 0, 0.5, 0, 0, 0, 0], values=values,
                            value_names=names)
    F, G = objectives_and_constraints(batch, paper_objectives(), (0.097, 0.117))
    assert CONSTRAINT_NAMES == ("g1_g2", "g3", "failed")
    # paper Eq. 21 normalisers: 5 m/s^2, 3.5, 1, 0.65, 35 kN
    np.testing.assert_allclose(F[0], [1.0 / 5, 2.0 / 3.5, 0.5, 0.3 / 0.65, 20e3 / 35e3])
    np.testing.assert_array_equal(G[0], 0.0)
    assert np.all(F[1:] == DUMMY_OBJECTIVE) and np.all(np.isfinite(F))
    np.testing.assert_allclose(G[1], [1.0, 0.0, 0.0])  # flag
    np.testing.assert_allclose(G[2], [1.5, 0.0, 0.0])  # flag + the problem's violation
    # computed: conicity distance outside (0.097, 0.117): 0.125 - 0.117, 0.097 - 0.090
    np.testing.assert_allclose(G[3], [0.0, 0.008, 0.0], atol=1e-15)
    np.testing.assert_allclose(G[4], [0.0, 0.007, 0.0], atol=1e-15)
    np.testing.assert_allclose(G[5], [0.0, 0.0, 1.0])
    np.testing.assert_allclose(G[6], [0.0, 0.0, 1.0])
    # without a known band g3 falls back to a flag
    _, G_flag = objectives_and_constraints(batch, paper_objectives())
    assert G_flag[3, 1] == 1.0 and G_flag[4, 1] == 1.0


def test_missing_objective_names_are_reported():
    batch = EvaluationBatch(objective=[0.0], status=["ok"], values=[[1.0, 2.0]],
                            value_names=("a", "b"))
    with pytest.raises(InputError, match="objective names"):
        objectives_and_constraints(batch, TWO)
    with pytest.raises(InputError, match="objective names"):
        run_nsga2(MultiObjectiveVectorProblem(zdt1, np.zeros(3), np.ones(3),
                                              ("x1", "x2", "x3"), ("a", "b")),
                  pop_size=4, n_gen=1, objectives=TWO)


@pytest.mark.parametrize("kwargs, name", [
    ({"pop_size": 3}, "pop_size"), ({"n_gen": 0}, "n_gen"), ({"seed": -1}, "seed"),
    ({"seed": 1.5}, "seed"), ({"objectives": "paper"}, "objectives"),
])
def test_bad_run_arguments(kwargs, name):
    with pytest.raises(InputError, match=name):
        run_nsga2(zdt1_problem(), **{"objectives": TWO, **kwargs})


def test_bad_objective_spec():
    with pytest.raises(InputError, match="normalisers"):
        ObjectiveSpec(("f1", "f2"), (1.0, 0.0), (0.5, 0.5))
    with pytest.raises(InputError, match="weights"):
        ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.0, 0.0))
    with pytest.raises(InputError, match="objective names"):
        ObjectiveSpec(("f1",), (1.0,), (1.0,))


# -- convergence on problems with known fronts -------------------------------------


def test_zdt1_front_approaches_the_known_front(zdt1_run):
    res = zdt1_run
    assert res.n_evaluations == 40 * 40 and res.generations == 40
    assert res.feasible.all() and len(res) == 40
    # Zitzler, Deb & Thiele 2000: the front is f2 = 1 - sqrt(f1).  computed (seeds 0-9,
    # this budget): NSGA-II IGD 0.0106-0.0132, 40 ideally spaced points 0.0095, random
    # search with the same 1600 evaluations 0.14-0.24
    assert igd(res.F, zdt1_front()) < 0.02
    # computed: HV of the true front to (1, 1) is the integral of sqrt(f1) = 2/3, an
    # upper bound for any approximation; NSGA-II reached 0.649-0.652 on seeds 0-9
    hv = res.history.hypervolume
    assert 0.64 < hv[-1] <= 2.0 / 3.0
    assert hv[-1] > hv[0] and res.history.front_size[-1] == 40
    np.testing.assert_array_equal(res.history.generation, np.arange(1, 41))
    np.testing.assert_array_equal(res.history.evaluations, 40 * np.arange(1, 41))


def test_constr_front_follows_the_active_constraint(constr_run):
    res = constr_run
    # Deb 2001 §14.1.1: infeasible designs would dominate the front (the unconstrained
    # front f2 = 1/f1 reaches f1 = 0.1); none may appear
    assert res.feasible.all() and set(res.status) == {"ok"}
    assert np.all(constr_constraints(res.X) <= 0.0)
    assert res.F[:, 0].min() >= 7.0 / 18.0 - 1e-9  # computed: g1 = g2 = 0 at x1 = 7/18
    # part of the front lies on g1 = 0 (x1 < 2/3), part on x2 = 0
    assert (res.F[:, 0] < 0.6).sum() >= 5 and (res.F[:, 0] > 0.7).sum() >= 5
    # IGD in objectives scaled by the front's ranges (f1 0.39 ... 1, f2 1 ... 9).
    # computed (seeds 0-9, this budget): NSGA-II 0.0135-0.0189, 40 ideally spaced points
    # 0.0102, random search with 1600 evaluations 0.022-0.036
    scale = np.array([1.0 - 7.0 / 18.0, 8.0])
    assert igd(res.F / scale, constr_front() / scale) < 0.02
    # values are the raw objectives (normaliser 1)
    np.testing.assert_allclose(res.values, constr(res.X), rtol=1e-12)


def always_violated(X):
    """A constraint no design satisfies; the violation 1 + x1 is smallest at x1 = 0.1."""
    return (1.0 + X[:, 0])[:, None]


def test_no_feasible_design_is_reported_not_hidden():
    problem = MultiObjectiveVectorProblem(constr, np.array([0.1, 0.0]), np.array([1.0, 5.0]),
                                          ("x1", "x2"), ("f1", "f2"), always_violated)
    res = run_nsga2(problem, pop_size=12, n_gen=10, seed=1, objectives=CONSTR_SPEC)
    assert len(res) >= 1 and not res.feasible.any()
    assert set(res.status) == {"infeasible:g"} and np.all(np.isnan(res.values))
    np.testing.assert_array_equal(res.history.front_size, 0)
    np.testing.assert_array_equal(res.history.hypervolume, 0.0)
    np.testing.assert_array_equal(res.history.feasible_share, 0.0)
    # the least infeasible design is kept (computed: violation 1 + x1, minimum at x1 = 0.1)
    assert res.X[0, 0] < 0.1 + 0.05
    assert res.choose().feasible is False


def test_collapsed_design_space_stops_as_stalled(tmp_path):
    # a 1e-20 wide box: pymoo's duplicate elimination (distance 1e-16) rejects every
    # new design, so no generation after the initial one can be made
    problem = MultiObjectiveVectorProblem(zdt1, np.zeros(3), np.full(3, 1e-20),
                                          ("x1", "x2", "x3"), ("f1", "f2"))
    path = tmp_path / "stall.ckpt"
    res = run_nsga2(problem, pop_size=8, n_gen=5, seed=1, objectives=TWO, checkpoint=path)
    assert res.stop_reason == "stalled" and res.generations == 1 and len(res) >= 1
    assert resume_nsga2(path, problem).stop_reason == "stalled"


def test_progress_reports_every_generation():
    seen = []
    run_nsga2(zdt1_problem(), pop_size=8, n_gen=5, seed=1, objectives=TWO,
              progress=seen.append)
    assert [p.generation for p in seen] == [1, 2, 3, 4, 5]
    assert [p.evaluations for p in seen] == [8, 16, 24, 32, 40]  # computed: pop_size * gen
    assert all(p.n_gen == 5 and p.eta >= 0.0 for p in seen) and seen[-1].eta == 0.0
    assert all(0 < p.front_size <= 8 and 0.0 <= p.hypervolume <= 2.0 / 3.0 for p in seen)


# -- reproducibility ----------------------------------------------------------------


def test_same_seed_same_front_other_seed_differs(constr_run):
    again = run_nsga2(constr_problem(), pop_size=40, n_gen=40, seed=3, objectives=CONSTR_SPEC)
    assert_same_front(constr_run, again)
    other = run_nsga2(constr_problem(), pop_size=40, n_gen=5, seed=4, objectives=CONSTR_SPEC)
    assert not np.array_equal(other.X[:3], constr_run.X[:3])


def test_global_numpy_random_state_is_untouched():
    # the run draws only from its own seeded Generator, never from numpy's global stream
    before = np.random.get_state()  # noqa: NPY002 - the legacy stream is what is checked
    run_nsga2(zdt1_problem(), pop_size=8, n_gen=3, seed=1, objectives=TWO)
    after = np.random.get_state()  # noqa: NPY002
    np.testing.assert_array_equal(after[1], before[1])
    assert after[2] == before[2]


def test_process_backend_gives_the_serial_front(tmp_path):
    kwargs = {"pop_size": 20, "n_gen": 8, "seed": 5, "objectives": CONSTR_SPEC}
    serial = run_nsga2(constr_problem(), backend=SerialBackend(), **kwargs)
    with ProcessBackend(max_workers=2, chunk_size=3, numba_cache_dir=tmp_path) as backend:
        parallel = run_nsga2(constr_problem(), backend=backend, **kwargs)
    assert_same_front(serial, parallel)


def test_dask_backend_gives_the_serial_front():
    distributed = pytest.importorskip("distributed")
    from treadopt.optimize import DaskBackend

    kwargs = {"pop_size": 12, "n_gen": 4, "seed": 6, "objectives": CONSTR_SPEC}
    serial = run_nsga2(constr_problem(), **kwargs)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        with DaskBackend(scheduler=cluster.scheduler_address, chunk_size=5) as backend:
            res = run_nsga2(constr_problem(), backend=backend, **kwargs)
    assert_same_front(serial, res)


# -- checkpoint / resume --------------------------------------------------------------


class StopAfter:
    """Progress callback that interrupts after generation ``n``."""

    def __init__(self, n: int) -> None:
        self.n = n

    def __call__(self, progress) -> None:
        if progress.generation >= self.n:
            raise KeyboardInterrupt


@dataclass
class InterruptingProblem:
    """Wraps a problem; raises KeyboardInterrupt on evaluation call number ``at``."""

    inner: MultiObjectiveVectorProblem
    at: int
    calls: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.names, self.lower, self.upper = self.inner.names, self.inner.lower, self.inner.upper

    def evaluate_batch(self, X):
        self.calls.append(len(X))
        if len(self.calls) == self.at:
            raise KeyboardInterrupt
        return self.inner.evaluate_batch(X)


KW = {"pop_size": 16, "n_gen": 9, "seed": 7, "objectives": CONSTR_SPEC}


@pytest.fixture(scope="module")
def full_run():
    return run_nsga2(constr_problem(), **KW)


def test_interrupt_between_generations_then_resume(full_run, tmp_path):
    path = tmp_path / "run.ckpt"
    part = run_nsga2(constr_problem(), checkpoint=path, progress=StopAfter(4), **KW)
    assert part.stop_reason == "interrupted" and part.generations == 4
    assert path.read_bytes().startswith(b"TREADOPT-NSGA2-CHECKPOINT\n")
    assert sorted(os.listdir(tmp_path)) == ["run.ckpt"]  # atomic: no temporary left
    res = resume_nsga2(path, constr_problem())
    assert res.stop_reason == "max_generations"
    assert_same_front(full_run, res)
    # resuming a finished run evaluates nothing more
    again = resume_nsga2(path, constr_problem())
    assert_same_front(full_run, again)


def test_interrupt_inside_a_generation_discards_it(full_run, tmp_path):
    path = tmp_path / "run.ckpt"
    problem = InterruptingProblem(constr_problem(), at=6)  # during generation 6
    part = run_nsga2(problem, checkpoint=path, **KW)
    assert part.stop_reason == "interrupted" and part.generations == 5
    res = resume_nsga2(path, constr_problem())
    assert_same_front(full_run, res)


def test_extending_a_finished_run_matches_a_longer_run(full_run, tmp_path):
    path = tmp_path / "run.ckpt"
    short = run_nsga2(constr_problem(), checkpoint=path, **{**KW, "n_gen": 5})
    assert short.generations == 5 and short.stop_reason == "max_generations"
    res = resume_nsga2(path, constr_problem(), n_gen=KW["n_gen"])
    assert_same_front(full_run, res)
    with pytest.raises(InputError, match="n_gen"):
        resume_nsga2(path, constr_problem(), n_gen=3)  # fewer than the 9 already run


def test_resume_checks_problem_and_file(tmp_path):
    path = tmp_path / "run.ckpt"
    run_nsga2(constr_problem(), checkpoint=path, pop_size=8, n_gen=2, seed=1,
              objectives=CONSTR_SPEC)
    with pytest.raises(InputError, match="problem"):
        resume_nsga2(path, zdt1_problem())
    with pytest.raises(InputError, match="checkpoint"):
        resume_nsga2(tmp_path / "missing.ckpt", constr_problem())
    bogus = tmp_path / "mpga.ckpt"
    bogus.write_bytes(b"TREADOPT-MPGA-CHECKPOINT\n" + pickle.dumps({}))
    with pytest.raises(InputError, match="NSGA-II checkpoint"):
        resume_nsga2(bogus, constr_problem())


@dataclass
class CountingProblem:
    """Wraps a problem and records how many rows it was asked to evaluate."""

    inner: MultiObjectiveVectorProblem
    rows: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.names, self.lower, self.upper = self.inner.names, self.inner.lower, self.inner.upper

    def evaluate_batch(self, X):
        self.rows.append(len(X))
        return self.inner.evaluate_batch(X)


def test_whole_generations_reach_the_backend_once(constr_run):
    problem = CountingProblem(constr_problem())
    res = run_nsga2(problem, pop_size=40, n_gen=40, seed=3, objectives=CONSTR_SPEC)
    assert_same_front(constr_run, res)
    # one batch per generation (serial backend); cached designs are not re-evaluated
    assert len(problem.rows) == 40
    assert sum(problem.rows) == res.n_evaluations - res.cache_hits


# -- the paper's objectives, choose() and the table ---------------------------------------


@pytest.fixture(scope="module")
def paper_run():
    return run_nsga2(paper_like_problem(), pop_size=24, n_gen=12, seed=2)


def test_paper_objectives_are_normalised_by_the_limits(paper_run):
    res = paper_run
    assert res.spec.names == ("f1", "f2", "f3", "f4", "f5")
    # paper Eq. 21: F_i = f_i / (5 m/s^2, 3.5, 1, 0.65, 35 kN)
    np.testing.assert_allclose(res.F * np.asarray(PAPER_NORMALISERS), res.values, rtol=1e-12)
    point = res.choose()
    # the default choice minimises the paper's weighted sum over the front ...
    # (Eq. 21 is summed here by other code, so the minimum is compared within round-off,
    # not by its index: two points within the last bit of each other may swap places)
    eq21 = np.array([weighted_objective(v) for v in res.values])
    assert eq21[point.index] == pytest.approx(eq21.min(), rel=1e-12)
    # ... and its value is Eq. 21 of treadopt.assess (comparable with the MPGA's best_f)
    assert point.weighted == pytest.approx(weighted_objective(point.values), rel=1e-12)
    np.testing.assert_allclose(point.weights, PAPER_WEIGHTS)


def test_choose_by_weights_and_index(paper_run):
    res = paper_run
    only_f1 = res.choose(weights=(1, 0, 0, 0, 0))
    assert only_f1.F[0] == res.F[:, 0].min()  # computed: argmin of the first column
    assert res.choose(index=2).index == 2 and res.choose(index=-1).index == len(res) - 1
    np.testing.assert_array_equal(res.choose(index=3).x, res.X[3])
    with pytest.raises(InputError, match="index"):
        res.choose(index=len(res))
    with pytest.raises(InputError, match="index"):
        res.choose(weights=(1, 0, 0, 0, 0), index=0)
    with pytest.raises(InputError, match="weights"):
        res.choose(weights=(1, 0))
    with pytest.raises(InputError, match="weights"):
        res.choose(weights=(1, -1, 0, 0, 0))


def test_choose_and_table_share_one_weighted_sum(paper_run, monkeypatch):
    # choose() and the table's column f must come from one computation of the weighted
    # sum (a matrix product and a row product may round differently with another BLAS);
    # a stand-in that rounds "differently" must reach both, and both must agree with it
    from treadopt.optimize import nsga2

    calls = []

    def perturbed(F, w):
        calls.append(F.shape)
        return np.asarray(F) @ np.asarray(w) * (1.0 + 1e-15 * np.arange(F.shape[0]))

    monkeypatch.setattr(nsga2, "weighted_sums", perturbed)
    table = paper_run.pareto_front_table()
    best = paper_run.choose()
    assert calls == [paper_run.F.shape] * 2  # whole front both times, no per-row product
    assert table.data[0, -1] == best.weighted
    assert best.weighted == perturbed(paper_run.F, best.weights)[best.index]


def test_pareto_front_table(paper_run, tmp_path):
    table = paper_run.pareto_front_table()
    assert table.columns == ("a", "b", "c", "f1", "f2", "f3", "f4", "f5", "f1_n", "f2_n",
                             "f3_n", "f4_n", "f5_n", "f")
    assert table.units[:4] == ("m", "m", "m", "m/s^2") and table.units[7] == "N"
    assert table.data.shape == (len(paper_run), 14)
    assert np.all(np.diff(table.data[:, -1]) >= 0)  # best weighted sum first
    best = paper_run.choose()
    np.testing.assert_array_equal(table.data[0, :3], best.x)
    assert table.data[0, -1] == best.weighted
    path = table.to_csv(tmp_path / "front.csv")
    back = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(back.reshape(table.data.shape), table.data)
    assert path.read_text().splitlines()[0].startswith("a [m],b [m],c [m],f1 [m/s^2]")


# -- the real profile-design problem (vehicle runs replaced by a stand-in) ------------------


FS = 200.0  # paper Table 1 sampling frequency [Hz]


@dataclass
class StandInResult:
    """The fields of treadopt.vehicle.SimulationResult that the assessment reads."""

    time: np.ndarray
    distance: np.ndarray
    status: str
    message: str
    speed: float
    sample_rate: float
    channels: dict
    units: dict
    static_wheel_load: np.ndarray


def stand_in_run(scenarios, wheel, rail, geometry):
    """The problem's runner interface: one stand-in result per scenario."""
    return [_stand_in_result(name, wheel) for name in scenarios]


def _stand_in_result(scenario: str, wheel) -> StandInResult:
    """Signals tied to the tread's drop at 10 mm: more drop, more straight-track
    acceleration but less curve flange force (a trade-off, so the front has > 1 point)."""
    drop = 1000.0 * abs(float(wheel.height(0.010)))  # mm
    p = 50e3  # N, nominal wheel load
    n = int(20.0 * FS)
    t = np.arange(n) / FS
    ch = {name: np.zeros((n, 4, 2)) for name in (
        "wheel_lateral_force", "creepage_x", "creepage_y", "spin", "creep_force_x",
        "creep_force_y", "contact_s_wheel", "wear_number")}
    ch["wheel_vertical_force"] = np.full((n, 4, 2), p)
    for name in ("wheelset_lateral_displacement", "wheelset_yaw",
                 "wheelset_lateral_acceleration"):
        ch[name] = np.zeros((n, 4))
    for name in ("bolster_lateral_acceleration", "carbody_lateral_acceleration",
                 "carbody_vertical_acceleration"):
        ch[name] = np.zeros((n, 2))
    ch["sideframe_lateral_acceleration"] = np.zeros((n, 2, 2))
    if scenario.endswith("straight"):
        ch["wheelset_lateral_acceleration"][:, 0] = (0.5 + drop) * np.sin(2 * np.pi * 1.7 * t)
        ch["carbody_lateral_acceleration"][:, 0] = 0.5 * np.sin(2 * np.pi * 1.0 * t)
    else:
        ch["wheel_lateral_force"][:, 0, 1] = 25e3 - 4e3 * drop
        ch["wheel_vertical_force"][:, 0, 0] = 0.8 * p
    return StandInResult(t, 25.0 * t, "ok", "", 25.0, FS, ch, {}, np.full((4, 2), p))


@pytest.fixture(scope="module")
def profile_problem():
    from treadopt.optimize.problem import ProfileDesignConfig, ProfileDesignProblem

    # band 0.107 +- 0.03: computed, a 9^3 grid of Table 4 designs has conicities
    # 0.121-0.149 where a profile exists, so +-0.01 (the default) admits none
    cfg = ProfileDesignConfig.from_best_conicity(1, conicity_band=0.03, runner=stand_in_run)
    return ProfileDesignProblem(cfg)


def test_profile_design_problem_front(profile_problem):
    res = run_nsga2(profile_problem, pop_size=12, n_gen=6, seed=1)
    assert res.names == ("R2", "R3", "x_O1") and res.feasible.all()
    assert set(res.status) == {"ok"}  # paper §2.3: no g1/g2/g3 violator in the front
    lam = res.values[:, res.value_names.index("conicity")]
    assert np.all((lam > 0.077) & (lam < 0.137))  # computed: 0.107 -+ 0.03
    assert np.all(res.X >= profile_problem.lower) and np.all(res.X <= profile_problem.upper)
    # the chosen point's weighted sum is the problem's own Eq. 21 objective f
    point = res.choose()
    f = profile_problem.evaluate_batch(point.x[None]).objective[0]
    assert point.weighted == pytest.approx(f, rel=1e-12)
    table = res.pareto_front_table()
    assert table.columns[-3:] == ("f", "conicity", "f_std")
    k = res.value_names.index("conicity")
    np.testing.assert_allclose(table.data[0, -2], point.values[k])  # best row first
    assert res.history.feasible_share[0] < 1.0  # computed: random Table 4 designs often fail g1


# -- seeded initial designs -----------------------------------------------------------


def sliver(X):
    """Feasible only within 1e-6 of x1 = 0.5 (like design case 2, a sliver of its box)."""
    return (np.abs(X[:, 0] - 0.5) - 1e-6)[:, None]


def sliver_problem() -> MultiObjectiveVectorProblem:
    return MultiObjectiveVectorProblem(constr, np.array([0.1, 0.0]), np.array([1.0, 5.0]),
                                       ("x1", "x2"), ("f1", "f2"), sliver,
                                       infeasible_status="infeasible:g")


def test_initial_designs_start_the_population():
    # a random start of 8 in the box misses the sliver (probability 8 * 2e-6 / 0.9)
    plain = run_nsga2(sliver_problem(), pop_size=8, n_gen=2, seed=1, objectives=CONSTR_SPEC)
    assert not plain.feasible.any()
    seeded = run_nsga2(sliver_problem(), pop_size=8, n_gen=2, seed=1, objectives=CONSTR_SPEC,
                       initial=np.array([[0.5, 2.0]]))
    assert seeded.feasible.any() and seeded.history.feasible_share[0] == pytest.approx(1 / 8)
    np.testing.assert_allclose(seeded.X[seeded.feasible][:, 0], 0.5, atol=1e-6)
    again = run_nsga2(sliver_problem(), pop_size=8, n_gen=2, seed=1, objectives=CONSTR_SPEC,
                      initial=np.array([[0.5, 2.0]]))
    assert_same_front(seeded, again)


@pytest.mark.parametrize("initial, name", [
    (np.zeros((9, 2)) + 0.5, "initial"),         # more designs than pop_size = 8
    (np.array([[0.5, 2.0, 1.0]]), "initial"),   # 3 values for 2 variables
    (np.array([[0.05, 2.0]]), r"initial\[0, 0\]"),  # x1 below its bound 0.1
])
def test_bad_initial_designs(initial, name):
    with pytest.raises(InputError, match=name):
        run_nsga2(sliver_problem(), pop_size=8, n_gen=1, seed=1, initial=initial)
