"""treadopt.vehicle: freight wagon with two three-piece bogies.

``simulate`` runs the wagon (car body, 2 bolsters, 4 side frames, 4
wheelsets; wedge dampers, cross-bracing, centre plates, side bearings,
adapter clearances) on a ``treadopt.track.Line`` with irregularities and
returns a ``SimulationResult``; ``run_scenario`` runs the paper's scenarios;
``wagon_contact`` builds the per-profile contact data once for reuse.  See
docs/vehicle-model.md.
"""

# first: importing it drops numba caches compiled from older sources
import treadopt.vehicle._numba_cache  # noqa: F401
from treadopt.vehicle.config import load_wagon, save_wagon
from treadopt.vehicle.contact_data import (
    WheelsetContact,
    conical_contact,
    contact_for_profiles,
    prepare_contact,
)
from treadopt.vehicle.parameters import Wagon, WagonParameters
from treadopt.vehicle.result import SimulationResult
from treadopt.vehicle.scenarios import (
    SCENARIOS,
    lead_length,
    run_scenario,
    run_scenarios,
    scenario_inputs,
    scenario_names,
)
from treadopt.vehicle.simulate import simulate, wagon_contact
from treadopt.vehicle.speed import SpeedProfile
from treadopt.vehicle.wagons import get_wagon, wagon_names

__all__ = [
    "SCENARIOS",
    "SimulationResult",
    "SpeedProfile",
    "Wagon",
    "WagonParameters",
    "WheelsetContact",
    "conical_contact",
    "contact_for_profiles",
    "get_wagon",
    "lead_length",
    "load_wagon",
    "prepare_contact",
    "run_scenario",
    "run_scenarios",
    "save_wagon",
    "scenario_inputs",
    "scenario_names",
    "simulate",
    "wagon_contact",
    "wagon_names",
]
