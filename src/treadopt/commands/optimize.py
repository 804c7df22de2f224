"""``treadopt optimize``: the paper's whole study (conicity study, GA, comparison, report).

With no arguments it runs the full study of the paper on the built-in
defaults (:class:`treadopt.study.StudyConfig`); ``--quick`` runs a
reduced study that still exercises every stage.  Evaluations run on local
processes (``--workers``) or on a Dask cluster (``--scheduler``); a seeded
run gives the same results on either.  Ctrl-C stops after the last complete
generation; ``--resume`` continues it.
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
from rich.live import Live
from rich.logging import RichHandler
from rich.table import Table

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
            seed: int | None, wagon: str | None = None):
    from dataclasses import replace

    from treadopt.study import StudyConfig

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


@contextmanager
def _stop_signals(received: list[int]):
    """SIGTERM behaves like Ctrl-C (SIGINT): the workers are stopped and KeyboardInterrupt
    is raised, so the run ends after its last checkpoint.  The signals received are
    appended to ``received`` (to tell the two apart)."""

    def stop(signum, _frame) -> None:
        if received:  # a second signal while stopping: let the first stop finish
            return
        received.append(signum)
        _stop_children()  # so no pool waits for its pending tasks on the way out
        raise KeyboardInterrupt

    old = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


class _LineHandler(logging.Handler):
    """A log record as one plain line on the console (``warning: ...``)."""

    def emit(self, record: logging.LogRecord) -> None:
        labelled(f"{record.levelname.lower()}:", "yellow", record.getMessage())


@contextmanager
def _log_to_console():
    """Show treadopt warnings (failed runs ...) above the live display, not through it."""
    logger = logging.getLogger("treadopt")
    if console.is_terminal:
        handler = RichHandler(console=console, show_path=False, level=logging.WARNING)
    else:  # a log file: one line per message, no columns or wrapping
        handler = _LineHandler(level=logging.WARNING)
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


def _cell(value, verdict, scale: float = 1.0, spec: str = ".4g") -> str:
    if value is None:
        return "-"
    text = format(value * scale, spec)
    return text if verdict is None else f"{text} {verdict}"


def _print_summary(summary: dict, out: Path) -> None:
    """Profiles side by side: each objective term with its unit, limit and verdict."""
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
    table.add_row("critical hunting speed", "km/h", "", *(
        _cell(p.get("critical_speed_kmh"), None, spec=".0f") for p in profiles))
    table.add_row("evaluation status", "", "", *(
        str((p["objective"] or {}).get("status", "")) for p in profiles))
    console.print(table)
    if crit:
        say(f"f3-f5: {crit['f3']['statistic']} (GB/T 5599-2019); f1: "
            f"{crit['f1']['statistic']} (UIC 518); f2: {crit['f2']['statistic']}")
    for name, c in summary["cases"].items():
        design = ", ".join(f"{n} = {v:.4g}" for n, v in zip(c["design_names"], c["design_mm"],
                                                           strict=True))
        say(f"{name} ({design} mm; {c['n_evaluations']} evaluations, {c['cache_hits']} "
            f"cache hits): {c.get('outcome', c['stop_reason'])}")
    for text in summary.get("warnings", []):
        warning(text)
    say(f"report: {out / 'report.html'}")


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
        out: _Out = DEFAULT_OUT,
        config: Annotated[Path | None, typer.Option(
            "--config", help="TOML file of study settings (see StudyConfig).")] = None,
        resume: Annotated[bool, typer.Option(
            "--resume", help="Continue the GA from the checkpoints in --out.")] = False,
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

        with user_errors({"scheduler": "--scheduler", "wagon": "--wagon"}):
            n = _cores() if workers is None else workers
            check_option("--workers", n, 1, None, integer=True)
            cfg = _config(quick, config, method, case, seed, wagon)
            # every check that needs no computation, before the display starts and before
            # anything is written: profiles, wagon, output folder, --resume, scheduler
            check_study_inputs(cfg, out, resume, "--out")
            backend = _backend(n, scheduler)
            if isinstance(backend, DaskBackend):
                backend.connect(timeout=SCHEDULER_TIMEOUT_S)
            stopped: list[int] = []
            try:
                with _stop_signals(stopped), backend, _log_to_console(), _Display() as display:
                    summary = run_study(cfg, out, backend=backend, resume=resume,
                                        progress=display, workers=n)
            except KeyboardInterrupt:
                _stop_children()
                how = "terminated (SIGTERM):" if stopped == [signal.SIGTERM] else "interrupted:"
                labelled(how, "yellow", "finished stages and the last complete GA generation "
                         f"are saved in {out}; continue with --resume.")
                code = EXIT_SIGTERM if stopped == [signal.SIGTERM] else EXIT_SIGINT
                raise typer.Exit(code=code) from None
        if as_json:
            print_json(summary.summary)
        else:
            _print_summary(summary.summary, out)
        why = not_ok(summary.summary)
        if why:
            labelled("not ok:", "bold red", "; ".join(why) + " (exit status 1)")
            raise typer.Exit(code=EXIT_NOT_OK)
