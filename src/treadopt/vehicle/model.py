"""Assembly of the numba arrays of the wagon model from the parameters.

:func:`assemble` packs a :class:`~treadopt.vehicle.parameters.WagonParameters`
and the run settings into the parameter vector (layout.P_*), the mass vector
(locked coordinates have zero inverse mass), the static preloads of every
force element and the initial (static-equilibrium) state.

Static load path on level track (computed; statically determinate for the
symmetric wagon): each bogie carries half the car-body weight, of which the
two side bearings take their preload and the centre plate the rest; each
spring nest carries half of (bogie share + bolster weight); each axle box half
of (nest + side frame); each wheel half of (2 boxes + wheelset).  The element
preloads are set to these forces, so the nominal configuration is the exact
static equilibrium (wedge and yaw sliders unloaded), lowered by the Hertz
approach of the static wheel load.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from treadopt.errors import InputError
from treadopt.vehicle.contact_data import WheelsetContact
from treadopt.vehicle.layout import (
    CT_COS,
    CT_GH,
    CT_H,
    CT_R,
    LAW_LINEAR_FIXED,
    N_PAR,
    N_WHEELSETS,
    NQ,
    NU,
    NX,
    P_CBL,
    P_CCPY,
    P_CCPZ,
    P_CN,
    P_CPZ,
    P_CRY,
    P_CRZ,
    P_DJ,
    P_DS,
    P_DSB,
    P_DYT,
    P_E,
    P_F11,
    P_F22,
    P_FCP0,
    P_FN0,
    P_FP0,
    P_FSB0,
    P_FWS0,
    P_G,
    P_GPX,
    P_GPY,
    P_GSH,
    P_HB,
    P_HC,
    P_HCP,
    P_HFL,
    P_HSF,
    P_HSP,
    P_IBX,
    P_IBZ,
    P_ICX,
    P_ICY,
    P_ICZ,
    P_ISY,
    P_ISZ,
    P_IWX,
    P_IWY,
    P_IWZ,
    P_KA,
    P_KBAR,
    P_KBL,
    P_KCPY,
    P_KCPZ,
    P_KPS,
    P_KPSI,
    P_KPX,
    P_KPY,
    P_KPZ,
    P_KRY,
    P_KRZ,
    P_KS,
    P_KSB,
    P_KSBS,
    P_KSX,
    P_KSY,
    P_KSZ,
    P_KWST,
    P_KWZ,
    P_LAW,
    P_LC,
    P_LCB,
    P_LPEND,
    P_LT,
    P_MB,
    P_MC,
    P_MRY,
    P_MRZ,
    P_MSF,
    P_MU,
    P_MUCP,
    P_MUP,
    P_MUSB,
    P_MUW,
    P_MW,
    P_NU,
    P_NY,
    P_R0,
    P_RAIL,
    P_RCP,
    P_TANB,
    P_TDX,
    P_TN,
    P_TSB,
    P_TX0,
    P_V,
    P_VN,
    P_VREG,
    P_VV0,
    P_VX0,
    P_X0,
    P_Y0,
    RAIL0,
)
from treadopt.vehicle.parameters import WagonParameters

#: Velocity scale [m/s] of the smooth sign that selects the wedge normal
#: force of compression or extension (handbook §4.3 regularisation).
WEDGE_DIRECTION_VELOCITY = 1.0e-2


@dataclass(frozen=True)
class StaticLoads:
    """Static forces of the load path on level track [N]."""

    centre_plate: float  # per rim contact point (2 per bogie)
    side_bearing: float  # per bearing
    spring_nest: float  # per bogie side
    wedge_spring: float  # per bogie side (part of the nest)
    axle_box: float  # per box
    wheel: float  # per wheel


def static_loads(wagon: WagonParameters) -> StaticLoads:
    """Static load path of the symmetric wagon on level track [N].

    Computed by statics (module docstring); the wheel load equals the total
    weight / 8 (handbook dynamics.md §2.2: 29.87 kN for the paper's wagon).
    """
    g = wagon.gravity
    half_body = 0.5 * wagon.carbody_mass * g
    cp = 0.5 * (half_body - 2.0 * wagon.side_bearing_preload)
    nest = 0.5 * (half_body + wagon.bolster_mass * g)
    box = 0.5 * (nest + wagon.sideframe_mass * g)
    wheel = box + 0.5 * wagon.wheelset_mass * g
    wedge = nest * wagon.wedge_spring_stiffness / wagon.spring_vertical_stiffness
    return StaticLoads(cp, wagon.side_bearing_preload, nest, wedge, box, wheel)


@dataclass(frozen=True, eq=False)
class ModelArrays:
    """Everything the integrator needs, as plain arrays."""

    par: np.ndarray
    mass: np.ndarray
    inv_mass: np.ndarray
    ctab: np.ndarray
    x0: np.ndarray  # initial state (NX,)
    u0: np.ndarray  # initial sliders (NU,)
    loads: StaticLoads


def _mass_vectors(wagon: WagonParameters, flexible_rails: bool):
    mass = np.zeros(NQ)
    w = wagon
    body = [
        (0, (0.0, w.carbody_mass, w.carbody_mass, w.carbody_roll_inertia,
             w.carbody_pitch_inertia, w.carbody_yaw_inertia)),
    ]
    for j in range(2):
        body.append((1 + j, (0.0, w.bolster_mass, w.bolster_mass, w.bolster_roll_inertia,
                             0.0, w.bolster_yaw_inertia)))
        for s in range(2):
            body.append((3 + 2 * j + s, (w.sideframe_mass, w.sideframe_mass, w.sideframe_mass,
                                         0.0, w.sideframe_pitch_inertia,
                                         w.sideframe_yaw_inertia)))
    for k in range(4):
        body.append((7 + k, (0.0, w.wheelset_mass, w.wheelset_mass, w.wheelset_roll_inertia,
                             w.wheelset_spin_inertia, w.wheelset_yaw_inertia)))
    for b, ms in body:
        mass[6 * b : 6 * b + 6] = ms
    if flexible_rails:
        for k in range(4 * N_WHEELSETS // 2):
            mass[RAIL0 + 2 * k] = w.rail_lateral_mass
            mass[RAIL0 + 2 * k + 1] = w.rail_vertical_mass
    inv = np.where(mass > 0.0, 1.0 / np.where(mass > 0.0, mass, 1.0), 0.0)
    return mass, inv


def pack_parameters(wagon: WagonParameters, speed: float, creep_law: int,
                    flexible_rails: bool, polach_k=(1.0, 1.0),
                    fixed_creep=(0.0, 0.0)) -> np.ndarray:
    """Packed parameter vector (layout.P_*) for a wagon at ``speed`` [m/s]."""
    w = wagon
    loads = static_loads(w)
    p = np.zeros(N_PAR)
    p[P_V] = speed
    p[P_G] = w.gravity
    p[P_R0] = w.wheel_radius
    p[P_LC] = 0.5 * w.bogie_centre_distance
    p[P_LT] = 0.5 * w.wheelbase
    p[P_DJ] = 0.5 * w.journal_span
    p[P_DS] = 0.5 * w.spring_span
    p[P_DSB] = 0.5 * w.side_bearing_span
    p[P_RCP] = w.centre_plate_radius
    p[P_HC] = w.carbody_cog_height
    p[P_HB] = w.bolster_cog_height
    p[P_HSF] = w.sideframe_cog_height
    p[P_HSP] = w.spring_height
    p[P_HCP] = w.centre_plate_height
    p[P_HFL] = w.floor_height
    p[P_MC] = w.carbody_mass
    p[P_MB] = w.bolster_mass
    p[P_MSF] = w.sideframe_mass
    p[P_MW] = w.wheelset_mass
    p[P_ICX] = w.carbody_roll_inertia
    p[P_ICY] = w.carbody_pitch_inertia
    p[P_ICZ] = w.carbody_yaw_inertia
    p[P_IBX] = w.bolster_roll_inertia
    p[P_IBZ] = w.bolster_yaw_inertia
    p[P_ISY] = w.sideframe_pitch_inertia
    p[P_ISZ] = w.sideframe_yaw_inertia
    p[P_IWX] = w.wheelset_roll_inertia
    p[P_IWY] = w.wheelset_spin_inertia
    p[P_IWZ] = w.wheelset_yaw_inertia
    p[P_KSZ] = w.spring_vertical_stiffness
    p[P_KSY] = w.spring_lateral_stiffness
    p[P_KSX] = w.spring_longitudinal_stiffness
    p[P_KWZ] = w.wedge_spring_stiffness
    p[P_TANB] = math.tan(w.wedge_angle)
    p[P_MUW] = w.wedge_friction
    p[P_KWST] = w.wedge_stick_stiffness
    p[P_CBL] = w.bolster_stop_clearance
    p[P_KBL] = w.bolster_stop_stiffness
    p[P_KPZ] = w.primary_vertical_stiffness
    p[P_CPZ] = w.primary_vertical_damping
    p[P_KPX] = w.primary_longitudinal_stiffness
    p[P_KPY] = w.primary_lateral_stiffness
    p[P_MUP] = w.primary_friction
    p[P_GPX] = w.primary_longitudinal_clearance
    p[P_GPY] = w.primary_lateral_clearance
    p[P_KPS] = w.primary_stop_stiffness
    p[P_LPEND] = w.sideframe_pendulum_length
    lcb = w.cross_bracing_half_length
    dj = 0.5 * w.journal_span
    # shear stiffness K of the X brace: K = 2 k_bar (l/L_half)^2 (computed)
    p[P_KBAR] = w.cross_bracing_stiffness * (lcb * lcb + dj * dj) / (2.0 * lcb * lcb)
    p[P_LCB] = lcb
    p[P_KCPZ] = 0.5 * w.centre_plate_vertical_stiffness
    p[P_CCPZ] = 0.5 * w.centre_plate_vertical_damping
    p[P_KCPY] = w.centre_plate_lateral_stiffness
    p[P_CCPY] = w.centre_plate_lateral_damping
    p[P_MUCP] = w.centre_plate_friction
    p[P_KPSI] = w.yaw_stick_stiffness
    p[P_FSB0] = w.side_bearing_preload
    p[P_KSB] = w.side_bearing_stiffness
    p[P_TSB] = w.side_bearing_travel
    p[P_KSBS] = w.side_bearing_solid_stiffness
    p[P_MUSB] = w.side_bearing_friction
    p[P_E] = w.young_modulus
    p[P_NU] = w.poisson_ratio
    p[P_GSH] = w.young_modulus / (2.0 * (1.0 + w.poisson_ratio))
    p[P_MU] = w.friction_coefficient
    p[P_CN] = w.contact_damping
    p[P_KA], p[P_KS] = polach_k
    p[P_LAW] = creep_law
    p[P_F11], p[P_F22] = fixed_creep
    p[P_RAIL] = 1.0 if flexible_rails else 0.0
    p[P_MRY] = w.rail_lateral_mass
    p[P_KRY] = w.rail_lateral_stiffness
    p[P_CRY] = w.rail_lateral_damping
    p[P_MRZ] = w.rail_vertical_mass
    p[P_KRZ] = w.rail_vertical_stiffness
    p[P_CRZ] = w.rail_vertical_damping
    p[P_FCP0] = loads.centre_plate
    p[P_FN0] = loads.spring_nest
    p[P_FWS0] = loads.wedge_spring
    p[P_FP0] = loads.axle_box
    p[P_VREG] = WEDGE_DIRECTION_VELOCITY
    # constant speed unless a profile is packed over it (speed.pack_profile)
    p[P_VN] = 1
    p[P_VX0] = 0.0
    p[P_VV0] = speed
    return p


def stack_contact(contacts: list[WheelsetContact]) -> np.ndarray:
    """(4, n_y, 2, N_CT) array of the 4 wheelsets (common grid required)."""
    if len(contacts) != N_WHEELSETS:
        raise InputError("contact", f"{len(contacts)} wheelsets", f"{N_WHEELSETS}")
    c0 = contacts[0]
    for k, c in enumerate(contacts):
        if c.n_y != c0.n_y or abs(c.y0 - c0.y0) > 1e-12 or abs(c.dy - c0.dy) > 1e-15:
            raise InputError(f"contact[{k}]", f"grid {c.y0}+{c.dy}x{c.n_y}",
                             "the same lateral grid as wheelset 0")
    return np.ascontiguousarray(np.stack([c.array for c in contacts]))


def static_approach(contact: WheelsetContact, wheel_load: float) -> float:
    """Vertical Hertz approach [m] of the centred wheelset under ``wheel_load`` [N]."""
    arr = contact.array
    i0 = int(round(-contact.y0 / contact.dy))
    e = 0.0
    for side in range(2):
        g = arr[i0, side, CT_GH]
        cosd = arr[i0, side, CT_COS]
        # N cos(delta) = P; normal approach = G N^(2/3) = e cos(delta)
        n = wheel_load / cosd
        e += g * n ** (2.0 / 3.0) / cosd - arr[i0, side, CT_H]
    return 0.5 * e


def assemble(wagon: WagonParameters, contacts: list[WheelsetContact], speed: float,
             creep_law: int, flexible_rails: bool = False, *, polach_k=(1.0, 1.0),
             fixed_creep=(0.0, 0.0)) -> ModelArrays:
    """Model arrays of the wagon with the per-wheelset contact data."""
    par = pack_parameters(wagon, speed, creep_law, flexible_rails, polach_k, fixed_creep)
    if creep_law == LAW_LINEAR_FIXED and min(fixed_creep) <= 0.0:
        raise InputError("fixed_creep", fixed_creep, "two creep coefficients > 0 N")
    ctab = stack_contact(contacts)
    c0 = contacts[0]
    par[P_Y0] = c0.y0
    par[P_DYT] = c0.dy
    par[P_NY] = c0.n_y
    mass, inv = _mass_vectors(wagon, flexible_rails)
    loads = static_loads(wagon)
    x0 = np.zeros(NX)
    # all bodies lowered by the mean static Hertz approach (rigid-body shift)
    z0 = -float(np.mean([static_approach(c, loads.wheel) for c in contacts]))
    for b in range(11):
        x0[6 * b + 2] = z0
    # spin perturbation: roll without longitudinal creep on the centred radius
    for k, c in enumerate(contacts):
        i0 = int(round(-c.y0 / c.dy))
        r_c = 0.5 * (c.array[i0, 0, CT_R] + c.array[i0, 1, CT_R])
        x0[NQ + 6 * (7 + k) + 4] = speed / r_c - speed / wagon.wheel_radius
    return ModelArrays(par=par, mass=mass, inv_mass=inv, ctab=ctab, x0=x0,
                       u0=np.zeros(NU), loads=loads)


def set_track(par: np.ndarray, x_grid0: float, dx: float, n: int, x_start: float) -> None:
    """Store the track grid and the start distance in the parameter vector."""
    par[P_TX0] = x_grid0
    par[P_TDX] = dx
    par[P_TN] = n
    par[P_X0] = x_start


__all__ = [
    "ModelArrays", "StaticLoads", "assemble", "pack_parameters", "set_track", "stack_contact",
    "static_approach", "static_loads",
]
