"""Plots of a line's alignment/cant and of track irregularity samples.

Object-oriented matplotlib (``matplotlib.figure.Figure``, no pyplot state), so
plots can be made in worker processes; millimetres on the axes only.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from treadopt._atomic import atomic_write_bytes
from treadopt.track.alignment import Line
from treadopt.track.irregularity import TrackIrregularity, welch_psd
from treadopt.track.spectra import Spectrum, wavelength_band_to_omega

__all__ = ["plot_line", "plot_irregularity", "plot_psd", "save_png", "sample_channels"]


def plot_line(line: Line, dx: float = 1.0) -> Figure:
    """Curvature, cant and plan view of ``line`` (sampled every ``dx`` [m])."""
    s = line.sample(dx)
    fig = Figure(figsize=(9.0, 7.5), layout="constrained")
    ax_k, ax_h, ax_xy = fig.subplots(3, 1)
    ax_k.plot(s.x, s.curvature * 1e3, color="C0")
    ax_k.set_ylabel("curvature [1/km]\n(+ = left)")
    ax_k.set_title(f"{line.name}: length {line.length:g} m")
    ax_h.plot(s.x, s.superelevation * 1e3, color="C1")
    ax_h.set_ylabel("cant (outer rail) [mm]")
    ax_h.set_xlabel("distance x [m]")
    for ax in (ax_k, ax_h):
        for xb in line.section_starts[1:]:
            ax.axvline(xb, color="0.8", lw=0.8, zorder=0)
        ax.grid(True, alpha=0.3)
    east, north = line.coordinates(s.x)
    ax_xy.plot(east, north, color="C2")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.set_xlabel("east [m]")
    ax_xy.set_ylabel("north [m]")
    ax_xy.grid(True, alpha=0.3)
    return fig


def plot_irregularity(irr: TrackIrregularity) -> Figure:
    """The four rail channels of ``irr`` along the line, in mm."""
    fig = Figure(figsize=(9.0, 6.5), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    axes[0].plot(irr.x, irr.vertical_left * 1e3, lw=0.6, label="left")
    axes[0].plot(irr.x, irr.vertical_right * 1e3, lw=0.6, label="right")
    axes[0].set_ylabel("vertical [mm] (+ up)")
    axes[0].set_title(f"irregularity '{irr.name}'")
    axes[1].plot(irr.x, irr.lateral_left * 1e3, lw=0.6, label="left")
    axes[1].plot(irr.x, irr.lateral_right * 1e3, lw=0.6, label="right")
    axes[1].set_ylabel("lateral [mm] (+ left)")
    axes[1].set_xlabel("distance x [m]")
    for ax in axes:
        ax.legend(loc="upper right")
        ax.grid(True, alpha=0.3)
    return fig


def sample_channels(irr: TrackIrregularity, spectrum: Spectrum) -> dict[str, np.ndarray]:
    """The sample's channels that correspond to the spectrum's synthesis channels [m]."""
    return {name: np.asarray(getattr(irr, name)) for name in spectrum.synthesis_channels}


def plot_psd(
    irr: TrackIrregularity,
    spectrum: Spectrum,
    wavelength_band=(1.0, 50.0),
    nperseg: int | None = None,
) -> Figure:
    """Target PSD vs Welch estimate of the sample for each synthesis channel.

    Axes: Ω [rad/m] and one-sided PSD [mm²/(rad/m)], log-log; the band is
    shaded. ``nperseg`` defaults to a quarter of the sample (at most 4096
    points), so short lines still average about seven Welch segments.
    """
    om_lo, om_hi = wavelength_band_to_omega(wavelength_band)
    dx = float(irr.x[1] - irr.x[0])
    channels = sample_channels(irr, spectrum)
    if nperseg is None:
        nperseg = int(min(4096, max(256, irr.x.size // 4)))
    fig = Figure(figsize=(10.0, 7.5), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    for ax, (name, signal) in zip(axes, channels.items(), strict=True):
        om, p = welch_psd(signal, dx, nperseg)
        ax.loglog(om, p * 1e6, lw=0.8, label="sample (Welch)")
        target_om = np.geomspace(om_lo, om_hi, 400)
        target = spectrum(name, target_om) * 1e6
        ax.loglog(target_om, target, "k--", lw=1.2, label="target")
        # out-of-band Welch leakage spans many decades; keep the band readable
        ax.set_ylim(target.min() / 30.0, target.max() * 10.0)
        ax.axvspan(om_lo, om_hi, color="0.93", zorder=0)
        ax.set_xlim(om_lo / 2.0, min(om_hi * 2.0, np.pi / dx))
        ax.set_title(name.replace("_", " "))
        ax.set_xlabel("Ω [rad/m]")
        ax.set_ylabel("PSD [mm²/(rad/m)]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="lower left")
    fig.suptitle(f"{spectrum.description or spectrum.name}: one-sided PSD")
    return fig


def save_png(fig: Figure, path: str | os.PathLike, dpi: int = 110) -> Path:
    """Render ``fig`` to PNG and write it atomically."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return atomic_write_bytes(path, buf.getvalue())
