"""Helpers shared by the CLI sub-commands."""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from typing import Any

import typer
from rich.console import Console

from treadopt.assess._io import json_default
from treadopt.errors import TreadoptError

console = Console(stderr=True)


def print_json(data: Any) -> None:
    """Write ``data`` as JSON to stdout (numpy values converted)."""
    sys.stdout.write(json.dumps(data, indent=2, default=json_default) + "\n")


@contextmanager
def user_errors():
    """Turn treadopt errors into a one-line message and exit code 2."""
    try:
        yield
    except TreadoptError as exc:
        console.print(f"[red]error:[/red] {exc}")
        raise typer.Exit(code=2) from exc
