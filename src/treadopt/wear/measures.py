"""What a worn wheel tells: flange measures, hollow, worn area, conicity, limits.

Flange thickness Sd (at 10 mm above the tape circle from the back-face
plane), flange height Sh and qR follow EN 15313 as implemented in
:mod:`treadopt.profiles.measures`.  Hollow depth is the straightedge
measure of the AAR gauge (the false flange on the field side stands above
the lowest point of the tread; US Army TR0655 reproducing the AAR rules,
Fig. 2-9): ``max_s [max_{s' > s} z(s') - z(s)]`` over the tread (field side
of the flange root), zero for a new coned or LM tread whose radius falls
monotonically toward the field side.  Equivalent conicity at 3 mm amplitude
is EN 15302's (:func:`treadopt.contact.conicity.equivalent_conicity`) on the
worn wheel pair against the rail.

Limits (:data:`LIMITS`): no Chinese freight-wheel limit values could be
found (《铁路货车运用维修规程》 and TG/CL224-2016 were not accessible), so the
values are European (Germany, EBO Anlage 6, for wheels of 330-840 mm
diameter, the 840 mm 转K2 wheel's class; Sh for D > 760 mm) and North
American (AAR interchange rules as reproduced in US Army course TR0655;
49 CFR 229.75 for hollow treads, written for locomotives in road service).
They are stated as such wherever they are shown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from treadopt.contact.conicity import equivalent_conicity
from treadopt.errors import InputError, TreadoptError
from treadopt.profiles import measures as pm
from treadopt.profiles.core import Profile

__all__ = ["LIMITS", "Limit", "hollow_depth", "profile_measures", "reprofiling",
           "first_limit", "first_limits", "FLANGE_ANGLE"]

#: Contact angle [rad] where the flange begins: 14 deg, the flange-contact
#: criterion of the wagon model (treadopt.vehicle.wheelrail); wear on the
#: field side of it is tread wear, on the flange side flange (root) wear (LM:
#: at s = -24.7 mm).
FLANGE_ANGLE = math.radians(14.0)


@dataclass(frozen=True)
class Limit:
    """An in-service limit of one measure.

    ``key`` names the measure of :func:`profile_measures`; ``bound`` in mm;
    ``kind`` "min" (condemned below) or "max" (condemned above); ``source``.
    """

    key: str
    bound: float
    kind: str
    source: str

    def reached(self, value: float) -> bool:
        return value < self.bound if self.kind == "min" else value > self.bound


LIMITS = (
    Limit("Sd_mm", 27.5, "min", "EBO Anlage 6 (Germany), wheels 330-840 mm: Sd >= 27.5 mm "
          "(Chinese freight value not found)"),
    Limit("Sh_mm", 36.0, "max", "EBO Anlage 6 (Germany), wheels > 760 mm: Sh <= 36 mm "
          "(Chinese freight value not found)"),
    Limit("qR_mm", 6.5, "min", "EBO Anlage 6 (Germany): qR >= 6.5 mm (Chinese freight value "
          "not found)"),
    Limit("Sh_mm", 38.1, "max", "AAR interchange rules (US Army TR0655): high flange at 1 1/2 in"),
    Limit("hollow_mm", 7.94, "max", "49 CFR 229.75 (US, locomotives in road service): tread "
          "worn hollow 5/16 in; no freight-wagon value found"),
)


def _flange_split(profile: Profile, step: float = 1e-4) -> float:
    """s [m] of the profile where its slope angle first exceeds FLANGE_ANGLE,
    walking from the tape circle toward the flange tip."""
    s_tip, _ = pm.flange_tip(profile)
    s = np.arange(0.0, s_tip, -step)
    steep = np.flatnonzero(-np.asarray(profile.slope(s)) > math.tan(FLANGE_ANGLE))
    return float(s[steep[0]]) if steep.size else float(s_tip)


def hollow_depth(profile: Profile, step: float = 1e-4) -> float:
    """Hollow (straightedge) depth [m] of the tread: see the module docstring."""
    s0 = _flange_split(profile)
    s = np.arange(s0, profile.s_max, step)
    z = np.asarray(profile.height(s))
    # highest point on the field side of every s (running maximum from the field end)
    field_max = np.maximum.accumulate(z[::-1])[::-1]
    return float(max(0.0, (field_max - z).max()))


def conicity_3mm(contact) -> float:
    """EN 15302 equivalent conicity at 3 mm from a WheelsetContact's Δr table."""
    y = contact.y0 + contact.dy * np.arange(contact.delta_r.size)
    keep = np.abs(y) <= 0.015
    return float(equivalent_conicity(y[keep], contact.delta_r[keep], 0.003))


