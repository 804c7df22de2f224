"""``treadopt optimize``: the paper's whole study (conicity study, GA, comparison, report).

With no arguments it runs the full study of the paper on the built-in
defaults (:class:`treadopt.study.StudyConfig`); ``--quick`` runs a
reduced study that still exercises every stage.  Evaluations run on local
processes (``--workers``) or on a Dask cluster (``--scheduler``); a seeded
run gives the same results on either.  Ctrl-C or SIGTERM stops the run; the
finished treads of the conicity study and the last complete GA generation are
kept, the stop message lists what was saved, and ``--resume`` continues it
with the settings it was started with (a difference is refused before
anything runs; a finished run is reported as complete).  Results go to
stdout, progress, warnings and errors to stderr.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import re
import signal
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.live import Live
from rich.logging import RichHandler
from rich.table import Table
from rich.text import Text

from treadopt.commands._common import (
    EXIT_NOT_OK,
    EXIT_SIGINT,
    EXIT_SIGTERM,
    WAGON_HELP,
    check_option,
    console,
    default_out,
    labelled,
    out_option,
    print_json,
    say,
    stop_signals,
    user_errors,
    warning,
)
from treadopt.errors import InputError

_Out = out_option("optimize", "the run folder (summary.json, profiles, GA logs, report.html)")
DEFAULT_OUT = default_out("optimize")

#: Seconds to wait for the Dask scheduler of --scheduler before giving up.
SCHEDULER_TIMEOUT_S = 10.0
_SCHEDULER = re.compile(r"^(tcp|tls)://[^\s/:]+:\d{1,5}$")
_CASES = {"1": (1,), "2": (2,), "both": (1, 2)}


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _config(quick: bool, config_file: Path | None, method: str | None, case: str | None,
            seed: int | None, wagon: str | None = None, preset: str = "paper"):
    from dataclasses import replace

    from treadopt.study import StudyConfig
    from treadopt.study.config import PRESETS

    if preset not in PRESETS:
        raise InputError("--preset", preset, " | ".join(PRESETS))
    if preset == "robust":
        cfg = StudyConfig.robust(quick=quick)
    else:
        cfg = StudyConfig.quick() if quick else StudyConfig()
    if config_file is not None:
        cfg = StudyConfig.from_toml(config_file, cfg)
    changes = {}
    if method is not None:
        changes["method"] = method
    if case is not None:
        if case not in _CASES:
            raise InputError("--case", case, "1, 2 or both")
        changes["cases"] = _CASES[case]
    if seed is not None:
        changes["seed"] = seed
    if wagon is not None:
        changes["wagon"] = wagon
    return replace(cfg, **changes) if changes else cfg


def _backend(workers: int, scheduler: str | None):
    from treadopt.optimize.backends import DaskBackend, ProcessBackend, SerialBackend

    if scheduler is not None:
        if not _SCHEDULER.match(scheduler):
            raise InputError("--scheduler", scheduler, "tcp://HOST:PORT (e.g. tcp://10.0.0.5:8786)")
        return DaskBackend(scheduler)
    return ProcessBackend(max_workers=workers) if workers > 1 else SerialBackend()


def _stop_children(timeout: float = 5.0) -> None:
    """Terminate the worker processes this process started (GA pool, conicity study,
    evaluation): after a stop their work is lost anyway, and none may outlive the run."""
    children = multiprocessing.active_children()
    for proc in children:
        proc.terminate()
    for proc in children:
        proc.join(timeout)
        if proc.is_alive():
            proc.kill()


class _LineHandler(logging.Handler):
    """A log record as one plain line on the console (``warning: ...``)."""

    def emit(self, record: logging.LogRecord) -> None:
        labelled(f"{record.levelname.lower()}:", "yellow", record.getMessage())


def _not_in_summary(record: logging.LogRecord) -> bool:
    """False for the warnings the summary holds: they are printed once, with the results."""
    from treadopt.study.pipeline import SUMMARY_WARNING

    return not getattr(record, SUMMARY_WARNING, False)


@contextmanager
def _log_to_console():
    """Show treadopt warnings (failed runs ...) above the live display, not through it."""
    logger = logging.getLogger("treadopt")
    if console.is_terminal:
        handler = RichHandler(console=console, show_path=False, level=logging.WARNING)
    else:  # a log file: one line per message, no columns or wrapping
        handler = _LineHandler(level=logging.WARNING)
    handler.addFilter(_not_in_summary)
    logger.addHandler(handler)
    try:
        yield
    finally:
        logger.removeHandler(handler)


class _Display:
    """Progress on stderr: a live table on a terminal, plain lines otherwise.

    The live table has six columns, so its headers fit an 80-column terminal;
    written to a file or a pipe (no terminal), each change of the progress is
    one line of its own, so a log file reads top to bottom.
    """

    COLUMNS = ("stage", "done", "evaluations (cache)", "best f", "feasible", "time")

    def __init__(self, plain: bool | None = None) -> None:
        self.start = time.perf_counter()
        self.last = None
        self.plain = (not console.is_terminal) if plain is None else plain
        self._last_line = ""
        self.live = (None if self.plain else
                     Live(self._table(), console=console, refresh_per_second=4,
                          transient=False))

    def _cells(self) -> tuple[str, ...]:
        p = self.last
        elapsed = f"{time.perf_counter() - self.start:.0f} s"
        if p is None:
            return ("starting", "", "", "", "", elapsed)
        share = "" if p.feasible_share != p.feasible_share else f"{100 * p.feasible_share:.0f} %"
        best = "" if p.best_f == float("inf") or p.best_f >= 1e9 else f"{p.best_f:.5f}"
        eta = "" if p.eta != p.eta else f", ETA {p.eta:.0f} s"
        done = f"{p.done}/{p.total}" if p.total else ""
        evals = f"{p.evaluations} ({p.cache_hits})" if p.evaluations else ""
        return (p.stage, done, evals, best, share, elapsed + eta)

    def _table(self) -> Table:
        t = Table(title="treadopt optimize", caption=getattr(self.last, "message", "") or None)
        for col in self.COLUMNS:
            t.add_column(col, no_wrap=col in ("done", "best f", "feasible"))
        t.add_row(*self._cells())
        return t

    def _line(self) -> str:
        stage, done, evals, best, share, when = self._cells()
        parts = [f"{stage}: {self.last.message}" if self.last.message else stage]
        parts += [f"{done} done"] if done else []
        parts += [f"{evals.split()[0]} evaluations, {evals.split()[1][1:-1]} cache hits"
                  ] if evals else []
        parts += [f"best f {best}"] if best else []
        parts += [f"feasible {share}"] if share else []
        return f"[{when}] " + " | ".join(parts)

    def __call__(self, p) -> None:
        self.last = p
        if self.live is not None:
            self.live.update(self._table())
            return
        line = self._line()
        key = line.split("] ", 1)[1]
        if key != self._last_line:  # one line per change, never a redraw
            self._last_line = key
            say(line)

    def __enter__(self) -> _Display:
        if self.live is not None:
            self.live.start()
        return self

    def __exit__(self, *exc) -> None:
        if self.live is not None:
            self.live.stop()


#: Results (the summary table and the case lines) go to stdout, so that ``> out.txt`` or a
#: pipe captures them; progress, warnings and errors stay on stderr (``console``).
results = Console(markup=False)


def _result(text: str) -> None:
    """One line of the results on stdout (plain text, never wrapped)."""
    results.print(Text(str(text)), soft_wrap=True)


def _cell(value, verdict, scale: float = 1.0, spec: str = ".4g") -> str:
    if value is None:
        return "-"
    text = format(value * scale, spec)
    return text if verdict is None else f"{text} {verdict}"


def _windows(windows) -> str:
    return ", ".join(f"{a:.0f}-{b:.0f}" for a, b in windows) if windows else "none"


def _stability_rows(table: Table, profiles: list[dict]) -> float | None:
    """The figures the stability requirement is judged on; returns the required speed."""
    stab = [p.get("stability") or {} for p in profiles]
    if not any(stab):
        table.add_row("critical hunting speed", "km/h", "", *(
            _cell(p.get("critical_speed_kmh"), None, spec=".0f") for p in profiles))
        return None
    required = next((s["required_speed_kmh"] for s in stab if s.get("required_speed_kmh")),
                    None)
    table.add_row("critical speed: median", "km/h", "", *(
        _cell(s.get("median_kmh"), None, spec=".0f") for s in stab))
    table.add_row("critical speed: conservative", "km/h",
                  "" if required is None else f">= {required:.4g}", *(
                      _cell(s.get("conservative_kmh"), s.get("verdict"), spec=".0f")
                      for s in stab))
    table.add_row("unstable speed windows", "km/h", "", *(
        _windows(s.get("windows_kmh")) if s else "-" for s in stab))
    return required


def _case_line(name: str, case: dict, summary: dict) -> str:
    """What a case presents: the design of its Des profile (the one chosen on the
    selection seeds, as in profiles/ and the report), else why there is none."""
    des = next((p for p in summary.get("profiles", []) if p.get("case") == name), None)
    sel = (summary.get("design_selection") or {}).get(name) or {}
    ga = (f"GA: {case['n_evaluations']} evaluations, {case['cache_hits']} cache hits, "
          f"{case.get('outcome', case['stop_reason'])}")
    if des is None or not des.get("design_mm"):
        why = sel.get("note") or "no design presented"
        return f"{name}: no Des{name[-1]} presented ({why}); {ga}"
    design = ", ".join(f"{n} = {v:.4g}" for n, v in zip(des["design_names"], des["design_mm"],
                                                       strict=True))
    rank = sel.get("chosen_ga_rank")
    seeds = summary.get("selection_seeds") or []
    origin = (f"GA rank {rank} of the candidates re-evaluated on {len(seeds)} selection seeds"
              if rank is not None else "the GA optimum")
    return f"{name}: {des['name']} ({design} mm; {origin}); {ga}"


def _print_summary(summary: dict, out: Path) -> None:
    """Profiles side by side on stdout: each objective term with its unit, limit and
    verdict, the stability figures, and what each case presents."""
    profiles = summary["profiles"]
    crit = summary.get("criteria", {})
    load = summary.get("load_case") or {}
    title = (f"{' vs '.join(p['name'] for p in profiles)} on {summary['rail']} at "
             f"{summary['speed_kmh']:g} km/h")
    caption = (f"{load['wagon']}: static wheel load {load['static_wheel_load_kN']:.1f} kN"
               if load else None)
    table = Table(title=title, caption=caption)
    table.add_column("quantity")
    table.add_column("unit")
    table.add_column("limit", justify="right")
    for p in profiles:
        table.add_column(p["name"], justify="right")
    table.add_row("f, objective (paper Eq. 21)", "-", "", *(
        _cell((p["objective"] or {}).get("f"), None) for p in profiles))
    for key in ("f1", "f2", "f3", "f4", "f5"):
        c = crit.get(key, {"name": key, "unit": "-", "limit": None})
        scale, unit = (1e-3, "kN") if c["unit"] == "N" else (1.0, c["unit"])
        limit = "-" if c.get("limit") is None else format(c["limit"] * scale, ".4g")
        table.add_row(f"{key} {c['name']}", unit, limit, *(
            _cell((p["objective"] or {}).get(key), (p.get("verdicts") or {}).get(key), scale)
            for p in profiles))
    table.add_row("equivalent conicity at 3 mm", "-", "", *(
        _cell(p.get("conicity_3mm"), None) for p in profiles))
    required = _stability_rows(table, profiles)
    table.add_row("evaluation status", "", "", *(
        str((p["objective"] or {}).get("status", "")) for p in profiles))
    results.print(table)
    if crit:
        _result(f"f3-f5: {crit['f3']['statistic']} (GB/T 5599-2019); f1: "
                f"{crit['f1']['statistic']} (UIC 518); f2: {crit['f2']['statistic']}")
    if required is not None:
        cfg = summary.get("config") or {}
        margin = cfg.get("stability_margin")
        how = f"{margin:g} x {summary['speed_kmh']:g} km/h; " if margin else ""
        if cfg.get("stability_rule") == "lm":  # the robust study's rule (docs/robustness.md)
            how = (f"the largest of {how.rstrip('; ')}, 1.1 x 120 km/h and LM's conservative "
                   "critical speed minus the search tolerance; ")
        _result(f"stability: a Des must be stable up to {required:.4g} km/h ({how}EN 14363 "
                "tests at 1.1 x the admissible speed) on the conservative critical speed, the "
                "lowest speed at which any seed is unstable (median: half of them are; "
                "windows: unstable speeds below a stable one)")
    for name, c in summary["cases"].items():
        _result(_case_line(name, c, summary))
    if summary.get("robustness"):
        from treadopt.study.robustness import panel_lines

        for line in panel_lines(summary["robustness"]):
            _result(line)
    _result(f"report: {out / 'report.html'}")


def not_ok(summary: dict) -> list[str]:
    """Why a finished study did not end "ok" (empty if it did)."""
    why = [f"{name}: no feasible design" for name, c in summary.get("cases", {}).items()
           if not c.get("feasible", True)]
    why += [f"{p['name']}: evaluation status {p['objective'].get('status')}"
            for p in summary.get("profiles", [])
            if p.get("objective") and p["objective"].get("status") != "ok"]
    return why


def register(app: typer.Typer) -> None:
    """Add the ``optimize`` command to ``app``."""

    @app.command("optimize")
    def optimize(
        quick: Annotated[bool, typer.Option(
            "--quick", help="Reduced study (tiny GA, short tracks): every stage in minutes.")
        ] = False,
        preset: Annotated[str, typer.Option(
            "--preset", help="paper (the paper's study, default) or robust (empty and loaded "
            "wagon, set-up tolerances, wear concentration, stability against LM; "
            "docs/robustness.md).")] = "paper",
        out: _Out = DEFAULT_OUT,
        config: Annotated[Path | None, typer.Option(
            "--config", help="TOML file of study settings (see StudyConfig).")] = None,
        resume: Annotated[bool, typer.Option(
            "--resume", help="Continue the stopped run in --out (same options as its start).")
        ] = False,
        workers: Annotated[int | None, typer.Option(
            "--workers", help="Local worker processes (default: all cores).")] = None,
        scheduler: Annotated[str | None, typer.Option(
            "--scheduler", help="Dask scheduler tcp://HOST:8786 for the GA evaluations.")
        ] = None,
        method: Annotated[str | None, typer.Option(
            "--method", help="mpga (the paper) or nsga2.")] = None,
        case: Annotated[str | None, typer.Option(
            "--case", help="Design case: 1, 2 or both.")] = None,
        seed: Annotated[int | None, typer.Option("--seed", help="Optimiser seed.")] = None,
        wagon: Annotated[str | None, typer.Option(
            "--wagon", help=WAGON_HELP + " Overrides the study file's wagon.")] = None,
        as_json: Annotated[bool, typer.Option(
            "--json", help="Print summary.json to stdout at the end.")] = False,
    ) -> None:
        """Run the paper's study: optimal conicity, GA per case, LM vs Des1 vs Des2, report."""
        from treadopt.optimize.backends import DaskBackend
        from treadopt.study import run_study
        from treadopt.study.pipeline import check_study_inputs
        from treadopt.study.runfolder import completed_summary

        with user_errors({"scheduler": "--scheduler", "wagon": "--wagon"}):
            n = _cores() if workers is None else workers
            check_option("--workers", n, 1, None, integer=True)
            cfg = _config(quick, config, method, case, seed, wagon, preset)
            if resume:
                _check_quick(cfg, out, quick, lambda: _config(not quick, config, method, case,
                                                               seed, wagon, preset))
            # every check that needs no computation, before the display starts and before
            # anything is written: profiles, wagon, method, output folder, --resume (the
            # settings of the run there), scheduler
            check_study_inputs(cfg, out, resume, "--out")
            finished = completed_summary(out) if resume else None
            if finished is not None:
                labelled("complete:", "green", f"the run in {out} has finished (summary.json); "
                         "nothing to resume, nothing recomputed. Its results:")
                _show(finished, out, as_json)
                return
            backend = _backend(n, scheduler)
            if isinstance(backend, DaskBackend):
                backend.connect(timeout=SCHEDULER_TIMEOUT_S)
            stopped: list[int] = []
            try:
                with stop_signals(stopped, _stop_children), backend, _log_to_console(), _Display() as display:
                    summary = run_study(cfg, out, backend=backend, resume=resume,
                                        progress=display, workers=n)
            except KeyboardInterrupt:
                _stop_children()
                how = "terminated (SIGTERM):" if stopped == [signal.SIGTERM] else "interrupted:"
                labelled(how, "yellow", _stop_message(cfg, out))
                code = EXIT_SIGTERM if stopped == [signal.SIGTERM] else EXIT_SIGINT
                raise typer.Exit(code=code) from None
        _show(summary.summary, out, as_json)


