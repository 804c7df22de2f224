"""Genetic operators of the Sheffield GA Toolbox, ported to NumPy.

Each function reproduces one Toolbox m-file (``crtbp``, ``bs2rv``, ``ranking``,
``select``/``sus``, ``xovsp``, ``mut``, ``reins``) or one function of the
Chinese-textbook MPGA (``immigrant``), acting on a single population held as
an ``(n_individuals, n_bits)`` ``uint8`` array, one individual per row.
Objective values are *minimised*, as in the Toolbox.  All randomness comes
from a :class:`numpy.random.Generator` passed in by the caller.

References
----------
.. [1] Chipperfield, A., Fleming, P., Pohlheim, H., Fonseca, C., "Genetic
   Algorithm Toolbox User's Guide", University of Sheffield, 1994, ch. 2.
.. [2] MATLAB 智能算法30个案例分析, case "多种群遗传算法的函数优化"
   (immigrant.m, EliteInduvidual.m, MPGA.m).
.. [3] Baker, J. E., "Reducing bias and inefficiency in the selection
   algorithm", Proc. ICGA 2, 1987, pp. 14-21 (stochastic universal sampling).
"""

from __future__ import annotations

import numpy as np

from treadopt.errors import InputError

__all__ = [
    "crtbp",
    "bs2rv",
    "rv2bs",
    "snap",
    "gray_to_binary",
    "ranking",
    "n_selected",
    "sus",
    "select",
    "xovsp",
    "mut",
    "reins",
    "immigrant",
]


def _as_bits(chrom: np.ndarray, name: str = "chrom") -> np.ndarray:
    bits = np.asarray(chrom)
    if bits.ndim != 2:
        raise InputError(name, f"array of shape {bits.shape}", "2-D array (individuals x bits)")
    if bits.size and ((bits != 0) & (bits != 1)).any():
        raise InputError(name, "non-binary values", "0/1 entries only")
    return bits.astype(np.uint8, copy=False)


def _probability(name: str, value: float) -> float:
    value = float(value)
    if not 0.0 <= value <= 1.0:
        raise InputError(name, value, "[0, 1]")
    return value


def crtbp(n_individuals: int, n_bits: int, rng: np.random.Generator) -> np.ndarray:
    """Create a random binary population (Toolbox ``crtbp``).

    Parameters
    ----------
    n_individuals : int
        Number of individuals (rows), >= 1.
    n_bits : int
        Chromosome length in bits (columns), >= 1.
    rng : numpy.random.Generator
        Random source; each locus is an independent fair bit.

    Returns
    -------
    numpy.ndarray
        ``(n_individuals, n_bits)`` array of 0/1 (``uint8``).

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``crtbp``.
    """
    if n_individuals < 1:
        raise InputError("n_individuals", n_individuals, ">= 1")
    if n_bits < 1:
        raise InputError("n_bits", n_bits, ">= 1")
    return rng.integers(0, 2, size=(n_individuals, n_bits), dtype=np.uint8)


def gray_to_binary(gray: np.ndarray) -> np.ndarray:
    """Convert Gray-coded bit strings (last axis, MSB first) to plain binary.

    Binary bit k is the parity (cumulative XOR) of Gray bits 1..k, the rule
    used inside the Toolbox's ``bs2rv``.

    Parameters
    ----------
    gray : numpy.ndarray
        0/1 array; the last axis is one Gray-coded substring, MSB first.

    Returns
    -------
    numpy.ndarray
        Binary bits of the same shape (``uint8``).

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``bs2rv``.
    """
    return np.bitwise_xor.accumulate(np.asarray(gray, dtype=np.uint8), axis=-1)


