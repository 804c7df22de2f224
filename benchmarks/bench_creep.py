"""Per-call time of the contact-mechanics kernels called from a numba loop.

Targets (issue 3): SHE and Polach <= 0.2 us per call, FASTSIM (10 x 20 grid)
<= 20 us per call.  Run: ``python benchmarks/bench_creep.py``.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from treadopt.contact.creep import (
    fastsim_kernel,
    linear_kernel,
    polach2005_kernel,
    polach_kernel,
    she_kernel,
)
from treadopt.contact.hertz import hertz_constants_kernel, hertz_force_kernel, hertz_kernel

E, NU = 2.06e11, 0.3
G = E / (2.0 * (1.0 + NU))
MU = 0.3


@njit(cache=True)
def _loop_linear(xi, n, a, b):
    acc = 0.0
    for i in range(xi.shape[0]):
        fx, fy, mz = linear_kernel(xi[i, 0], xi[i, 1], xi[i, 2], n[i], a[i], b[i], MU, G, NU)
        acc += fx + fy + mz
    return acc


@njit(cache=True)
def _loop_she(xi, n, a, b):
    acc = 0.0
    for i in range(xi.shape[0]):
        fx, fy, mz = she_kernel(xi[i, 0], xi[i, 1], xi[i, 2], n[i], a[i], b[i], MU, G, NU)
        acc += fx + fy + mz
    return acc


@njit(cache=True)
def _loop_polach(xi, n, a, b):
    acc = 0.0
    for i in range(xi.shape[0]):
        fx, fy, mz = polach_kernel(
            xi[i, 0], xi[i, 1], xi[i, 2], n[i], a[i], b[i], MU, G, NU, 1.0, 1.0
        )
        acc += fx + fy + mz
    return acc


@njit(cache=True)
def _loop_polach2005(xi, n, a, b):
    acc = 0.0
    for i in range(xi.shape[0]):
        fx, fy, mz = polach2005_kernel(
            xi[i, 0], xi[i, 1], xi[i, 2], n[i], a[i], b[i], 0.55, 0.4, 0.6, 1.0, 0.4, 25.0, G, NU
        )
        acc += fx + fy + mz
    return acc


@njit(cache=True)
def _loop_fastsim(xi, n, a, b):
    acc = 0.0
    for i in range(xi.shape[0]):
        fx, fy, mz = fastsim_kernel(
            xi[i, 0], xi[i, 1], xi[i, 2], n[i], a[i], b[i], MU, G, NU, 10, 20
        )
        acc += fx + fy + mz
    return acc


@njit(cache=True)
def _loop_hertz_force(delta, A, B):
    acc = 0.0
    for i in range(delta.shape[0]):
        n, a, b = hertz_force_kernel(delta[i], A[i], B[i], E, NU)
        acc += n + a + b
    return acc


@njit(cache=True)
def _loop_hertz_constants(A, B):
    acc = 0.0
    for i in range(A.shape[0]):
        g, ca, cb = hertz_constants_kernel(A[i], B[i], E, NU)
        acc += g + ca + cb
    return acc


def _time(fn, *args, repeat: int = 5) -> float:
    fn(*args)  # compile / load cache
    n = args[0].shape[0]
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6  # us per call


def main() -> None:
    rng = np.random.default_rng(20261213)
    n = 200_000
    xi = np.column_stack([rng.normal(0, 2e-3, n), rng.normal(0, 2e-3, n), rng.normal(0, 0.5, n)])
    normal = rng.uniform(20e3, 120e3, n)
    A = rng.uniform(1.0, 1.4, n)
    B = rng.uniform(0.5, 20.0, n)
    a = np.empty(n)
    b = np.empty(n)
    for i in range(n):
        a[i], b[i], _, _ = hertz_kernel(normal[i], A[i], B[i], E, NU)
    delta = rng.uniform(1e-5, 1e-4, n)
    rows = [
        ("linear_kernel", _time(_loop_linear, xi, normal, a, b), None),
        ("she_kernel", _time(_loop_she, xi, normal, a, b), 0.2),
        ("polach_kernel", _time(_loop_polach, xi, normal, a, b), 0.2),
        ("polach2005_kernel", _time(_loop_polach2005, xi, normal, a, b), 0.2),
        ("fastsim_kernel 10x20", _time(_loop_fastsim, xi[:20_000], normal, a, b), 20.0),
        ("hertz_force_kernel", _time(_loop_hertz_force, delta, A, B), None),
        ("hertz_constants_kernel", _time(_loop_hertz_constants, A, B), None),
    ]
    print(f"{'kernel':<26}{'us/call':>10}{'target':>10}")
    for name, us, target in rows:
        tgt = f"{target:.1f}" if target is not None else "-"
        flag = "" if target is None or us <= target else "  (over target)"
        print(f"{name:<26}{us:>10.3f}{tgt:>10}{flag}")


if __name__ == "__main__":
    main()
