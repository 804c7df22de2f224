"""The main job as one pipeline: :func:`run_study` (paper Fig. 5)."""

from __future__ import annotations

import logging
import math
import os
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from treadopt import __version__
from treadopt._atomic import check_output_dir, prepare_output_dir
from treadopt.assess.scenarios import curve_radius
from treadopt.errors import ConfigError, InputError, TreadoptError
from treadopt.optimize.backends import Backend, SerialBackend
from treadopt.optimize.checkpoint import read_checkpoint
from treadopt.optimize.problem import (
    ProfileDesignConfig,
    ProfileDesignProblem,
)
from treadopt.optimize.racing import RaceRule
from treadopt.profiles.io import write_csv
from treadopt.stability.conicity_study import (
    ConicityStudyResult,
)
from treadopt.study.band import CaseBand, case_band, seed_designs, tolerance_seeds
from treadopt.study.config import StudyConfig, load_wagon, resolve_profile
from treadopt.study.conicity import _check_study_key, _conicity_stage
from treadopt.study.design import (
    _check_resume,
    _design_config,
    _ga_key,
    _read_key,
    _run_mpga,
    _run_nsga2,
)
from treadopt.study.evaluate import (
    _design_wheel,
    _evaluate_all,
    critical_summary,
    parallel_map,
    seed_objective,
)
from treadopt.study.results import (
    OBJECTIVE_UNITS,
    CaseOutcome,
    ProfileOutcome,
    ProgressFn,
    StudyProgress,
    StudySummary,
    case_dir,
    finite_or_none,
    load_case,
    objective_criteria,
    verdicts,
    wagon_label,
    write_json,
)
from treadopt.study.robustness import (
    other_load_state,
    required_speed,
    robust_design,
    robustness_stage,
    wear_share_of,
    with_seeds,
    with_wagon,
)
from treadopt.study.runfolder import (
    RUN_CONFIG,
    describe_changes,
    resume_changes,
    write_run_record,
)
from treadopt.study.scenarios import (
    CURVE,
    SPECTRUM,
    VehicleCriticalSpeed,
    circular_section,
    curving_section,
    paper_scenarios,
    scenario_line,
)
from treadopt.study.selection import Selection, select_design
from treadopt.study.unseen import UNSEEN_FIRST_SEED, unseen_comparison

SUMMARY_FORMAT = "treadopt.run/1"
#: Attribute set on the log records of the warnings that summary.json also holds.
SUMMARY_WARNING = "treadopt_summary_warning"
logger = logging.getLogger("treadopt.study")


# --------------------------------------------------------------------------
# summary and the pipeline
# --------------------------------------------------------------------------
def _stability(critical: dict | None, required_kmh: float | None,
               rule: str = "margin") -> dict | None:
    """The figures of a profile's critical-speed ensemble that the stability requirement
    is judged on, with the verdict (:mod:`treadopt.study.selection`: a Des must be stable
    up to the required speed on the conservative figure)."""
    if critical is None:
        return None
    cons, bound = critical.get("conservative_kmh"), critical.get("conservative_bound")
    if not required_kmh:
        verdict = None
    elif bound == "above_range":  # no seed unstable at any speed tried
        verdict = "pass" if (cons is None or cons >= required_kmh) else None
    else:
        verdict = None if cons is None else ("pass" if cons >= required_kmh else "fail")
    return {"required_speed_kmh": required_kmh or None,
            "conservative_kmh": cons, "conservative_bound": bound,
            "median_kmh": critical.get("median_kmh"),
            "median_bound": critical.get("median_bound"),
            "windows_kmh": critical.get("windows_kmh") or [],
            "verdict": verdict,
            "rule": ("stable up to the required speed (stability_margin x speed_kmh, EN 14363"
                     + ("; LM's conservative figure - the search tolerance; 1.1 x 120 km/h"
                        if rule == "lm" else "")
                     + ") on the conservative figure, the lowest speed with any unstable seed")}


def _tidy(value: Any) -> Any:
    """``value`` with every float cut to 15 significant digits: the round-off of unit
    conversions (99.00000000000001 km/h) is not shown as if it were data."""
    if isinstance(value, float):
        return float(f"{value:.15g}") if math.isfinite(value) else value
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_tidy(v) for v in value]
    return value


