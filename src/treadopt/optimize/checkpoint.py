"""Checkpoint files of long MPGA runs and the per-generation log CSV.

A checkpoint is a pickle of the complete GA state (RNG state, populations,
objectives, Pc/Pm, elite record, cache, history, counters), preceded by a
magic header and written atomically (temporary sibling + ``os.replace``), so
a crash or Ctrl-C never leaves a truncated file.  Reading uses a restricted
unpickler (the Python ``pickle`` documentation's "restricting globals"
recipe): only numpy arrays, scalars and random generators, a few builtin
containers and classes defined in treadopt can be reconstructed, so a crafted file cannot name and call an arbitrary function.
"""

from __future__ import annotations

import importlib
import io
import os
import pickle
from pathlib import Path
from typing import Any

from treadopt._atomic import atomic_write_bytes, atomic_write_text
from treadopt.errors import InputError

__all__ = ["CHECKPOINT_VERSION", "write_checkpoint", "read_checkpoint", "write_csv_rows",
           "restricted_loads"]

CHECKPOINT_VERSION = 1
_MAGIC = b"TREADOPT-MPGA-CHECKPOINT\n"

# What a GA state pickles: arrays, dtypes and scalars (numpy 1.x and 2.x module
# names), the RNG and its seed sequence, and builtin containers.
_NUMPY_GLOBALS = {
    "numpy": {"ndarray", "dtype", "sum"},
    "numpy.core.multiarray": {"_reconstruct", "scalar"},
    "numpy._core.multiarray": {"_reconstruct", "scalar"},
    "numpy.core.numeric": {"_frombuffer"},
    "numpy._core.numeric": {"_frombuffer"},
    "numpy.random._pickle": {"__generator_ctor", "__bit_generator_ctor",
                             "__randomstate_ctor"},
    "numpy.random._pcg64": {"PCG64", "PCG64DXSM"},
    "numpy.random._mt19937": {"MT19937"},
    "numpy.random._philox": {"Philox"},
    "numpy.random._sfc64": {"SFC64"},
    "numpy.random.bit_generator": {"SeedSequence", "__pyx_unpickle_SeedSequence"},
    "builtins": {"set", "frozenset", "tuple", "list", "dict", "complex", "slice", "range",
                 "bytearray"},
    "collections": {"OrderedDict"},
}


class _RestrictedUnpickler(pickle.Unpickler):
    """Unpickler that reconstructs only the globals a GA state needs.

    The numpy and builtin names of ``_NUMPY_GLOBALS``, classes (never
    functions) defined in modules under ``classes``, and any object defined
    in modules under ``callables``.
    """

    def __init__(self, file: io.BytesIO, classes: tuple[str, ...], callables: tuple[str, ...]):
        super().__init__(file)
        self.classes, self.callables = classes, callables

    def find_class(self, module: str, name: str) -> Any:
        if name in _NUMPY_GLOBALS.get(module, ()):
            return super().find_class(module, name)
        if module.startswith(self.classes + self.callables) and "." not in name:
            obj = getattr(importlib.import_module(module), name, None)
            own = getattr(obj, "__module__", None) == module
            if own and (isinstance(obj, type) or module.startswith(self.callables)):
                return obj
        raise pickle.UnpicklingError(f"global {module}.{name} is not allowed in a checkpoint")


def restricted_loads(data: bytes, classes: tuple[str, ...] = ("treadopt.",),
                     callables: tuple[str, ...] = ()) -> Any:
    """Unpickle ``data`` allowing only GA-state globals (raises ``pickle.UnpicklingError``).

    Parameters
    ----------
    data : bytes
        Pickle stream (without the magic header).
    classes : tuple of str
        Module prefixes whose classes may be reconstructed.
    callables : tuple of str
        Module prefixes whose functions may be referenced too (pymoo stores
        its operator functions in its algorithm objects).
    """
    return _RestrictedUnpickler(io.BytesIO(data), tuple(classes), tuple(callables)).load()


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
    try:
        payload = restricted_loads(data[len(_MAGIC):])
    except pickle.UnpicklingError as exc:
        raise InputError("checkpoint", os.fspath(path),
                         "a treadopt MPGA checkpoint file", f"unreadable: {exc}") from exc
    if not isinstance(payload, dict) or payload.get("version") != CHECKPOINT_VERSION:
        version = payload.get("version") if isinstance(payload, dict) else None
        raise InputError("checkpoint version", version, str(CHECKPOINT_VERSION))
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
