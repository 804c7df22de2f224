"""treadopt.assess: dynamic assessment per GB/T 5599-2019 / UIC 518.

Indices of plain signals (numpy arrays + sample rate) with ``*_from_result``
wrappers for :class:`treadopt.vehicle.SimulationResult`; the paper's objective
(Eqs. 20-21); the full :class:`Assessment`; the nonlinear critical hunting
speed (:mod:`treadopt.assess.hunting`: the perturbed-then-ideal track test;
:mod:`treadopt.assess.instability`: classification of a run by engineering
criteria; :mod:`treadopt.assess.hunting_seeds`: the seed-ensemble critical
speed; :mod:`treadopt.assess.ramp_down`: the ramp-down method), seed-ensemble
statistics (:mod:`treadopt.assess.ensemble`) and the optimal-conicity study
(:mod:`treadopt.assess.conicity_study`).
"""

from treadopt.assess.assessment import PAPER_AXLE_LOAD, Assessment, IndexValue, assess
from treadopt.assess.conicity_study import ConicityStudyResult, run_conicity_study
from treadopt.assess.hunting import (
    HuntingResult,
    HuntingRun,
    LimitCycleDetector,
    VehicleHuntingRun,
    critical_speed,
    find_critical_speed,
    ramp_down_critical_speed,
)
from treadopt.assess.hunting_seeds import SeedCriticalSpeed, seed_critical_speed
from treadopt.assess.instability import HuntingClassifier, HuntingOutcome
from treadopt.assess.objective import (
    PAPER_NORMALISERS,
    PAPER_WEIGHTS,
    ObjectiveValue,
    paper_objective,
    weighted_objective,
)
from treadopt.assess.ramp_down import VehicleRampDown, ramp_down_readings
from treadopt.assess.ride import ride_grade, ride_index, ride_index_from_result
from treadopt.assess.safety import (
    axle_lateral_force,
    axle_lateral_force_limit,
    derailment_coefficient,
    derailment_coefficient_limit,
    wheel_unloading_limit,
    wheel_unloading_ratio,
)
from treadopt.assess.stability import (
    BogieStability,
    bogie_lateral_stability,
    wheelset_acceleration_rms,
)
from treadopt.assess.wear_index import usfd_wear_rate, wear_index

__all__ = [
    "PAPER_AXLE_LOAD",
    "PAPER_NORMALISERS",
    "PAPER_WEIGHTS",
    "Assessment",
    "BogieStability",
    "ConicityStudyResult",
    "HuntingClassifier",
    "HuntingOutcome",
    "HuntingResult",
    "HuntingRun",
    "IndexValue",
    "LimitCycleDetector",
    "ObjectiveValue",
    "SeedCriticalSpeed",
    "VehicleHuntingRun",
    "VehicleRampDown",
    "assess",
    "axle_lateral_force",
    "axle_lateral_force_limit",
    "bogie_lateral_stability",
    "critical_speed",
    "derailment_coefficient",
    "derailment_coefficient_limit",
    "find_critical_speed",
    "paper_objective",
    "ramp_down_critical_speed",
    "ramp_down_readings",
    "ride_grade",
    "ride_index",
    "ride_index_from_result",
    "run_conicity_study",
    "seed_critical_speed",
    "usfd_wear_rate",
    "wear_index",
    "weighted_objective",
    "wheel_unloading_limit",
    "wheel_unloading_ratio",
    "wheelset_acceleration_rms",
]