def _profile_entry(p: ProfileOutcome, case: CaseOutcome | None, points: dict,
                   criteria: dict, required_kmh: float | None = None,
                   rule: str = "margin") -> dict:
    entry: dict[str, Any] = {
        "name": p.name,
        "paper_name": p.name if p.name in ("LM", "Des1", "Des2") else None,
        "case": None if case is None else case_dir(case.case),
        "objective": p.objective,
        "verdicts": verdicts(p.objective, criteria),
        "conicity_3mm": finite_or_none(p.conicity_3mm),
        "band_width_mm": finite_or_none(p.band_width * 1e3),
        "critical_speed_kmh": None if p.critical_speed is None else p.critical_speed * 3.6,
        "critical_speed_bound": p.critical_bound,
        "critical_speed_statistics": p.critical,
        "stability": _stability(p.critical, required_kmh, rule),
        "best_generation": None,
        "generations": None,
    }
    if case is not None:
        entry.update(design_names=list(case.names), design_mm=[v * 1e3 for v in case.x],
                     points_mm={k: [v[0] * 1e3, v[1] * 1e3] for k, v in points.items()},
                     best_generation=case.best_generation, generations=case.generations,
                     feasible=case.feasible)
    return entry


def _warnings(config: StudyConfig, study: ConicityStudyResult | None,
              outcomes: dict[int, CaseOutcome], bands: dict[int, CaseBand] | None = None,
              selections: dict[int, Selection] | None = None) -> list[str]:
    """Results a user must not take at face value."""
    out = []
    if study is not None and not study.has_interior_maximum:
        rule = ("the band rule of docs/objective-seeds.md applies (band_rule = auto)"
                if config.band_rule == "auto" else
                "Z1, Z2 and the g3 band follow that edge value (band_rule = paper)")
        out.append(
            f"conicity study: the critical speed peaks at the edge of the studied range "
            f"(best conicity {study.best_conicity:.3f} of {study.conicities.min():.3f}-"
            f"{study.conicities.max():.3f}; the paper finds an interior optimum at 0.107); "
            f"{rule} (set conicity_study.run = false to use the paper's 0.107)")
    for case, band in (bands or {}).items():
        if band.rule != "paper":
            out.append(f"{case_dir(case)}: g3 band rule '{band.rule}': {band.note}")
    for case, res in outcomes.items():
        if not res.feasible:
            out.append(
                f"{case_dir(case)}: no feasible design in {res.n_evaluations} evaluations "
                f"(best individual {res.status}); no Des{case} profile is exported or evaluated")
    for case, sel in (selections or {}).items():
        if outcomes.get(case) is not None and outcomes[case].feasible and (
                sel.chosen is None or sel.chosen.rank != 1):
            out.append(f"{case_dir(case)}: {sel.note}")
    return out


def _band_note(bands: dict[int, CaseBand], config: StudyConfig) -> str:
    """How ``paper_g3_band`` and the per-case bands relate, in words."""
    other = [f"{case_dir(c)}: {b.rule} {b.limits[0]:.3f}-{b.limits[1]:.3f}"
             for c, b in bands.items() if b.rule != "paper"]
    text = (f"paper_g3_band is the paper's band, best conicity +- {config.conicity_band:g} "
            "(Eq. 25); g3_bands holds the band each case was optimised in")
    return text + ("; " + ", ".join(other) + " (the band rule, see each case's note)"
                   if other else "; every case used the paper's band")


def _objectives(jobs: list[tuple], workers: int) -> list[dict]:
    """:func:`seed_objective` of every ``(wheel, design)`` job (local processes if workers > 1)."""
    return parallel_map(seed_objective, jobs, workers)


