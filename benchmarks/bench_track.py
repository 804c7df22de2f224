"""Speed of track irregularity synthesis and line sampling (treadopt.track).

Target: a 10 km sample at 0.25 m with 2000 harmonics per channel (4
channels, 40 001 points: 3.2e8 harmonic terms) in well under 5 s, so a
dynamics run never waits for its excitation. Prints the time and harmonic
terms per second of the numba phasor kernel, the IFFT method, a direct numpy
cos-sum for comparison (on 1 km), and the line sampling rate.

Run: python benchmarks/bench_track.py
"""

from __future__ import annotations

import time

import numpy as np

from treadopt.track import presets
from treadopt.track.irregularity import synthesize


def _best(fn, repeat: int = 3) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    synthesize("fra5", 100.0, seed=0)  # numba compile / cache load
    length, dx, nh = 10_000.0, 0.25, 2000
    n = int(length / dx) + 1
    t = _best(lambda: synthesize("fra5", length, seed=1, dx=dx, n_harmonics=nh))
    print(
        f"harmonics  10 km, dx 0.25 m, 2000 harm x 4 ch: {t:7.3f} s "
        f"({4 * n * nh / t / 1e6:7.0f} M terms/s)"
    )
    t = _best(lambda: synthesize("fra5", length, seed=1, dx=dx, method="ifft"))
    print(f"ifft       10 km, dx 0.25 m, 4 ch:             {t:7.3f} s")

    rng = np.random.default_rng(0)
    x = np.arange(4001) * dx  # 1 km
    om, ph, amp = rng.uniform(0.1, 6.3, nh), rng.uniform(0, 2 * np.pi, nh), rng.random(nh)

    def direct() -> None:
        for i in range(0, x.size, 500):
            xs = x[i : i + 500]
            (amp * np.cos(np.outer(xs, om) + ph)).sum(axis=1)

    t = _best(direct)
    print(
        f"numpy cos-sum reference, 1 km, 1 channel:      {t:7.3f} s "
        f"({x.size * nh / t / 1e6:7.0f} M terms/s)"
    )

    line = presets.paper_r800()
    xs = np.linspace(0.0, line.length, 1_000_001)
    t = _best(lambda: (line.curvature(xs), line.cant_angle(xs), line.heading(xs)))
    print(f"Line curvature+cant+heading, 1e6 points:       {t:7.3f} s")


if __name__ == "__main__":
    main()
