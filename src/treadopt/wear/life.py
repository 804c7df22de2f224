"""The re-profiling interval and the wheel's life in km.

The re-profiling interval is the mileage at which the first in-service limit
of :data:`treadopt.wear.measures.LIMITS` is reached (either wheel, linearly
interpolated between steps, :func:`treadopt.wear.measures.first_limit`).
At that mileage the wheelset is turned back to the new shape; the diameter
it loses (:func:`treadopt.wear.measures.reprofiling`: twice the radius cut,
the wear included) is interpolated at the interval, and the larger of the
two wheels is taken (both wheels of a wheelset are turned to the same
diameter).

The rim allows ``n = floor((D_new - D_last) / dD)`` re-profilings, each
leaving a diameter of at least the last-turning diameter ``D_last``; the
wheel runs one interval new and one after each re-profiling:

    life = (n + 1) x interval

Assumptions (stated in the output): every interval repeats the first (the
turned wheel has the new shape; the effect of the smaller radius on wear is
neglected); the lathe removes nothing beyond the worn profile (no extra cut
for flats, shelling or rolling-contact fatigue, which real turning adds: the
life is an upper bound on this duty); the last interval ends above the
in-service (condemning) diameter, i.e. that limit lies at least one
interval's tread wear below ``D_last``.

Diameters: the 转K2 wheel is 840 mm new (the wagon model's wheel radius
0.42 m, :class:`treadopt.vehicle.parameters.WagonParameters`, from the paper's
Table 2).  No Chinese last-turning or
condemning diameter of that wheel could be found (《铁路货车运用维修规程》 was
not accessible); the default :data:`LAST_TURNING_DIAMETER` is an assumption:
a wheel vendor's maintenance note gives 790 mm as the wear limit of an
860 mm wheel (70 mm of diameter; train-wheels.com, "Train Wheel Maintenance
Procedures"), and the same 70 mm on the 840 mm wheel gives 770 mm.  Give
the operator's value where it is known.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from treadopt.assess._io import json_safe
from treadopt.errors import InputError
from treadopt.wear.measures import LIMITS, first_limits

__all__ = ["NEW_DIAMETER", "LAST_TURNING_DIAMETER", "DIAMETER_SOURCE", "WheelLife",
           "wheel_life"]

#: New wheel diameter of the 转K2 bogie [m].
NEW_DIAMETER = 0.840
#: Last-turning diameter [m] (assumption, see the module docstring).
LAST_TURNING_DIAMETER = 0.770
#: Where the two diameters come from.
DIAMETER_SOURCE = ("new 840 mm: the 转K2 wheel; last turning 770 mm: ASSUMPTION (no Chinese "
                   "freight value found): the 70 mm diameter allowance of an 860 mm wheel "
                   "(790 mm wear limit) quoted by a wheel vendor (train-wheels.com, Train "
                   "Wheel Maintenance Procedures) applied to the 840 mm wheel")


@dataclass(frozen=True)
class WheelLife:
    """Re-profiling interval and wheel life.

    Attributes
    ----------
    interval_km : mileage of the first limit [km] (None: no limit reached).
    limit : the measure that set it ("Sd_mm" ...) and ``side`` the wheel.
    diameter_loss_mm : diameter lost per re-profiling (larger wheel) [mm].
    new_diameter_mm, last_turning_diameter_mm : the rim [mm].
    reprofilings : re-profilings the rim allows.
    life_km : (reprofilings + 1) x interval [km] (None without an interval).
    note : assumptions, or why no life is given.
    """

    interval_km: float | None
    limit: str | None
    side: str | None
    diameter_loss_mm: float | None
    new_diameter_mm: float
    last_turning_diameter_mm: float
    reprofilings: int | None
    life_km: float | None
    note: str
    source: str = DIAMETER_SOURCE

    def to_dict(self) -> dict:
        return json_safe(dict(self.__dict__))


def wheel_life(records, new_diameter: float = NEW_DIAMETER,
               last_turning_diameter: float = LAST_TURNING_DIAMETER,
               limits=LIMITS) -> WheelLife:
    """Interval and life of the wheel from a wear history's records.

    Parameters
    ----------
    records : list of dict (WearHistory.records): ``mileage_km`` and per wheel
        (``left``, ``right``) the measures, including ``diameter_loss_mm``.
    new_diameter, last_turning_diameter : [m], 0.3 <= last < new <= 1.3.
    limits : the in-service limits (default :data:`treadopt.wear.measures.LIMITS`).

    Returns
    -------
    WheelLife (interval and life None when no limit is reached in the records).
    """
    for name, v in (("new_diameter", new_diameter),
                    ("last_turning_diameter", last_turning_diameter)):
        if not (math.isfinite(v) and 0.3 <= v <= 1.3):
            raise InputError(name, v, "[0.3, 1.3] m")
    if not last_turning_diameter < new_diameter:
        raise InputError("last_turning_diameter", last_turning_diameter,
                         f"< new_diameter = {new_diameter} m")
    dn, dl = 1e3 * new_diameter, 1e3 * last_turning_diameter
    hits = [(hit[0], hit[1].key, name) for name, hit in first_limits(records, limits).items()
            if hit is not None]
    if not hits:
        last = records[-1]["mileage_km"] if records else 0.0
        return WheelLife(None, None, None, None, dn, dl, None, None,
                         f"no re-profiling limit reached by {last:.0f} km: the interval is "
                         "longer than the run (run further, or --past-limits)")
    km, key, side = min(hits)
    miles = np.array([r["mileage_km"] for r in records], dtype=float)
    loss = max(float(np.interp(km, miles, [r[s]["diameter_loss_mm"] for r in records]))
               for s in ("left", "right"))
    if not (math.isfinite(loss) and loss > 0.0 and km > 0.0):
        return WheelLife(km, key, side, loss, dn, dl, None, None,
                         "no diameter lost at the limit: no life can be given")
    n = int(math.floor((dn - dl) / loss + 1e-9))
    return WheelLife(km, key, side, loss, dn, dl, n, (n + 1) * km,
                     "life = (re-profilings + 1) x interval; every interval as the first, "
                     "no extra cut for defects (an upper bound on this duty)")