def _check_quick(cfg, out: Path, quick: bool, other) -> None:
    """Refuse to resume a --quick run without --quick (or the reverse), saying so: the
    whole list of differing settings would hide the one option that makes them."""
    from treadopt.errors import ConfigError, TreadoptError
    from treadopt.study.runfolder import describe_changes, resume_changes

    changes = resume_changes(cfg, out)
    if not changes:
        return
    try:
        alternative = other()
    except TreadoptError:  # the settings are not valid the other way: no such hint
        return
    if resume_changes(alternative, out) == []:
        there, fix = ("without", "drop") if quick else ("with", "add")
        raise ConfigError(
            f"--resume: {out} holds a run started {there} --quick, another configuration "
            f"({describe_changes(changes)}); {fix} --quick to continue it, or run without "
            "--resume to start a new run")


def _stop_message(cfg, out: Path) -> str:
    """What a stopped run kept, exactly (read from the folder)."""
    from treadopt.study.runfolder import saved_stages

    saved = saved_stages(cfg, out)
    if not saved:
        what = ("no tread of the conicity study and " if cfg.conicity_study.run else "") + (
            "no GA population")
        return (f"nothing finished yet was saved in {out} ({what} had finished); --resume "
                "starts the run again.")
    return (f"saved in {out}: {'; '.join(saved)}; --resume (with the same options) continues "
            "from there, the rest is computed again.")


def _show(summary: dict, out: Path, as_json: bool) -> None:
    """The results on stdout, the warnings once on stderr, and the exit status."""
    if as_json:
        print_json(summary)
    else:
        _print_summary(summary, out)
    for text in summary.get("warnings", []):
        warning(text)
    why = not_ok(summary)
    if why:
        labelled("not ok:", "bold red", "; ".join(why) + " (exit status 1)")
        raise typer.Exit(code=EXIT_NOT_OK)
