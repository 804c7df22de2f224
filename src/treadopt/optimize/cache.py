"""Memo cache of evaluations keyed by chromosome.

A binary GA re-creates identical chromosomes often (30-46 % of all
evaluations on Hartmann-3 and the textbook 2-D function at the paper's
settings, measured with an independent re-implementation; docs/mpga.md
section 5); with a
deterministic objective a repeat costs nothing.  The key is the packed
chromosome (``numpy.packbits`` bytes), which maps one-to-one to the decoded
design vector for a fixed encoding; with a design resolution
(``MPGAConfig.resolution``) it is the snapped design vector instead, so that
chromosomes decoding to one grid point share one evaluation.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from treadopt.errors import InputError
from treadopt.optimize.base import EvaluationBatch

__all__ = ["CachedEntry", "EvaluationCache", "chromosome_keys"]


class CachedEntry(NamedTuple):
    """One stored evaluation (see :class:`~treadopt.optimize.base.EvaluationBatch`)."""

    objective: float
    status: str
    violation: float
    values: tuple[float, ...]


def chromosome_keys(chrom: np.ndarray) -> list[bytes]:
    """Hashable keys, one per row of a 0/1 chromosome array."""
    packed = np.packbits(np.asarray(chrom, dtype=np.uint8), axis=1)
    return [row.tobytes() for row in packed]


class EvaluationCache:
    """Evaluations by chromosome key, with rollback to the last commit.

    ``rollback`` forgets entries added since the last ``commit`` so that an
    interrupted generation leaves no trace (a resumed run then reports the
    same cache hits as an uninterrupted one).

    Parameters
    ----------
    enabled : bool, default True
        If False every request is evaluated (hits are always 0).
    value_names : tuple of str
        The problem's extra output names (used when a batch is all hits).
    """

    def __init__(self, enabled: bool = True, value_names: tuple[str, ...] = ()) -> None:
        self.enabled = bool(enabled)
        self.value_names = tuple(value_names)
        self._entries: dict[bytes, CachedEntry] = {}
        self._committed = 0

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, key: bytes) -> CachedEntry | None:
        """Stored entry for ``key`` or None."""
        return self._entries.get(key)

    def lookup(
        self,
        chrom: np.ndarray,
        evaluate: Callable[[np.ndarray], EvaluationBatch],
        keys: list[bytes] | None = None,
    ) -> tuple[EvaluationBatch, int]:
        """Evaluate the rows of ``chrom``, computing only unseen chromosomes.

        Parameters
        ----------
        chrom : numpy.ndarray
            ``(n, L)`` chromosomes.
        evaluate : callable
            ``evaluate(rows_index) -> EvaluationBatch`` for the given row
            indices of ``chrom`` (the caller decodes and dispatches them).
        keys : list of bytes, optional
            One key per row instead of the packed chromosomes (e.g. the
            snapped design vector of ``MPGAConfig.resolution``); rows with
            equal keys are one evaluation.

        Returns
        -------
        tuple
            The batch for all ``n`` rows in order, and the number of rows
            served without computing (repeats, also within this batch).
        """
        keys = chromosome_keys(chrom) if keys is None else list(keys)
        if len(keys) != len(chrom):
            raise InputError("keys", f"{len(keys)} keys", f"one per chromosome ({len(chrom)})")
        if not self.enabled:  # compute every row; entries still kept for look-ups
            batch = evaluate(np.arange(len(keys)))
            for j, key in enumerate(keys):
                self._store(key, batch, j)
            return batch, 0
        first: dict[bytes, int] = {}
        for i, key in enumerate(keys):
            if key not in self._entries and key not in first:
                first[key] = i
        if first:
            rows = np.fromiter(first.values(), dtype=int, count=len(first))
            batch = evaluate(rows)
            for j, key in enumerate(first):
                self._store(key, batch, j)
        names = self.value_names
        entries = [self._entries[k] for k in keys]
        out = EvaluationBatch(
            objective=np.array([e.objective for e in entries]),
            status=np.array([e.status for e in entries], dtype=object),
            violation=np.array([e.violation for e in entries]),
            values=np.array([e.values for e in entries], dtype=float).reshape(
                len(entries), len(names)
            ),
            value_names=names,
        )
        return out, len(keys) - len(first)

    def _store(self, key: bytes, batch: EvaluationBatch, j: int) -> None:
        self.value_names = batch.value_names
        self._entries[key] = CachedEntry(
            float(batch.objective[j]), str(batch.status[j]),
            float(batch.violation[j]), tuple(float(v) for v in batch.values[j]),
        )

    def items(self) -> list[tuple[bytes, CachedEntry]]:
        """All stored (key, entry) pairs in insertion order."""
        return list(self._entries.items())

    def status_counts(self) -> dict[str, int]:
        """Number of distinct stored chromosomes per status."""
        counts: dict[str, int] = {}
        for entry in self._entries.values():
            counts[entry.status] = counts.get(entry.status, 0) + 1
        return counts

    def commit(self) -> None:
        """Mark the current entries as belonging to a complete generation."""
        self._committed = len(self._entries)

    def rollback(self) -> None:
        """Drop the entries added since the last :meth:`commit`."""
        extra = len(self._entries) - self._committed
        for key in list(reversed(self._entries))[:extra]:
            del self._entries[key]

    def __getstate__(self) -> dict:
        # Committed entries only, as arrays: compact and fast to pickle.
        items = list(self._entries.items())[: self._committed]
        statuses = [e.status for _, e in items]
        names, codes = np.unique(np.array(statuses, dtype=object).astype(str),
                                 return_inverse=True) if items else ([], [])
        return {
            "enabled": self.enabled,
            "value_names": self.value_names,
            "keys": [k for k, _ in items],
            "objective": np.array([e.objective for _, e in items], dtype=float),
            "violation": np.array([e.violation for _, e in items], dtype=float),
            "status_names": [str(n) for n in names],
            "status_codes": np.asarray(codes, dtype=np.int32),
            "values": np.array([e.values for _, e in items], dtype=float).reshape(
                len(items), len(self.value_names)),
        }

    def __setstate__(self, state: dict) -> None:
        self.enabled = state["enabled"]
        self.value_names = tuple(state["value_names"])
        names = state["status_names"]
        self._entries = {
            key: CachedEntry(float(f), names[c], float(v), tuple(float(x) for x in row))
            for key, f, v, c, row in zip(state["keys"], state["objective"], state["violation"],
                                         state["status_codes"], state["values"], strict=True)
        }
        self._committed = len(self._entries)
