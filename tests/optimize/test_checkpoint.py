"""Checkpoints, exact resume, Ctrl-C handling, progress hook and the log CSV."""

from __future__ import annotations

import csv
import os
import signal
import threading
import time
from dataclasses import dataclass, field

import numpy as np
import pytest

from treadopt.errors import InputError
from treadopt.optimize import (
    MPGA,
    MPGAConfig,
    ProcessBackend,
    benchmark_problem,
    minimize,
    resume,
)
from treadopt.optimize.benchmarks_fn import VectorProblem, hartmann3
from treadopt.optimize.checkpoint import read_checkpoint, write_checkpoint

CONFIG = MPGAConfig(max_generations=60)
SEED = 8


def same(a, b):
    np.testing.assert_array_equal(a.history.pop_best, b.history.pop_best)
    np.testing.assert_array_equal(a.history.pop_mean, b.history.pop_mean)
    np.testing.assert_array_equal(a.history.evaluations, b.history.evaluations)
    np.testing.assert_array_equal(a.history.cache_hits, b.history.cache_hits)
    np.testing.assert_array_equal(a.best_x, b.best_x)
    np.testing.assert_array_equal(a.elite_f, b.elite_f)
    assert (a.best_f, a.best_generation, a.generations, a.n_evaluations, a.cache_hits,
            a.stop_reason) == (b.best_f, b.best_generation, b.generations, b.n_evaluations,
                               b.cache_hits, b.stop_reason)


@pytest.fixture(scope="module")
def reference():
    return minimize(benchmark_problem("hartmann3"), CONFIG, seed=SEED)


def stop_at(k):
    def progress(p):
        if p.generation == k:
            raise KeyboardInterrupt
    return progress


@dataclass
class InterruptAfter:
    """Hartmann-3 that raises KeyboardInterrupt on its ``n``-th batch (mid-generation)."""

    n: int
    calls: list = field(default_factory=list)
    names: tuple = ("x1", "x2", "x3")
    lower: np.ndarray = field(default_factory=lambda: np.zeros(3))
    upper: np.ndarray = field(default_factory=lambda: np.ones(3))

    def evaluate_batch(self, X):
        self.calls.append(len(X))
        if len(self.calls) == self.n:
            raise KeyboardInterrupt
        return benchmark_problem("hartmann3").evaluate_batch(X)


def test_resume_after_interrupt_gives_same_result(reference, tmp_path):
    ckpt = tmp_path / "run.ckpt"
    part = minimize(benchmark_problem("hartmann3"), CONFIG, seed=SEED, checkpoint=ckpt,
                    progress=stop_at(12))
    assert part.stop_reason == "interrupted" and part.generations == 12
    assert read_checkpoint(ckpt).generation == 12
    final = resume(ckpt, benchmark_problem("hartmann3"))
    same(reference, final)
    assert read_checkpoint(ckpt).stop_reason == reference.stop_reason
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]  # atomic writes


def test_resume_keeps_the_tolerance_reference(tmp_path):
    # The stop count's reference (the best at the last gain > tolerance) is checkpointed
    # state: the checkpoint holds the reference and count that the rule of docs/mpga.md
    # section 3 gives when replayed on the uninterrupted run's history, and the resumed
    # run stops where the uninterrupted one does.
    tol = 1e-4
    cfg = MPGAConfig(max_generations=60, tolerance=tol)
    whole = minimize(benchmark_problem("hartmann3"), cfg, seed=SEED)
    assert whole.stop_reason == "converged" and whole.generations < 60
    k = whole.generations - 5
    reference, count = np.inf, 0
    for best in whole.history.overall_best[:k]:
        reference, count = (best, 0) if best < reference - tol else (reference, count + 1)
    ckpt = tmp_path / "tol.ckpt"
    part = minimize(benchmark_problem("hartmann3"), cfg, seed=SEED, checkpoint=ckpt,
                    progress=stop_at(k))
    assert part.stop_reason == "interrupted"
    state = read_checkpoint(ckpt)
    assert (state.generation, state.reference_f, state.stagnation) == (k, reference, count)
    same(whole, resume(ckpt, benchmark_problem("hartmann3")))


def test_resume_of_a_checkpoint_without_the_tolerance_reference(tmp_path):
    # A checkpoint written before the stop tolerance existed has no reference_f; its
    # rule counted any strict gain, so the reference is its best, and the run resumes
    # as the uninterrupted one (a reference of +inf would restart the MG count).
    cfg = MPGAConfig(max_generations=200, mg=3)
    whole = minimize(benchmark_problem("hartmann3"), cfg, seed=SEED)
    assert whole.stop_reason == "converged"
    ckpt = tmp_path / "old.ckpt"
    minimize(benchmark_problem("hartmann3"), cfg, seed=SEED, checkpoint=ckpt,
             progress=stop_at(whole.generations - 2))
    state = read_checkpoint(ckpt)
    assert state.stagnation > 0
    del state.reference_f
    write_checkpoint(ckpt, state)
    same(whole, resume(ckpt, benchmark_problem("hartmann3")))