def bs2rv(
    chrom: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    bits_per_variable: int,
    gray: bool = True,
) -> np.ndarray:
    """Decode binary chromosomes to real values (Toolbox ``bs2rv``).

    Implements the textbook MPGA's ``FieldD``: consecutive substrings of
    ``bits_per_variable`` bits per variable, MSB first, Gray code (``code=1``)
    or plain binary, linear scaling (``scale=0``) with both bounds included
    (``lbin=ubin=1``): ``x = lb + (ub - lb) * I / (2**L - 1)``.

    Parameters
    ----------
    chrom : numpy.ndarray
        ``(n, n_var * bits_per_variable)`` 0/1 array.
    lower, upper : numpy.ndarray
        ``(n_var,)`` lower and upper bounds, in the variables' own units
        (SI for treadopt problems); ``upper > lower``.
    bits_per_variable : int
        Substring length L, 1 ... 52 (exact in float64).
    gray : bool, default True
        Gray-coded substrings (``code = 1``) if True, else standard binary.

    Returns
    -------
    numpy.ndarray
        ``(n, n_var)`` decoded values.

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``bs2rv``
       (worked example FieldD = [8; -1; 10; 1; 0; 1; 1]).
    """
    bits = _as_bits(chrom)
    lower = np.atleast_1d(np.asarray(lower, dtype=float))
    upper = np.atleast_1d(np.asarray(upper, dtype=float))
    if not 1 <= int(bits_per_variable) <= 52:
        raise InputError("bits_per_variable", bits_per_variable, "1 ... 52")
    n_bits = int(bits_per_variable)
    n_var = lower.size
    if upper.shape != lower.shape:
        raise InputError("upper", upper.shape, f"same shape as lower {lower.shape}")
    if bits.shape[1] != n_var * n_bits:
        raise InputError(
            "chrom", f"{bits.shape[1]} bits", f"n_var * bits_per_variable = {n_var * n_bits}"
        )
    sub = bits.reshape(bits.shape[0], n_var, n_bits)
    if gray:
        sub = gray_to_binary(sub)
    weights = 2.0 ** np.arange(n_bits - 1, -1, -1)
    integer = sub @ weights
    return lower + (upper - lower) * integer / (2.0**n_bits - 1.0)


