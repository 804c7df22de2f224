"""Plots of a vehicle simulation result (forces, Q/P, displacements, accelerations).

Object-oriented matplotlib (no pyplot state); forces in kN and
displacements in mm on the axes only.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from treadopt._atomic import atomic_write_bytes

__all__ = ["plot_wheel_forces", "plot_derailment", "plot_motion", "save_simulation_plots"]

_SIDES = ("left", "right")


def _x(result):
    return np.asarray(result.distance)


def plot_wheel_forces(result) -> Figure:
    """Lateral (Q) and vertical (P) wheel forces of every wheel [kN]."""
    ch = result.channels
    fig = Figure(figsize=(10.0, 7.0), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for name, ax, label in (("wheel_lateral_force", axes[0], "Q [kN]"),
                            ("wheel_vertical_force", axes[1], "P [kN]")):
        data = ch[name] / 1e3
        for w in range(data.shape[1]):
            for s in range(2):
                ax.plot(_x(result), data[:, w, s], lw=0.6, label=f"ws{w} {_SIDES[s]}")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=4, fontsize=7)
    axes[0].set_title(f"wheel forces ({result.status}, {result.speed * 3.6:.0f} km/h)")
    axes[1].set_xlabel("distance of car centre [m]")
    return fig


def plot_derailment(result) -> Figure:
    """Derailment coefficient Q/P, wheel unloading (P0 - P)/P0 and axle lateral force."""
    ch = result.channels
    q = ch["wheel_lateral_force"]
    p = ch["wheel_vertical_force"]
    p0 = np.asarray(result.static_wheel_load)
    qp = np.where(p > 1.0, q / np.maximum(p, 1.0), np.nan)
    fig = Figure(figsize=(10.0, 8.0), layout="constrained")
    ax_qp, ax_dp, ax_h = fig.subplots(3, 1, sharex=True)
    for w in range(q.shape[1]):
        for s in range(2):
            ax_qp.plot(_x(result), qp[:, w, s], lw=0.6, label=f"ws{w} {_SIDES[s]}")
            ax_dp.plot(_x(result), (p0[w, s] - p[:, w, s]) / p0[w, s], lw=0.6)
        ax_h.plot(_x(result), (q[:, w, 0] - q[:, w, 1]) / 1e3, lw=0.6, label=f"ws{w}")
    ax_qp.set_ylabel("Q/P [-]")
    ax_dp.set_ylabel("dP/P [-]")
    ax_h.set_ylabel("axle lateral force [kN]")
    ax_qp.legend(ncol=4, fontsize=7)
    ax_h.legend(ncol=4, fontsize=7)
    ax_h.set_xlabel("distance of car centre [m]")
    for ax in (ax_qp, ax_dp, ax_h):
        ax.grid(True, alpha=0.3)
    return fig


def plot_motion(result) -> Figure:
    """Wheelset lateral displacement [mm] and lateral accelerations [m/s^2]."""
    ch = result.channels
    fig = Figure(figsize=(10.0, 9.0), layout="constrained")
    ax_y, ax_aw, ax_as, ax_ac = fig.subplots(4, 1, sharex=True)
    x = _x(result)
    y = ch["wheelset_lateral_displacement"] * 1e3
    for w in range(y.shape[1]):
        ax_y.plot(x, y[:, w], lw=0.6, label=f"ws{w}")
        ax_aw.plot(x, ch["wheelset_lateral_acceleration"][:, w], lw=0.5)
    sf = ch["sideframe_lateral_acceleration"]
    for j in range(sf.shape[1]):
        for s in range(2):
            ax_as.plot(x, sf[:, j, s], lw=0.5, label=f"bogie{j} {_SIDES[s]}")
    for j in range(ch["carbody_lateral_acceleration"].shape[1]):
        ax_ac.plot(x, ch["carbody_lateral_acceleration"][:, j], lw=0.6, label=f"lat b{j}")
        ax_ac.plot(x, ch["carbody_vertical_acceleration"][:, j], lw=0.6, label=f"vert b{j}")
    ax_y.set_ylabel("wheelset y [mm]")
    ax_aw.set_ylabel("wheelset ay [m/s2]")
    ax_as.set_ylabel("side frame ay [m/s2]")
    ax_ac.set_ylabel("car floor a [m/s2]")
    ax_ac.set_xlabel("distance of car centre [m]")
    for ax in (ax_y, ax_as, ax_ac):
        ax.legend(ncol=4, fontsize=7)
    for ax in (ax_y, ax_aw, ax_as, ax_ac):
        ax.grid(True, alpha=0.3)
    return fig


def _png(fig: Figure, path: Path, dpi: int = 110) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return atomic_write_bytes(path, buf.getvalue())


def save_simulation_plots(result, folder: str | os.PathLike) -> list[Path]:
    """Write wheel_forces.png, derailment.png and motion.png into ``folder``."""
    folder = Path(folder)
    if result.time.size < 2:
        return []
    return [
        _png(plot_wheel_forces(result), folder / "wheel_forces.png"),
        _png(plot_derailment(result), folder / "derailment.png"),
        _png(plot_motion(result), folder / "motion.png"),
    ]
