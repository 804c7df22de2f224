"""Speed of the paper's parametric tread construction (treadopt.profiles.parametric).

An optimiser builds one profile per individual and generation, so the
construction must be negligible next to a dynamics run (target: < 1 ms per
profile). Prints constructions and full profiles per second for the case-1
and case-2 design vectors at the middle of the paper's Tables 4 and 5, and
the feasible share of random vectors drawn from those tables.

Run: python benchmarks/bench_parametric.py
"""

from __future__ import annotations

import time

import numpy as np

from treadopt.errors import InfeasibleProfileError
from treadopt.profiles import parametric as pm
from treadopt.profiles.lm import lm_construction

MM = 1e-3


def _rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return n / (time.perf_counter() - t0)


def main(n: int = 5000) -> None:
    tread = pm.ParametricTread.from_lm()
    lm = lm_construction()

    def on(centre, radius, s):  # lower-branch height of an LM arc
        return centre[1] - (radius**2 - (s - centre[0]) ** 2) ** 0.5

    z1_cd, z2_cd = (-5 * MM, on(lm.O3, lm.R3, -5 * MM)), (8 * MM, on(lm.O3, lm.R3, 8 * MM))
    z1_bc = (-12 * MM, on(lm.O2, lm.R2, -12 * MM))
    c1 = (0.1, 0.5, -25.5 * MM, z1_cd, z2_cd)
    c2 = (0.5, lm.C[0], lm.C[1], z1_bc, z2_cd)
    rows = [
        ("case1_construction", lambda: pm.case1_construction(*c1, base=tread)),
        ("case1_profile", lambda: pm.case1_profile(*c1, base=tread)),
        ("case2_construction", lambda: pm.case2_construction(*c2, base=tread)),
        ("case2_profile", lambda: pm.case2_profile(*c2, base=tread)),
        ("case1_profile + sample(0.1 mm)", lambda: pm.case1_profile(*c1, base=tread).sample()),
        ("case1_profile, base=None (LM rebuilt)", lambda: pm.case1_profile(*c1)),
    ]
    for name, fn in rows:
        rate = _rate(fn, n)
        print(f"{name:40s} {rate:10.0f} /s   {1e6 / rate:8.1f} us each")

    rng = np.random.default_rng(0)
    ok1 = ok2 = 0
    m = 2000
    for _ in range(m):
        R2, R3 = rng.uniform(*pm.R2_RANGE), rng.uniform(*pm.R3_RANGE)
        try:
            pm.case1_construction(R2, R3, rng.uniform(-25.9, -25.1) * MM, z1_cd, z2_cd, base=tread)
            ok1 += 1
        except InfeasibleProfileError:
            pass
        try:
            pm.case2_construction(
                R3,
                rng.uniform(-10.5, -8) * MM,
                rng.uniform(0.757, 1) * MM,
                z1_bc,
                z2_cd,
                base=tread,
            )
            ok2 += 1
        except InfeasibleProfileError:
            pass
    print(f"feasible share, Table 4 (LM's Z1, Z2 on CD): {ok1 / m:.3f}")
    print(f"feasible share, Table 5 (LM's Z1 on BC, Z2 on CD): {ok2 / m:.3f}")


if __name__ == "__main__":
    main()