def test_interrupt_mid_generation_keeps_last_complete(reference, tmp_path):
    ckpt = tmp_path / "mid.ckpt"
    problem = InterruptAfter(n=9)  # batch 1 = initial population, batch 9 = generation 8
    run = MPGA(problem, CONFIG, seed=SEED, checkpoint=ckpt)
    part = run.run()
    assert part.stop_reason == "interrupted" and part.generations == 7
    # the same object continues in memory (RNG and cache rolled back) ...
    same(reference, run.run())
    # ... and so does the checkpoint of generation 7
    same(reference, resume(ckpt, benchmark_problem("hartmann3")))


def test_resume_rejects_other_problem(tmp_path):
    ckpt = tmp_path / "c.ckpt"
    minimize(benchmark_problem("hartmann3"), MPGAConfig(max_generations=2), seed=0,
             checkpoint=ckpt)
    other = VectorProblem(hartmann3, np.zeros(3), np.full(3, 2.0), ("x1", "x2", "x3"))
    with pytest.raises(InputError, match="problem"):
        resume(ckpt, other)
    bad = tmp_path / "not.ckpt"
    bad.write_bytes(b"hello")
    with pytest.raises(InputError, match="checkpoint"):
        read_checkpoint(bad)
    write_checkpoint(bad, {"x": 1})
    with pytest.raises(InputError, match="checkpoint"):
        resume(bad, benchmark_problem("hartmann3"))


def test_progress_and_log_csv(tmp_path):
    seen = []
    log = tmp_path / "log.csv"
    res = minimize(benchmark_problem("hartmann3"), MPGAConfig(max_generations=10), seed=3,
                   log_csv=log, progress=seen.append)
    assert [p.generation for p in seen] == list(range(0, 11))
    assert seen[-1].evaluations == res.n_evaluations and seen[-1].best_f == res.best_f
    assert all(p.eta >= 0 and p.feasible_share == 1.0 for p in seen)  # no constraints
    with open(log, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == res.generations
    assert [int(r["generation"]) for r in rows] == list(range(1, 11))
    got = np.array([[float(r[f"best_{i}"]) for i in range(5)] for r in rows])
    np.testing.assert_array_equal(got, res.history.pop_best)  # repr round-trips exactly
    assert [int(r["evaluations"]) for r in rows] == res.history.evaluations.tolist()
    wall = [float(r["wall_time_s"]) for r in rows]
    assert wall == sorted(wall)


@dataclass(frozen=True)
class SlowHartmann:
    """Hartmann-3 taking ``delay`` seconds per batch (module level: picklable)."""

    delay: float
    names: tuple = ("x1", "x2", "x3")
    lower: np.ndarray = field(default_factory=lambda: np.zeros(3))
    upper: np.ndarray = field(default_factory=lambda: np.ones(3))

    def evaluate_batch(self, X):
        time.sleep(self.delay)
        return benchmark_problem("hartmann3").evaluate_batch(X)


@pytest.fixture
def sigint_raises():
    # A process started in the background by a non-interactive shell inherits SIGINT
    # ignored (POSIX), and Python then keeps it ignored: give the test the interactive
    # disposition, Ctrl-C raising KeyboardInterrupt, whatever started pytest.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_with_process_backend(reference, tmp_path, sigint_raises):
    # a real SIGINT to this process while it waits for the workers (which ignore it)
    ckpt = tmp_path / "sig.ckpt"
    timer = threading.Timer(0.1, os.kill, (os.getpid(), signal.SIGINT))

    def arm(progress):  # SIGINT 0.1 s after generation 2, during a later generation
        if progress.generation == 2:
            timer.start()

    with ProcessBackend(max_workers=2, chunk_size=45) as backend:
        try:
            part = minimize(SlowHartmann(0.05), CONFIG, seed=SEED, backend=backend,
                            checkpoint=ckpt, progress=arm)
        finally:
            timer.cancel()
    assert part.stop_reason == "interrupted"
    assert 2 <= part.generations < reference.generations
    assert read_checkpoint(ckpt).generation == part.generations
    same(reference, resume(ckpt, benchmark_problem("hartmann3")))


class _Exploit:
    """Pickles to a call of os.getcwd (stand-in for any function a crafted file names)."""

    def __reduce__(self):
        import os

        return (os.getcwd, ())


def test_crafted_checkpoint_cannot_call_functions(tmp_path):
    # Python pickle docs, "Restricting globals": a pickle can name any callable;
    # the checkpoint reader must refuse globals outside numpy/builtins/treadopt classes.
    import pickle

    from treadopt.optimize import nsga2
    from treadopt.optimize.checkpoint import _MAGIC

    evil = tmp_path / "evil.ckpt"
    evil.write_bytes(_MAGIC + pickle.dumps({"version": 1, "state": _Exploit()}))
    with pytest.raises(InputError, match="posix.getcwd is not allowed|os.getcwd is not allowed"):
        read_checkpoint(evil)
    with pytest.raises(InputError, match="not allowed"):
        nsga2._load_state(nsga2._MAGIC + pickle.dumps({"state": _Exploit()}), "evil")
    # a treadopt function is refused too (only classes are reconstructed)
    evil.write_bytes(_MAGIC + pickle.dumps({"version": 1, "state": read_checkpoint}))
    with pytest.raises(InputError, match="read_checkpoint is not allowed"):
        read_checkpoint(evil)