def _selection_seeds(config: StudyConfig, baseline, reference: ProfileDesignConfig,
                     workers: int, report: ProgressFn
                     ) -> tuple[tuple[int, ...], tuple[int, ...], float | None]:
    """The first ``selection_seeds`` seeds on which LM finishes both runs, those skipped,
    and LM's f on the chosen seeds (the mean of its per-seed values; None without seeds).

    A track sample on which the reference tread itself derails cannot rank
    treads against LM; the next seed takes its place.  At most three times
    as many seeds are tried.  (Seed 9 of the paper scenarios was such a
    sample until the track input covered every point a wheel visits: it
    derailed on a reflected track tail, docs/track-irregularity.md §7.)
    """
    n, first = config.selection_seeds, config.irregularity_seed
    ok: list[int] = []
    skipped: list[int] = []
    f_ok: list[float] = []
    nxt = first
    while len(ok) < n and nxt < first + 3 * n:
        batch = list(range(nxt, min(nxt + n - len(ok), first + 3 * n)))
        nxt = batch[-1] + 1
        report(StudyProgress("evaluate", f"LM on selection seeds {batch[0]}-{batch[-1]}"))
        values = _objectives([(baseline, with_seeds(reference, (k,))) for k in batch], workers)
        for k, v in zip(batch, values, strict=True):
            if v["status"] == "ok":
                ok.append(k)
                f_ok.append(float(v["f"]))
            else:
                skipped.append(k)
    # seed_objective's f over these seeds is the same mean of the per-seed values
    return tuple(ok), tuple(skipped), (float(np.mean(f_ok)) if f_ok else None)


def _confirmed(config: StudyConfig, outcomes: dict[int, CaseOutcome],
               designs: dict[int, ProfileDesignConfig], baseline,
               reference: ProfileDesignConfig, workers: int, report: ProgressFn,
               lm_f: float | None = None) -> tuple[float, dict[int, tuple]]:
    """LM's f and each case's best ``selection_candidates`` re-evaluated on the selection seeds.

    ``designs`` / ``reference`` carry the runner of the selection seeds;
    ``lm_f``: LM's f on them if already known (else LM is evaluated too).
    Returns LM's f, per case the confirmed ranking (x, f, values, GA f, GA
    rank) sorted by the confirmed f, and per case the candidates that failed
    a run there (x, GA f, GA rank, status).
    """
    cands = {c: (res.ranking or ((res.x, res.f, res.values),))[:config.selection_candidates]
             for c, res in outcomes.items() if res.feasible}
    jobs = [] if lm_f is not None else [(baseline, reference)]
    index = []
    for case, ranking in cands.items():
        for k, (x, f, _) in enumerate(ranking, start=1):
            wheel, _pts = _design_wheel(case, x, designs[case])
            if wheel is not None:
                jobs.append((wheel, designs[case]))
                index.append((case, x, f, k))
    report(StudyProgress("evaluate", f"LM and {len(index)} candidates on "
                         f"{config.selection_seeds} selection seeds", 0, len(jobs)))
    values = _objectives(jobs, workers)
    if lm_f is None:
        lm_f, values = values[0]["f"], values[1:]
    out: dict[int, list] = {c: [] for c in cands}
    failed: dict[int, list] = {c: [] for c in cands}
    for (case, x, ga_f, k), v in zip(index, values, strict=True):
        if v["f"] is not None:
            terms = {t: v[t] for t in ("f1", "f2", "f3", "f4", "f5")}
            out[case].append((x, float(v["f"]), terms, float(ga_f), k))
        else:
            failed[case].append((x, float(ga_f), k, str(v["status"])))
    ranked = {c: tuple(sorted(r, key=lambda t: t[1])) for c, r in out.items()}
    return (float("inf") if lm_f is None else float(lm_f)), ranked, failed


def _select(config: StudyConfig, outcomes: dict[int, CaseOutcome],
            designs: dict[int, ProfileDesignConfig], baseline, reference: ProfileDesignConfig,
            hunting: VehicleCriticalSpeed, required: float, workers: int,
            report: ProgressFn, lm_f: float | None = None) -> dict[int, Selection]:
    """Des1 / Des2: the best candidates better than LM and stable to ``required`` m/s.

    With ``selection_seeds`` the candidates and LM are compared on those
    seeds (``designs`` / ``reference`` carry their runner; ``lm_f`` is LM's
    f there when known), else on the GA's.
    """
    confirmed = None
    failed: dict[int, list] = {}
    if not any(res.feasible for res in outcomes.values()):
        lm_f = float("inf")
    elif config.selection_seeds:
        lm_f, confirmed, failed = _confirmed(config, outcomes, designs, baseline, reference,
                                             workers, report, lm_f)
    else:
        report(StudyProgress("evaluate", "LM objective for the design selection"))
        lm_f = seed_objective(baseline, reference)["f"]
        lm_f = float("inf") if lm_f is None else float(lm_f)
    check = None
    if config.stability_margin > 0:
        def check(wheel, speed):
            return hunting.check(wheel, speed, max_workers=workers)

    out = {}
    for case, res in outcomes.items():
        ranking = res.ranking if res.feasible else ()
        if res.feasible and not ranking:  # an optimiser without a ranking: its optimum only
            ranking = ((res.x, res.f, res.values),)
        ga_f = ga_rank = None
        if confirmed is not None and res.feasible:
            ranking = tuple(t[:3] for t in confirmed[case])
            ga_f = tuple(t[3] for t in confirmed[case])
            ga_rank = tuple(t[4] for t in confirmed[case])
        report(StudyProgress("evaluate", f"{case_dir(case)}: stability check of the candidates"))
        out[case] = select_design(case, ranking, designs[case], lm_f, check, required,
                                  config.max_candidates, ga_f=ga_f, ga_rank=ga_rank,
                                  failed=failed.get(case, ()))
    return out


