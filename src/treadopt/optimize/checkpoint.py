"""Checkpoint files of long MPGA runs and the per-generation log CSV.

A checkpoint is a pickle of the complete GA state (RNG state, populations,
objectives, Pc/Pm, elite record, cache, history, counters), preceded by a
magic header and written atomically (temporary sibling + ``os.replace``), so
a crash or Ctrl-C never leaves a truncated file.  Load checkpoints only from
trusted sources: unpickling can run code.
"""

from __future__ import annotations

import io
import os
import pickle
from pathlib import Path
from typing import Any

from treadopt._atomic import atomic_write_bytes, atomic_write_text
from treadopt.errors import InputError

__all__ = ["CHECKPOINT_VERSION", "write_checkpoint", "read_checkpoint", "write_csv_rows"]

CHECKPOINT_VERSION = 1
_MAGIC = b"TREADOPT-MPGA-CHECKPOINT\n"


def write_checkpoint(path: str | os.PathLike, state: Any) -> Path:
    """Write ``state`` to ``path`` atomically.

    Parameters
    ----------
    path : path-like
        Target file (its folder is created if needed).
    state : object
        Picklable GA state.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    buf = io.BytesIO()
    buf.write(_MAGIC)
    pickle.dump({"version": CHECKPOINT_VERSION, "state": state}, buf,
                protocol=pickle.HIGHEST_PROTOCOL)
    return atomic_write_bytes(path, buf.getvalue())


def read_checkpoint(path: str | os.PathLike) -> Any:
    """Read a checkpoint written by :func:`write_checkpoint`.

    Parameters
    ----------
    path : path-like
        Checkpoint file.

    Returns
    -------
    object
        The stored state.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("checkpoint", os.fspath(path), "an existing checkpoint file")
    data = path.read_bytes()
    if not data.startswith(_MAGIC):
        raise InputError("checkpoint", os.fspath(path), "a treadopt MPGA checkpoint file")
    payload = pickle.loads(data[len(_MAGIC):])
    if payload.get("version") != CHECKPOINT_VERSION:
        raise InputError("checkpoint version", payload.get("version"), str(CHECKPOINT_VERSION))
    return payload["state"]


def write_csv_rows(path: str | os.PathLike, header: list[str], rows: list[list[Any]]) -> Path:
    """Write a whole CSV table atomically (rewritten each generation).

    Parameters
    ----------
    path : path-like
        Target file.
    header : list of str
        Column names.
    rows : list of list
        Rows of values; floats written with ``repr`` (round-trip exact).

    Returns
    -------
    pathlib.Path
        The written file.
    """
    def fmt(value: Any) -> str:
        return repr(float(value)) if isinstance(value, float) else str(value)

    lines = [",".join(header)] + [",".join(fmt(v) for v in row) for row in rows]
    return atomic_write_text(path, "\n".join(lines) + "\n")
