"""The paper's two simulation scenarios and their assessment.

Straight: 600 m tangent track; curve: 600 m straight, 100 m transition,
R800 x 500 m with 100 mm cant, 100 m transition; US class 5 irregularity
on both; 90 km/h; 200 Hz (the paper Table 1, section 2.2).  The runs are
the vehicle layer's named scenarios ``"paper-straight"`` and
``"paper-curve"`` (:func:`treadopt.vehicle.run_scenario`), so the
optimiser and the assessment see the same irregularity for a given seed
and the objective is reproducible to the last digit.

References
----------
.. [1] The paper, section 2.2 (Table 1) and sections 5.3-5.4.
"""

from __future__ import annotations

from dataclasses import dataclass

from treadopt.assess.assessment import PAPER_AXLE_LOAD, Assessment, assess
from treadopt.assess.objective import (
    PAPER_NORMALISERS,
    PAPER_WEIGHTS,
    ObjectiveValue,
    paper_objective,
)
from treadopt.errors import InputError
from treadopt.limits import SPEED_MAX_KMH, SPEED_RANGE_TEXT
from treadopt.profiles import library
from treadopt.profiles.core import Profile
from treadopt.track import Circular, Line, Transition, presets
from treadopt.vehicle import run_scenarios, wagon_contact
from treadopt.vehicle.parameters import WagonParameters
from treadopt.vehicle.result import SimulationResult
from treadopt.vehicle.scenarios import get_scenario, scaled_line

__all__ = [
    "PAPER_SPEED",
    "PaperScenarios",
    "curve_section",
    "curve_radius",
    "run_paper_scenarios",
    "assess_profile",
    "objective_for_profile",
    "short_scenarios",
]

#: 90 km/h, m/s.
PAPER_SPEED = 90.0 / 3.6
_STRAIGHT, _CURVE = "paper-straight", "paper-curve"


def _profile(p: str | Profile) -> Profile:
    return library.get(p) if isinstance(p, str) else p


def curve_section(line: Line) -> tuple[float, float]:
    """Distance range from the start of the first curved section to the line end, m."""
    starts = list(line.section_starts) + [line.length]
    for k, sec in enumerate(line.sections):
        if isinstance(sec, Transition | Circular):
            return float(starts[k]), float(line.length)
    raise InputError("line", line.name, "a line with a curve (Transition or Circular section)")


def curve_radius(line: Line) -> float:
    """Radius of the (first) circular curve of a line, m."""
    for sec in line.sections:
        if isinstance(sec, Circular):
            return float(sec.radius)
    raise InputError("line", line.name, "a line with a Circular section")


@dataclass(frozen=True)
class PaperScenarios:
    """Settings of the straight and curve runs.

    Attributes
    ----------
    speed : float, m/s (paper: 90 km/h).
    seed : int, irregularity seed (:func:`treadopt.vehicle.run_scenario`).
    length_scale : float, every section length scaled by this (tests), (0, 1].
    """

    speed: float = PAPER_SPEED
    seed: int = 1
    length_scale: float = 1.0

    def __post_init__(self) -> None:
        if not 0 < self.speed <= SPEED_MAX_KMH / 3.6:
            raise InputError("speed", self.speed,
                             f"0 < speed <= {SPEED_MAX_KMH / 3.6:.4g} m/s ({SPEED_RANGE_TEXT})",
                             unit="m/s")
        if int(self.seed) != self.seed or self.seed < 0:
            raise InputError("seed", self.seed, "integer >= 0")
        if not 0 < self.length_scale <= 1:
            raise InputError("length_scale", self.length_scale, "0 < scale <= 1")

    def curve_line(self) -> Line:
        """The (scaled) curve line."""
        return scaled_line(presets.get(get_scenario(_CURVE).line), self.length_scale)


def short_scenarios(seed: int = 1, speed: float = PAPER_SPEED) -> PaperScenarios:
    """The paper's scenarios at a quarter of their length (tests): 150 m
    straight (6 s, more than one 5 s ride-index window) and 325 m curve line."""
    return PaperScenarios(speed=speed, seed=seed, length_scale=0.25)


def run_paper_scenarios(
    wheel: str | Profile,
    rail: str | Profile = "CN60",
    wagon: WagonParameters | None = None,
    scenarios: PaperScenarios | None = None,
    progress=None,
) -> tuple[SimulationResult, SimulationResult]:
    """Simulate the straight and the curve run of the paper.

    Parameters
    ----------
    wheel, rail : profile names or Profiles.
    wagon : WagonParameters (default the paper's wagon).
    scenarios : PaperScenarios (default the paper's settings).
    progress : optional callback ``(run_name, fraction)``; one run, named
        ``"straight + curve"`` (the straight is read from the curve run).

    Returns
    -------
    (straight_result, curve_result)
    """
    sc = scenarios or PaperScenarios()
    w, r = _profile(wheel), _profile(rail)
    contact = wagon_contact(w, r, wagon=wagon)
    # one run: the straight scenario is the curve line's lead straight
    cb = None if progress is None else (lambda f: progress("straight + curve", f))
    straight, curve = run_scenarios((_STRAIGHT, _CURVE), speed=sc.speed, seed=sc.seed,
                                    wagon=wagon, length_scale=sc.length_scale,
                                    contact=contact, progress=cb)
    return straight, curve


def _axle_load(wagon: WagonParameters | None) -> float:
    if wagon is None:
        return PAPER_AXLE_LOAD
    return 2.0 * wagon.static_wheel_load


def assess_profile(
    wheel: str | Profile,
    rail: str | Profile = "CN60",
    wagon: WagonParameters | None = None,
    scenarios: PaperScenarios | None = None,
    processing: str = "gbt5599",
    progress=None,
) -> Assessment:
    """Run both paper scenarios and assess them (all indices + objective).

    The curve indices are taken from the start of the first transition to
    the end of the curve line; the Q/P limit uses the circular radius.

    References
    ----------
    .. [1] The paper sections 2.2, 5.3, 5.4; GB/T 5599-2019.
    """
    sc = scenarios or PaperScenarios()
    straight, curve = run_paper_scenarios(wheel, rail, wagon, sc, progress)
    line = sc.curve_line()
    w_name = wheel if isinstance(wheel, str) else wheel.name
    r_name = rail if isinstance(rail, str) else rail.name
    return assess(
        straight, curve, wagon_axle_load=_axle_load(wagon), curve_radius=curve_radius(line),
        processing=processing, curve_section=curve_section(line),
        title=f"{w_name} / {r_name} at {sc.speed * 3.6:g} km/h, seed {sc.seed}",
    )  # fmt: skip


def objective_for_profile(
    wheel: str | Profile,
    rail: str | Profile = "CN60",
    wagon: WagonParameters | None = None,
    scenarios: PaperScenarios | None = None,
    weights: tuple[float, ...] = PAPER_WEIGHTS,
    normalisers: tuple[float, ...] = PAPER_NORMALISERS,
    processing: str = "gbt5599",
) -> ObjectiveValue:
    """The paper's objective f of a wheel profile (both runs simulated).

    A derailed run gives ``f = inf`` with its status (see
    :func:`treadopt.assess.objective.paper_objective`).

    References
    ----------
    .. [1] The paper, Eqs. (20)-(21).
    """
    sc = scenarios or PaperScenarios()
    straight, curve = run_paper_scenarios(wheel, rail, wagon, sc)
    return paper_objective(
        straight, curve, weights=weights, normalisers=normalisers, processing=processing,
        curve_section=curve_section(sc.curve_line()),
    )  # fmt: skip
