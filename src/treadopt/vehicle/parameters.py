"""Parameters of the freight wagon with two three-piece bogies.

The default wagon is the paper's (Table 2: masses, bogie-centre distance,
wheelbase, spring span, cross-bracing stiffness, wheel radius); every other
value comes from the handbook's Chinese freight-wagon parameter sets
(dynamics.md §4.2, 转8A/转K2-type) or, where no published value exists, is a
stated engineering assumption.  The ``source`` of each field says which.

All values are SI (kg, m, N/m, N·s/m, kg·m², rad).  Per-side elements
(spring nest, wedge pair, side bearing) are given per side of one bogie;
primary elements per axle box.

References
----------
.. [1] Paper: "Wheel Profile Optimization of Speed-up Freight Train Based on
   Multi-population Genetic Algorithm", Table 2.
.. [2] treadopt reference handbook, dynamics.md §4.2 (VTCM parameter set,
   转8A-type empty wagon), §4.3 (force elements), §5.2 (check case).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from treadopt.errors import InputError

_HB42 = "handbook dynamics.md §4.2 (转8A/VTCM set)"
_PAPER = "paper Table 2"
_ASSUME = "assumption (no published 转K2 value; order of magnitude)"


def _p(default: float, unit: str, lo: float, hi: float, source: str, *, strict_lo=False):
    """A parameter field with unit, valid range [lo, hi] and source."""
    return field(
        default=default,
        metadata={"unit": unit, "lo": lo, "hi": hi, "source": source, "strict_lo": strict_lo},
    )


def _pos(default: float, unit: str, hi: float, source: str):
    """A strictly positive parameter."""
    return _p(default, unit, 0.0, hi, source, strict_lo=True)


@dataclass(frozen=True)
class WagonParameters:
    """All parameters of the wagon model (SI units; see field metadata).

    Construct with keyword overrides, ``WagonParameters(carbody_mass=20e3)``,
    or from a TOML file with :func:`treadopt.vehicle.config.load_wagon`.
    Every value is range-checked on construction; an impossible value raises
    :class:`~treadopt.errors.InputError` naming the parameter.
    """

    # --- masses and inertias -------------------------------------------------
    carbody_mass: float = _pos(17500.0, "kg", 2e5, _PAPER)
    carbody_roll_inertia: float = _pos(
        3.19e4, "kg m2", 1e7, "handbook §4.2 empty wagon 2.66e4 scaled by mass ratio 17500/14600"
    )
    carbody_pitch_inertia: float = _pos(
        3.19e5, "kg m2", 1e8, "handbook §4.2 empty wagon 2.66e5 scaled by mass ratio"
    )
    carbody_yaw_inertia: float = _pos(
        3.40e5, "kg m2", 1e8, "handbook §4.2 empty wagon 2.84e5 scaled by mass ratio"
    )
    bolster_mass: float = _pos(373.5, "kg", 5e3, _PAPER)
    bolster_roll_inertia: float = _pos(190.0, "kg m2", 1e4, "assumed equal to JBz, " + _HB42)
    bolster_yaw_inertia: float = _pos(190.0, "kg m2", 1e4, "JBz, " + _HB42)
    sideframe_mass: float = _pos(373.5, "kg", 5e3, _PAPER)
    sideframe_pitch_inertia: float = _pos(100.0, "kg m2", 1e4, "J1y, " + _HB42)
    sideframe_yaw_inertia: float = _pos(80.0, "kg m2", 1e4, "J1z, " + _HB42)
    wheelset_mass: float = _pos(1154.0, "kg", 5e3, _PAPER)
    wheelset_roll_inertia: float = _pos(740.0, "kg m2", 1e4, "Jwx, " + _HB42)
    wheelset_spin_inertia: float = _pos(100.0, "kg m2", 1e3, "Jwy, " + _HB42)
    wheelset_yaw_inertia: float = _pos(740.0, "kg m2", 1e4, "Jwz, " + _HB42)

    # --- geometry ------------------------------------------------------------
    bogie_centre_distance: float = _pos(11.7, "m", 30.0, _PAPER)
    wheelbase: float = _pos(1.75, "m", 4.0, _PAPER)
    wheel_radius: float = _pos(0.42, "m", 0.7, _PAPER)
    spring_span: float = _pos(1.956, "m", 2.5, _PAPER + " (suspension span)")
    journal_span: float = _pos(1.956, "m", 2.5, "RD2 journal spacing, handbook §4.1 (unverified)")
    carbody_cog_height: float = _pos(1.50, "m", 4.0, _ASSUME + ": empty gondola, above rail")
    bolster_cog_height: float = _pos(0.58, "m", 1.5, _ASSUME)
    sideframe_cog_height: float = _pos(0.45, "m", 1.5, _ASSUME)
    spring_height: float = _pos(0.44, "m", 1.5, _ASSUME + ": spring-nest mid height")
    centre_plate_height: float = _pos(0.69, "m", 1.5, _ASSUME)
    centre_plate_radius: float = _pos(0.1775, "m", 0.3, "355 mm diameter, handbook §4.3")
    side_bearing_span: float = _pos(1.52, "m", 2.5, "handbook §4.3 (转K2/转K6, about 1520 mm)")
    floor_height: float = _pos(1.10, "m", 3.0, _ASSUME + ": car floor above rail")
    cross_bracing_half_length: float = _pos(
        0.35, "m", 0.9, _ASSUME + ": longitudinal half spacing of the brace joints"
    )

    # --- central suspension (per side of a bogie) ----------------------------
    spring_vertical_stiffness: float = _pos(5.32e6, "N/m", 1e8, "Ksz, " + _HB42)
    spring_lateral_stiffness: float = _pos(4.14e6, "N/m", 1e8, "Ksy, " + _HB42)
    spring_longitudinal_stiffness: float = _pos(4.14e6, "N/m", 1e8, "Ksx, " + _HB42)
    wedge_spring_stiffness: float = _pos(
        7.69e5, "N/m", 1e7, "Ksz1, " + _HB42 + " read as the wedge-spring part of Ksz"
    )
    wedge_angle: float = _p(
        math.radians(40.0), "rad", math.radians(10.0), math.radians(70.0),
        "handbook §4.3 (30-45 deg, unverified)",
    )
    wedge_friction: float = _p(0.35, "-", 0.0, 0.8, "column friction, handbook §4.3 (0.3-0.4)")
    wedge_stick_stiffness: float = _pos(
        5.0e6, "N/m", 1e9, _ASSUME + ": contact/wedge compliance in stick"
    )
    bolster_stop_clearance: float = _p(0.010, "m", 0.0, 0.05, _ASSUME + ": gib clearance")
    bolster_stop_stiffness: float = _pos(2.0e7, "N/m", 1e9, _ASSUME)

    # --- primary: bearing adapter in the pedestal (per axle box) -------------
    primary_vertical_stiffness: float = _pos(
        2.0e8, "N/m", 1e10, _ASSUME + ": rigid steel adapter (handbook §4.2 Kpz = rigid)"
    )
    primary_vertical_damping: float = _p(2.0e4, "N s/m", 0.0, 1e7, _ASSUME + ": contact damping")
    primary_longitudinal_stiffness: float = _pos(
        1.0e7, "N/m", 1e9, "stick stiffness, handbook §5.2 check case (10 MN/m per box)"
    )
    primary_lateral_stiffness: float = _pos(
        2.5e6, "N/m", 1e9, "stick stiffness, handbook §5.2 check case (5 MN/m per wheelset)"
    )
    primary_friction: float = _p(0.30, "-", 0.0, 1.0, _ASSUME + ": adapter crown, steel on steel")
    primary_longitudinal_clearance: float = _p(0.002, "m", 0.0, 0.02, _ASSUME)
    primary_lateral_clearance: float = _p(0.005, "m", 0.0, 0.03, _ASSUME)
    primary_stop_stiffness: float = _pos(5.0e7, "N/m", 1e10, _ASSUME)
    sideframe_pendulum_length: float = _p(
        0.0, "m", 0.0, 1.0,
        "side-frame lateral pendulum (gravitational stiffness box load / length per box) "
        "instead of the lateral adapter stick; 0 = off (elasto-slip adapter); the "
        "lateral clearance stop then limits the swing; length an estimate (docs §7)",
    )

    # --- cross-bracing -------------------------------------------------------
    cross_bracing_stiffness: float = _pos(14.8e6, "N/m", 1e9, _PAPER + " (shear stiffness)")

    # --- centre plate and side bearings (per bogie / per bearing) -----------
    centre_plate_vertical_stiffness: float = _pos(
        2.0e8, "N/m", 1e10, _ASSUME + ": steel contact (stiff)"
    )
    centre_plate_vertical_damping: float = _p(1.0e5, "N s/m", 0.0, 1e8, _ASSUME)
    centre_plate_lateral_stiffness: float = _pos(
        5.0e7, "N/m", 1e10, _ASSUME + ": lateral constraint by the plate rim"
    )
    centre_plate_lateral_damping: float = _p(5.0e4, "N s/m", 0.0, 1e8, _ASSUME)
    centre_plate_friction: float = _p(0.30, "-", 0.0, 1.0, "handbook §4.3 (0.2-0.4)")
    yaw_stick_stiffness: float = _pos(
        2.0e6, "N m/rad", 1e9, _ASSUME + ": torsional stick stiffness of plate + bearings"
    )
    side_bearing_preload: float = _p(4.0e3, "N", 0.0, 5e4, "handbook §4.3 (a few kN)")
    side_bearing_stiffness: float = _pos(1.0e6, "N/m", 1e9, "handbook §4.3 (order 1 MN/m)")
    side_bearing_travel: float = _p(0.012, "m", 0.0, 0.05, _ASSUME + ": travel to solid")
    side_bearing_solid_stiffness: float = _pos(5.0e7, "N/m", 1e10, _ASSUME)
    side_bearing_friction: float = _p(0.30, "-", 0.0, 1.0, "handbook §4.3 (0.2-0.4)")

    # --- wheel-rail contact --------------------------------------------------
    young_modulus: float = _pos(2.06e11, "Pa", 1e12, "docs/conventions.md material defaults")
    poisson_ratio: float = _p(0.30, "-", 0.0, 0.49, "docs/conventions.md material defaults")
    friction_coefficient: float = _p(0.30, "-", 0.0, 1.0, "docs/conventions.md (mu = 0.3)")
    contact_damping: float = _p(
        1.0e5, "N s/m", 0.0, 1e7, _ASSUME + ": normal contact damping, zeta about 0.07"
    )

    # --- optional lumped rail under each wheel (moves with the wheel) --------
    rail_lateral_mass: float = _pos(150.0, "kg", 1e4, _ASSUME + ": effective rail + sleeper")
    rail_lateral_stiffness: float = _pos(4.0e7, "N/m", 1e10, _ASSUME)
    rail_lateral_damping: float = _p(2.0e5, "N s/m", 0.0, 1e8, _ASSUME)
    rail_vertical_mass: float = _pos(150.0, "kg", 1e4, _ASSUME)
    rail_vertical_stiffness: float = _pos(8.0e7, "N/m", 1e10, _ASSUME)
    rail_vertical_damping: float = _p(3.0e5, "N s/m", 0.0, 1e8, _ASSUME)

    gravity: float = _pos(9.81, "m/s2", 20.0, "standard value used by the handbook §2.2")

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            meta = f.metadata
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise InputError(f.name, value, "a real number", f"unit {meta['unit']}")
            lo, hi = meta["lo"], meta["hi"]
            bad_lo = value <= lo if meta["strict_lo"] else value < lo
            if not math.isfinite(value) or bad_lo or value > hi:
                rng = f"({lo}, {hi}]" if meta["strict_lo"] else f"[{lo}, {hi}]"
                raise InputError(f.name, value, f"{rng} {meta['unit']}")
            object.__setattr__(self, f.name, float(value))
        self._check_consistency()

    def _check_consistency(self) -> None:
        w_half = 0.5 * self.carbody_mass * self.gravity
        if 2.0 * self.side_bearing_preload >= w_half:
            raise InputError(
                "side_bearing_preload", self.side_bearing_preload,
                f"< {w_half / 2:.0f} N (half the car-body load per bogie side)",
                "the centre plate would carry no load",
            )
        if self.wedge_friction >= math.tan(self.wedge_angle):
            raise InputError(
                "wedge_friction", self.wedge_friction,
                f"< tan(wedge_angle) = {math.tan(self.wedge_angle):.3f}", "the wedge would lock",
            )
        if self.wedge_spring_stiffness >= self.spring_vertical_stiffness:
            raise InputError(
                "wedge_spring_stiffness", self.wedge_spring_stiffness,
                f"< spring_vertical_stiffness = {self.spring_vertical_stiffness}",
                "wedge springs are part of the spring nest",
            )
        if 0.0 < self.sideframe_pendulum_length < 0.05:
            raise InputError(
                "sideframe_pendulum_length", self.sideframe_pendulum_length,
                "0 (off) or [0.05, 1.0] m", "a shorter pendulum is not a side frame",
            )
        if self.cross_bracing_half_length >= 0.5 * self.wheelbase:
            raise InputError(
                "cross_bracing_half_length", self.cross_bracing_half_length,
                f"< wheelbase/2 = {0.5 * self.wheelbase}",
            )
        if self.centre_plate_radius >= 0.5 * self.side_bearing_span:
            raise InputError(
                "centre_plate_radius", self.centre_plate_radius,
                f"< side_bearing_span/2 = {0.5 * self.side_bearing_span}",
            )

    # --- derived quantities ----------------------------------------------------
    @property
    def total_mass(self) -> float:
        """Mass of the whole wagon [kg] (car body + 2 bogies)."""
        bogie = 2 * self.sideframe_mass + self.bolster_mass + 2 * self.wheelset_mass
        return self.carbody_mass + 2 * bogie

    @property
    def static_wheel_load(self) -> float:
        """Static vertical wheel load of the symmetric wagon on level track [N]."""
        return self.total_mass * self.gravity / 8.0

    def replace(self, **changes: float) -> WagonParameters:
        """A copy with some parameters changed (validated)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise InputError("parameter", sorted(unknown)[0], "a WagonParameters field name")
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return WagonParameters(**values)

    @classmethod
    def describe(cls) -> list[tuple[str, float, str, str]]:
        """(name, default, unit, source) of every parameter, for documentation."""
        return [
            (f.name, f.default, f.metadata["unit"], f.metadata["source"]) for f in fields(cls)
        ]


#: The paper's wagon (alias used throughout the package).
Wagon = WagonParameters
