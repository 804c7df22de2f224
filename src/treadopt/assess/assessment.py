"""Full dynamic assessment of a wagon from a straight and a curve run.

Collects every index of GB/T 5599-2019 / UIC 518 used by the paper with its
value, limit, unit and verdict, plus the paper's objective.

References
----------
.. [1] GB/T 5599-2019, Specification for dynamic performance assessment and
   testing verification of rolling stock (ride index, Q/P, dP/P, H, bogie
   stability).
.. [2] UIC 518 (2009), Testing and approval of railway vehicles from the
   point of view of their dynamic behaviour; EN 14363:2016 (signal
   processing, track-shift force).
.. [3] "Wheel Profile Optimization of Speed-up Freight Train Based on
   Multi-population Genetic Algorithm", sections 2.2, 5.3, 5.4.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from treadopt.assess._io import inf_if_none, json_safe, read_json, write_json_atomic
from treadopt.assess._result import require_ok
from treadopt.assess.objective import (
    PAPER_NORMALISERS,
    PAPER_WEIGHTS,
    ObjectiveValue,
    weighted_objective,
)
from treadopt.assess.ride import RIDE_GRADES_FREIGHT, ride_grade, ride_index_from_result
from treadopt.assess.safety import (
    WHEEL_UNLOADING_LIMIT_MAX_SPEED,
    axle_lateral_force_from_result,
    axle_lateral_force_limit,
    derailment_coefficient_from_result,
    derailment_coefficient_limit,
    prudhomme_limit,
    static_axle_load,
    wheel_unloading_limit,
    wheel_unloading_ratio_from_result,
)
from treadopt.assess.signals import SignalProcessing, processing_preset
from treadopt.assess.stability import (
    WHEELSET_ACCELERATION_RMS_LIMIT,
    bogie_lateral_stability_from_result,
    wheelset_acceleration_rms_from_result,
)
from treadopt.assess.wear_index import wear_index_from_result
from treadopt.errors import InputError

__all__ = [
    "PAPER_WAGON_MASS",
    "PAPER_AXLE_LOAD",
    "IndexValue",
    "Assessment",
    "assess",
    "assess_run",
    "index_table",
    "objective_criteria",
]

#: The paper's wagon, kg: car body 17 500 plus per bogie two side frames (373.5),
#: a bolster (373.5) and two wheelsets (1154), the paper's Table 2.
PAPER_WAGON_MASS = 17500.0 + 2 * (2 * 373.5 + 373.5 + 2 * 1154.0)
#: Its static axle load, N (59.74 kN).
PAPER_AXLE_LOAD = static_axle_load(PAPER_WAGON_MASS, 4)

_VERDICTS = ("pass", "fail", "info")


@dataclass(frozen=True)
class IndexValue:
    """One assessed index.

    Attributes
    ----------
    key : str, machine name (e.g. "derailment_coefficient").
    scenario : "straight" or "curve" (or "objective").
    name : str, human-readable name.
    value : float, SI unit ``unit``.
    limit : float or None, same unit; None for information-only indices.
    unit : str, SI unit ("" = dimensionless).
    verdict : "pass" | "fail" | "info".
    note : str, source, processing, grade (short).
    """

    key: str
    scenario: str
    name: str
    value: float
    limit: float | None
    unit: str
    verdict: str
    note: str = ""

    def __post_init__(self) -> None:
        if self.verdict not in _VERDICTS:
            raise InputError("verdict", self.verdict, str(_VERDICTS))


def _check(value: float, limit: float) -> str:
    return "pass" if value <= limit else "fail"


@dataclass(frozen=True)
class Assessment:
    """All indices of one wheel/rail/vehicle combination.

    Attributes
    ----------
    indices : tuple of IndexValue.
    objective : ObjectiveValue of the paper's Eq. (21).
    meta : dict of str -> str/float (speed, axle load, processing, ...).
    """

    indices: tuple[IndexValue, ...]
    objective: ObjectiveValue
    meta: dict

    def __getitem__(self, key: str) -> IndexValue:
        """Index by ``"scenario.key"`` (e.g. ``"curve.derailment_coefficient"``)."""
        for item in self.indices:
            if f"{item.scenario}.{item.key}" == key:
                return item
        raise KeyError(key)

    @property
    def passed(self) -> bool:
        """True if no index failed its limit."""
        return all(item.verdict != "fail" for item in self.indices)

    def to_dict(self) -> dict:
        """Strict-JSON form (SI values; a non-finite value is None)."""
        return json_safe(
            {
                "passed": self.passed,
                "meta": self.meta,
                "objective": self.objective.to_dict(),
                "indices": [asdict(item) for item in self.indices],
            }
        )

    def save_json(self, path: str | os.PathLike) -> Path:
        """Write the assessment as JSON (atomic: temporary file + os.replace)."""
        return write_json_atomic(path, self.to_dict())

    @classmethod
    def load_json(cls, path: str | os.PathLike) -> Assessment:
        """Read an assessment written by :meth:`save_json`."""
        data = read_json(path)
        obj = data["objective"]
        objective = ObjectiveValue(
            f=inf_if_none(obj["f"]),
            terms=np.array([inf_if_none(v) for v in obj["terms"].values()]),
            weights=np.asarray(obj["weights"], dtype=float),
            normalisers=np.asarray(obj["normalisers"], dtype=float),
            status=obj["status"],
        )
        indices = tuple(
            IndexValue(**{**item, "value": inf_if_none(item["value"])}) for item in data["indices"]
        )
        return cls(indices, objective, dict(data["meta"]))

    def rich_table(self):
        """A :class:`rich.table.Table` of all indices (forces shown in kN)."""
        return index_table(self.indices, self.meta.get("title", "treadopt assessment"))


def index_table(indices, title: str, scenario_column: bool = True):
    """A :class:`rich.table.Table` of :class:`IndexValue` rows: value, limit, unit, verdict
    and the note that names the statistic (forces shown in kN)."""
    from rich.table import Table
    from rich.text import Text

    table = Table(title=title)
    cols = ("scenario",) if scenario_column else ()
    for col in (*cols, "index", "value", "limit", "unit", "verdict", "statistic / note"):
        table.add_column(col, justify="right" if col in ("value", "limit") else "left")
    colour = {"pass": "green", "fail": "red", "info": "cyan"}
    for item in indices:
        scale, unit = (1e-3, "kN") if item.unit == "N" else (1.0, item.unit)
        limit = "-" if item.limit is None else f"{item.limit * scale:.4g}"
        table.add_row(
            *((item.scenario,) if scenario_column else ()),
            item.name,
            f"{item.value * scale:.4g}",
            limit,
            unit or "-",
            Text(item.verdict, style=colour[item.verdict]),
            item.note,
        )
    return table


def assess_run(
    result: object,
    scenario: str,
    curve_radius: float = np.inf,
    axle_load: float | None = None,
    processing: str | SignalProcessing = "gbt5599",
    section: tuple[float, float] | None = None,
) -> tuple[IndexValue, ...]:
    """The GB/T 5599-2019 safety indices and the running-stability indices of one run.

    Parameters
    ----------
    result : SimulationResult with status "ok".
    scenario : label of the run (``"straight"``, ``"curve"``).
    curve_radius : radius of the run's curve, m (sets the Q/P limit; inf on straight track).
    axle_load : static axle load P0, N; default from the run's static wheel loads.
    processing : safety signal processing (default GB/T 5599-2019).
    section : distance range to assess [m]; None = the whole run.

    Returns
    -------
    tuple of IndexValue
        Q/P, dP/P, H, track-shift force, wheelset acceleration RMS and the
        side-frame stability, each with its limit and verdict.

    References
    ----------
    .. [1] GB/T 5599-2019 (indices and limits); UIC 518 (wheelset acceleration).
    """
    require_ok(result, f"{scenario} run")
    if axle_load is None:
        axle_load = float(np.asarray(result.static_wheel_load, dtype=float).sum(axis=1).mean())
    proc = processing_preset(processing)
    return tuple(_safety_rows(result, scenario, curve_radius, axle_load, proc, section)
                 + _stability_rows(result, scenario, section))


def _ride_rows(result: object, scenario: str) -> list[IndexValue]:
    acceptable = RIDE_GRADES_FREIGHT[-1][1]
    rows = []
    for direction in ("lateral", "vertical"):
        w = ride_index_from_result(result, direction)
        rows.append(
            IndexValue(
                f"ride_index_{direction}",
                scenario,
                f"ride index W, car body {direction}",
                w,
                acceptable,
                "",
                _check(w, acceptable),
                f"GB/T 5599; {ride_grade(w)} (4.0/4.25 unverif.)",
            )
        )
    return rows


def _safety_rows(
    result: object,
    scenario: str,
    radius: float,
    axle_load: float,
    proc: SignalProcessing,
    section: tuple[float, float] | None,
) -> list[IndexValue]:
    qp = derailment_coefficient_from_result(result, proc, section)
    dp = wheel_unloading_ratio_from_result(result, proc, section)
    h = axle_lateral_force_from_result(result, proc, section)
    h_en = axle_lateral_force_from_result(result, "en14363", section)
    qp_lim = derailment_coefficient_limit(radius)
    speed = getattr(result, "speed", None)
    # above 160 km/h GB/T 5599-2019 tabulates no dP/P limit: the value is shown, not judged
    dp_lim = (None if speed is not None and speed > WHEEL_UNLOADING_LIMIT_MAX_SPEED + 1e-9
              else wheel_unloading_limit(speed))
    h_lim = axle_lateral_force_limit(axle_load)
    note = f"GB/T 5599-2019; {proc.describe()}"
    return [
        IndexValue("derailment_coefficient", scenario, "derailment coefficient Q/P",
                   qp, qp_lim, "", _check(qp, qp_lim), note),
        IndexValue("wheel_unloading_ratio", scenario, "wheel unloading ratio dP/P",
                   dp, dp_lim, "", "info" if dp_lim is None else _check(dp, dp_lim),
                   note if dp_lim is not None else note + "; no limit above 160 km/h"),
        IndexValue("axle_lateral_force", scenario, "axle lateral force H",
                   h, h_lim, "N", _check(h, h_lim), note + "; 15 kN + P0/3"),
        IndexValue("track_shift_force", scenario, "track-shift force (sum Y)2m",
                   h_en, prudhomme_limit(axle_load), "N", "info",
                   "EN 14363; Prud'homme, unverif."),
    ]  # fmt: skip


def _stability_rows(
    result: object, scenario: str, section: tuple[float, float] | None = None
) -> list[IndexValue]:
    acc = wheelset_acceleration_rms_from_result(result, section)
    bogie = bogie_lateral_stability_from_result(result, section)
    return [
        IndexValue(
            "wheelset_acceleration_rms",
            scenario,
            "wheelset lateral acceleration RMS",
            acc,
            WHEELSET_ACCELERATION_RMS_LIMIT,
            "m/s^2",
            _check(acc, WHEELSET_ACCELERATION_RMS_LIMIT),
            "UIC 518 (paper); max of wheelsets",
        ),
        IndexValue(
            "bogie_lateral_stability",
            scenario,
            "side-frame lateral acc. peak (0.5-10 Hz)",
            bogie.max_peak,
            bogie.limit,
            "m/s^2",
            "pass" if bogie.stable else "fail",
            f"GB/T 5599; {bogie.longest_run} in a row (>= {bogie.n_consecutive} unstable)",
        ),
    ]


def assess(
    straight_result: object,
    curve_result: object,
    wagon_axle_load: float = PAPER_AXLE_LOAD,
    curve_radius: float = 800.0,
    processing: str | SignalProcessing = "gbt5599",
    curve_section: tuple[float, float] | None = None,
    weights: tuple[float, ...] = PAPER_WEIGHTS,
    normalisers: tuple[float, ...] = PAPER_NORMALISERS,
    title: str = "treadopt assessment",
) -> Assessment:
    """Assess a wagon on the paper's straight and curve scenarios.

    Parameters
    ----------
    straight_result : SimulationResult on straight track (status "ok").
    curve_result : SimulationResult through the curve (status "ok").
    wagon_axle_load : static axle load P0, N (paper's wagon: 59.74 kN).
    curve_radius : radius of the curve run, m (sets the Q/P limit; R800).
    processing : safety signal processing ("gbt5599", "en14363", "raw").
    curve_section : distance range of the curve run to assess (e.g. the
        circular curve), m; None = whole run.
    weights, normalisers : of the objective (paper's by default).
    title : table title.

    Returns
    -------
    Assessment

    References
    ----------
    .. [1] GB/T 5599-2019; UIC 518; the paper sections 2.2, 5.3, 5.4.
    """
    require_ok(straight_result, "straight run")
    require_ok(curve_result, "curve run")
    proc = processing_preset(processing)
    rows = _stability_rows(straight_result, "straight")
    rows += _ride_rows(straight_result, "straight")
    rows += _safety_rows(straight_result, "straight", np.inf, wagon_axle_load, proc, None)
    rows += _safety_rows(curve_result, "curve", curve_radius, wagon_axle_load, proc,
                         curve_section)  # fmt: skip
    rows += _stability_rows(curve_result, "curve", curve_section)
    wear = wear_index_from_result(curve_result, curve_section)
    rows += [
        IndexValue("wear_index_mean", "curve", "wear index We, mean (worst wheel)",
                   wear.mean_all, None, "J/m", "info", "paper 5.4; -(Fx xi_x + Fy xi_y)"),
        IndexValue("wear_index_max", "curve", "wear index We, max",
                   wear.max_all, None, "J/m", "info", "paper 5.4"),
    ]  # fmt: skip
    value = {f"{r.scenario}.{r.key}": r.value for r in rows}
    terms = np.array(
        [
            value["straight.wheelset_acceleration_rms"],
            value["straight.ride_index_lateral"],
            value["curve.derailment_coefficient"],
            value["curve.wheel_unloading_ratio"],
            value["curve.axle_lateral_force"],
        ]
    )
    objective = ObjectiveValue(
        weighted_objective(terms, weights, normalisers),
        terms,
        np.asarray(weights, dtype=float),
        np.asarray(normalisers, dtype=float),
    )
    rows.append(
        IndexValue("objective", "objective", "paper objective f (Eq. 21)", objective.f,
                   None, "", "info", "weights " + ", ".join(f"{w:g}" for w in weights))
    )  # fmt: skip
    meta = {
        "title": title,
        "speed": None
        if getattr(straight_result, "speed", None) is None
        else float(straight_result.speed),
        "wagon_axle_load": float(wagon_axle_load),
        "curve_radius": float(curve_radius),
        "processing": proc.name,
    }
    return Assessment(tuple(rows), objective, meta)


def objective_criteria(speed_kmh: float, axle_load: float = PAPER_AXLE_LOAD,
                       curve_radius: float = 800.0, processing: str = "gbt5599") -> dict:
    """What each term of the paper's objective (Eq. 20) is: statistic, unit, limit, source.

    Parameters
    ----------
    speed_kmh : float
        Running speed [km/h] (the dP/P limit is tabulated up to 160 km/h).
    axle_load : float
        Static axle load P0 [N] (sets the H limit 15 kN + P0/3).
    curve_radius : float
        Radius of the curve run [m] (sets the Q/P limit).
    processing : str
        Signal processing of f3-f5.

    Returns
    -------
    dict
        ``{"f1": {"name", "statistic", "unit", "limit", "source"}, ...}``; limits in
        the SI unit given (None where no limit applies).

    References
    ----------
    .. [1] GB/T 5599-2019, Railway vehicles - Specification for evaluation of the
       dynamic performance and accreditation test (derailment coefficient, wheel
       unloading ratio, axle lateral force, ride index).
    .. [2] UIC 518 (2009), Testing and approval of railway vehicles from the point of
       view of their dynamic behaviour (wheelset lateral acceleration, as quoted by
       the paper for f1).
    """
    stat = processing_preset(processing).describe() + " over the curve run"
    speed = speed_kmh / 3.6
    dp = (wheel_unloading_limit(speed) if speed <= WHEEL_UNLOADING_LIMIT_MAX_SPEED + 1e-9
          else None)
    return {
        "f1": {"name": "wheelset lateral acceleration RMS (straight)",
               "statistic": "RMS over the straight run, largest of the wheelsets",
               "unit": "m/s^2", "limit": WHEELSET_ACCELERATION_RMS_LIMIT, "source": "UIC 518"},
        "f2": {"name": "lateral ride index W (straight)",
               "statistic": "Sperling ride index of the car body, worst floor point",
               "unit": "-", "limit": RIDE_GRADES_FREIGHT[-1][1],
               "source": "GB/T 5599-2019, freight wagon 'acceptable'"},
        "f3": {"name": "derailment coefficient Q/P (curve)", "statistic": stat, "unit": "-",
               "limit": derailment_coefficient_limit(curve_radius),
               "source": f"GB/T 5599-2019, R = {curve_radius:g} m"},
        "f4": {"name": "wheel unloading ratio dP/P (curve)", "statistic": stat, "unit": "-",
               "limit": dp, "source": "GB/T 5599-2019, v <= 160 km/h"},
        "f5": {"name": "axle lateral force H (curve)", "statistic": stat, "unit": "N",
               "limit": axle_lateral_force_limit(axle_load),
               "source": f"GB/T 5599-2019, 15 kN + P0/3 with P0 = {axle_load / 1e3:.2f} kN"},
    }