#: Files of a run folder; --resume needs at least one of them.
_RUN_MARKERS = (RUN_CONFIG, "summary.json", "conicity_study.json", "ga")


def _check_method(config: StudyConfig) -> None:
    """NSGA-II needs pymoo, the optional ``moo`` extra: checked before anything runs."""
    if config.method != "nsga2":
        return
    try:
        import pymoo  # noqa: F401
    except ImportError as exc:
        raise InputError("method", "nsga2", "mpga, or nsga2 with pymoo installed",
                         f"pymoo is not installed ({exc}); install the extra with "
                         "pip install 'treadopt[moo]'") from None


def check_study_inputs(config: StudyConfig, out_dir: str | os.PathLike, resume: bool = False,
                       out_name: str = "out_dir") -> None:
    """Everything of a study that can be checked before its first expensive stage.

    The wheel and rail profiles and the wagon file must load, ``out_dir``
    must be usable as an output folder, and with ``resume`` it must hold a
    run with readable GA records.  Nothing is created.

    Parameters
    ----------
    config : StudyConfig
    out_dir : path-like
    resume : bool
        The run is to continue the run in ``out_dir``.
    out_name : str
        How the caller named ``out_dir`` (``"--out"`` on the command line).

    Raises
    ------
    InputError, ConfigError, OutputError
        Naming the setting, the file or the folder.
    """
    if not isinstance(config, StudyConfig):
        raise InputError("config", type(config).__name__, "a StudyConfig")
    for name, kind in (("wheel", "wheel"), ("rail", "rail")):
        resolve_profile(getattr(config, name), kind, name)
    load_wagon(config.wagon)
    _check_method(config)
    out = check_output_dir(out_dir, out_name)
    if not resume:
        return
    if not out.is_dir() or not any((out / m).exists() for m in _RUN_MARKERS):
        raise InputError("--resume", os.fspath(out),
                         f"a run folder of treadopt optimize (with {', '.join(_RUN_MARKERS)})",
                         "nothing to resume there; run without --resume to start a new run")
    changes = resume_changes(config, out)
    if changes:
        raise ConfigError(
            f"--resume: {out} holds a run with other settings ({describe_changes(changes)}); "
            "resume it with the settings it was started with, or run without --resume (or "
            "with another --out) to start a new run")
    if changes is None:  # a folder of an earlier version: compare the conicity study's key
        _check_study_key(config, out)
    for case in config.cases:
        ga_dir = out / "ga" / case_dir(case)
        key = ga_dir / "problem.json"
        if key.is_file():
            _read_key(key)
        checkpoint = ga_dir / "checkpoint.pkl"
        if checkpoint.is_file():
            if config.method == "mpga":
                read_checkpoint(checkpoint)
            else:
                from treadopt.optimize.nsga2 import _load_state

                _load_state(checkpoint.read_bytes(), os.fspath(checkpoint))


def _backend_workers(backend: Backend) -> int:
    return int(getattr(backend, "max_workers", 1) or 1)


