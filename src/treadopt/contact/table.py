"""Contact tables: rigid contact geometry tabulated over the lateral displacement.

A :class:`ContactTable` is what the vehicle model interpolates in its time
loop: on a uniform grid of wheelset lateral displacements ``y`` it stores, per
wheel (0 = left, 1 = right) and per contact point (0 = primary, 1 =
secondary), the contact positions, rolling radius, contact angle, transverse
radii and gaps, plus wheelset roll, height and rolling-radius difference.
All arrays are NaN-free; absent secondary points are flagged in ``valid``
(their entries copy the primary point), so linear interpolation never
produces NaN.  :func:`interp_uniform` is a numba kernel for that lookup.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
from numba import njit

from treadopt._atomic import atomic_write
from treadopt.contact.conicity import equivalent_conicity
from treadopt.contact.geometry import ContactSolver, WheelsetGeometry
from treadopt.errors import InputError

__all__ = [
    "ContactTable",
    "build_contact_table",
    "default_y_grid",
    "interp_uniform",
]

_POINT_FIELDS = ("s_wheel", "s_rail", "y_track", "r", "delta", "R_wheel", "R_rail", "gap")
_Y_FIELDS = ("roll", "dz", "delta_r")
_FORMAT = "treadopt.contact_table/1"


def default_y_grid() -> np.ndarray:
    """Default lateral grid [m]: -15 ... +15 mm in 0.05 mm steps (601 points)."""
    return np.arange(-300, 301) * 0.05e-3


@njit(cache=True, fastmath=False)
def interp_uniform(y0, dy, values, y):
    """Linear interpolation on a uniform grid (numba kernel).

    Parameters
    ----------
    y0, dy : float
        First grid point and spacing [m] (``table.y[0]``, ``table.dy``).
    values : numpy.ndarray
        Tabulated values, first axis along the grid (e.g. ``table.r``
        reshaped to ``(n_y, -1)``, or a 1-D array).
    y : float
        Query point [m]; clamped to the grid ends.

    Returns
    -------
    numpy.ndarray or float
        Interpolated row (same trailing shape as ``values``).
    """
    n = values.shape[0]
    x = (y - y0) / dy
    if x <= 0.0:
        return values[0] * 1.0
    if x >= n - 1:
        return values[n - 1] * 1.0
    k = int(x)
    f = x - k
    return values[k] * (1.0 - f) + values[k + 1] * f


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Rigid contact geometry on a grid of lateral displacements.

    Attributes
    ----------
    y : numpy.ndarray, shape (n_y,)
        Lateral wheelset displacement [m], strictly increasing (uniform when
        built by :func:`build_contact_table` with its default grid).
    s_wheel, s_rail, y_track, r, delta, R_wheel, R_rail, gap : numpy.ndarray
        Shape (n_y, 2, 2) = [y, wheel (0 left, 1 right), point (0 primary,
        1 secondary)]; meaning and units as in
        :class:`~treadopt.contact.geometry.ContactState` (m, rad).
    valid : numpy.ndarray of bool, shape (n_y, 2, 2)
        Whether the point exists (always True for point 0).
    roll, dz, delta_r : numpy.ndarray, shape (n_y,)
        Wheelset roll [rad], height change [m], ``r_left - r_right`` [m].
    geometry : WheelsetGeometry
    names : tuple of str
        Profile names (wheel_left, wheel_right, rail_left, rail_right).
    options : dict
        Solver settings used (step, secondary_tol, min_separation, roll).
    """

    y: np.ndarray
    s_wheel: np.ndarray = field(repr=False)
    s_rail: np.ndarray = field(repr=False)
    y_track: np.ndarray = field(repr=False)
    r: np.ndarray = field(repr=False)
    delta: np.ndarray = field(repr=False)
    R_wheel: np.ndarray = field(repr=False)
    R_rail: np.ndarray = field(repr=False)
    gap: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    roll: np.ndarray = field(repr=False)
    dz: np.ndarray = field(repr=False)
    delta_r: np.ndarray = field(repr=False)
    geometry: WheelsetGeometry = field(default_factory=WheelsetGeometry)
    names: tuple = ("", "", "", "")
    options: dict = field(default_factory=dict)

    def __post_init__(self):
        y = np.asarray(self.y, dtype=float)
        n = y.size
        if y.ndim != 1 or n < 2 or not np.all(np.isfinite(y)) or not np.all(np.diff(y) > 0):
            raise InputError("y", f"shape {y.shape}", "1-D, >= 2 finite, strictly increasing [m]")
        object.__setattr__(self, "y", y)
        for name in _POINT_FIELDS:
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != (n, 2, 2):
                raise InputError(name, f"shape {a.shape}", f"({n}, 2, 2)")
            if not np.all(np.isfinite(a)):
                raise InputError(name, "non-finite entries", "finite values (use `valid`)")
            object.__setattr__(self, name, a)
        v = np.asarray(self.valid, dtype=bool)
        if v.shape != (n, 2, 2):
            raise InputError("valid", f"shape {v.shape}", f"({n}, 2, 2)")
        object.__setattr__(self, "valid", v)
        for name in _Y_FIELDS:
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != (n,) or not np.all(np.isfinite(a)):
                raise InputError(name, f"shape {a.shape}", f"({n},) finite")
            object.__setattr__(self, name, a)
        object.__setattr__(self, "names", tuple(str(s) for s in self.names))

    # -- grid
    @property
    def n_y(self) -> int:
        return int(self.y.size)

    @property
    def dy(self) -> float:
        """Grid spacing [m]; InputError if the grid is not uniform."""
        d = np.diff(self.y)
        if np.ptp(d) > 1e-9 * max(abs(d[0]), 1e-12) + 1e-15:
            raise InputError("y", "non-uniform grid", "uniform spacing for dy/interp_uniform")
        return float((self.y[-1] - self.y[0]) / (self.n_y - 1))

    # -- derived quantities
    def equivalent_conicity(self, amplitudes, method: str = "en15302"):
        """tan(gamma_e) at ``amplitudes`` [m] from ``delta_r`` (see conicity module)."""
        return equivalent_conicity(self.y, self.delta_r, amplitudes, method)

    def band_width(self, y_max: float = 3e-3) -> np.ndarray:
        """Lateral width [m] of the primary contact band on each wheel, |y| <= y_max.

        ``max - min`` of ``s_wheel[:, w, 0]`` over the grid points with
        ``|y| <= y_max`` (paper section 5.2, Fig. 7: 8.83 mm for LM on CN60
        at 3 mm).  Returns shape (2,) = (left, right).
        """
        if not (math.isfinite(y_max) and 0 < y_max <= np.abs(self.y).max()):
            raise InputError("y_max", y_max, f"(0, {np.abs(self.y).max():.6g}] m")
        m = np.abs(self.y) <= y_max + 1e-12
        s = self.s_wheel[m, :, 0]
        return s.max(axis=0) - s.min(axis=0)

    def interpolate(self, y) -> ContactTable:
        """Table linearly interpolated at ``y`` [m] (strictly increasing, in range).

        Float arrays are interpolated linearly; ``valid`` is taken from the
        nearest grid point.
        """
        yq = np.atleast_1d(np.asarray(y, dtype=float))
        if yq.ndim != 1 or not np.all(np.isfinite(yq)):
            raise InputError("y", y, "finite values [m]")
        lo, hi = float(self.y[0]), float(self.y[-1])
        if yq.min() < lo - 1e-12 or yq.max() > hi + 1e-12:
            bad = float(yq[(yq < lo) | (yq > hi)][0])
            raise InputError("y", bad, f"[{lo:.6g}, {hi:.6g}] m (table range)")
        if yq.size < 2 or not np.all(np.diff(yq) > 0):
            raise InputError("y", y, ">= 2 strictly increasing values [m]")
        k = np.clip(np.searchsorted(self.y, yq, side="right") - 1, 0, self.n_y - 2)
        f = (yq - self.y[k]) / (self.y[k + 1] - self.y[k])
        out = {}
        for name in _POINT_FIELDS:
            a = getattr(self, name)
            out[name] = a[k] * (1 - f)[:, None, None] + a[k + 1] * f[:, None, None]
        for name in _Y_FIELDS:
            a = getattr(self, name)
            out[name] = a[k] * (1 - f) + a[k + 1] * f
        out["valid"] = np.where((f < 0.5)[:, None, None], self.valid[k], self.valid[k + 1])
        return ContactTable(y=yq, geometry=self.geometry, names=self.names,
                            options=dict(self.options), **out)

    # -- files
    def save(self, path) -> Path:
        """Write the table to ``path`` (.npz, atomic: temp file + os.replace)."""
        path = Path(path)
        if path.suffix != ".npz":
            raise InputError("path", str(path), "a file name ending in .npz")
        meta = {
            "format": _FORMAT,
            "geometry": self.geometry.as_dict(),
            "names": list(self.names),
            "options": self.options,
        }
        arrays = {f.name: getattr(self, f.name) for f in fields(self)
                  if f.name in ("y", "valid", *_POINT_FIELDS, *_Y_FIELDS)}
        return atomic_write(
            path, lambda fh: np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)
        )

    @classmethod
    def load(cls, path) -> ContactTable:
        """Read a table written by :meth:`save`."""
        path = Path(path)
        if not path.is_file():
            raise InputError("path", str(path), "an existing .npz contact table")
        with np.load(path, allow_pickle=False) as data:
            if "meta" not in data:
                raise InputError("path", str(path), "a treadopt contact table (.npz with meta)")
            meta = json.loads(str(data["meta"]))
            if meta.get("format") != _FORMAT:
                raise InputError("path", str(path), f"format {_FORMAT!r}",
                                 f"found {meta.get('format')!r}")
            arrays = {k: np.array(data[k]) for k in data.files if k != "meta"}
        return cls(geometry=WheelsetGeometry(**meta["geometry"]), names=tuple(meta["names"]),
                   options=meta["options"], **arrays)


