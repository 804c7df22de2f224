"""Wear index We of the paper over a run, and the USFD wear rate.

The per-contact laws live in :mod:`treadopt.contact.wear` and are re-exported
here: ``wear_index(Fx, Fy, xi_x, xi_y) = -(Fx xi_x + Fy xi_y)`` (the paper's
``Fx xi_x + Fy xi_y`` with treadopt's forces opposing creepage, i.e. the
dissipated power per metre rolled, positive) and ``usfd_wear_rate``.

References
----------
.. [1] The paper, section 5.4: We = Fx xi_x + Fy xi_y (wear index of the
   wheel and rail at an instant; Fig. 19, mean over the curve).
.. [2] R. Lewis, R. S. Dwyer-Joyce, "Wear mechanisms and transitions in
   railway wheel steels", Proc. IMechE Part J 218 (2004) 467-478; USFD wear
   function as used by Braghin et al., Wear 261 (2006) 1253-1264
   (coefficients as quoted there, not checked against the 2004 paper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from treadopt.assess._result import channel, section_slice
from treadopt.contact.wear import usfd_wear_rate, wear_index
from treadopt.errors import InputError

__all__ = [
    "WearIndexSummary",
    "wear_index",
    "usfd_wear_rate",
    "wear_index_from_result",
]


@dataclass(frozen=True)
class WearIndexSummary:
    """Wear index statistics of a run.

    Attributes
    ----------
    mean : array (n_wheelsets, 2), time mean of We per wheel, N.
    max : array (n_wheelsets, 2), maximum of We per wheel, N.
    mean_all : float, largest per-wheel mean, N.
    max_all : float, largest value, N.
    """

    mean: np.ndarray
    max: np.ndarray
    mean_all: float
    max_all: float


def wear_index_from_result(
    result: object, section: tuple[float, float] | None = None
) -> WearIndexSummary:
    """Wear index of every wheel of a result over a section (e.g. the curve).

    Uses channels ``creep_force_x``, ``creepage_x``, ``creep_force_y``,
    ``creepage_y`` (n, n_wheelsets, 2).  If the channels hold a second
    (flange) contact point as a trailing axis of size 2, its index is added.

    References
    ----------
    .. [1] The paper section 5.4, Fig. 19 (mean over the curve).
    """
    sl = section_slice(result, section)
    names = ("creep_force_x", "creepage_x", "creep_force_y", "creepage_y")
    fx, xx, fy, xy = (channel(result, n)[sl] for n in names)
    if not fx.shape == xx.shape == fy.shape == xy.shape:
        raise InputError("creep channels", [fx.shape, xx.shape, fy.shape, xy.shape], "equal shapes")
    we = wear_index(fx, fy, xx, xy)
    if we.ndim == 4:  # (n, n_wheelsets, 2, n_points): sum the contact points
        we = we.sum(axis=3)
    if we.ndim != 3:
        raise InputError("creep channels", f"shape {we.shape}", "(n, n_wheelsets, 2)")
    mean = we.mean(axis=0)
    mx = we.max(axis=0)
    return WearIndexSummary(mean, mx, float(mean.max()), float(mx.max()))