def run_study(
    config: StudyConfig,
    out_dir: str | os.PathLike,
    *,
    backend: Backend | None = None,
    resume: bool = False,
    progress: ProgressFn | None = None,
    workers: int | None = None,
) -> StudySummary:
    """Run the paper's study (Fig. 5) and write the run folder.

    Parameters
    ----------
    config : StudyConfig
        Settings (default the paper's; :meth:`StudyConfig.quick` for a
        reduced run).
    out_dir : path-like
        Output folder (layout in :mod:`treadopt.report.paper_report` plus
        the files listed in this module's docstring).
    backend : Backend, optional
        Where the GA evaluations run (serial, processes, Dask); default
        serial.  Results do not depend on it.
    resume : bool, default False
        Continue the GA of every case from its checkpoint (finished cases
        are not re-run).  Without it, an existing checkpoint is discarded.
    progress : callable, optional
        ``progress(StudyProgress)``; raising ``KeyboardInterrupt`` inside a
        GA stage stops after the generation just saved.
    workers : int, optional
        Local processes for the conicity study and the final evaluations;
        default the backend's ``max_workers`` (1 for serial / Dask).

    Returns
    -------
    StudySummary

    Raises
    ------
    KeyboardInterrupt
        If a GA stage was interrupted (its last complete generation is
        checkpointed; rerun with ``resume=True``).

    References
    ----------
    .. [1] The paper, §3, §4.2 (Fig. 5) and §5.
    """
    check_study_inputs(config, out_dir, resume)
    out = prepare_output_dir(out_dir, "out_dir")
    if not resume or not (out / RUN_CONFIG).is_file():
        # a new run: the results of an earlier one in the folder are stale from here on
        for stale in ("summary.json", "timings.json"):
            if not resume:
                (out / stale).unlink(missing_ok=True)
        write_run_record(out, config)
    backend = backend or SerialBackend()
    workers = _backend_workers(backend) if workers is None else int(workers)
    if workers < 1:
        raise InputError("workers", workers, ">= 1")
    report = progress or (lambda p: None)
    timings: dict[str, float] = {}
    wagon = load_wagon(config.wagon)
    rail = resolve_profile(config.rail, "rail")
    baseline = resolve_profile(config.wheel, "wheel")

    t0 = time.perf_counter()
    study, source = _conicity_stage(config, out, workers, report)
    timings["conicity_study_s"] = time.perf_counter() - t0

    runner = paper_scenarios(config)
    hunting = VehicleCriticalSpeed.from_settings(config.conicity_study, wagon, config.rail,
                                                 SPECTRUM, config.irregularity_seed,
                                                 config.creep_law)
    critical = hunting if config.critical_speeds else None
    # the robust study's references: LM's critical speed and wear concentration
    lm_hunting = lm_share = None
    if config.stability_rule == "lm" and critical is not None:
        report(StudyProgress("references", "critical speed of LM (stability rule)"))
        lm_hunting = hunting(baseline, max_workers=workers)
    lm_conservative = None
    if lm_hunting is not None:  # a seed ensemble's conservative figure, else the single search's
        lm_conservative = (critical_summary(lm_hunting) or {}).get(
            "conservative_kmh", float(lm_hunting.critical_speed) * 3.6)
    required_kmh = required_speed(config, lm_conservative)
    required = required_kmh / 3.6
    if config.wear_share_margin is not None:
        report(StudyProgress("references", "wear concentration of LM"))
        first = _design_config(config, config.cases[0], study, runner)
        lm_share = wear_share_of(baseline, first, with_wagon(
            first, load_wagon(other_load_state(config))) if config.loaded_share > 0 else None)
    designs, bands = {}, {}
    for case in config.cases:
        report(StudyProgress(f"optimise {case_dir(case)}", "g3 band"))
        # the robust study's additions first: its tolerance set decides the cone (band.py rule 6)
        designs[case], bands[case] = case_band(
            robust_design(_design_config(config, case, study, runner), config, lm_share),
            study, required, config.conicity_band, config.band_rule,
            resolution=config.mpga.resolution if config.method == "mpga" else None)
    reference = next(iter(designs.values()))
    outcomes: dict[int, CaseOutcome] = {}
    for case, design in designs.items():
        t0 = time.perf_counter()
        ga_dir = out / "ga" / case_dir(case)
        ga_dir.mkdir(parents=True, exist_ok=True)
        race = None if config.race_alpha is None else RaceRule(alpha=config.race_alpha)
        if race is not None and race.looks(config.objective_seeds):  # the GA's problem only
            design = replace(design, race=race)
        problem = ProfileDesignProblem(design)
        cont = _check_resume(ga_dir, _ga_key(design, config, case), resume)
        # feasible starting points where g3 is not the paper's band (band.py rule 5):
        # one per MPGA population; NSGA-II gets the same designs, so that both
        # methods start from the same information and can be compared
        seeded = bands[case].rule in ("admissible", "stability-check")
        initial = seed_designs(bands[case], config.mpga.n_populations, design) if seeded else None
        if design.tolerance_setups:  # the robust study: in the band at every set-up
            report(StudyProgress(f"optimise {case_dir(case)}", "tolerance-feasible seeds"))
            initial = (np.asarray(bands[case].tolerance_seeds[:config.mpga.n_populations])
                       if bands[case].tolerance_seeds else
                       tolerance_seeds(bands[case].seeds, config.mpga.n_populations, design))
            initial = initial if initial.size else None
        if config.method == "mpga":
            outcomes[case] = _run_mpga(problem, config, case, ga_dir, backend, cont, report,
                                       initial)
        else:
            outcomes[case] = _run_nsga2(problem, config, case, ga_dir, backend, cont, report,
                                        initial)
        write_json(ga_dir / "result.json", outcomes[case].to_json())
        timings[f"{case_dir(case)}_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    skipped_seeds: tuple[int, ...] = ()
    lm_selection_f = None
    if config.selection_seeds and any(res.feasible for res in outcomes.values()):
        # the decision and the final figures on the selection seeds
        seeds, skipped_seeds, lm_selection_f = _selection_seeds(config, baseline, reference,
                                                                workers, report)
        if seeds:
            designs = {c: with_seeds(d, seeds) for c, d in designs.items()}
            reference = with_seeds(reference, seeds)
    selections = _select(config, outcomes, designs, baseline, reference, hunting, required,
                         workers, report, lm_selection_f)
    timings["selection_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    # LM's critical speed is known already when the stability rule needed it
    jobs = [("LM" if config.wheel == "LM" else Path(config.wheel).stem, baseline, reference,
             os.fspath(out), None if lm_hunting is not None else critical, None)]
    points: dict[str, dict] = {jobs[0][0]: {}}
    cases_of: dict[str, CaseOutcome | None] = {jobs[0][0]: None}
    for case, res in outcomes.items():
        if not res.feasible:  # the best infeasible individual is no design: not exported
            continue
        sel = selections[case]
        if sel.chosen is None:  # failed the usability check: not presented
            continue
        res = replace(res, x=sel.chosen.x, f=sel.chosen.f, values=sel.chosen.values)
        wheel, pts = _design_wheel(case, res.x, designs[case])
        if wheel is None:  # no profile at all (g1/g2): nothing to simulate
            continue
        name = f"Des{case}"
        jobs.append((name, wheel, designs[case], os.fspath(out), critical, case))
        points[name], cases_of[name] = pts, res
    report(StudyProgress("evaluate", "profiles " + ", ".join(j[0] for j in jobs), 0, len(jobs)))
    evaluated = _evaluate_all(jobs, workers, report)
    if lm_hunting is not None:
        lm_hunting.save_json(out / "sim" / f"{jobs[0][0]}_hunting.json")
        evaluated[0] = replace(evaluated[0], critical_speed=float(lm_hunting.critical_speed),
                               critical_bound=lm_hunting.bound,
                               critical=critical_summary(lm_hunting))
    write_csv(rail, out / "rail.csv")
    timings["evaluate_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    report(StudyProgress("robustness", "panel of " + ", ".join(j[0] for j in jobs) + (
        "" if config.panel_wear_life is None else
        f", with a wear evolution of each to {config.panel_wear_life.mileage_km:.0f} km "
        "(docs/robustness.md, \"Wear life\")")))
    panel_bands = {j[0]: bands[j[5] if j[5] is not None else config.cases[0]].limits
                   for j in jobs}
    try:
        panel = robustness_stage(config, jobs, evaluated, panel_bands, workers,
                                 curve_radius(scenario_line(CURVE, config.length_scale)),
                                 reference.processing)
    except TreadoptError as exc:  # the results above are kept; the summary says why
        panel = {"error": str(exc), "profiles": {}}
    timings["robustness_s"] = time.perf_counter() - t0
    unseen = None
    if config.unseen_seeds:
        t0 = time.perf_counter()
        seeds = range(UNSEEN_FIRST_SEED, UNSEEN_FIRST_SEED + config.unseen_seeds)
        report(StudyProgress("unseen", f"LM and the designs on {config.unseen_seeds} unseen "
                             "seeds, both load states, corner set-ups"))
        unseen = unseen_comparison({j[0]: j[1] for j in jobs}, {j[0]: j[2] for j in jobs},
                                   seeds, load_wagon(other_load_state(config)), workers)
        timings["unseen_s"] = time.perf_counter() - t0

    if study is not None:
        best_conicity, z1, z2 = study.best_conicity, study.z1, study.z2
    else:
        best_conicity, z1, z2 = reference.best_conicity, reference.z1, reference.z2
    lo = best_conicity - config.conicity_band
    radius = curve_radius(scenario_line(CURVE, config.length_scale))
    criteria = objective_criteria(config.speed_kmh, 2.0 * wagon.static_wheel_load, radius,
                                  reference.processing)
    warnings = _warnings(config, study, outcomes, bands, selections)
    if panel.get("error"):
        warnings.append(f"robustness panel not computed: {panel['error']}")
    if skipped_seeds:
        warnings.append(f"selection seeds {list(skipped_seeds)} skipped: LM does not finish both "
                        "runs on them (a derailment of the reference tread cannot rank "
                        "treads); the next seeds take their place")
    for text in warnings:
        # also in summary["warnings"]; a caller that shows those skips these records
        logger.warning(text, extra={SUMMARY_WARNING: True})
    summary = {
        "format": SUMMARY_FORMAT,
        "title": "LM vs Des1 vs Des2 (treadopt optimize)",
        "treadopt_version": __version__,
        "rail": config.rail,
        "speed_kmh": config.speed_kmh,
        "seed": config.seed,
        "reference": evaluated[0].name,
        "curve_section_m": list(circular_section(config.length_scale)),
        "assessed_curve_section_m": list(curving_section(config.length_scale)),
        "method": config.method,
        "load_case": load_case(wagon_label(config.wagon), wagon.total_mass,
                               wagon.static_wheel_load),
        "curve_radius_m": radius,
        "objective_units": dict(OBJECTIVE_UNITS),
        "criteria": criteria,
        "conicity_study": {
            "source": source,
            "best_conicity": best_conicity,
            "z1_mm": [v * 1e3 for v in z1],
            "z2_mm": [v * 1e3 for v in z2],
            # the paper's band (Eq. 25) around the best conicity; the band each case was
            # optimised in, and the rule that chose it, is in g3_bands
            "paper_g3_band": [lo, best_conicity + config.conicity_band],
            "g3_bands": {case_dir(c): b.to_json() for c, b in bands.items()},
            "g3_band_note": _band_note(bands, config),
            "statistic": study.statistic if study is not None else None,
        },
        "objective_seeds": list(runner.seeds),
        # the seeds of the choice of Des1 / Des2 and of the profiles' f below
        "selection_seeds": list(reference.runner.seeds),
        "selection_candidates": config.selection_candidates if config.selection_seeds else None,
        "selection_seeds_skipped": list(skipped_seeds),  # LM did not finish a run on them
        "hunting": {"method": config.conicity_study.method,
                    "seeds": [v if isinstance(v, str) else int(v) for v in hunting.ensemble],
                    "statistic": config.conicity_study.statistic,
                    "grid_step_kmh": config.conicity_study.grid_step_kmh,
                    "tolerance_kmh": config.conicity_study.speed_tolerance_kmh,
                    "excited_length_m": config.conicity_study.excited_length,
                    "ideal_length_m": config.conicity_study.ideal_length,
                    "required_speed_kmh": required_kmh},
        "design_selection": {case_dir(c): s.to_json() for c, s in selections.items()},
        "cases": {case_dir(c): o.to_json() for c, o in outcomes.items()},
        "profiles": [_profile_entry(p, cases_of[p.name], points[p.name], criteria,
                                    required_kmh, config.stability_rule) for p in evaluated],
        "warnings": warnings,
        "preset": config.preset,
        "robustness": panel,
        "unseen": unseen,
        "config": config.to_dict(),
    }
    summary = _tidy(summary)
    write_json(out / "summary.json", summary)

    t0 = time.perf_counter()
    report(StudyProgress("report", "building report.html"))
    from treadopt.report.paper_report import build_report

    report_path = build_report(out)
    timings["report_s"] = time.perf_counter() - t0
    write_json(out / "timings.json", timings)
    report(StudyProgress("done", os.fspath(out)))
    return StudySummary(out, float(best_conicity), tuple(z1), tuple(z2), source, outcomes,
                        {p.name: p for p in evaluated}, summary, report_path)
