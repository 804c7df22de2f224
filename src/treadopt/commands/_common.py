"""Helpers shared by the CLI sub-commands."""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.text import Text

from treadopt.assess._io import json_default
from treadopt.errors import InputError, RunNotOkError, TreadoptError
from treadopt.limits import check_range

#: Exit status of every command (README, "Exit status"): 0 = finished and every
#: result "ok"; 1 = finished, but a result is not "ok" (a run derailed or lifted a
#: wheel, no feasible design); 2 = bad input or output location, nothing computed;
#: 130 = stopped by Ctrl-C (SIGINT), 143 = stopped by SIGTERM (both after the last
#: checkpoint).
EXIT_OK = 0
EXIT_NOT_OK = 1
EXIT_INPUT = 2
EXIT_SIGINT = 130
EXIT_SIGTERM = 143

#: The exit codes as shown by ``--help``.
EXIT_STATUS_HELP = (
    "Exit status: 0 = finished, every result ok; 1 = finished, but a result is not ok (a "
    "run derailed, lifted a wheel or blew up, or a design case found no feasible design; "
    "the files are written); 2 = bad input or output location, nothing computed; 130 = "
    "stopped by Ctrl-C, 143 = stopped by SIGTERM (both after the last checkpoint).")

#: Messages, tables and progress go to stderr (stdout carries --json only).  Markup is
#: off: every string is shown as written, so "[mm]", "[kN]" or a TOML table name such
#: as "[mpga]" in a message or a table cell is not taken for a Rich style tag.
console = Console(stderr=True, markup=False)


def say(text: str, style: str | None = None) -> None:
    """Print ``text`` as plain text (no markup), optionally in one style."""
    console.print(Text(str(text), style=style or ""), soft_wrap=True)


def labelled(label: str, style: str, text: str) -> None:
    """Print ``label`` in ``style`` followed by ``text`` as plain text."""
    # soft wrap: one line however long (the terminal wraps it; a log file keeps it whole)
    console.print(Text.assemble((label, style), " ", str(text)), soft_wrap=True)


def error(text: str) -> None:
    """One-line error message on stderr."""
    labelled("error:", "bold red", text)


def warning(text: str) -> None:
    """One-line warning on stderr."""
    labelled("warning:", "yellow", text)


#: Every command that writes files writes them into one folder, ``--out DIR``
#: (created if missing), by default ``treadopt-out/<command>/`` in the current folder.
OUT_ROOT = Path("treadopt-out")


def default_out(command: str) -> Path:
    """Default output folder of ``command``: ``treadopt-out/<command>``."""
    return OUT_ROOT / command


def out_option(command: str, what: str = "") -> Any:
    """The ``--out DIR`` option of ``command`` (an Annotated type for its parameter)."""
    text = f"Output folder{' for ' + what if what else ''} (created if missing)."
    return Annotated[Path, typer.Option("--out", help=text)]


def print_json(data: Any) -> None:
    """Write ``data`` as JSON to stdout (numpy values converted)."""
    sys.stdout.write(json.dumps(data, indent=2, default=json_default) + "\n")


#: Check a command-line value in the unit the user typed it in (returns it); the error
#: names the option as typed: ``--gauge-mm = 0 mm is invalid; valid: [900, 1800] mm``.
check_option = check_range


@contextmanager
def user_errors(options: dict[str, str] | None = None):
    """Turn treadopt errors into a one-line message and exit code 2.

    Parameters
    ----------
    options : dict, optional
        Parameter name of a lower layer -> the option the user typed for it
        (same unit), so that e.g. a ``dx`` error reads ``--dx-m = ...``.
    """
    try:
        yield
    except RunNotOkError as exc:  # valid input, but a run did not end "ok"
        error(str(exc))
        raise typer.Exit(code=EXIT_NOT_OK) from exc
    except InputError as exc:
        if options and exc.name in options:
            exc = InputError(options[exc.name], exc.value, exc.valid, exc.detail, unit=exc.unit)
        error(str(exc))
        raise typer.Exit(code=EXIT_INPUT) from exc
    except TreadoptError as exc:
        error(str(exc))
        raise typer.Exit(code=EXIT_INPUT) from exc
    except OSError as exc:  # a file system problem during the run: one line, no traceback
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        error(f"{where}{exc.strerror or exc}")
        raise typer.Exit(code=EXIT_INPUT) from exc


#: The ``--wagon`` option of every simulating command.
WAGON_HELP = ("Wagon: a built-in name (k2-empty = the paper's empty wagon, k2-loaded = "
              "loaded to 21 t per axle) or a TOML file of parameter overrides.")
WagonOption = Annotated[str, typer.Option("--wagon", help=WAGON_HELP)]
DEFAULT_WAGON = "k2-empty"


def wagon_from_option(spec: str):
    """The wagon of ``--wagon`` (built-in name or TOML file); errors name ``--wagon``."""
    from treadopt.vehicle.wagons import get_wagon

    try:
        return get_wagon(spec)
    except InputError as exc:
        raise InputError("--wagon", exc.value, exc.valid, exc.detail, unit=exc.unit) from None
