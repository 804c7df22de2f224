"""Speed, memory and step convergence of the wagon model (prints figures).

Runs LM/CN60 on the paper's two scenarios (paper-straight 600 m, paper-curve
1300 m, FRA class 5, 90 km/h, 200 Hz) on one core after JIT warm-up, prints
the real-time factor (simulated s / wall s, lead-in included), the peak
memory, the paper's indices (raw maxima and, if ``treadopt.assess`` is
importable, the paper's processed f1..f5), and a step-convergence study of
the raw maxima of Q, P and wheelset lateral acceleration (chaotic over the
full runs; the processed statistics are in bench_vehicle_convergence.py).

    python benchmarks/bench_vehicle.py [--no-convergence] [--wheel LM]

Target: >= 50x real time for the two scenarios together (76 s simulated in
<= 1.5 s wall); aim 100x.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from treadopt.profiles import library
from treadopt.vehicle import run_scenario, wagon_contact


def _maxima(result) -> np.ndarray:
    ch = result.channels
    return np.array([np.abs(ch["wheel_lateral_force"]).max(),
                     ch["wheel_vertical_force"].max(),
                     np.abs(ch["wheelset_lateral_acceleration"]).max()])


def _indices(result) -> dict:
    ch = result.channels
    q, p = ch["wheel_lateral_force"], ch["wheel_vertical_force"]
    p0 = result.static_wheel_load[None]
    acc = ch["wheelset_lateral_acceleration"]
    return {
        "ws acc RMS max [m/s2]": float(np.sqrt((acc**2).mean(axis=0)).max()),
        "Q/P max": float((np.abs(q) / np.maximum(p, 1.0)).max()),
        "dP/P max": float(((p0 - p) / p0).max()),
        "H max [kN]": float(np.abs(q[:, :, 0] - q[:, :, 1]).max() / 1e3),
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--wheel", default="LM")
    parser.add_argument("--rail", default="CN60")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-convergence", action="store_true")
    args = parser.parse_args()

    t0 = time.perf_counter()
    contact = wagon_contact(library.get(args.wheel), library.get(args.rail))
    print(f"contact tables {args.wheel}/{args.rail}: {time.perf_counter() - t0:.2f} s "
          "(first call includes JIT of the geometry)")
    t0 = time.perf_counter()
    run_scenario("paper-straight", contact=contact, distance=10.0)
    print(f"JIT warm-up (or cache load): {time.perf_counter() - t0:.2f} s")

    total_sim = total_wall = 0.0
    results = {}
    for name in ("paper-straight", "paper-curve"):
        r = run_scenario(name, contact=contact, seed=args.seed)
        sim, wall = r.info["simulated_time_s"], r.info["wall_time_s"]
        total_sim += sim
        total_wall += wall
        results[name] = r
        print(f"{name:15s} status {r.status:8s} {sim:6.1f} s simulated in {wall:5.2f} s wall: "
              f"{sim / wall:6.1f}x real time (step {r.info['step_s'] * 1e3:.3f} ms)")
        if r.status != "ok":
            print(f"    {r.message}")
    print(f"both scenarios: {total_sim:.1f} s in {total_wall:.2f} s = "
          f"{total_sim / total_wall:.1f}x real time (target >= 50x, aim 100x)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak resident memory of the process: {peak:.0f} MB")

    for name, r in results.items():
        if r.time.size:
            text = ", ".join(f"{k} {v:.3f}" for k, v in _indices(r).items())
            print(f"{name} raw maxima ({args.wheel}/{args.rail}): {text}")
    try:
        from treadopt.assess.objective import objective_terms

        f = objective_terms(results["paper-straight"], results["paper-curve"])
        print("paper f1..f5 (assess, GB/T 5599 processing): "
              f"f1 {f[0]:.3f} m/s2, f2 {f[1]:.3f}, f3 {f[2]:.3f}, f4 {f[3]:.3f}, "
              f"f5 {f[4] / 1e3:.2f} kN (paper LM: f1 2.96 m/s2, W 1.25)")
    except Exception as exc:  # assess layer optional here
        print(f"paper f1..f5 not available: {type(exc).__name__}: {exc}")

    if args.no_convergence:
        return
    print("step convergence (raw maxima of Q, P, ws lateral acceleration; processed maxima "
          "and RMS: benchmarks/bench_vehicle_convergence.py):")
    h0 = results["paper-straight"].info["step_s"]
    for name in ("paper-straight", "paper-curve"):
        ref = None
        for step in (h0, h0 / 2, h0 / 4):
            r = run_scenario(name, contact=contact, seed=args.seed, step=step)
            m = _maxima(r) if r.time.size else np.full(3, np.nan)
            line = (f"  {name:15s} h {step * 1e3:.4f} ms: {r.status:8s} Q {m[0] / 1e3:7.2f} kN "
                    f"P {m[1] / 1e3:7.2f} kN acc {m[2]:6.2f} m/s2")
            if ref is not None:
                rel = (ref / m - 1.0) * 100
                line += f"   change vs half step: {rel[0]:+.2f} % {rel[1]:+.2f} % {rel[2]:+.2f} %"
            print(line)
            ref = m


if __name__ == "__main__":
    main()
