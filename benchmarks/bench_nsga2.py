"""NSGA-II (``--method nsga2``) overhead per generation and front quality.

With the real objective (two vehicle-dynamics runs per feasible design) the
optimiser's own work per generation (pymoo mating and survival, the
hypervolume of the front, the memo cache and the pickled checkpoint) must be
negligible: target < 50 ms per generation at the default pop_size 40 with
5 objectives, against 40 simulations pairs.  Also prints, over several
seeds, the IGD and hypervolume reached on ZDT1 (3 variables) and Deb's
CONSTR at the defaults (pop 40) with 40 generations, next to the ideal
values (computed: 40 points evenly spaced in arc length on the true front).

Run: python benchmarks/bench_nsga2.py [--seeds 10] [--workers 2]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from treadopt.optimize import ProcessBackend
from treadopt.optimize.nsga2 import (
    MultiObjectiveVectorProblem,
    ObjectiveSpec,
    constr,
    constr_constraints,
    constr_front,
    igd,
    run_nsga2,
    zdt1,
    zdt1_front,
)


def five_objectives(X: np.ndarray) -> np.ndarray:
    """Cheap 5-output stand-in shaped like the paper's f1..f5 in SI (for timing only)."""
    x1, x2, x3 = X[:, 0], X[:, 1], X[:, 2]
    return np.column_stack([
        1.0 + 2.0 * x1 + x2**2, 2.0 + (1.0 - x1) + x3**2, 0.2 + 0.4 * (1.0 - x1) ** 2,
        0.1 + 0.3 * x1**2 + (1.0 - x2), 20e3 + 10e3 * (1.0 - x1) + 5e3 * (1.0 - x3),
    ])


@dataclass
class Timed:
    """Wraps a problem and sums the time spent in ``evaluate_batch``."""

    inner: MultiObjectiveVectorProblem
    seconds: list = field(default_factory=lambda: [0.0])

    def __post_init__(self) -> None:
        self.names, self.lower, self.upper = self.inner.names, self.inner.lower, self.inner.upper

    def evaluate_batch(self, X):
        t0 = time.perf_counter()
        out = self.inner.evaluate_batch(X)
        self.seconds[0] += time.perf_counter() - t0
        return out


def overhead(n_gen: int = 60) -> None:
    problem = Timed(MultiObjectiveVectorProblem(
        five_objectives, np.zeros(3), np.ones(3), ("a", "b", "c"),
        ("f1", "f2", "f3", "f4", "f5")))
    run_nsga2(problem, pop_size=40, n_gen=3, seed=0)  # warm-up: imports, numba caches
    with tempfile.TemporaryDirectory() as tmp:
        for label, kwargs in (("no checkpoint", {}),
                              ("checkpoint", {"checkpoint": Path(tmp) / "n.ckpt"})):
            problem.seconds[0] = 0.0
            t0 = time.perf_counter()
            res = run_nsga2(problem, pop_size=40, n_gen=n_gen, seed=0, **kwargs)
            total = time.perf_counter() - t0
            per_gen = (total - problem.seconds[0]) / res.generations
            size = (Path(tmp) / "n.ckpt").stat().st_size if kwargs else 0
            print(f"  overhead per generation, 5 objectives, pop 40 ({label:13s}): "
                  f"{1e3 * per_gen:7.2f} ms  (front {len(res)}, HV {res.history.hypervolume[-1]:.4f}"
                  + (f", checkpoint {size / 1e3:.0f} kB)" if size else ")"))


def _ideal_igd(front_fn, scale: np.ndarray) -> float:
    fine = front_fn(20001) / scale
    arc = np.r_[0.0, np.cumsum(np.sqrt((np.diff(fine, axis=0) ** 2).sum(axis=1)))]
    idx = np.minimum(np.searchsorted(arc, np.linspace(0.0, arc[-1], 40)), fine.shape[0] - 1)
    return igd(fine[idx], front_fn() / scale)


def quality(seeds: int) -> None:
    cases = {
        "ZDT1 (3 var)": (
            MultiObjectiveVectorProblem(zdt1, np.zeros(3), np.ones(3), ("x1", "x2", "x3"),
                                        ("f1", "f2")),
            ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.5, 0.5)), zdt1_front,
            np.array([1.0, 1.0])),
        "CONSTR": (
            MultiObjectiveVectorProblem(constr, np.array([0.1, 0.0]), np.array([1.0, 5.0]),
                                        ("x1", "x2"), ("f1", "f2"), constr_constraints),
            ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.5, 0.5), hv_reference=(1.1, 10.0)),
            constr_front, np.array([1.0 - 7.0 / 18.0, 8.0])),
    }
    for name, (problem, spec, front_fn, scale) in cases.items():
        igds, hvs, secs = [], [], []
        for seed in range(seeds):
            t0 = time.perf_counter()
            res = run_nsga2(problem, pop_size=40, n_gen=40, seed=seed, objectives=spec)
            secs.append(time.perf_counter() - t0)
            igds.append(igd(res.F / scale, front_fn() / scale))
            hvs.append(res.history.hypervolume[-1])
        print(f"  {name:13s} IGD (scaled) median {np.median(igds):.4f} max {np.max(igds):.4f}"
              f" (ideal 40 points {_ideal_igd(front_fn, scale):.4f}); HV median "
              f"{np.median(hvs):.4f}; {np.median(secs):.2f} s per 1600-evaluation run")


def backend_dispatch(workers: int) -> None:
    problem = MultiObjectiveVectorProblem(constr, np.array([0.1, 0.0]), np.array([1.0, 5.0]),
                                          ("x1", "x2"), ("f1", "f2"), constr_constraints)
    spec = ObjectiveSpec(("f1", "f2"), (1.0, 1.0), (0.5, 0.5), hv_reference=(1.1, 10.0))
    t0 = time.perf_counter()
    ref = run_nsga2(problem, pop_size=40, n_gen=20, seed=1, objectives=spec)
    serial = time.perf_counter() - t0
    with ProcessBackend(max_workers=workers) as backend:
        t0 = time.perf_counter()
        res = run_nsga2(problem, pop_size=40, n_gen=20, seed=1, objectives=spec,
                        backend=backend)
        parallel = time.perf_counter() - t0
    same = np.array_equal(ref.X, res.X) and np.array_equal(ref.F, res.F)
    print(f"  20 generations serial {serial:.2f} s, {workers} processes {parallel:.2f} s "
          f"(incl. pool start; dispatch cost {1e3 * (parallel - serial) / 20:.1f} ms/gen); "
          f"identical front: {same}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print("NSGA-II overhead (objective time excluded):")
    overhead()
    print(f"Front quality, pop 40 x 40 generations, seeds 0-{args.seeds - 1}:")
    quality(args.seeds)
    print("Process backend:")
    backend_dispatch(args.workers)


if __name__ == "__main__":
    main()