def rv2bs(
    x: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    bits_per_variable: int,
    gray: bool = True,
) -> np.ndarray:
    """Encode real values as chromosomes, the inverse of :func:`bs2rv`.

    Each value is rounded to the nearest of the ``2**L`` levels of its
    variable (``I = round((x - lb) / (ub - lb) * (2**L - 1))``), so that
    ``bs2rv(rv2bs(x))`` is within half a level of ``x``.  Used to place
    known designs into an initial population.

    Parameters
    ----------
    x : numpy.ndarray
        ``(n, n_var)`` values inside ``[lower, upper]``.
    lower, upper : numpy.ndarray
        ``(n_var,)`` bounds, as for :func:`bs2rv`.
    bits_per_variable : int
        Substring length L, 1 ... 52.
    gray : bool, default True
        Gray-coded substrings if True (binary ``b`` to Gray ``b XOR (b >> 1)``).

    Returns
    -------
    numpy.ndarray
        ``(n, n_var * bits_per_variable)`` 0/1 array (``uint8``).

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``bs2rv``
       (the decoding this inverts).
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    lower = np.atleast_1d(np.asarray(lower, dtype=float))
    upper = np.atleast_1d(np.asarray(upper, dtype=float))
    if not 1 <= int(bits_per_variable) <= 52:
        raise InputError("bits_per_variable", bits_per_variable, "1 ... 52")
    n_bits = int(bits_per_variable)
    if x.shape[1:] != lower.shape or upper.shape != lower.shape:
        raise InputError("x", x.shape, f"(n, {lower.size}) with bounds of shape {lower.shape}")
    bad = ~np.isfinite(x) | (x < lower) | (x > upper)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InputError(f"x[{i}, {j}]", float(x[i, j]),
                         f"[{lower[j]!r}, {upper[j]!r}] (the variable's bounds)")
    levels = 2.0**n_bits - 1.0
    integer = np.rint((x - lower) / (upper - lower) * levels).astype(np.uint64)
    if gray:
        integer = integer ^ (integer >> np.uint64(1))
    shifts = np.arange(n_bits - 1, -1, -1, dtype=np.uint64)
    bits = (integer[..., None] >> shifts) & np.uint64(1)
    return bits.reshape(x.shape[0], -1).astype(np.uint8)


def snap(X: np.ndarray, lower: np.ndarray, upper: np.ndarray, step: float | None
         ) -> np.ndarray:
    """``X`` snapped to the grid ``lower + k * step`` inside ``[lower, upper]``.

    ``step`` None returns ``X`` unchanged (the design resolution of
    ``MPGAConfig.resolution``; a point on the grid stays where it is).
    """
    if step is None:
        return X
    lower = np.asarray(lower, dtype=float)
    k_max = np.floor((np.asarray(upper, dtype=float) - lower) / step + 1e-9)
    k = np.clip(np.round((np.asarray(X, dtype=float) - lower) / step), 0.0, k_max)
    return lower + k * step


def ranking(objv: np.ndarray, selective_pressure: float = 2.0) -> np.ndarray:
    """Linear rank-based fitness for minimisation (Toolbox ``ranking``).

    Individuals are sorted by descending objective (the worst gets position 1,
    the best position ``n``); ``FitnV(pos) = 2 - SP + 2 (SP - 1)(pos - 1)/(n - 1)``.
    Equal objective values get the mean fitness of the positions they span.

    Parameters
    ----------
    objv : numpy.ndarray
        ``(n,)`` finite objective values (smaller is better), n >= 2.
    selective_pressure : float, default 2
        SP in [1, 2]; SP = 2 gives fitness 0 (worst) ... 2 (best), mean 1.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` fitness values (larger is fitter), summing to n.

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``ranking``.
    """
    objv = np.asarray(objv, dtype=float)
    if objv.ndim != 1 or objv.size < 2:
        raise InputError("objv", f"shape {objv.shape}", "1-D array of at least 2 values")
    if not np.isfinite(objv).all():
        raise InputError("objv", "non-finite values", "finite objective values")
    if not 1.0 <= selective_pressure <= 2.0:
        raise InputError("selective_pressure", selective_pressure, "[1, 2]")
    n = objv.size
    sp = float(selective_pressure)
    order = np.argsort(-objv, kind="stable")  # worst first
    pos_fitness = 2.0 - sp + 2.0 * (sp - 1.0) * np.arange(n) / (n - 1)
    sorted_obj = objv[order]
    _, group = np.unique(sorted_obj, return_inverse=True)
    mean = np.bincount(group, weights=pos_fitness) / np.bincount(group)
    fitness = np.empty(n)
    fitness[order] = mean[group]
    return fitness


def n_selected(n_individuals: int, ggap: float) -> int:
    """Number of offspring per population, ``max(floor(n * GGAP + 0.5), 2)``.

    Parameters
    ----------
    n_individuals : int
        Population size.
    ggap : float
        Generation gap (> 0; may exceed 1 as in the Toolbox).

    Returns
    -------
    int
        NSel.

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``select``.
    """
    if ggap <= 0:
        raise InputError("ggap", ggap, "> 0")
    return max(int(np.floor(n_individuals * ggap + 0.5)), 2)


def sus(fitness: np.ndarray, n_sel: int, rng: np.random.Generator) -> np.ndarray:
    """Stochastic universal sampling with the Toolbox's final shuffle (``sus``).

    ``n_sel`` equally spaced pointers ``total/n_sel * (r + 0 ... n_sel-1)`` with
    one ``r ~ U(0, 1)`` pick the individual whose cumulative-fitness interval
    ``[cum[i-1], cum[i])`` contains them; the index list is then shuffled
    (crossover mates neighbouring rows).

    Parameters
    ----------
    fitness : numpy.ndarray
        ``(n,)`` non-negative fitness values with a positive sum.
    n_sel : int
        Number of individuals to select, >= 1.
    rng : numpy.random.Generator
        Random source (one uniform draw, then one permutation).

    Returns
    -------
    numpy.ndarray
        ``(n_sel,)`` selected row indices.

    References
    ----------
    .. [1] Baker, J. E., Proc. ICGA 2, 1987, pp. 14-21.
    .. [2] Chipperfield et al., GA Toolbox User's Guide, 1994, ``sus``.
    """
    fitness = np.asarray(fitness, dtype=float)
    if n_sel < 1:
        raise InputError("n_sel", n_sel, ">= 1")
    if fitness.ndim != 1 or not np.isfinite(fitness).all() or (fitness < 0).any():
        raise InputError("fitness", "invalid fitness vector", "1-D, finite, >= 0")
    cum = np.cumsum(fitness)
    total = cum[-1]
    if total <= 0:
        raise InputError("fitness", f"sum {total}", "> 0")
    pointers = total / n_sel * (rng.random() + np.arange(n_sel))
    idx = np.searchsorted(cum, pointers, side="right")
    idx = np.minimum(idx, fitness.size - 1)  # guard against round-off at the top end
    return idx[rng.permutation(n_sel)]


def select(
    chrom: np.ndarray, fitness: np.ndarray, ggap: float, rng: np.random.Generator
) -> np.ndarray:
    """Select ``NSel`` parents by SUS with a generation gap (Toolbox ``select``).

    Parameters
    ----------
    chrom : numpy.ndarray
        ``(n, n_bits)`` population.
    fitness : numpy.ndarray
        ``(n,)`` fitness (e.g. from :func:`ranking`).
    ggap : float
        Generation gap; ``NSel = max(floor(n * ggap + 0.5), 2)``.
    rng : numpy.random.Generator
        Random source.

    Returns
    -------
    numpy.ndarray
        ``(NSel, n_bits)`` copies of the selected chromosomes, shuffled.

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``select``.
    """
    bits = _as_bits(chrom)
    idx = sus(fitness, n_selected(bits.shape[0], ggap), rng)
    return bits[idx].copy()


def xovsp(chrom: np.ndarray, pc: float, rng: np.random.Generator) -> np.ndarray:
    """Single-point crossover of neighbouring rows (Toolbox ``xovsp``).

    Rows 1-2, 3-4, ... are paired (an odd last row is copied).  Each pair is
    crossed with probability ``pc`` at a cut ``k`` uniform in 1 ... L-1 over
    the whole chromosome: child 1 = ``p1[:k] + p2[k:]``, child 2 the
    complement.  Random draws: one uniform per pair, then one cut per pair.

    Parameters
    ----------
    chrom : numpy.ndarray
        ``(n, L)`` 0/1 array.
    pc : float
        Crossover probability in [0, 1].
    rng : numpy.random.Generator
        Random source.

    Returns
    -------
    numpy.ndarray
        ``(n, L)`` offspring (a new array).

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``xovsp`` /
       ``xovmp`` (example 110101 / 101010, k = 3 -> 110010 / 101101).
    """
    bits = _as_bits(chrom).copy()
    pc = _probability("pc", pc)
    n, length = bits.shape
    n_pairs = n // 2
    if n_pairs == 0 or length < 2:
        return bits
    do_cross = rng.random(n_pairs) < pc
    cuts = rng.integers(1, length, size=n_pairs)
    return _cross_pairs(bits, do_cross, cuts)


def _cross_pairs(bits: np.ndarray, do_cross: np.ndarray, cuts: np.ndarray) -> np.ndarray:
    """Swap the tails (loci >= cut) of rows 2i and 2i+1 where ``do_cross``."""
    n_pairs = cuts.size
    first = bits[0 : 2 * n_pairs : 2]
    second = bits[1 : 2 * n_pairs : 2]
    tail = (np.arange(bits.shape[1])[None, :] >= cuts[:, None]) & do_cross[:, None]
    new_first = np.where(tail, second, first)
    new_second = np.where(tail, first, second)
    bits[0 : 2 * n_pairs : 2] = new_first
    bits[1 : 2 * n_pairs : 2] = new_second
    return bits


def mut(chrom: np.ndarray, pm: float, rng: np.random.Generator) -> np.ndarray:
    """Bit-flip mutation (Toolbox ``mut``, base 2).

    Every locus flips independently with probability ``pm``.

    Parameters
    ----------
    chrom : numpy.ndarray
        ``(n, L)`` 0/1 array.
    pm : float
        Mutation probability per bit in [0, 1].
    rng : numpy.random.Generator
        Random source (one uniform per locus).

    Returns
    -------
    numpy.ndarray
        Mutated copy.

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``mut``.
    """
    bits = _as_bits(chrom)
    pm = _probability("pm", pm)
    flips = rng.random(bits.shape) < pm
    return bits ^ flips.astype(np.uint8)


def reins(
    chrom: np.ndarray,
    objv: np.ndarray,
    sel_chrom: np.ndarray,
    sel_objv: np.ndarray,
    insertion_rate: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Fitness-based reinsertion for minimisation (Toolbox ``reins``, Select=1).

    ``NIns = min(max(floor(INSR * NSel + 0.5), 1), n)`` offspring (the best by
    ascending objective when ``NIns < NSel``) overwrite the parents with the
    **largest** objective (least fit), worst parent first; objective values
    are copied along (no re-evaluation).  Ties keep row order (stable sort).

    Parameters
    ----------
    chrom, objv : numpy.ndarray
        Parents ``(n, L)`` and their objective values ``(n,)``.
    sel_chrom, sel_objv : numpy.ndarray
        Offspring ``(NSel, L)`` and their objective values ``(NSel,)``.
    insertion_rate : float, default 1
        INSR in [0, 1], fraction of offspring inserted.

    Returns
    -------
    tuple of numpy.ndarray
        New population and its objective values (new arrays).

    References
    ----------
    .. [1] Chipperfield et al., GA Toolbox User's Guide, 1994, ``reins``
       (example: parents ObjV 21 ... 28, six offspring -> parents 21, 22 survive).
    """
    bits = _as_bits(chrom)
    sel_bits = _as_bits(sel_chrom, "sel_chrom")
    objv = np.asarray(objv, dtype=float)
    sel_objv = np.asarray(sel_objv, dtype=float)
    if objv.shape != (bits.shape[0],):
        raise InputError("objv", objv.shape, f"({bits.shape[0]},)")
    if sel_objv.shape != (sel_bits.shape[0],):
        raise InputError("sel_objv", sel_objv.shape, f"({sel_bits.shape[0]},)")
    if sel_bits.shape[1] != bits.shape[1]:
        raise InputError("sel_chrom", sel_bits.shape, f"(NSel, {bits.shape[1]})")
    insertion_rate = _probability("insertion_rate", insertion_rate)
    n, n_sel = bits.shape[0], sel_bits.shape[0]
    n_ins = min(max(int(np.floor(insertion_rate * n_sel + 0.5)), 1), n)
    if n_ins < n_sel:
        offspring = np.argsort(sel_objv, kind="stable")[:n_ins]
    else:
        offspring = np.arange(n_ins)
    slots = np.argsort(-objv, kind="stable")[:n_ins]
    new_bits = bits.copy()
    new_objv = objv.copy()
    new_bits[slots] = sel_bits[offspring]
    new_objv[slots] = sel_objv[offspring]
    return new_bits, new_objv


def immigrant(chrom: np.ndarray, objv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ring immigration of the textbook MPGA (``immigrant.m``), for minimisation.

    For i = 0 ... N-1 in order, the best individual (smallest objective, first
    occurrence) of population i replaces the worst (largest objective, first
    occurrence) of population (i + 1) mod N, chromosome and objective copied,
    sequentially in place: population i's best may be the immigrant it has
    just received from i - 1.

    Parameters
    ----------
    chrom : numpy.ndarray
        ``(N, P, L)`` populations.
    objv : numpy.ndarray
        ``(N, P)`` objective values.

    Returns
    -------
    tuple of numpy.ndarray
        New populations and objective values (new arrays).

    References
    ----------
    .. [1] MATLAB 智能算法30个案例分析, "多种群遗传算法的函数优化", immigrant.m.
    """
    chrom = np.array(chrom, dtype=np.uint8)
    objv = np.array(objv, dtype=float)
    if chrom.ndim != 3 or objv.shape != chrom.shape[:2]:
        raise InputError("chrom/objv", f"{chrom.shape}/{objv.shape}", "(N, P, L) and (N, P)")
    n_pop = chrom.shape[0]
    for i in range(n_pop):
        target = (i + 1) % n_pop
        best = int(np.argmin(objv[i]))
        worst = int(np.argmax(objv[target]))
        chrom[target, worst] = chrom[i, best]
        objv[target, worst] = objv[i, best]
    return chrom, objv
