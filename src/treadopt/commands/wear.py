"""``treadopt wear``: wheel-profile wear evolution over mileage (docs/wear-evolution.md)."""

from __future__ import annotations

import contextlib
import math
import signal
import time
from dataclasses import replace
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from treadopt._atomic import atomic_write, check_output_dir, prepare_output_dir
from treadopt.assess._io import json_safe
from treadopt.commands._common import (
    EXIT_NOT_OK,
    EXIT_SIGINT,
    EXIT_SIGTERM,
    WorkersOption,
    check_option,
    default_out,
    error,
    out_option,
    print_json,
    profile_from_option,
    profile_help,
    say,
    show,
    stop_signals,
    user_errors,
    warning,
    workers_from_option,
)

_Out = out_option("wear", "the checkpoint, worn profiles (CSV, .prw), wear.json and the plots")
DEFAULT_OUT = default_out("wear")


def _evaluate(history, wheel, rail, wagon, mileages, n_seeds, stability, quick, stopped,
              ckpt, map_fn=None):
    """The worn-wheel performance (treadopt.wear.performance) of the command's run."""
    from treadopt.profiles import library
    from treadopt.wear.performance import PerformanceSettings, evaluate_wear_performance

    ps = PerformanceSettings(seeds=tuple(range(1, n_seeds + 1)),
                             wagon="k2-empty" if wagon is None else wagon,
                             length_scale=0.25 if quick else 1.0, stability=stability)
    lm = library.get("LM")
    same = (wheel.name == "LM" and np.allclose(history.z_new[0], lm.height(history.grid)))
    t0 = time.perf_counter()
    try:
        with stop_signals(stopped):
            return evaluate_wear_performance(
                history, rail, ps, mileages, reference=None if same else lm, name=wheel.name,
                progress=lambda text: say(f"[{time.perf_counter() - t0:.0f} s] {text}"),
                map_fn=map_fn)
    except KeyboardInterrupt:
        how = "terminated (SIGTERM)" if stopped == [signal.SIGTERM] else "interrupted"
        say(f"{how} during the evaluation: the wear states are saved in {ckpt}; --resume "
            "evaluates again")
        raise typer.Exit(code=EXIT_SIGTERM if stopped == [signal.SIGTERM]
                         else EXIT_SIGINT) from None


def _write_states(history, out: Path, name: str, performance) -> None:
    """OUT/profiles/<wheel>-<km>km.csv (left; -R: right) of the final state and of every
    evaluated one, so that ``--wheel OUT/<wheel>-<km>km`` gives it to any command."""
    from treadopt.profiles.io import write_csv

    (out / "profiles").mkdir(exist_ok=True)
    steps = {len(history.profiles) - 1}
    if performance is not None:
        steps |= {s.step for s in performance.states if s.label == "worn"}
    for k in sorted(steps):
        km = history.records[k]["mileage_km"]
        for side, tail in ((0, ""), (1, "-R")):
            stem = f"{name}-{km:.0f}km{tail}"
            write_csv(history.profile(k, side, stem), out / "profiles" / f"{stem}.csv")