def build_contact_table(wheel_left, wheel_right, rail_left, rail_right,
                        geometry: WheelsetGeometry | None = None, y=None,
                        **options) -> ContactTable:
    """Tabulate rigid wheel-rail contact over lateral displacements ``y``.

    Parameters
    ----------
    wheel_left, wheel_right, rail_left, rail_right : Profile
        Right-side-frame profiles (docs/conventions.md).
    geometry : WheelsetGeometry, optional
        Default: Chinese set-up (1435 mm, 16 mm, 1353 mm, r0 0.42 m, 1:40).
    y : array_like, optional
        Lateral displacements [m], strictly increasing; default
        :func:`default_y_grid` (-15 ... 15 mm, 0.05 mm).
    **options
        ``step``, ``secondary_tol``, ``min_separation``, ``roll`` of
        :class:`~treadopt.contact.geometry.ContactSolver`.

    Returns
    -------
    ContactTable

    References
    ----------
    .. [1] A. H. Wickens, "Fundamentals of Rail Vehicle Dynamics", 2003, ch. 2.
    .. [2] EN 15302:2008+A1:2010 (rolling-radius difference tables).
    """
    ys = default_y_grid() if y is None else np.asarray(y, dtype=float)
    if ys.ndim != 1 or ys.size < 2 or not np.all(np.diff(ys) > 0):
        raise InputError("y", y, "1-D, >= 2 strictly increasing displacements [m]")
    solver = ContactSolver(wheel_left, wheel_right, rail_left, rail_right, geometry, **options)
    g = solver.solve_grid(ys)
    opts = {"step": solver.step, "secondary_tol": solver.secondary_tol,
            "min_separation": solver.min_separation, "roll": solver.roll}
    return ContactTable(
        y=g.y, s_wheel=g.s_wheel, s_rail=g.s_rail, y_track=g.y_track, r=g.r, delta=g.delta,
        R_wheel=g.R_wheel, R_rail=g.R_rail, gap=g.gap, valid=g.valid, roll=g.roll, dz=g.dz,
        delta_r=g.delta_r, geometry=solver.geometry, names=solver.names, options=opts,
    )
