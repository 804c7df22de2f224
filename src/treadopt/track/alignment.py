"""Horizontal alignment and cant of a railway line.

A :class:`Line` is a chain of sections - :class:`Straight`, :class:`Transition`
(clothoid) and :class:`Circular` - and offers curvature, cant and heading as
vectorised functions of the distance ``x`` [m] along the line.

Sign conventions (docs/conventions.md):

* curvature [1/m] is positive for a left-hand curve (the line turns left,
  looking in the running direction); heading is its integral [rad];
* ``superelevation(x)`` is the cant height [m] of the outer rail (>= 0);
* ``signed_superelevation(x)`` and ``cant_angle(x)`` carry the sign of the
  curve: positive when the **right** rail is the higher one (normal cant of a
  left-hand curve), negative when the left rail is higher;
* cant angle = asin(superelevation / rail_spacing), where ``rail_spacing`` is
  the lateral distance of the rail contact points.

A transition is a clothoid: curvature varies linearly with distance between
the end value of the previous section and the start value of the next one
(zero at either end of the line), and the cant varies linearly too (straight
ramp), the common design practice on Chinese and European main lines.

References
----------
.. [1] GB 50090-2006, Code for design of railway line (铁路线路设计规范):
   cant h = 11.8 V^2 / R [mm, km/h, m], which is h = s V^2 / (g R) with a
   rail spacing s = 1500 mm (1500 / (9.81 * 3.6^2) = 11.8).
.. [2] EN 13803:2017, Railway applications - Track alignment design
   parameters - Track gauges 1435 mm and wider (cant, cant deficiency,
   clothoid transitions with linear cant ramps).
.. [3] C. Esveld, Modern Railway Track, 2nd ed., MRT-Productions, 2001,
   ch. 2 (alignment, equilibrium cant, cant deficiency).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from treadopt.errors import InputError

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2] used by the cant formulas of [1]_."""

DEFAULT_GAUGE = 1.435
"""Standard track gauge [m]."""

DEFAULT_RAIL_SPACING = 1.5
"""Lateral distance of the rail contact points [m] used for cant (GB 50090 [1]_)."""

_X_TOLERANCE = 1e-9  # [m] round-off allowance at the ends of the line


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise InputError(name, value, "finite and > 0")
    return value


@dataclass(frozen=True)
class Straight:
    """Tangent track of ``length`` [m]: zero curvature, zero cant."""

    length: float

    def __post_init__(self) -> None:
        _positive("Straight.length", self.length)


@dataclass(frozen=True)
class Transition:
    """Clothoid transition of ``length`` [m] with a linear cant ramp.

    Curvature and cant run linearly from the end values of the previous
    section to the start values of the next one (zero at a line end).
    """

    length: float

    def __post_init__(self) -> None:
        _positive("Transition.length", self.length)


@dataclass(frozen=True)
class Circular:
    """Circular curve.

    Parameters
    ----------
    length : float
        Arc length of the curve [m], > 0.
    radius : float
        Curve radius [m], > 0.
    superelevation : float
        Cant height of the outer rail [m], 0 <= h < rail spacing of the line.
    direction : {"left", "right"}
        Direction the line turns, looking in the running direction.
    """

    length: float
    radius: float
    superelevation: float = 0.0
    direction: str = "left"

    def __post_init__(self) -> None:
        _positive("Circular.length", self.length)
        _positive("Circular.radius", self.radius)
        h = float(self.superelevation)
        if not np.isfinite(h) or h < 0.0:
            raise InputError("Circular.superelevation", h, "finite and >= 0 m")
        if self.direction not in ("left", "right"):
            raise InputError("Circular.direction", self.direction, "'left' or 'right'")

    @property
    def sign(self) -> float:
        """+1 for a left-hand curve, -1 for a right-hand curve."""
        return 1.0 if self.direction == "left" else -1.0

    @property
    def curvature(self) -> float:
        """Signed curvature [1/m] (positive = left-hand)."""
        return self.sign / float(self.radius)

    @property
    def signed_superelevation(self) -> float:
        """Cant height [m], positive when the right rail is higher."""
        return self.sign * float(self.superelevation)


Section = Straight | Transition | Circular


@dataclass(frozen=True)
class _SectionTable:
    """Per-section start/end [m], curvature k0 + dk*u and cant h0 + dh*u, heading at start."""

    start: np.ndarray
    end: np.ndarray
    k0: np.ndarray
    dk: np.ndarray
    h0: np.ndarray
    dh: np.ndarray
    psi0: np.ndarray


