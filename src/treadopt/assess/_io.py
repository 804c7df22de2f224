"""JSON files of assessment results, written atomically (treadopt._atomic)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from treadopt._atomic import atomic_write_text


def json_default(obj: Any) -> Any:
    """``json.dumps`` default: numpy arrays and scalars as Python values."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def json_safe(obj: Any) -> Any:
    """``obj`` with numpy values converted and non-finite floats as None.

    Strict JSON has no Infinity/NaN; a failed run's infinite objective or
    amplitude is written as ``null`` (the loaders turn it back into inf).
    """
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def inf_if_none(value: Any) -> float:
    """Inverse of :func:`json_safe` for a float that may have been inf."""
    return float("inf") if value is None else float(value)


def write_json_atomic(path: str | os.PathLike, data: Any) -> Path:
    """Write ``data`` as strict JSON to ``path`` (temporary file + os.replace)."""
    text = json.dumps(json_safe(data), indent=2, default=json_default, allow_nan=False)
    return atomic_write_text(path, text + "\n")


def read_json(path: str | os.PathLike) -> Any:
    """Read a JSON file written by :func:`write_json_atomic`."""
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)
