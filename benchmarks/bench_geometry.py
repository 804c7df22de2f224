"""Benchmark: rigid contact table build and equivalent conicity (issue 2).

Target: building the default contact table (601 lateral positions, -15..15 mm
step 0.05 mm) for one profile pair in <= 0.05 s after JIT warm-up.

Run: ``python benchmarks/bench_geometry.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from treadopt.contact import ContactSolver, WheelsetGeometry, build_contact_table
from treadopt.profiles import library

TARGET_BUILD_S = 0.05


def _timeit(fn, repeat: int) -> np.ndarray:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return np.array(times)


def _report(label: str, t: np.ndarray) -> None:
    print(f"{label:<48s} median {np.median(t) * 1e3:8.2f} ms   min {t.min() * 1e3:8.2f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()

    for wheel_name, rail_name, geo in (
        ("LM", "CN60", WheelsetGeometry()),
        ("S1002", "60E1", WheelsetGeometry(gauge_height=0.014, back_to_back=1.360,
                                           r0_left=0.46, r0_right=0.46)),
    ):
        w, r = library.get(wheel_name), library.get(rail_name)
        t0 = time.perf_counter()
        table = build_contact_table(w, w, r, r, geo)  # includes JIT compile / cache load
        first = time.perf_counter() - t0
        print(f"\n{wheel_name} on {rail_name}: first build (JIT/cache) {first * 1e3:.1f} ms")

        t_build = _timeit(lambda w=w, r=r, geo=geo: build_contact_table(w, w, r, r, geo),
                          args.repeat)
        _report("build_contact_table, 601 points", t_build)
        ok = np.median(t_build) <= TARGET_BUILD_S
        print(f"  target <= {TARGET_BUILD_S * 1e3:.0f} ms: {'met' if ok else 'NOT met'}")

        solver = ContactSolver(w, w, r, r, geo)
        ys = table.y
        _report("ContactSolver.solve_grid only (601 points)",
                _timeit(lambda s=solver, ys=ys: s.solve_grid(ys), args.repeat))
        _report("ContactSolver.solve, one y",
                _timeit(lambda s=solver: s.solve(3e-3), args.repeat))

        amps = np.arange(1, 11) * 1e-3
        _report("equivalent_conicity en15302, 10 amplitudes",
                _timeit(lambda t=table, a=amps: t.equivalent_conicity(a), args.repeat))
        _report("equivalent_conicity harmonic, 10 amplitudes",
                _timeit(lambda t=table, a=amps: t.equivalent_conicity(a, "harmonic"), args.repeat))
        te = table.equivalent_conicity(amps)
        band = table.band_width(3e-3)
        print("  tan(gamma_e) 1..10 mm:", " ".join(f"{v:.4f}" for v in te))
        print(f"  tan(gamma_e) at 3 mm: {te[2]:.4f}   contact band |y|<=3 mm: "
              f"{band[0] * 1e3:.2f} / {band[1] * 1e3:.2f} mm (left/right)")
        n_two = int(table.valid[:, :, 1].any(axis=1).sum())
        print(f"  grid points with two-point contact: {n_two}")


if __name__ == "__main__":
    main()