@dataclass(frozen=True)
class LineSamples:
    """A :class:`Line` sampled on a distance grid; plain float arrays for numba.

    All arrays have the shape of ``x``. Units: ``x`` [m], ``curvature`` [1/m],
    ``curvature_rate`` [1/m^2], ``superelevation`` and
    ``signed_superelevation`` [m], ``cant_angle`` [rad], ``cant_angle_rate``
    [rad/m], ``heading`` [rad].
    """

    x: np.ndarray
    curvature: np.ndarray
    curvature_rate: np.ndarray
    superelevation: np.ndarray
    signed_superelevation: np.ndarray
    cant_angle: np.ndarray
    cant_angle_rate: np.ndarray
    heading: np.ndarray


@dataclass(frozen=True)
class Line:
    """A railway line made of consecutive sections.

    Parameters
    ----------
    sections : sequence of Straight, Transition, Circular
        Sections in running order. Two transitions may not be adjacent (the
        curvature at their junction would be undefined).
    gauge : float
        Track gauge [m], default 1.435 m.
    rail_spacing : float
        Lateral distance of the rail contact points [m] used to turn a cant
        height into a cant angle; default 1.5 m as in GB 50090 [1]_ (EN 13803
        uses 1.5 m for standard gauge as well).
    name : str
        Label used in reports.

    Notes
    -----
    Every function of ``x`` accepts a scalar or an array of distances in
    ``[0, length]`` and returns a float or array of the same shape; a
    distance outside the line raises :class:`~treadopt.errors.InputError`.
    At a section boundary the value of the following section is returned
    (only rates are discontinuous there).

    References
    ----------
    .. [1] GB 50090-2006, Code for design of railway line (h = 11.8 V^2/R
       implies a rail spacing of 1500 mm).
    """

    sections: tuple[Section, ...]
    gauge: float = DEFAULT_GAUGE
    rail_spacing: float = DEFAULT_RAIL_SPACING
    name: str = "line"
    _table: _SectionTable = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        sections = tuple(self.sections)
        if not sections:
            raise InputError("sections", sections, "at least one section")
        for i, sec in enumerate(sections):
            if not isinstance(sec, Straight | Transition | Circular):
                raise InputError(f"sections[{i}]", sec, "a Straight, Transition or Circular")
        gauge = _positive("gauge", self.gauge)
        if not 0.5 <= gauge <= 2.0:
            raise InputError("gauge", gauge, "0.5 .. 2.0 m")
        spacing = _positive("rail_spacing", self.rail_spacing)
        if not 0.5 <= spacing <= 2.5:
            raise InputError("rail_spacing", spacing, "0.5 .. 2.5 m")
        object.__setattr__(self, "sections", sections)
        object.__setattr__(self, "gauge", gauge)
        object.__setattr__(self, "rail_spacing", spacing)
        object.__setattr__(self, "_table", _build_table(sections, spacing))

    # ------------------------------------------------------------------ basics
    @property
    def length(self) -> float:
        """Total length of the line [m]."""
        return float(self._table.end[-1])

    @property
    def section_starts(self) -> np.ndarray:
        """Distance [m] at which each section starts."""
        return self._table.start.copy()

    def _locate(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Section index and distance into that section for each ``x``."""
        xa = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(xa)):
            raise InputError("x", x, "finite distances")
        length = self.length
        if xa.size and (xa.min() < -_X_TOLERANCE or xa.max() > length + _X_TOLERANCE):
            bad = xa.min() if xa.min() < 0 else xa.max()
            raise InputError("x", float(bad), f"0 .. {length:g} m (the line length)")
        xa = np.clip(xa, 0.0, length)
        idx = np.searchsorted(self._table.start, xa, side="right") - 1
        idx = np.clip(idx, 0, len(self.sections) - 1)
        return idx, xa - self._table.start[idx]

    @staticmethod
    def _out(x, values: np.ndarray):
        return float(values) if np.ndim(x) == 0 else values

    # ---------------------------------------------------------- functions of x
    def curvature(self, x):
        """Signed curvature [1/m] at distance ``x`` [m] (positive = left-hand)."""
        idx, u = self._locate(x)
        t = self._table
        return self._out(x, t.k0[idx] + t.dk[idx] * u)

    def curvature_rate(self, x):
        """Rate of change of curvature with distance, dκ/dx [1/m^2]."""
        idx, _ = self._locate(x)
        return self._out(x, self._table.dk[idx].copy())

    def signed_superelevation(self, x):
        """Cant height [m], positive when the right rail is higher."""
        idx, u = self._locate(x)
        t = self._table
        return self._out(x, t.h0[idx] + t.dh[idx] * u)

    def superelevation(self, x):
        """Cant height of the outer rail [m] (>= 0)."""
        return np.abs(self.signed_superelevation(x))

    def cant_angle(self, x):
        """Cant angle asin(h / rail_spacing) [rad], positive when the right rail is higher."""
        return self._out(
            x, np.arcsin(np.asarray(self.signed_superelevation(x)) / self.rail_spacing)
        )

    def cant_angle_rate(self, x):
        """Rate of change of the cant angle with distance [rad/m].

        d/dx asin(h/s) = h' / sqrt(s^2 - h^2), with h' the ramp gradient.
        """
        idx, u = self._locate(x)
        t = self._table
        h = t.h0[idx] + t.dh[idx] * u
        s = self.rail_spacing
        return self._out(x, t.dh[idx] / np.sqrt(s * s - h * h))

    def heading(self, x):
        """Heading angle [rad], the integral of curvature from ``x = 0`` (heading 0 there)."""
        idx, u = self._locate(x)
        t = self._table
        return self._out(x, t.psi0[idx] + t.k0[idx] * u + 0.5 * t.dk[idx] * u * u)

    def coordinates(self, x, step: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
        """Global plan position (east, north) [m] of the centre line at ``x``.

        The line starts at (0, 0) heading along +east; the position is the
        integral of (cos ψ, sin ψ) by the trapezoidal rule on a grid of
        ``step`` [m] (error O(step^2 κ), below 1e-6 m for step 0.1 m and
        R >= 100 m), then interpolated.
        """
        step = _positive("step", step)
        n = max(int(np.ceil(self.length / step)), 1) + 1
        grid = np.linspace(0.0, self.length, n)
        psi = self.heading(grid)
        dx = np.diff(grid)
        east = np.concatenate(([0.0], np.cumsum(0.5 * dx * (np.cos(psi[1:]) + np.cos(psi[:-1])))))
        north = np.concatenate(([0.0], np.cumsum(0.5 * dx * (np.sin(psi[1:]) + np.sin(psi[:-1])))))
        xa = np.asarray(x, dtype=float)
        self._locate(xa)  # validates the range
        return np.interp(xa, grid, east), np.interp(xa, grid, north)

    def sample(self, dx: float = 0.25, x: np.ndarray | None = None) -> LineSamples:
        """Sample every quantity on a uniform grid of spacing ``dx`` [m] (or on ``x``).

        The uniform grid runs from 0 to ``length`` and always contains both ends.
        """
        if x is None:
            dx = _positive("dx", dx)
            n = max(int(np.ceil(self.length / dx - 1e-9)), 1) + 1
            x = np.linspace(0.0, self.length, n)
        x = np.ascontiguousarray(x, dtype=float)
        h = np.asarray(self.signed_superelevation(x), dtype=float)
        return LineSamples(
            x=x,
            curvature=np.asarray(self.curvature(x), dtype=float),
            curvature_rate=np.asarray(self.curvature_rate(x), dtype=float),
            superelevation=np.abs(h),
            signed_superelevation=h,
            cant_angle=np.arcsin(h / self.rail_spacing),
            cant_angle_rate=np.asarray(self.cant_angle_rate(x), dtype=float),
            heading=np.asarray(self.heading(x), dtype=float),
        )


def _build_table(sections: tuple[Section, ...], rail_spacing: float) -> _SectionTable:
    """Per-section start, end, curvature/cant at start and their gradients, heading at start."""
    n = len(sections)
    # End-point values of the non-transition sections; transitions take their neighbours'.
    k_fixed = [s.curvature if isinstance(s, Circular) else 0.0 for s in sections]
    h_fixed = []
    for i, sec in enumerate(sections):
        if isinstance(sec, Circular):
            if sec.superelevation >= rail_spacing:
                raise InputError(
                    f"sections[{i}].superelevation",
                    sec.superelevation,
                    f"0 <= h < rail_spacing = {rail_spacing:g} m",
                )
            h_fixed.append(sec.signed_superelevation)
        else:
            h_fixed.append(0.0)
        if isinstance(sec, Transition) and i + 1 < n and isinstance(sections[i + 1], Transition):
            raise InputError(
                f"sections[{i + 1}]",
                sections[i + 1],
                "a Straight or Circular (two transitions may not be adjacent)",
            )
    lengths = np.array([float(s.length) for s in sections])
    end = np.cumsum(lengths)
    start = end - lengths
    k0 = np.zeros(n)
    dk = np.zeros(n)
    h0 = np.zeros(n)
    dh = np.zeros(n)
    for i, sec in enumerate(sections):
        if isinstance(sec, Transition):
            k_a = k_fixed[i - 1] if i > 0 else 0.0
            k_b = k_fixed[i + 1] if i + 1 < n else 0.0
            h_a = h_fixed[i - 1] if i > 0 else 0.0
            h_b = h_fixed[i + 1] if i + 1 < n else 0.0
            k0[i], dk[i] = k_a, (k_b - k_a) / lengths[i]
            h0[i], dh[i] = h_a, (h_b - h_a) / lengths[i]
        else:
            k0[i], h0[i] = k_fixed[i], h_fixed[i]
    # Heading at each section start: exact integral of the piecewise-linear curvature.
    dpsi = k0 * lengths + 0.5 * dk * lengths**2
    psi0 = np.concatenate(([0.0], np.cumsum(dpsi)[:-1]))
    return _SectionTable(start=start, end=end, k0=k0, dk=dk, h0=h0, dh=dh, psi0=psi0)


# ------------------------------------------------------------------ helpers
def balance_speed(radius, superelevation, rail_spacing=DEFAULT_RAIL_SPACING, g=GRAVITY):
    """Equilibrium (balance) speed of a canted curve [m/s].

    v_eq = sqrt(g R h / s), the speed at which the lateral component of
    gravity in the track plane balances the centripetal acceleration
    (small-angle form, tan φ ≈ sin φ = h/s, as used in [1]_ and [2]_).

    Parameters
    ----------
    radius : float or array
        Curve radius R [m], > 0.
    superelevation : float or array
        Cant height h [m], >= 0.
    rail_spacing : float
        Lateral distance of the rail contact points s [m], default 1.5.
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        Balance speed [m/s].

    References
    ----------
    .. [1] GB 50090-2006, Code for design of railway line, h = 11.8 V^2/R.
    .. [2] EN 13803:2017, Track alignment design parameters, equilibrium cant.
    """
    r = _positive_array("radius", radius)
    h = _nonneg_array("superelevation", superelevation)
    s = _positive("rail_spacing", rail_spacing)
    return _scalar_or(np.sqrt(g * r * h / s))


def cant_deficiency(speed, radius, superelevation, rail_spacing=DEFAULT_RAIL_SPACING, g=GRAVITY):
    """Cant deficiency [m]: equilibrium cant s v^2 / (g R) minus the applied cant.

    Negative values are a cant excess (train slower than the balance speed).

    Parameters
    ----------
    speed : float or array
        Vehicle speed v [m/s], >= 0.
    radius : float or array
        Curve radius R [m], > 0.
    superelevation : float or array
        Applied cant height h [m], >= 0.
    rail_spacing : float
        Lateral distance of the rail contact points s [m], default 1.5.
    g : float
        Gravitational acceleration [m/s^2].

    References
    ----------
    .. [1] EN 13803:2017, Track alignment design parameters, cant deficiency I.
    .. [2] C. Esveld, Modern Railway Track, 2001, section 2.3.
    """
    v = _nonneg_array("speed", speed)
    r = _positive_array("radius", radius)
    h = _nonneg_array("superelevation", superelevation)
    s = _positive("rail_spacing", rail_spacing)
    return _scalar_or(s * v * v / (g * r) - h)


def unbalanced_lateral_acceleration(
    speed, radius, superelevation, rail_spacing=DEFAULT_RAIL_SPACING, g=GRAVITY
):
    """Unbalanced (uncompensated) lateral acceleration in the track plane [m/s^2].

    a_q = v^2 / R - g h / s = g I / s, with I the cant deficiency (the
    small-angle form used with cant deficiency in [1]_; positive toward the
    outside of the curve).

    Parameters
    ----------
    speed : float or array
        Vehicle speed v [m/s], >= 0.
    radius : float or array
        Curve radius R [m], > 0.
    superelevation : float or array
        Applied cant height h [m], >= 0.
    rail_spacing : float
        Lateral distance of the rail contact points s [m], default 1.5.
    g : float
        Gravitational acceleration [m/s^2].

    References
    ----------
    .. [1] EN 13803:2017, Track alignment design parameters.
    """
    v = _nonneg_array("speed", speed)
    r = _positive_array("radius", radius)
    h = _nonneg_array("superelevation", superelevation)
    s = _positive("rail_spacing", rail_spacing)
    return _scalar_or(v * v / r - g * h / s)


def _positive_array(name: str, value) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise InputError(name, value, "finite and > 0")
    return a


def _nonneg_array(name: str, value) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)) or np.any(a < 0.0):
        raise InputError(name, value, "finite and >= 0")
    return a


def _scalar_or(a: np.ndarray):
    return float(a) if np.ndim(a) == 0 else a
