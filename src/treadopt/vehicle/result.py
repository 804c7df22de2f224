"""Result of a wagon simulation (docs/conventions.md, "Vehicle results")."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from treadopt._atomic import atomic_write
from treadopt.errors import InputError

_FORMAT = "treadopt.simulation_result/1"


@dataclass(eq=False)
class SimulationResult:
    """Time histories of one run.

    Attributes
    ----------
    time : (n,) s, from the start of the recorded part (after the lead-in).
    distance : (n,) m, position of the car-body centre along the line.
    status : "ok" | "derailed" | "blew_up" | "lift_off".
    message : what happened (time and position where a run stopped).
    speed : forward speed [m/s].
    sample_rate : output rate [Hz].
    channels : name -> array; per wheel (n, 4, 2), per wheelset (n, 4), side
        frames (n, 2, 2), bolsters and car-body floor points (n, 2).
    units : name -> unit string.
    static_wheel_load : (4, 2) static wheel loads [N].
    info : run metadata (scalars/strings): wall time, real-time factor, step,
        creep law, profile names, ...
    """

    time: np.ndarray
    distance: np.ndarray
    status: str
    message: str
    speed: float
    sample_rate: float
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    static_wheel_load: np.ndarray
    info: dict[str, object] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def duration(self) -> float:
        """Recorded time span [s]."""
        return float(self.time[-1] - self.time[0]) if self.time.size else 0.0

    def __repr__(self) -> str:
        return (f"SimulationResult(status={self.status!r}, n={self.time.size}, "
                f"speed={self.speed:.3f} m/s, channels={len(self.channels)})")

    def head(self, distance: float) -> SimulationResult:
        """The samples up to car-body position ``distance`` [m] (inclusive).

        A run that stopped before ``distance`` keeps its status and message;
        one that went past it is ``"ok"`` over the part returned.  Used to
        read a scenario that is the first part of a longer one from the
        longer run (:func:`treadopt.vehicle.scenarios.run_scenarios`).
        """
        if not (np.isfinite(distance) and distance > 0.0):
            raise InputError("distance", distance, "> 0 m")
        n = int(np.searchsorted(self.distance, distance + 1e-9, side="right"))
        reached = n < self.distance.size or (self.ok and n > 0)
        status, message = ("ok", "ok") if reached else (self.status, self.message)
        return SimulationResult(
            time=self.time[:n].copy(), distance=self.distance[:n].copy(), status=status,
            message=message, speed=self.speed, sample_rate=self.sample_rate,
            channels={k: v[:n].copy() for k, v in self.channels.items()},
            units=dict(self.units), static_wheel_load=self.static_wheel_load.copy(),
            info=dict(self.info),
        )

    # ------------------------------------------------------------------ files
    def save_npz(self, path) -> Path:
        """Write the result to ``path`` (.npz; atomic temp file + os.replace)."""
        path = Path(path)
        if path.suffix != ".npz":
            raise InputError("path", str(path), "a file name ending in .npz")
        meta = {"format": _FORMAT, "status": self.status, "message": self.message,
                "speed": self.speed, "sample_rate": self.sample_rate, "units": self.units,
                "info": {k: (v if isinstance(v, str | int | float | bool) else str(v))
                         for k, v in self.info.items()}}
        arrays = {f"ch__{k}": v for k, v in self.channels.items()}

        def writer(fh):
            np.savez_compressed(fh, meta=np.array(json.dumps(meta)), time=self.time,
                                distance=self.distance,
                                static_wheel_load=self.static_wheel_load, **arrays)

        atomic_write(path, writer)
        return path

    @classmethod
    def load_npz(cls, path) -> SimulationResult:
        """Read a result written by :meth:`save_npz`."""
        path = Path(path)
        if not path.is_file():
            raise InputError("path", str(path), "an existing .npz simulation result")
        with np.load(path, allow_pickle=False) as data:
            if "meta" not in data:
                raise InputError("path", str(path), "a treadopt simulation result (.npz)")
            meta = json.loads(str(data["meta"]))
            if meta.get("format") != _FORMAT:
                raise InputError("path", str(path), f"format {_FORMAT!r}")
            channels = {k[4:]: np.array(data[k]) for k in data.files if k.startswith("ch__")}
            return cls(time=np.array(data["time"]), distance=np.array(data["distance"]),
                       status=meta["status"], message=meta["message"], speed=meta["speed"],
                       sample_rate=meta["sample_rate"], channels=channels,
                       units=dict(meta["units"]),
                       static_wheel_load=np.array(data["static_wheel_load"]),
                       info=dict(meta.get("info", {})))

    def save_csv(self, folder) -> list[Path]:
        """Write one CSV per channel group into ``folder`` (atomic per file).

        ``wheels.csv`` (per-wheel channels, columns ``<name>_w<k>_<L|R>``),
        ``bodies.csv`` (all other channels) - both with time and distance.
        """
        folder = Path(folder)
        per_wheel = {k: v for k, v in self.channels.items() if v.ndim == 3 and v.shape[1:] == (4, 2)}
        other = {k: v for k, v in self.channels.items() if k not in per_wheel}
        written = []
        for fname, group in (("wheels.csv", per_wheel), ("bodies.csv", other)):
            cols = [self.time, self.distance]
            head = ["time_s", "distance_m"]
            for name, arr in group.items():
                flat = arr.reshape(arr.shape[0], int(np.prod(arr.shape[1:])))  # also for n = 0
                unit = self.units.get(name, "")
                for c in range(flat.shape[1]):
                    if arr.ndim == 3 and arr.shape[1:] == (4, 2):
                        label = f"{name}_w{c // 2}_{'LR'[c % 2]}"
                    elif flat.shape[1] > 1:
                        label = f"{name}_{c}"
                    else:
                        label = name
                    head.append(f"{label} [{unit}]")
                    cols.append(flat[:, c])
            data = np.column_stack(cols)

            def writer(fh, data=data, head=head):
                np.savetxt(fh, data, delimiter=",", header=",".join(head), comments="",
                           fmt="%.7g")

            path = folder / fname
            atomic_write(path, writer)
            written.append(path)
        return written
