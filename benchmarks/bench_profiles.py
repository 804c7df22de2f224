"""Speed of profile evaluation, construction and file reading (treadopt.profiles).

Target: contact-geometry tables evaluate z, z' and curvature on ~1e5-1e6
lateral points per wheel/rail pair, so a profile query should run at >= 1e7
points/s (vectorised numpy over segments), and building or reading a
profile should take well under 0.1 s.  Prints points/s of height, slope and
curvature for an exact profile (S1002: 8 analytic segments) and a sampled
one (60E1 resampled at 0.1 mm, one PCHIP piece with ~750 knots), the time
to build every built-in, to read the Manchester benchmark .prw, and the
rotate (cant) time.

Run: python benchmarks/bench_profiles.py
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from treadopt.profiles import library
from treadopt.profiles.io import read_profile
from treadopt.profiles.lm import conical_tread

REF = Path(__file__).resolve().parents[1] / ".." / "shared" / "reference" / "profiles"


def _best(fn, repeat: int = 5) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    n = 1_000_000
    for label, prof in (
        ("S1002 exact", library.get("S1002")),
        ("60E1 resampled 0.1 mm", library.get("60E1").resample(1e-4)),
    ):
        s = np.random.default_rng(0).uniform(prof.s_min, prof.s_max, n)
        for what in ("height", "slope", "curvature"):
            fn = getattr(prof, what)
            t = _best(lambda fn=fn, s=s: fn(s))
            print(f"{label:24s} {what:10s} {n / t / 1e6:8.1f} Mpoints/s")
        t = _best(lambda p=prof: p.height(0.001), repeat=2000)
        print(f"{label:24s} scalar     {t * 1e6:8.1f} us/call")
    t = _best(lambda: [library._BUILDERS[k]() for k in library.names()])
    print(f"build all {len(library.names())} built-ins      {t * 1e3:8.2f} ms")
    t = _best(lambda: conical_tread(0.107))
    print(f"conical_tread(0.107)         {t * 1e3:8.2f} ms")
    t = _best(lambda: library.get("60E1").rotate(math.atan(1 / 40)))
    print(f"60E1 rotate 1:40             {t * 1e3:8.2f} ms")
    prw = REF / "MBench_S1002_v3.prw"
    if prw.is_file():
        t = _best(lambda: read_profile(prw))
        print(f"read MBench_S1002_v3.prw     {t * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
