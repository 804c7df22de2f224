"""The paper's comprehensive dynamic objective (Eqs. 20-21).

    f = w1 f1/5 + w2 f2/3.5 + w3 f3/1 + w4 f4/0.65 + w5 f5/35 kN

f1: max RMS wheelset lateral acceleration on straight track, m/s^2;
f2: ride index W on straight track (car-body lateral, worst floor point);
f3: max |Q/P| in the curve; f4: max dP/P in the curve; f5: max axle lateral
force in the curve, N.  Weights 0.25, 0.15, 0.2, 0.2, 0.2.

References
----------
.. [1] The paper, section 2.2, Eqs. (20)-(21); normalisers from the limits of
   UIC 518 (5 m/s^2, as the paper quotes it, section 5.3) and GB/T 5599-2019
   (W 3.5 "excellent", dP/P 0.65, H = 15 kN + P0/3 = 34.9 kN for the paper's
   wagon, computed from its Table 2 masses).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from treadopt.assess._io import json_safe
from treadopt.assess._result import require_ok
from treadopt.assess.ride import ride_index_from_result
from treadopt.assess.safety import (
    axle_lateral_force_from_result,
    derailment_coefficient_from_result,
    wheel_unloading_ratio_from_result,
)
from treadopt.assess.signals import SignalProcessing
from treadopt.assess.stability import wheelset_acceleration_rms_from_result
from treadopt.errors import InputError

__all__ = [
    "PAPER_WEIGHTS",
    "PAPER_NORMALISERS",
    "OBJECTIVE_TERMS",
    "ObjectiveValue",
    "objective_terms",
    "weighted_objective",
    "paper_objective",
]

#: w1..w5 of the paper's Eq. (21).
PAPER_WEIGHTS = (0.25, 0.15, 0.2, 0.2, 0.2)
#: Normalisers of Eq. (21) in SI: 5 m/s^2, 3.5, 1, 0.65, 35 kN.
PAPER_NORMALISERS = (5.0, 3.5, 1.0, 0.65, 35.0e3)
#: Names of f1..f5.
OBJECTIVE_TERMS = (
    "wheelset_acceleration_rms",
    "ride_index",
    "derailment_coefficient",
    "wheel_unloading_ratio",
    "axle_lateral_force",
)


def _vector(values: object, name: str, positive: bool) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if v.shape != (5,) or not np.all(np.isfinite(v)):
        raise InputError(name, values, "5 finite numbers")
    if positive and np.any(v <= 0):
        raise InputError(name, values, "5 numbers > 0")
    if not positive and np.any(v < 0):
        raise InputError(name, values, "5 numbers >= 0")
    return v


def weighted_objective(
    terms: np.ndarray,
    weights: tuple[float, ...] = PAPER_WEIGHTS,
    normalisers: tuple[float, ...] = PAPER_NORMALISERS,
) -> float:
    """Weighted, normalised sum ``sum_i w_i f_i / n_i`` (the paper's Eq. 21).

    Parameters
    ----------
    terms : array (5,), f1..f5 in SI (f5 in N).
    weights : 5 weights >= 0 (paper: 0.25, 0.15, 0.2, 0.2, 0.2).
    normalisers : 5 normalisers > 0 in the units of f (paper: 5 m/s^2, 3.5,
        1, 0.65, 35e3 N).

    References
    ----------
    .. [1] The paper, Eq. (21).
    """
    f = np.asarray(terms, dtype=float)
    if f.shape != (5,):
        raise InputError("terms", terms, "5 values f1..f5")
    w = _vector(weights, "weights", positive=False)
    n = _vector(normalisers, "normalisers", positive=True)
    return float(np.sum(w * f / n))


@dataclass(frozen=True)
class ObjectiveValue:
    """Value of the paper's objective.

    Attributes
    ----------
    f : float, weighted normalised sum (dimensionless); ``inf`` when a run
        failed (``status`` says which).
    terms : array (5,), f1..f5 in SI (f5 in N; the paper quotes kN).
    weights, normalisers : arrays (5,) used.
    status : "ok" or "<scenario>: <simulation status>".
    """

    f: float
    terms: np.ndarray
    weights: np.ndarray = field(default_factory=lambda: np.asarray(PAPER_WEIGHTS))
    normalisers: np.ndarray = field(default_factory=lambda: np.asarray(PAPER_NORMALISERS))
    status: str = "ok"

    @property
    def f1(self) -> float:
        """Max wheelset lateral acceleration RMS on straight track, m/s^2."""
        return float(self.terms[0])

    @property
    def f2(self) -> float:
        """Ride index W, straight track, car-body lateral."""
        return float(self.terms[1])

    @property
    def f3(self) -> float:
        """Max derailment coefficient Q/P in the curve."""
        return float(self.terms[2])

    @property
    def f4(self) -> float:
        """Max wheel unloading ratio dP/P in the curve."""
        return float(self.terms[3])

    @property
    def f5(self) -> float:
        """Max axle lateral force in the curve, N."""
        return float(self.terms[4])

    @property
    def contributions(self) -> np.ndarray:
        """w_i f_i / n_i of each term (they sum to f)."""
        return self.weights * self.terms / self.normalisers

    def to_dict(self) -> dict:
        """Strict-JSON form (terms by name, SI; inf written as None)."""
        return json_safe(
            {
                "f": self.f,
                "status": self.status,
                "terms": dict(zip(OBJECTIVE_TERMS, self.terms.tolist(), strict=True)),
                "weights": self.weights.tolist(),
                "normalisers": self.normalisers.tolist(),
            }
        )


def objective_terms(
    straight_result: object,
    curve_result: object,
    processing: str | SignalProcessing = "gbt5599",
    curve_section: tuple[float, float] | None = None,
    straight_section: tuple[float, float] | None = None,
) -> np.ndarray:
    """f1..f5 of the paper's Eq. (20) from one straight and one curve run.

    Parameters
    ----------
    straight_result, curve_result : SimulationResult (status "ok").
    processing : processing of the curve safety quantities (f3-f5):
        "gbt5599" (default; the paper processes the curve data "following
        GB/T 5599-2019"), "en14363" or "raw" (instantaneous maxima).
    curve_section, straight_section : (x_start, x_end) distance ranges, m,
        or None for the whole run.

    Returns
    -------
    array (5,), SI (f5 in N).

    References
    ----------
    .. [1] The paper, Eq. (20); f2 is the worst car-body floor point.
    """
    require_ok(straight_result, "straight run")
    require_ok(curve_result, "curve run")
    return np.array(
        [
            wheelset_acceleration_rms_from_result(straight_result, straight_section),
            ride_index_from_result(straight_result, "lateral", straight_section),
            derailment_coefficient_from_result(curve_result, processing, curve_section),
            wheel_unloading_ratio_from_result(curve_result, processing, curve_section),
            axle_lateral_force_from_result(curve_result, processing, curve_section),
        ]
    )


def paper_objective(
    straight_result: object,
    curve_result: object,
    weights: tuple[float, ...] = PAPER_WEIGHTS,
    normalisers: tuple[float, ...] = PAPER_NORMALISERS,
    processing: str | SignalProcessing = "gbt5599",
    curve_section: tuple[float, float] | None = None,
    on_failure: str = "inf",
) -> ObjectiveValue:
    """The paper's objective f (Eq. 21) with its terms f1..f5 (Eq. 20).

    Parameters
    ----------
    straight_result, curve_result : SimulationResult of the paper's two
        scenarios (600 m straight; R800 curve; US class 5; 90 km/h).
    weights : w1..w5 (paper: 0.25, 0.15, 0.2, 0.2, 0.2); pass your own for
        a user-weighted variant.
    normalisers : (paper: 5 m/s^2, 3.5, 1, 0.65, 35e3 N).
    processing : see :func:`objective_terms`.
    curve_section : distance range of the curve run to assess, m.
    on_failure : "inf" (a derailed / blown-up run gives f = inf, terms inf
        and the status; an optimiser ranks it last) or "raise"
        (SimulationError).

    Returns
    -------
    ObjectiveValue

    References
    ----------
    .. [1] The paper, Eqs. (20)-(21), section 2.2.
    """
    from treadopt.errors import SimulationError

    if on_failure not in ("inf", "raise"):
        raise InputError("on_failure", on_failure, '"inf" or "raise"')
    w = _vector(weights, "weights", positive=False)
    n = _vector(normalisers, "normalisers", positive=True)
    try:
        terms = objective_terms(straight_result, curve_result, processing, curve_section)
    except SimulationError as exc:
        if on_failure == "raise":
            raise
        return ObjectiveValue(float("inf"), np.full(5, np.inf), w, n, status=str(exc))
    return ObjectiveValue(weighted_objective(terms, w, n), terms, w, n)
