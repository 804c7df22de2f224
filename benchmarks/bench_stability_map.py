"""Hunting stability map of the wagon: speed grid x conical treads (+ LM) (prints figures).

Runs the paper's hunting test (``treadopt.assess.hunting.VehicleHuntingRun``:
excited straight track, then ideal track, wheelset lateral displacements
judged by ``LimitCycleDetector``) at every speed of a grid for the study's
conical treads (0.032-0.16, paper section 3) and LM, all on CN60.  It prints
one row per tread: ``.`` stable, ``U`` unstable (limit cycle, growth or a
stopped run), the lowest unstable speed of the grid and the onset of
persistent instability (the lowest grid speed above which every speed is
unstable).  Unlike the bisection of ``find_critical_speed`` the map shows
whether the stability boundary is monotone in speed.

    python benchmarks/bench_stability_map.py [--step-kmh 5] [--excited 800]
        [--set sideframe_pendulum_length=0.25 ...]

``--set`` overrides wagon parameters (``WagonParameters`` fields, SI units),
for parameter-sensitivity maps.  About 4 minutes on 2 cores at the defaults.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from treadopt.assess.conicity_study import cone_slope_for_conicity
from treadopt.assess.hunting import LimitCycleDetector, VehicleHuntingRun
from treadopt.profiles import library
from treadopt.vehicle.parameters import WagonParameters


def _wheel(tread: str):
    if tread == "LM":
        return library.get("LM")
    return library.conical_tread(cone_slope_for_conicity(float(tread)))


def _trial(job):
    tread, speed_kmh, overrides, excited, ideal = job
    run = VehicleHuntingRun(_wheel(tread), library.get("CN60"), WagonParameters(**overrides),
                            excited, ideal)  # fmt: skip
    verdict = LimitCycleDetector().classify_run(run(speed_kmh / 3.6))
    return tread, speed_kmh, verdict.unstable, verdict.verdict, verdict.frequency


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step-kmh", type=float, default=5.0)
    ap.add_argument("--speed-min-kmh", type=float, default=50.0)
    ap.add_argument("--speed-max-kmh", type=float, default=180.0)
    ap.add_argument("--excited", type=float, default=800.0, help="excited length, m")
    ap.add_argument("--ideal", type=float, default=300.0, help="ideal length, m")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE")
    args = ap.parse_args()
    overrides = {k: float(v) for k, v in (s.split("=", 1) for s in args.set)}
    WagonParameters(**overrides)  # validate before starting the pool
    treads = [f"{c:.4f}" for c in np.linspace(0.032, 0.16, 13)] + ["LM"]
    speeds = np.arange(args.speed_min_kmh, args.speed_max_kmh + 1e-9, args.step_kmh)
    jobs = [(t, float(v), overrides, args.excited, args.ideal) for t in treads for v in speeds]
    t0 = time.perf_counter()
    rows: dict[str, list] = {t: [] for t in treads}
    with ProcessPoolExecutor(args.workers) as pool:
        for tread, v, unstable, verdict, freq in pool.map(_trial, jobs, chunksize=4):
            rows[tread].append((v, unstable, verdict, freq))
    print(f"wagon overrides: {overrides or 'none'}; speeds {speeds[0]:g}-{speeds[-1]:g} km/h "
          f"step {args.step_kmh:g}; excited {args.excited:g} m + ideal {args.ideal:g} m")  # fmt: skip
    print(f"{'tread':>7s} {'first U':>8s} {'onset':>6s}  map (low -> high speed)")
    for tread, r in rows.items():
        flags = np.array([u for _, u, _, _ in r])
        first = next((v for v, u, _, _ in r if u), None)
        stable_idx = np.flatnonzero(~flags)
        onset = (speeds[stable_idx[-1] + 1] if stable_idx.size and stable_idx[-1] + 1 < speeds.size
                 else (speeds[0] if not stable_idx.size else None))  # fmt: skip
        fr = [f for _, u, vd, f in r if u and vd != "failed" and f > 0]
        mark = "".join("U" if u else "." for u in flags)
        print(f"{tread:>7s} {first if first is not None else '-':>8} "
              f"{onset if onset is not None else '-':>6}  {mark}"
              f"   limit-cycle freq {np.median(fr) if fr else 0:.1f} Hz")  # fmt: skip
    print(f"wall time {time.perf_counter() - t0:.0f} s for {len(jobs)} runs")


if __name__ == "__main__":
    main()