def _plots(history, out: Path, title: str, limit_km: float | None = None) -> list[Path]:
    """The wear plots (treadopt.report.wear_report.wear_figures) as PNG files in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    from treadopt.report.wear_report import wear_figures

    return [_save(fig, out / name) for name, fig in wear_figures(history, title, limit_km)]


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    def writer(fh):
        fig.savefig(fh, format="png", dpi=110, bbox_inches="tight")

    atomic_write(path, writer)
    plt.close(fig)
    return path


def _summary(history, duty, settings, wheel_name: str, life=None, performance=None) -> dict:
    from treadopt.wear.duty import duty_to_dict
    from treadopt.wear.measures import LIMITS, first_limits

    limits = {}
    for name, hit in first_limits(history.records).items():
        limits[name] = None if hit is None else {
            "mileage_km": hit[0], "measure": hit[1].key, "bound_mm": hit[1].bound,
            "kind": hit[1].kind, "source": hit[1].source, "value_mm": hit[2]}
    last = history.records[-1]
    return json_safe({
        "wheel": wheel_name, "mileage_km": history.mileage_km, "done": history.done,
        "steps": len(history.records) - 1,
        "first_limit": limits,
        "limits": [{"measure": lim.key, "bound_mm": lim.bound, "kind": lim.kind,
                    "source": lim.source} for lim in LIMITS],
        "final": {"left": last["left"], "right": last["right"],
                  "conicity_3mm": last["conicity_3mm"]},
        "records": history.records,
        "duty": duty_to_dict(duty), "settings": settings.to_dict(),
        "life": None if life is None else life.to_dict(),
        "performance": None if performance is None else performance.to_dict(),
        "notes": ("rail kept as given (new unless a worn rail file is given); wear averaged "
                  "over the 4 wheelsets; " + (
                      "performance of the worn wheel not evaluated (--evaluate-km)"
                      if performance is None else "performance: docs/wear-performance.md")),
    })


def parse_mileages(text: str | None, option: str = "--evaluate-km") -> list[float] | None:
    """The stated mileages [km] of ``--evaluate-km``: "50000,100000", or "all" (every
    state: returns None); an empty or bad list is an InputError of ``option``."""
    from treadopt.errors import InputError

    if text is None:
        return None
    if text.strip().lower() == "all":
        return None
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(option, text, "mileages in km separated by commas, or all") from None
    if not values or not all(math.isfinite(v) and 0.0 < v <= 2e6 for v in values):
        raise InputError(option, text, "mileages in (0, 2e6] km separated by commas, or all")
    return values


def _performance_table(perf: dict):
    from rich.table import Table

    tab = Table(title=f"worn-wheel performance (reference: {perf['reference']}, seeds "
                      f"{', '.join(str(s) for s in perf['settings']['seeds'])})")
    for col in ("state", "km", "f", "std", "delta f", "conicity 3 mm", "GB/T 5599",
                "v_crit [km/h]"):
        tab.add_column(col, justify="left" if col in ("state", "GB/T 5599") else "right")

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    for st in perf["states"]:
        if st["status"] != "ok":
            verdict = st["status"]
        else:
            verdict = "pass" if st["passed"] else "fail: " + ", ".join(st["failed_indices"])
        d = st["delta_f_vs_reference"]
        delta = "-" if d is None else (f"{d:+.4f}" + ("" if st["delta_f_se"] is None
                                                      else f" ± {st['delta_f_se']:.4f}"))
        tab.add_row(st["name"], f"{st['mileage_km']:.0f}", fmt(st["f"], ".4f"),
                    fmt(st["f_std"], ".4f"), delta, fmt(st["conicity_3mm"], ".4f"), verdict,
                    fmt(st["critical_speed_kmh"], ".0f"))
    return tab


def register(app: typer.Typer) -> None:
    @app.command("wear")
    def wear_cmd(
        wheel: Annotated[str, typer.Option(help=profile_help("wheel", "LM, LMA, S1002"))
                         ] = "LM",
        rail: Annotated[str, typer.Option(
            help=profile_help("rail", "CN60, 60E1")[:-1] + "; a worn rail file stays as given.")
        ] = "CN60",
        mileage_km: Annotated[float, typer.Option(help="target mileage [km], (0, 2e6]")
                              ] = 200000.0,
        duty: Annotated[str | None, typer.Option(
            help="duty TOML file (default: the built-in 转K2 main-line duty)")] = None,
        wagon: Annotated[str | None, typer.Option(
            "--wagon", help="run every case with this wagon (built-in name or TOML file) "
            "instead of the duty's empty/loaded wagons")] = None,
        law: Annotated[str, typer.Option(help="archard (KTH map) | usfd")] = "archard",
        archard_slip: Annotated[str, typer.Option(
            help="sliding the Archard law sees: rigid (elastic creep neglected, Jendel "
            "2002) | fastsim (FASTSIM's local slip with its elastic part)")] = "rigid",
        max_depth_step_mm: Annotated[float, typer.Option(
            help="largest wear depth added in one step [mm]")] = 0.2,
        smoothing_mm: Annotated[float, typer.Option(
            help="std of the Gaussian filter of the wear rate [mm], [0, 8]")] = 4.0,
        past_limits: Annotated[bool, typer.Option(
            "--past-limits", help="go on after the first re-profiling limit is reached")
        ] = False,
        out: _Out = DEFAULT_OUT,
        resume: Annotated[bool, typer.Option(
            "--resume", help="continue from the checkpoint in --out")] = False,
        workers: WorkersOption = None,
        evaluate_km: Annotated[str | None, typer.Option(
            "--evaluate-km", help="evaluate the worn wheel at these mileages [km], comma "
            "separated (the state at or after each; the final state if the run ends before), "
            "or all: paper objective f and GB/T 5599 verdicts on common seeds, new state and "
            "LM new as the reference (docs/wear-performance.md)")] = None,
        evaluate_seeds: Annotated[int, typer.Option(
            help="irregularity seeds 1..N of the evaluation, [1, 50]")] = 5,
        evaluate_stability: Annotated[bool, typer.Option(
            "--evaluate-stability", help="also the ramp-down critical speed of each evaluated "
            "state (one run of about 10 km each)")] = False,
        evaluate_quick: Annotated[bool, typer.Option(
            "--evaluate-quick", help="evaluation on lines a quarter of the paper's length "
            "(smoke test)")] = False,
        last_turning_diameter_mm: Annotated[float, typer.Option(
            help="last-turning wheel diameter [mm] of the wheel life (770: an assumption, "
            "docs/wear-performance.md), [300 mm, --new-diameter-mm)")] = 770.0,
        new_diameter_mm: Annotated[float, typer.Option(
            help="new wheel diameter [mm] (840: the 转K2 wheel), (300, 1300]")] = 840.0,
        json_out: Annotated[bool, typer.Option("--json", help="summary as JSON on stdout")
                            ] = False,
    ) -> None:
        """Evolve a wheel profile by wear over the mileage of a duty.

        Each step runs the duty's cases with frozen profiles, sums the local wear
        (Archard with the KTH map, or USFD) through every contact patch, spreads it
        round the circumference, scales it to the step whose largest depth is
        --max-depth-step-mm, smooths and updates the profile.  Stops at --mileage-km
        or, unless --past-limits, when the first re-profiling limit is reached.
        Checkpoint after every step; Ctrl-C then --resume gives the same result.
        With --evaluate-km the worn states run the paper's scenarios (f, GB/T 5599
        verdicts; --evaluate-stability: the ramp-down critical speed); the
        re-profiling interval and the wheel life in km are always reported.
        """
        from treadopt.wear import WearSettings, default_duty, load_duty
        from treadopt.wear.evolution import CHECKPOINT, WearStopped, run_wear, write_summary

        stopped: list[int] = []
        with user_errors({"mileage": "--mileage-km", "archard_slip": "--archard-slip"}):
            check_option("--mileage-km", mileage_km, 0.0, 2e6, "km", low_open=True)
            check_option("--max-depth-step-mm", max_depth_step_mm, 0.001, 2.0, "mm")
            check_option("--smoothing-mm", smoothing_mm, 0.0, 8.0, "mm")
            check_output_dir(out, "--out")
            mileages = parse_mileages(evaluate_km)
            check_option("--evaluate-seeds", evaluate_seeds, 1, 50, integer=True)
            check_option("--new-diameter-mm", new_diameter_mm, 300.0, 1300.0, "mm",
                         low_open=True)
            check_option("--last-turning-diameter-mm", last_turning_diameter_mm, 300.0,
                         new_diameter_mm, "mm", high_open=True)
            w = profile_from_option(wheel, "wheel", "--wheel")
            r = profile_from_option(rail, "rail", "--rail")
            d = default_duty() if duty is None else load_duty(duty)
            if wagon is not None:
                from treadopt.commands._common import wagon_from_option

                wagon_from_option(wagon)  # checks the name or file now
                d = replace(d, cases=tuple(replace(c, wagon=wagon) for c in d.cases))
            settings = WearSettings(law=law, max_depth_step=max_depth_step_mm * 1e-3,
                                    smoothing=smoothing_mm * 1e-3, archard_slip=archard_slip)
            ckpt = Path(out) / CHECKPOINT
            if resume and not ckpt.is_file():
                from treadopt.errors import InputError

                raise InputError("--resume", str(out), f"a folder holding {CHECKPOINT}")
            if not resume and ckpt.exists():
                from treadopt.errors import OutputError

                raise OutputError("--out", str(out), "a folder without a wear checkpoint",
                                  "it holds one: add --resume or choose another --out")
            prepare_output_dir(out, "--out")
            t0 = time.perf_counter()

            start_km: list[float] = []  # mileage when this invocation began (resume)

            def progress(kind, info):
                if kind == "run":
                    return
                el = time.perf_counter() - t0
                if not start_km:
                    start_km.append(info["mileage_km"] - info["step_km"])
                done_km = info["mileage_km"] - start_km[0]
                left_km = max(mileage_km - info["mileage_km"], 0.0)
                eta = el / done_km * left_km if done_km > 0 else math.nan
                L = info["left"]
                say(f"step {info['step']}: {info['mileage_km']:.0f} km (+{info['step_km']:.0f}),"
                    f" max rate {info['max_rate_mm_per_10000km']:.2f} mm/10000 km, Sd "
                    f"{L['Sd_mm']:.2f} Sh {L['Sh_mm']:.2f} qR {L['qR_mm']:.2f} hollow "
                    f"{L['hollow_mm']:.2f} mm, conicity {info['conicity_3mm']:.3f}; "
                    f"{el:.0f} s, ETA {eta:.0f} s (at this rate)")

            failure = None
            n_workers = workers_from_option(workers)
            # one pool for the steps' runs and the evaluation; the results do not depend on it
            backend = None
            if n_workers > 1:
                from treadopt.optimize.backends import ProcessBackend

                backend = ProcessBackend(n_workers)
            map_fn = None if backend is None else backend.map
            with backend or contextlib.nullcontext():
                try:
                    with stop_signals(stopped):
                        history = run_wear(w, r, d, settings, mileage_km * 1e3, checkpoint=ckpt,
                                           resume=resume, progress=progress,
                                           stop_at_limit=not past_limits,
                                           map_fn=map_fn)
                except WearStopped as exc:  # files of the states reached, then status 1
                    failure, history = exc, exc.history
                except KeyboardInterrupt:  # the backend has stopped its workers
                    how = "terminated (SIGTERM)" if stopped == [signal.SIGTERM] else "interrupted"
                    say(f"{how}: the last finished step is saved in {ckpt}; continue with --resume")
                    raise typer.Exit(code=EXIT_SIGTERM if stopped == [signal.SIGTERM]
                                     else EXIT_SIGINT) from None
                from treadopt.profiles.io import write_csv, write_simpack

                last = len(history.profiles) - 1
                for side, name in ((0, "left"), (1, "right")):
                    p = history.profile(last, side, f"{w.name} worn {history.mileage_km:.0f} km")
                    write_csv(p, Path(out) / f"worn_{name}.csv")
                    write_simpack(p, Path(out) / f"worn_{name}.prw")
                from treadopt.wear.life import wheel_life

                life = wheel_life(history.records, new_diameter_mm * 1e-3,
                                  last_turning_diameter_mm * 1e-3)
                performance = None
                if evaluate_km is not None:
                    performance = _evaluate(history, w, r, wagon, mileages, evaluate_seeds,
                                            evaluate_stability, evaluate_quick, stopped, ckpt,
                                            map_fn)
                _write_states(history, Path(out), w.name, performance)
                info = _summary(history, d, settings, w.name, life, performance)
                info["stopped"] = None if failure is None else str(failure)
                write_summary(Path(out) / "wear.json", history, info)
                hits = [h["mileage_km"] for h in info["first_limit"].values() if h]
                _plots(history, Path(out), w.name, min(hits) if hits else None)
                from treadopt.report.wear_report import build_wear_report

                report = build_wear_report(out)
                info["report"] = str(report)
        if json_out:
            print_json(info)
        else:
            if info["performance"] is not None:
                show(_performance_table(info["performance"]))
            lf = info["life"]
            if lf["life_km"] is None:
                say(f"wheel life: {lf['note']}")
            else:
                say(f"re-profiling interval {lf['interval_km']:.0f} km ({lf['limit']}, "
                    f"{lf['side']} wheel), {lf['diameter_loss_mm']:.2f} mm of diameter each; "
                    f"{lf['new_diameter_mm']:.0f} -> {lf['last_turning_diameter_mm']:.0f} mm "
                    f"allows {lf['reprofilings']} re-profilings: life {lf['life_km']:.0f} km "
                    "(last-turning diameter: see docs/wear-performance.md)")
            show(f"report written: {info['report']}")
            for side in ("left", "right"):
                hit = info["first_limit"][side]
                if hit is None:
                    say(f"{side} wheel: no re-profiling limit reached by "
                        f"{info['mileage_km']:.0f} km")
                else:
                    say(f"{side} wheel: first limit {hit['measure']} {hit['kind']} "
                        f"{hit['bound_mm']} mm at {hit['mileage_km']:.0f} km ({hit['source']})")
            f = info["final"]["left"]
            say(f"after {info['mileage_km']:.0f} km: tread wear {f['tread_wear_mm']:.2f} mm, "
                f"flange wear {f['flange_wear_mm']:.2f} mm, worn area {f['worn_area_mm2']:.1f} "
                f"mm^2; re-profiling removes {f['diameter_loss_mm']:.2f} mm of diameter "
                f"({f['removed_area_mm2']:.1f} mm^2 of section)")
        if failure is not None:
            error(str(failure))
            raise typer.Exit(code=EXIT_NOT_OK)
        bad = [f"{st['name']}: {st['status']}" for st in
               (info["performance"] or {}).get("states", []) if st["status"] != "ok"]
        if bad:  # a worn state derailed or lifted a wheel: the files say so, exit status 1
            error("evaluation not ok: " + "; ".join(bad) + " (exit status 1)")
            raise typer.Exit(code=EXIT_NOT_OK)
        if info["mileage_km"] < mileage_km - 1e-3:
            warning(f"stopped at a re-profiling limit before {mileage_km:g} km "
                    "(--past-limits to go on)")