def profile_measures(profile: Profile, new: Profile, grid: np.ndarray) -> dict:
    """Measures of a worn wheel [mm, mm^2] against its new profile.

    Returns Sd_mm, Sh_mm, qR_mm, hollow_mm, worn_area_mm2 (area between new
    and worn on the grid), max_wear_mm, tread_wear_mm and flange_wear_mm (the
    largest radial wear on the field / flange side of the flange root).  A
    flange measure that does not exist on the worn shape (e.g. a flange worn
    below the measuring height) is NaN, shown as null in JSON, never a number.
    """
    if not isinstance(profile, Profile):
        raise InputError("profile", profile, "a wheel Profile")
    out = {}
    for key, fn in (("Sd_mm", pm.flange_thickness), ("Sh_mm", pm.flange_height),
                    ("qR_mm", pm.qr), ("hollow_mm", hollow_depth)):
        try:
            out[key] = 1e3 * float(fn(profile))
        except (TreadoptError, ValueError):  # e.g. a flange worn below the measuring height
            out[key] = math.nan
    wear = np.asarray(new.height(grid)) - np.asarray(profile.height(grid))
    split = _flange_split(new)
    out["worn_area_mm2"] = 1e6 * float(np.trapezoid(wear, grid))
    out["max_wear_mm"] = 1e3 * float(wear.max())
    out["tread_wear_mm"] = 1e3 * float(wear[grid >= split].max())
    out["flange_wear_mm"] = 1e3 * float(wear[grid < split].max())
    return out


def reprofiling(profile: Profile, new: Profile, grid: np.ndarray) -> dict:
    """Material a re-profiling back to the new shape removes.

    The new shape is cut at the largest radius that lies nowhere outside the
    worn profile: radius loss ``dr = max_s (z_new - z_worn)`` over the grid;
    the turned-off cross-section is ``int (z_worn - z_new + dr) ds``.
    Returns radius_loss_mm, diameter_loss_mm and removed_area_mm2 (turned
    off, the wear itself not included).
    """
    zn = np.asarray(new.height(grid))
    zw = np.asarray(profile.height(grid))
    dr = float(max(0.0, (zn - zw).max()))
    removed = float(np.trapezoid(zw - (zn - dr), grid))
    return {"radius_loss_mm": 1e3 * dr, "diameter_loss_mm": 2e3 * dr,
            "removed_area_mm2": 1e6 * removed}


def first_limit(history: list[dict], limits=LIMITS):
    """(mileage [km], limit, value) of the first limit reached in a history of
    measures (each a dict with ``mileage_km`` and the measure keys), linearly
    interpolated between steps; None if none is reached."""
    best = None
    for lim in limits:
        prev = None
        for rec in history:
            v = rec.get(lim.key)
            if v is None or not math.isfinite(v):
                continue
            if lim.reached(v):
                km = rec["mileage_km"]
                if prev is not None and prev[1] != v:
                    f = (lim.bound - prev[1]) / (v - prev[1])
                    km = prev[0] + f * (rec["mileage_km"] - prev[0])
                if best is None or km < best[0]:
                    best = (km, lim, v)
                break
            prev = (rec["mileage_km"], v)
    return best


def first_limits(records: list[dict], limits=LIMITS) -> dict:
    """:func:`first_limit` of each wheel of a wear history's records (each with
    ``mileage_km`` and the measures of ``left`` and ``right``):
    ``{"left": hit or None, "right": hit or None}``."""
    return {side: first_limit([{"mileage_km": r["mileage_km"], **r[side]} for r in records],
                              limits)
            for side in ("left", "right")}
