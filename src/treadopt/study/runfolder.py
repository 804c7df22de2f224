"""What a run folder holds: its settings record, what a stop saved, whether it is complete.

A run of :func:`treadopt.study.run_study` writes ``run_config.json`` before
its first stage: the study settings (:meth:`StudyConfig.to_dict`) and the
parameters of the wagon they name (a wagon file may change between runs).
``--resume`` compares the settings it is given with that record before
anything is computed or written, and refuses a difference, naming every
setting that differs with its saved and its new value: a resumed run must
continue the same run, otherwise checkpoints of two problems would be mixed
and a finished stage (the conicity study) overwritten.

:func:`saved_stages` lists, after a stop, what a resume will not recompute
(treads of the conicity study, the last GA generation of each case);
:func:`completed_summary` tells a finished run (its ``summary.json`` and
``timings.json``, the pipeline's last file) from a stopped one.
"""

from __future__ import annotations

import json
import os
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from treadopt.errors import ConfigError
from treadopt.study.config import StudyConfig, load_wagon
from treadopt.study.results import case_dir, write_json

__all__ = ["RUN_CONFIG", "TREADS_DIR", "run_record", "write_run_record", "resume_changes",
           "describe_changes", "saved_stages", "completed_summary"]

#: The settings record of a run folder.
RUN_CONFIG = "run_config.json"
_FORMAT = "treadopt.run_config/1"
#: Folder of the per-tread checkpoints of the conicity study (:mod:`treadopt.study.conicity`).
TREADS_DIR = "conicity_study.treads"
#: How many differences a message lists before "and N more".
_SHOWN = 8


def _plain(value: Any) -> Any:
    """JSON-comparable form (tuples as lists, numpy scalars as Python numbers)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, "__dataclass_fields__"):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def run_record(config: StudyConfig) -> dict:
    """The settings record of a run of ``config`` (``run_config.json``)."""
    wagon = load_wagon(config.wagon)
    return _plain({"format": _FORMAT, "config": config.to_dict(),
                   "wagon_parameters": {f.name: getattr(wagon, f.name) for f in fields(wagon)}})


def write_run_record(out_dir: Path, config: StudyConfig) -> Path:
    """Write ``run_config.json`` of a (fresh) run into ``out_dir``."""
    return write_json(Path(out_dir) / RUN_CONFIG, run_record(config))


def _short(value: Any) -> str:
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _differences(old: Any, new: Any, prefix: str = "") -> list[str]:
    if isinstance(old, dict) and isinstance(new, dict):
        out: list[str] = []
        for k in sorted(set(old) | set(new), key=lambda k: (k not in new, k)):
            out += _differences(old.get(k), new.get(k), f"{prefix}{k}.")
        return out
    if old == new:
        return []
    return [f"{prefix.rstrip('.')} = {_short(old)} there, {_short(new)} now"]


def resume_changes(config: StudyConfig, out_dir: str | os.PathLike) -> list[str] | None:
    """The settings of ``config`` that differ from the run recorded in ``out_dir``.

    Returns
    -------
    list of str or None
        ``"name = saved there, new now"`` per differing setting (empty: the
        same run); None if the folder has no (readable) record.

    Raises
    ------
    ConfigError
        If ``run_config.json`` exists but is not a treadopt settings record.
    """
    path = Path(out_dir) / RUN_CONFIG
    if not path.is_file():
        return None
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"--resume: {path} is unreadable ({exc}); run without --resume to "
                          "start afresh") from None
    if not isinstance(old, dict) or old.get("format") != _FORMAT:
        raise ConfigError(f"--resume: {path} is not a treadopt run settings record; run "
                          "without --resume to start afresh")
    new = run_record(config)
    old_config = _added_later(old.get("config"), new["config"])
    return (_differences(_same_wagon(old_config), _same_wagon(new["config"]))
            + _differences(old.get("wagon_parameters"), new["wagon_parameters"],
                           "wagon parameter "))


#: Settings added after runs were recorded that only the stages after the final
#: evaluation read (the robustness panel), which a stopped run never keeps: a record
#: without them resumes with the current value.
ADDED_LATER = ("panel_wear_life",)


def _added_later(old: Any, new: dict) -> Any:
    if not isinstance(old, dict):
        return old
    return {**{k: new[k] for k in ADDED_LATER if k in new and k not in old}, **old}


def _same_wagon(config: Any) -> Any:
    """No wagon setting and "k2-empty" are the same wagon (the default)."""
    if isinstance(config, dict) and config.get("wagon") is None:
        return {**config, "wagon": "k2-empty"}
    return config


def describe_changes(changes: list[str]) -> str:
    """The differences of :func:`resume_changes` as one clause."""
    shown = "; ".join(changes[:_SHOWN])
    more = len(changes) - _SHOWN
    return shown + (f"; and {more} more" if more > 0 else "")


def _csv_rows(path: Path) -> int:
    try:
        return max(len([ln for ln in path.read_text().splitlines() if ln.strip()]) - 1, 0)
    except OSError:
        return 0


def saved_stages(config: StudyConfig, out_dir: str | os.PathLike) -> list[str]:
    """What ``out_dir`` keeps of a stopped run, in words (empty: nothing a resume reuses)."""
    out = Path(out_dir)
    saved = []
    if config.conicity_study.run:
        if (out / "conicity_study.json").is_file():
            saved.append("the conicity study (conicity_study.json)")
        else:
            n = len(list((out / TREADS_DIR).glob("*.pkl"))) if (out / TREADS_DIR).is_dir() else 0
            if n:
                saved.append(f"{n} of {config.conicity_study.n_treads} treads of the conicity "
                             f"study ({TREADS_DIR}/)")
    for case in config.cases:
        ga = out / "ga" / case_dir(case)
        if (ga / "result.json").is_file():
            saved.append(f"{case_dir(case)}: the finished GA (ga/{case_dir(case)}/)")
        elif (ga / "checkpoint.pkl").is_file():
            gens = _csv_rows(ga / "generations.csv")
            what = (f"the GA up to generation {gens}" if gens
                    else "the GA's initial population")
            saved.append(f"{case_dir(case)}: {what} (ga/{case_dir(case)}/checkpoint.pkl)")
    return saved


def completed_summary(out_dir: str | os.PathLike) -> dict | None:
    """``summary.json`` of a finished run in ``out_dir`` (None if the run did not finish:
    ``timings.json``, written after the report, is missing)."""
    out = Path(out_dir)
    if not ((out / "summary.json").is_file() and (out / "timings.json").is_file()):
        return None
    try:
        data = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    return data if isinstance(data, dict) else None
