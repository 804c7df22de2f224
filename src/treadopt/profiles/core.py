"""Profile geometry: analytic segments and the immutable :class:`Profile`.

A profile is a graph ``z(s)`` in the right-side frame of docs/conventions.md
(metres; ``s`` negative toward the track centre; wheel ``z`` = radius
increase, rail ``z`` = surface height upward).  It is a contiguous chain of
exact pieces (:class:`Line`, :class:`Arc`, :class:`Polynomial`) or of
interpolated measured data (:class:`SplinePiece`).

Sampled data are interpolated by a piecewise cubic Hermite interpolant with
PCHIP slopes (Fritsch & Carlson) by default.  PCHIP is shape preserving: it
adds no extremum and no inflection the data do not have, so a measured flange
root or a straight cone never acquires spurious wiggles that would create
false contact points; it is also local (one bad point disturbs only its
neighbours).  Sampling the exact S1002, 60E1 and LM profiles at 0.1 mm and
re-interpolating, PCHIP gave median slope errors of 1.5e-7 ... 1.4e-6 and
median curvature errors of 0.01 ... 0.1 1/m, two to three times smaller than
modified Akima (``method="akima"``, offered as an alternative).  The price is
that d2z/ds2 is only piecewise linear (continuous slope, curvature jumps at
knots).  For Hertz curvatures of *measured*, noisy profiles use the optional
``smoothing`` length (a Gaussian-weighted local quadratic regression of z,
which leaves straight lines and circular arcs unchanged up to the window
edges) before interpolation; do not smooth exact profiles, it rounds their
arc joints.

References
----------
.. [1] F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic interpolation",
   SIAM J. Numer. Anal. 17(2):238-246, 1980.
.. [2] H. Akima, "A new method of interpolation and smooth curve fitting based
   on local procedures", J. ACM 17(4):589-602, 1970.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy.interpolate import Akima1DInterpolator, PchipInterpolator

from treadopt.errors import InputError, ProfileError

#: Segments must meet in s within this distance [m].
CONTIGUITY_TOL = 1e-9
#: Height jump allowed at a segment joint [m] (S1002 has 1.2e-7 m at C/D).
CONTINUITY_TOL = 2e-7
#: Query points this far outside a segment/profile are clipped, not rejected [m].
_EDGE_TOL = 1e-12
_KINDS = ("wheel", "rail")
_METHODS = ("pchip", "akima")


def _as_array(s) -> np.ndarray:
    return np.asarray(s, dtype=float)


def _check_span(s0: float, s1: float, what: str) -> None:
    if not (math.isfinite(s0) and math.isfinite(s1)):
        raise ProfileError(f"{what}: segment bounds must be finite, got [{s0}, {s1}]")
    if not s1 > s0:
        raise ProfileError(f"{what}: segment needs s1 > s0, got [{s0}, {s1}]")


# --------------------------------------------------------------------------- segments


@dataclass(frozen=True)
class Line:
    """Straight line ``z = z0 + slope*(s - s0)`` on ``[s0, s1]`` (all in m)."""

    s0: float
    s1: float
    z0: float
    slope: float

    def __post_init__(self):
        _check_span(self.s0, self.s1, "Line")
        if not (math.isfinite(self.z0) and math.isfinite(self.slope)):
            raise ProfileError(f"Line: z0 and slope must be finite, got {self.z0}, {self.slope}")

    def z(self, s):
        return self.z0 + self.slope * (_as_array(s) - self.s0)

    def dz(self, s):
        return np.full_like(_as_array(s), self.slope)

    def d2z(self, s):
        return np.zeros_like(_as_array(s))

    def curvature(self, s):
        return np.zeros_like(_as_array(s))


@dataclass(frozen=True)
class Arc:
    """Circular arc of radius ``radius`` centred at ``(cs, cz)`` on ``[s0, s1]`` (m).

    ``branch=-1``: ``z = cz - sqrt(R^2 - (s-cs)^2)`` (lower half, centre above
    the curve, z'' > 0); ``branch=+1``: ``z = cz + sqrt(R^2 - (s-cs)^2)``.
    At an end where ``|s - cs| = R`` the tangent is vertical and ``dz`` is
    infinite (S1002/LMA back face); :meth:`curvature` stays finite (``1/R``).
    """

    s0: float
    s1: float
    cs: float
    cz: float
    radius: float
    branch: int = -1

    def __post_init__(self):
        _check_span(self.s0, self.s1, "Arc")
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise ProfileError(f"Arc: radius must be finite and > 0, got {self.radius}")
        if self.branch not in (-1, 1):
            raise ProfileError(f"Arc: branch must be -1 or +1, got {self.branch}")
        tol = 1e-9 * max(1.0, self.radius)
        if self.s0 < self.cs - self.radius - tol or self.s1 > self.cs + self.radius + tol:
            raise ProfileError(
                f"Arc: [{self.s0}, {self.s1}] exceeds the circle's span "
                f"[{self.cs - self.radius}, {self.cs + self.radius}]"
            )

    def _root(self, s):
        u = _as_array(s) - self.cs
        return u, np.sqrt(np.maximum(self.radius**2 - u * u, 0.0))

    def z(self, s):
        _, w = self._root(s)
        return self.cz + self.branch * w

    def dz(self, s):
        u, w = self._root(s)
        with np.errstate(divide="ignore"):
            return -self.branch * u / w

    def d2z(self, s):
        _, w = self._root(s)
        with np.errstate(divide="ignore"):
            return -self.branch * self.radius**2 / w**3

    def curvature(self, s):
        return np.full_like(_as_array(s), -self.branch / self.radius)


@dataclass(frozen=True)
class Polynomial:
    """Polynomial ``z = sum(coeffs[k] * s**k)`` in absolute ``s`` on ``[s0, s1]`` (m)."""

    s0: float
    s1: float
    coeffs: tuple[float, ...]

    def __post_init__(self):
        _check_span(self.s0, self.s1, "Polynomial")
        c = tuple(float(x) for x in self.coeffs)
        if not c or not all(math.isfinite(x) for x in c):
            raise ProfileError(f"Polynomial: coefficients must be finite and non-empty, got {c}")
        object.__setattr__(self, "coeffs", c)

    def _horner(self, order: int) -> tuple[float, ...]:
        # highest power first, for np.polyval (Horner); derivatives computed once
        cache = self.__dict__.get("_horner_cache")
        if cache is None:
            p = np.polynomial.Polynomial(self.coeffs)
            cache = tuple(tuple(float(c) for c in p.deriv(k).coef[::-1]) for k in range(3))
            object.__setattr__(self, "_horner_cache", cache)
        return cache[order]

    def _value(self, order: int, s):
        c = self._horner(order)
        if isinstance(s, float):  # scalar fast path: plain Horner, no array overhead
            acc = 0.0
            for ck in c:
                acc = acc * s + ck
            return acc
        return np.polyval(c, _as_array(s))

    def z(self, s):
        return self._value(0, s)

    def dz(self, s):
        return self._value(1, s)

    def d2z(self, s):
        return self._value(2, s)

    def curvature(self, s):
        return _curvature(self.dz(s), self.d2z(s))


@dataclass(frozen=True, eq=False)
class SplinePiece:
    """Piecewise cubic Hermite interpolant of sampled points on ``[s0, s1]`` (m).

    ``knots`` (strictly increasing, ``knots[0] == s0``, ``knots[-1] == s1``),
    ``values`` and ``slopes`` are the knot positions, heights and first
    derivatives.  Build it with :meth:`from_points`, which takes the slopes
    from PCHIP [1]_ (default) or modified Akima [2]_.

    References
    ----------
    .. [1] F. N. Fritsch, R. E. Carlson, SIAM J. Numer. Anal. 17(2), 1980.
    .. [2] H. Akima, J. ACM 17(4), 1970 (scipy's "makima" variant).
    """

    s0: float
    s1: float
    knots: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    slopes: np.ndarray = field(repr=False)
    method: str = "pchip"

    def __post_init__(self):
        _check_span(self.s0, self.s1, "SplinePiece")
        arrays = []
        for name in ("knots", "values", "slopes"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
            arrays.append(a)
        k, v, d = arrays
        if k.ndim != 1 or k.size < 2 or v.shape != k.shape or d.shape != k.shape:
            raise ProfileError("SplinePiece: knots, values, slopes must be 1-D of equal length >= 2")
        if not np.all(np.diff(k) > 0):
            raise ProfileError("SplinePiece: knots must be strictly increasing")
        if abs(k[0] - self.s0) > CONTIGUITY_TOL or abs(k[-1] - self.s1) > CONTIGUITY_TOL:
            raise ProfileError("SplinePiece: first/last knot must equal s0/s1")
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(d))):
            raise ProfileError("SplinePiece: values and slopes must be finite")

    @classmethod
    def from_points(cls, s, z, method: str = "pchip", smoothing: float = 0.0) -> SplinePiece:
        """Interpolate points ``(s, z)`` [m] (validated by the caller).

        ``smoothing`` [m] is the Gaussian width of an optional local quadratic
        regression applied to ``z`` first (0 = exact interpolation).  A value of
        a few knot spacings (e.g. 0.3e-3 m for 0.1 mm data) removes measurement
        noise from the curvature while keeping arcs and lines.
        """
        if method not in _METHODS:
            raise InputError("method", method, " | ".join(_METHODS))
        if not (math.isfinite(smoothing) and smoothing >= 0):
            raise InputError("smoothing", smoothing, ">= 0 m, finite")
        s = np.array(s, dtype=float)
        z = np.array(z, dtype=float)
        if smoothing > 0:
            z = _local_quadratic_smooth(s, z, float(smoothing))
        if method == "pchip":
            d = PchipInterpolator(s, z).derivative()(s)
        else:
            d = Akima1DInterpolator(s, z, method="makima").derivative()(s)
        return cls(float(s[0]), float(s[-1]), s, z, d, method)

    def _eval(self, s, order: int):
        arr = _as_array(s)
        out = _hermite_kernel(self.knots, self.values, self.slopes, arr.ravel(), order)
        return out.reshape(arr.shape)

    def z(self, s):
        return self._eval(s, 0)

    def dz(self, s):
        return self._eval(s, 1)

    def d2z(self, s):
        return self._eval(s, 2)

    def curvature(self, s):
        return _curvature(self.dz(s), self.d2z(s))


Segment = Line | Arc | Polynomial | SplinePiece


@njit(cache=True, fastmath=False)
def _hermite_kernel(knots, values, slopes, s, order):
    """Cubic Hermite interpolant (order 0, 1, 2 derivative) at points s (clamped intervals)."""
    n = knots.size
    out = np.empty(s.size)
    for j in range(s.size):
        x = s[j]
        # binary search for the interval i with knots[i] <= x < knots[i+1]
        lo, hi = 0, n - 1
        while hi - lo > 1:
            mid = (lo + hi) >> 1
            if knots[mid] <= x:
                lo = mid
            else:
                hi = mid
        h = knots[lo + 1] - knots[lo]
        t = (x - knots[lo]) / h
        v0, v1, d0, d1 = values[lo], values[lo + 1], slopes[lo], slopes[lo + 1]
        if order == 0:
            t2 = t * t
            t3 = t2 * t
            out[j] = ((2 * t3 - 3 * t2 + 1) * v0 + (t3 - 2 * t2 + t) * h * d0
                      + (-2 * t3 + 3 * t2) * v1 + (t3 - t2) * h * d1)
        elif order == 1:
            t2 = t * t
            out[j] = ((6 * t2 - 6 * t) * (v0 - v1) / h + (3 * t2 - 4 * t + 1) * d0
                      + (3 * t2 - 2 * t) * d1)
        else:
            out[j] = ((12 * t - 6) * (v0 - v1) / (h * h) + (6 * t - 4) * d0 / h
                      + (6 * t - 2) * d1 / h)
    return out


def _curvature(dz, d2z):
    return d2z / (1.0 + dz * dz) ** 1.5


@njit(cache=True, fastmath=False)
def _local_quadratic_smooth(s, z, sigma):
    """Gaussian-weighted local quadratic regression of z at every s (window 3 sigma)."""
    n = s.size
    out = np.empty(n)
    lo = 0
    hi = 0
    for i in range(n):
        while s[lo] < s[i] - 3.0 * sigma:
            lo += 1
        while hi < n - 1 and s[hi + 1] <= s[i] + 3.0 * sigma:
            hi += 1
        # normal equations of the weighted fit z ~ a + b u + c u^2, u = (s - s_i)/sigma
        m = np.zeros((3, 3))
        r = np.zeros(3)
        for j in range(lo, hi + 1):
            u = (s[j] - s[i]) / sigma
            w = math.exp(-0.5 * u * u)
            p = np.array([1.0, u, u * u])
            for a in range(3):
                r[a] += w * p[a] * z[j]
                for b in range(3):
                    m[a, b] += w * p[a] * p[b]
        if hi - lo >= 2 and abs(np.linalg.det(m)) > 1e-12 * m[0, 0] ** 3:
            out[i] = np.linalg.solve(m, r)[0]
        else:
            out[i] = z[i]
    return out


# --------------------------------------------------------------------------- segment maps


def _mirror_segment(seg: Segment) -> Segment:
    if isinstance(seg, Line):
        return Line(-seg.s1, -seg.s0, float(seg.z(seg.s1)), -seg.slope)
    if isinstance(seg, Arc):
        return Arc(-seg.s1, -seg.s0, -seg.cs, seg.cz, seg.radius, seg.branch)
    if isinstance(seg, Polynomial):
        c = tuple(ck * (-1.0) ** k for k, ck in enumerate(seg.coeffs))
        return Polynomial(-seg.s1, -seg.s0, c)
    return SplinePiece(
        -seg.s1, -seg.s0, -seg.knots[::-1], seg.values[::-1], -seg.slopes[::-1], seg.method
    )


def _shift_segment(seg: Segment, ds: float, dz: float) -> Segment:
    if isinstance(seg, Line):
        return Line(seg.s0 + ds, seg.s1 + ds, seg.z0 + dz, seg.slope)
    if isinstance(seg, Arc):
        return Arc(seg.s0 + ds, seg.s1 + ds, seg.cs + ds, seg.cz + dz, seg.radius, seg.branch)
    if isinstance(seg, Polynomial):
        p = np.polynomial.Polynomial(seg.coeffs)(np.polynomial.Polynomial([-ds, 1.0])) + dz
        return Polynomial(seg.s0 + ds, seg.s1 + ds, tuple(p.coef))
    return SplinePiece(
        seg.s0 + ds, seg.s1 + ds, seg.knots + ds, seg.values + dz, seg.slopes, seg.method
    )


def _rotate_points(s, z, c, sn, about):
    s = np.asarray(s, dtype=float) - about[0]
    z = np.asarray(z, dtype=float) - about[1]
    return about[0] + c * s - sn * z, about[1] + sn * s + c * z


def _rotate_segment(seg: Segment, angle: float, about, s0_new: float, s1_new: float,
                    step: float) -> Segment:
    """Rotate one segment exactly (lines, arcs) or by resampling (others)."""
    c, sn = math.cos(angle), math.sin(angle)
    if isinstance(seg, Line):
        # direction (1, slope) rotated must still advance in s
        ds_dir = c - sn * seg.slope
        if ds_dir <= 1e-12:
            raise ProfileError(f"rotate: line on [{seg.s0}, {seg.s1}] is no longer a graph z(s)")
        slope = (sn + c * seg.slope) / ds_dir
        ps, pz = _rotate_points(seg.s0, float(seg.z(seg.s0)), c, sn, about)
        return Line(s0_new, s1_new, float(pz + slope * (s0_new - ps)), slope)
    if isinstance(seg, Arc):
        cs, cz = _rotate_points(seg.cs, seg.cz, c, sn, about)
        th0 = math.atan2(float(seg.z(seg.s0)) - seg.cz, seg.s0 - seg.cs)
        th1 = math.atan2(float(seg.z(seg.s1)) - seg.cz, seg.s1 - seg.cs)
        if seg.branch == -1:
            th0 = th0 if th0 <= 0 else th0 - 2 * math.pi  # atan2 gives +pi at a vertical end
            th1 = min(th1, 0.0) if th1 <= math.pi / 2 else th1 - 2 * math.pi
        th0, th1 = th0 + angle, th1 + angle
        if seg.branch == -1:
            ok = -math.pi - 1e-12 <= th0 and th1 <= 1e-12
        else:
            ok = -1e-12 <= th1 and th0 <= math.pi + 1e-12
        if not ok:
            raise ProfileError(
                f"rotate: arc on [{seg.s0}, {seg.s1}] is no longer a graph z(s) after rotation"
            )
        lo, hi = float(cs) - seg.radius, float(cs) + seg.radius
        return Arc(max(s0_new, lo), min(s1_new, hi), float(cs), float(cz), seg.radius, seg.branch)
    n = max(4, int(math.ceil((seg.s1 - seg.s0) / step)) + 1)
    ss = np.linspace(seg.s0, seg.s1, n)
    rs, rz = _rotate_points(ss, seg.z(ss), c, sn, about)
    if not np.all(np.diff(rs) > 0):
        raise ProfileError(
            f"rotate: segment on [{seg.s0}, {seg.s1}] is no longer a graph z(s) after rotation"
        )
    rs[0], rs[-1] = s0_new, s1_new
    method = seg.method if isinstance(seg, SplinePiece) else "pchip"
    return SplinePiece.from_points(rs, rz, method=method)


# --------------------------------------------------------------------------- profile


def validate_points(s, z) -> tuple[np.ndarray, np.ndarray]:
    """Check sampled profile points; raise :class:`ProfileError` naming the problem.

    Requires 1-D arrays of equal length >= 4, finite values and strictly
    increasing ``s`` (no duplicates).  Returns float copies.
    """
    s = np.array(s, dtype=float)
    z = np.array(z, dtype=float)
    if s.ndim != 1 or z.ndim != 1 or s.shape != z.shape:
        raise ProfileError(f"s and z must be 1-D arrays of equal length, got {s.shape}, {z.shape}")
    if s.size < 4:
        raise ProfileError(f"a sampled profile needs at least 4 points, got {s.size}")
    for name, a in (("s", s), ("z", z)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise ProfileError(f"{name}[{bad[0]}] = {a[bad[0]]} is not finite (NaN or inf)")
    d = np.diff(s)
    dup = np.flatnonzero(d == 0)
    if dup.size:
        i = dup[0]
        raise ProfileError(f"duplicate s at index {i + 1}: s[{i}] = s[{i + 1}] = {s[i]}")
    back = np.flatnonzero(d < 0)
    if back.size:
        i = back[0]
        raise ProfileError(
            f"s is not monotone increasing at index {i + 1}: s[{i}] = {s[i]} > s[{i + 1}] = "
            f"{s[i + 1]} (reverse the point order or mirror the profile)"
        )
    return s, z


class Profile:
    """Immutable wheel or rail profile ``z(s)`` built from contiguous segments.

    Parameters
    ----------
    segments : sequence of Line, Arc, Polynomial, SplinePiece
        Ordered by ``s``; the end ``s1`` of each equals the next ``s0`` within
        1e-9 m and the heights agree within 2e-7 m (C0).
    kind : {"wheel", "rail"}
    name : str
    provenance : str
        Where the geometry comes from (standard, file, reconstruction).

    Notes
    -----
    Coordinates follow docs/conventions.md: metres, right-side frame, ``s``
    negative toward the track centre; wheel ``z`` = radius increase (0 at the
    tape circle), rail ``z`` = surface height upward (0 at the crown top).
    """

    __slots__ = ("_segments", "_kind", "_name", "_provenance", "_breaks", "_break_list")

    def __init__(self, segments, kind: str, name: str = "", provenance: str = ""):
        if kind not in _KINDS:
            raise InputError("kind", kind, " | ".join(_KINDS))
        segs = tuple(segments)
        if not segs:
            raise ProfileError("a profile needs at least one segment")
        for i, seg in enumerate(segs):
            if not isinstance(seg, Line | Arc | Polynomial | SplinePiece):
                raise ProfileError(f"segment {i} is a {type(seg).__name__}, not a profile segment")
        for i in range(len(segs) - 1):
            a, b = segs[i], segs[i + 1]
            if abs(a.s1 - b.s0) > CONTIGUITY_TOL:
                raise ProfileError(
                    f"segments {i} and {i + 1} are not contiguous: s1 = {a.s1} m, next s0 = "
                    f"{b.s0} m (tolerance {CONTIGUITY_TOL} m)"
                )
            jump = abs(float(a.z(a.s1)) - float(b.z(b.s0)))
            if not jump <= CONTINUITY_TOL:
                raise ProfileError(
                    f"height jump of {jump:.3e} m between segments {i} and {i + 1} at "
                    f"s = {a.s1} m (tolerance {CONTINUITY_TOL} m)"
                )
        self._segments = segs
        self._kind = kind
        self._name = str(name)
        self._provenance = str(provenance)
        self._breaks = np.array([seg.s1 for seg in segs[:-1]], dtype=float)
        self._break_list = [float(seg.s1) for seg in segs[:-1]]

    # -- attributes
    @property
    def segments(self) -> tuple[Segment, ...]:
        return self._segments

    @property
    def kind(self) -> str:
        return self._kind

    @property
    def name(self) -> str:
        return self._name

    @property
    def provenance(self) -> str:
        return self._provenance

    @property
    def s_min(self) -> float:
        return float(self._segments[0].s0)

    @property
    def s_max(self) -> float:
        return float(self._segments[-1].s1)

    @property
    def breakpoints(self) -> np.ndarray:
        """Segment boundaries [m], ``s_min`` and ``s_max`` included."""
        return np.concatenate(([self.s_min], self._breaks, [self.s_max]))

    def __repr__(self) -> str:
        return (
            f"Profile(name={self._name!r}, kind={self._kind!r}, s=[{self.s_min:.6g}, "
            f"{self.s_max:.6g}] m, {len(self._segments)} segments)"
        )

    # -- evaluation
    def _evaluate(self, s, method: str):
        if isinstance(s, float | int) and not isinstance(s, bool):
            return self._evaluate_scalar(float(s), method)
        arr = np.asarray(s, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise InputError("s", s, "finite values in metres")
        lo, hi = self.s_min, self.s_max
        if arr.size and (arr.min() < lo - _EDGE_TOL or arr.max() > hi + _EDGE_TOL):
            bad = arr[(arr < lo - _EDGE_TOL) | (arr > hi + _EDGE_TOL)].flat[0]
            raise InputError("s", float(bad), f"[{lo}, {hi}] m (profile {self._name!r})")
        idx = np.searchsorted(self._breaks, arr, side="right")
        out = np.empty(arr.shape)
        for k in np.unique(idx):
            seg = self._segments[k]
            mask = idx == k
            out[mask] = getattr(seg, method)(np.clip(arr[mask], seg.s0, seg.s1))
        return float(out) if out.ndim == 0 else out

    def _evaluate_scalar(self, v: float, method: str) -> float:
        lo, hi = self.s_min, self.s_max
        if not math.isfinite(v):
            raise InputError("s", v, "finite values in metres")
        if v < lo - _EDGE_TOL or v > hi + _EDGE_TOL:
            raise InputError("s", v, f"[{lo}, {hi}] m (profile {self._name!r})")
        seg = self._segments[bisect.bisect_right(self._break_list, v)]
        return float(getattr(seg, method)(min(max(v, seg.s0), seg.s1)))

    def height(self, s):
        """Height z(s) [m] at lateral position(s) ``s`` [m]."""
        return self._evaluate(s, "z")

    def slope(self, s):
        """Slope dz/ds [-] at ``s`` [m] (infinite at a vertical-tangent end)."""
        return self._evaluate(s, "dz")

    def second_derivative(self, s):
        """d2z/ds2 [1/m] at ``s`` [m]."""
        return self._evaluate(s, "d2z")

    def curvature(self, s):
        """Signed curvature ``z''/(1+z'^2)^1.5`` [1/m] at ``s`` [m] (> 0: centre above)."""
        return self._evaluate(s, "curvature")

    def sample(self, step: float = 1e-4) -> tuple[np.ndarray, np.ndarray]:
        """Points ``(s, z)`` [m] at spacing <= ``step`` [m], segment ends included."""
        if not (math.isfinite(step) and step > 0):
            raise InputError("step", step, "> 0 m, finite")
        parts = []
        for seg in self._segments:
            n = max(1, int(math.ceil((seg.s1 - seg.s0) / step - 1e-9)))
            parts.append(np.linspace(seg.s0, seg.s1, n + 1)[:-1])
        s = np.concatenate(parts + [np.array([self.s_max])])
        s = s[np.concatenate(([True], np.diff(s) > 0))]
        return s, np.asarray(self.height(s))

    # -- constructors
    @classmethod
    def from_points(cls, s, z, kind: str, name: str = "", provenance: str = "", *,
                    method: str = "pchip", smoothing: float = 0.0) -> Profile:
        """Profile through sampled points ``(s, z)`` [m] (one :class:`SplinePiece`).

        Raises :class:`ProfileError` for NaN/inf, fewer than 4 points, duplicate
        or non-monotone ``s`` (message names the index).  ``method`` is
        "pchip" (default, shape preserving) or "akima"; ``smoothing`` [m] see
        :meth:`SplinePiece.from_points`.
        """
        s, z = validate_points(s, z)
        piece = SplinePiece.from_points(s, z, method=method, smoothing=smoothing)
        return cls([piece], kind, name, provenance)

    @classmethod
    def from_segments(cls, segments, kind: str, name: str = "", provenance: str = "") -> Profile:
        """Same as the constructor."""
        return cls(segments, kind, name, provenance)

    def _with(self, segments, name=None, provenance=None) -> Profile:
        return Profile(
            segments,
            self._kind,
            self._name if name is None else name,
            self._provenance if provenance is None else provenance,
        )

    # -- transformations
    def resample(self, step: float, *, method: str = "pchip", smoothing: float = 0.0) -> Profile:
        """Sampled copy at spacing ``step`` [m] (a single :class:`SplinePiece`)."""
        s, z = self.sample(step)
        return Profile.from_points(
            s, z, self._kind, self._name, self._provenance, method=method, smoothing=smoothing
        )

    def mirror(self) -> Profile:
        """Mirror image ``s -> -s`` (right <-> left side)."""
        return self._with([_mirror_segment(seg) for seg in reversed(self._segments)])

    def shift(self, ds: float = 0.0, dz: float = 0.0) -> Profile:
        """Translated copy: ``z_new(s + ds) = z(s) + dz`` (ds, dz in m)."""
        for name, v in (("ds", ds), ("dz", dz)):
            if not math.isfinite(v):
                raise InputError(name, v, "finite value in metres")
        return self._with([_shift_segment(seg, float(ds), float(dz)) for seg in self._segments])

    def rotate(self, angle: float, about=(0.0, 0.0), *, step: float = 1e-4) -> Profile:
        """Rigid rotation by ``angle`` [rad], counter-clockwise in the (s, z) plane.

        Used to bake rail cant in: for a right rail (gauge side at negative s)
        canted toward the track centre by 1:40 use ``angle = atan(1/40)``.
        Lines and arcs stay exact; polynomials and splines are resampled at
        ``step`` [m] and re-interpolated.  Raises :class:`ProfileError` when the
        rotated curve is no longer a graph ``z(s)``.
        """
        if not (math.isfinite(angle) and abs(angle) < math.pi / 2):
            raise InputError("angle", angle, "(-pi/2, pi/2) rad")
        about = (float(about[0]), float(about[1]))
        c, sn = math.cos(angle), math.sin(angle)
        # joints (shared by neighbouring segments) rotated once so the result stays contiguous
        ends = [(self.s_min, float(self._segments[0].z(self.s_min)))]
        ends += [(seg.s1, float(seg.z(seg.s1))) for seg in self._segments]
        rs = [float(_rotate_points(p[0], p[1], c, sn, about)[0]) for p in ends]
        if not all(b > a for a, b in zip(rs[:-1], rs[1:], strict=True)):
            raise ProfileError("rotate: the rotated profile is no longer a graph z(s)")
        segs = [
            _rotate_segment(seg, angle, about, rs[i], rs[i + 1], step)
            for i, seg in enumerate(self._segments)
        ]
        return self._with(segs)
