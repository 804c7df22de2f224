"""Synthetic run folders for the report tests, written with the real writers of the other layers."""

from __future__ import annotations

import json

import numpy as np

from treadopt.contact import build_contact_table
from treadopt.profiles import library
from treadopt.profiles.io import write_csv
from treadopt.vehicle.result import SimulationResult

FS = 200.0  # Hz, paper Table 1 sampling frequency
SPEED = 25.0  # m/s = 90 km/h, paper Table 1
N_WS = 4

# Synthetic signal amplitudes (computed expectations are derived from them in the tests).
ACC_AMPLITUDE = (2.0, 1.5, 1.0, 0.5)  # m/s^2 per wheelset, 2 Hz sine
SIDEFRAME_AMPLITUDE = 3.0  # m/s^2, 3 Hz cosine (inside the 0.5-10 Hz band)
P0 = 50.0e3  # N static wheel load
Q_OUTER = 15.0e3  # N lateral force on the outer (right) wheel of wheelset 1
Q_INNER = -5.0e3  # N on the inner wheel
CREEP_K = 1.0e6  # N per unit creepage (forces oppose creepage)
XI = 2.0e-3  # creepage amplitude


def synthetic_result(scale: float = 1.0, duration: float = 8.0, status: str = "ok"):
    """A SimulationResult with analytic channels; ``scale`` multiplies all amplitudes."""
    t = np.arange(int(duration * FS)) / FS
    n = t.size
    x = SPEED * t
    ws_acc = np.column_stack([scale * a * np.sin(2 * np.pi * 2.0 * t) for a in ACC_AMPLITUDE])
    # cosine over whole periods: smooth under the even end-extension of the band-pass
    sf = scale * SIDEFRAME_AMPLITUDE * np.cos(2 * np.pi * 3.0 * t)
    sideframe = np.repeat(sf[:, None, None], 2, axis=1).repeat(2, axis=2)
    carbody = np.column_stack([0.3 * scale * np.sin(2 * np.pi * 1.5 * t)] * 2)
    q = np.zeros((n, N_WS, 2))
    q[:, 0, 1] = scale * Q_OUTER
    q[:, 0, 0] = scale * Q_INNER
    p = np.full((n, N_WS, 2), P0)
    p[:, 0, 0] = P0 * (1 - 0.2 * scale)  # inner wheel unloaded by 20 % x scale
    xi = np.full((n, N_WS, 2), XI * scale)
    fx = -CREEP_K * xi
    channels = {
        "wheelset_lateral_acceleration": ws_acc,
        "sideframe_lateral_acceleration": sideframe,
        "carbody_lateral_acceleration": carbody,
        "carbody_vertical_acceleration": carbody,
        "wheel_lateral_force": q,
        "wheel_vertical_force": p,
        "creepage_x": xi,
        "creepage_y": np.zeros_like(xi),
        "creep_force_x": fx,
        "creep_force_y": np.zeros_like(xi),
    }
    units = {k: "" for k in channels}
    return SimulationResult(time=t, distance=x, status=status, message="", speed=SPEED,
                            sample_rate=FS, channels=channels, units=units,
                            static_wheel_load=np.full((N_WS, 2), P0))


def write_run(run_dir, with_ga: bool = True, with_sims: bool = True):
    """Write a two-profile run folder (LM and a scaled 'Des1') with the real writers."""
    rail = library.get("CN60")
    lm = library.get("LM")
    profiles = []
    (run_dir / "profiles").mkdir(parents=True, exist_ok=True)
    for name, scale in (("LM", 1.0), ("Des1", 0.8)):
        write_csv(lm, run_dir / "profiles" / f"{name}.csv")
        build_contact_table(lm, lm, rail, rail).save(run_dir / "tables" / f"{name}.npz")
        if with_sims:
            synthetic_result(scale).save_npz(run_dir / "sim" / f"{name}_straight.npz")
            synthetic_result(scale).save_npz(run_dir / "sim" / f"{name}_curve.npz")
        entry = {"name": name, "objective": {"f": 0.5 * scale, "f1": 1.0, "f2": 1.2, "f3": 0.3,
                                             "f4": 0.2, "f5": 1.0e4, "status": "ok"},
                 "critical_speed_kmh": 135.0 / scale}
        if name == "Des1":
            entry.update(case="case1", design_names=["R2", "R3", "x_O1"],
                         design_mm=[100.0, 500.0, -25.5],
                         points_mm={"A": [-25.0, 10.0], "Z1": [-5.0, 0.5]})
        profiles.append(entry)
    if with_ga:
        rows = ["generation,best_0,mean_0,overall_best,evaluations,cache_hits,feasible_share,"
                "wall_time_s"]
        best = [0.9, 0.7, 0.7, 0.45, 0.45, 0.45]
        for g, b in enumerate(best, start=1):
            rows.append(f"{g},{b},{b + 0.1},{b},{20 * g},0,1.0,{g * 1.0}")
        (run_dir / "ga" / "case1").mkdir(parents=True)
        (run_dir / "ga" / "case1" / "generations.csv").write_text("\n".join(rows) + "\n")
    summary = {"format": "treadopt.run/1", "rail": "CN60", "speed_kmh": 90.0, "seed": 1,
               "reference": "LM", "curve_section_m": [50.0, 150.0], "profiles": profiles}
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    return run_dir
