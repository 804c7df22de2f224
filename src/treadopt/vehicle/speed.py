"""Speed of the wagon along the line: constant, or a piecewise-linear profile.

A :class:`SpeedProfile` gives the forward speed V [m/s] as a function of the
car-centre distance x [m] along the line, linear between its break points and
constant beyond the first and the last.  The vehicle model integrates the
distance as a state, ``dx/dt = V(x)``, and takes the longitudinal
acceleration ``a = V dV/dx`` into its moving-frame terms (see
docs/vehicle-model.md §1).  It is how the ramp-down method of the nonlinear
critical speed runs the wagon: start on a limit cycle at a high speed, then
decelerate slowly and read the speed at which the oscillation dies out.

References
----------
.. [1] O. Polach, "On non-linear methods of bogie stability assessment using
   computer simulations", Proc. IMechE Part F 220 (2006) 13-27 (ramp method).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from treadopt.errors import InputError
from treadopt.vehicle.layout import MAX_SPEED_POINTS, P_VN, P_VV0, P_VX0

#: Largest speed accepted [m/s] (500 km/h); beyond it the model is meaningless.
MAX_SPEED = 500.0 / 3.6


@dataclass(frozen=True, eq=False)
class SpeedProfile:
    """Forward speed [m/s] against car-centre distance [m], piecewise linear.

    Parameters
    ----------
    distance : array (n,), m, strictly increasing break points (1 <= n <= 32).
    speed : array (n,), m/s, in (0, 138.9] (500 km/h) at every break point.

    Examples
    --------
    >>> SpeedProfile.constant(25.0).at(100.0)
    25.0
    >>> ramp = SpeedProfile.ramp(40.0, 20.0, start=200.0, length=2000.0)
    >>> ramp.at(0.0), ramp.at(1200.0), ramp.at(5000.0)
    (40.0, 30.0, 20.0)
    """

    distance: np.ndarray
    speed: np.ndarray

    def __post_init__(self) -> None:
        x = np.atleast_1d(np.asarray(self.distance, dtype=float))
        v = np.atleast_1d(np.asarray(self.speed, dtype=float))
        if x.ndim != 1 or v.shape != x.shape or not 1 <= x.size <= MAX_SPEED_POINTS:
            raise InputError("speed profile", f"{x.size} distances, {v.size} speeds",
                             f"1 to {MAX_SPEED_POINTS} matching break points")
        if not np.all(np.isfinite(x)) or np.any(np.diff(x) <= 0.0):
            raise InputError("speed profile distance", x.tolist(),
                             "finite and strictly increasing [m]")
        bad = ~(np.isfinite(v) & (v > 0.0) & (v <= MAX_SPEED))
        if bad.any():
            raise InputError("speed profile speed", float(v[bad][0]),
                             f"(0, {MAX_SPEED:.2f}] m/s ((0, 500] km/h)")
        x.setflags(write=False)
        v.setflags(write=False)
        object.__setattr__(self, "distance", x)
        object.__setattr__(self, "speed", v)

    # ------------------------------------------------------------ constructors
    @classmethod
    def constant(cls, speed: float) -> SpeedProfile:
        """The same speed [m/s] everywhere."""
        return cls(np.array([0.0]), np.array([float(speed)]))

    @classmethod
    def ramp(cls, v_start: float, v_end: float, start: float, length: float) -> SpeedProfile:
        """``v_start`` up to distance ``start``, linear to ``v_end`` over ``length`` [m],
        then ``v_end``.  The deceleration is ``(v_start**2 - v_end**2) / (2 length)``."""
        if not (math.isfinite(length) and length > 0.0):
            raise InputError("ramp length", length, "> 0 m")
        return cls(np.array([float(start), float(start) + float(length)]),
                   np.array([float(v_start), float(v_end)]))

    @classmethod
    def deceleration(cls, v_start: float, v_end: float, start: float,
                     rate: float) -> SpeedProfile:
        """Ramp from ``v_start`` to ``v_end`` at a mean deceleration ``rate`` [m/s^2].

        The profile is linear in distance, so the deceleration ``V dV/dx``
        falls in proportion to the speed; ``rate`` is its mean over the ramp
        (the ramp length is ``(v_start**2 - v_end**2) / (2 rate)``).
        """
        if not (math.isfinite(rate) and rate > 0.0):
            raise InputError("deceleration rate", rate, "> 0 m/s^2")
        if not v_end < v_start:
            raise InputError("v_end", v_end, f"< v_start = {v_start} m/s (a deceleration)")
        return cls.ramp(v_start, v_end, start, (v_start**2 - v_end**2) / (2.0 * rate))

    # ------------------------------------------------------------ evaluation
    @property
    def is_constant(self) -> bool:
        return bool(np.all(self.speed == self.speed[0]))

    def at(self, x: float | np.ndarray) -> float | np.ndarray:
        """Speed [m/s] at distance ``x`` [m]."""
        out = np.interp(x, self.distance, self.speed)
        return float(out) if np.ndim(out) == 0 else out

    def slope(self, x: float) -> float:
        """dV/dx [1/s] at ``x`` (right-continuous)."""
        xs, vs = self.distance, self.speed
        if x < xs[0] or x >= xs[-1] or xs.size < 2:
            return 0.0
        i = int(np.searchsorted(xs, x, side="right")) - 1
        return float((vs[i + 1] - vs[i]) / (xs[i + 1] - xs[i]))

    def min_speed(self, x0: float, x1: float) -> float:
        """Lowest speed [m/s] on [x0, x1]."""
        inside = self.speed[(self.distance > x0) & (self.distance < x1)]
        return float(min(self.at(x0), self.at(x1), *inside.tolist()))

    def _knots(self, x0: float, x1: float) -> np.ndarray:
        inner = self.distance[(self.distance > x0) & (self.distance < x1)]
        return np.concatenate(([x0], inner, [x1]))

    def time_between(self, x0: float, x1: float) -> float:
        """Time [s] to run from ``x0`` to ``x1 >= x0`` (exact for the linear pieces)."""
        if x1 < x0:
            raise InputError("x1", x1, f">= x0 = {x0} m")
        knots = self._knots(x0, x1)
        t = 0.0
        for a, b in zip(knots[:-1], knots[1:], strict=True):
            va, vb = self.at(a), self.at(b)
            k = (vb - va) / (b - a) if b > a else 0.0
            t += (b - a) / va if abs(k) < 1e-12 else math.log(vb / va) / k
        return t

    def position_after(self, x0: float, duration: float) -> float:
        """Distance [m] reached ``duration`` seconds after passing ``x0``
        (negative durations run backwards)."""
        x, t = float(x0), float(duration)
        direction = 1.0 if t >= 0.0 else -1.0
        t = abs(t)
        for _ in range(2 * MAX_SPEED_POINTS + 2):
            if t <= 0.0:
                break
            # next break point in the running direction (or none)
            if direction > 0:
                ahead = self.distance[self.distance > x + 1e-12]
            else:
                ahead = self.distance[self.distance < x - 1e-12]
            v0 = self.at(x)
            k = self.slope(x if direction > 0 else np.nextafter(x, -np.inf)) * direction
            # x(t) = x + direction (v0 / k)(exp(k t) - 1) on a linear piece
            if abs(k) < 1e-12:
                step = v0 * t
            else:
                step = v0 / k * (math.exp(k * t) - 1.0)
            if ahead.size:
                nxt = ahead[0] if direction > 0 else ahead[-1]
                gap = abs(nxt - x)
                if step >= gap:
                    t -= self.time_between(*sorted((x, float(nxt))))
                    x = float(nxt)
                    continue
            return float(x + direction * step)
        return float(x)


    def positions(self, x0: float, times: np.ndarray) -> np.ndarray:
        """Distances [m] at ``times`` [s] (>= 0, increasing) after passing ``x0``."""
        t = np.asarray(times, dtype=float)
        if self.is_constant:
            return x0 + self.speed[0] * t
        knots = self.distance[self.distance > x0]
        starts = np.concatenate(([x0], knots))
        t_starts = np.concatenate(([0.0], np.cumsum(
            [self.time_between(a, b) for a, b in zip(starts[:-1], starts[1:], strict=True)])))
        seg = np.clip(np.searchsorted(t_starts, t, side="right") - 1, 0, starts.size - 1)
        xs, dt = starts[seg], t - t_starts[seg]
        v0 = self.at(xs)
        k = np.array([self.slope(float(x)) for x in starts])[seg]
        flat = np.abs(k) < 1e-12
        step = np.where(flat, v0 * dt, v0 / np.where(flat, 1.0, k) * np.expm1(k * dt))
        return xs + step


def pack_profile(profile: SpeedProfile, par: np.ndarray) -> None:
    """Store the break points in the packed parameter vector (layout.P_V*)."""
    n = profile.distance.size
    par[P_VN] = n
    par[P_VX0 : P_VX0 + n] = profile.distance
    par[P_VV0 : P_VV0 + n] = profile.speed


def as_profile(speed: float | SpeedProfile) -> SpeedProfile:
    """A SpeedProfile from a constant speed [m/s] or a profile (validated)."""
    if isinstance(speed, SpeedProfile):
        return speed
    if isinstance(speed, bool) or not isinstance(speed, int | float | np.floating):
        raise InputError("speed", speed, f"a speed in (0, {MAX_SPEED:.2f}] m/s or a SpeedProfile")
    if not (math.isfinite(speed) and 0.0 < speed <= MAX_SPEED):
        raise InputError("speed", speed, f"(0, {MAX_SPEED:.2f}] m/s ((0, 500] km/h)")
    return SpeedProfile.constant(float(speed))


__all__ = ["MAX_SPEED", "MAX_SPEED_POINTS", "SpeedProfile", "as_profile", "pack_profile"]
