"""Sheffield-toolbox operators on small hand-checkable cases."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.errors import InputError
from treadopt.optimize import operators as ops


def bits(*rows: str) -> np.ndarray:
    return np.array([[int(c) for c in r] for r in rows], dtype=np.uint8)


def as_str(chrom: np.ndarray) -> list[str]:
    return ["".join(str(int(b)) for b in row) for row in chrom]


# -- bs2rv --------------------------------------------------------------------


def test_bs2rv_guide_worked_example():
    # GA Toolbox guide, bs2rv worked example, FieldD = [8; -1; 10; 1; 0; 1; 1]
    # (the guide prints 4 decimals).
    chrom = bits("00000111", "10001001", "00101000", "11011011")
    x = ops.bs2rv(chrom, [-1.0], [10.0], 8, gray=True)
    np.testing.assert_allclose(x[:, 0], [-0.7843, 9.3961, 1.0706, 5.2980], atol=5e-5)


def test_bs2rv_plain_binary_and_both_bounds_included():
    # computed: 00000111 is I = 7 in plain binary, x = -1 + 11 * 7 / 255 (lbin = ubin = 1).
    x = ops.bs2rv(bits("00000111"), [-1.0], [10.0], 8, gray=False)
    assert x[0, 0] == pytest.approx(-1.0 + 11.0 * 7.0 / 255.0, rel=1e-15)
    # computed: Gray 00000000 -> I = 0 -> lb; Gray 10000000 -> binary 11111111 -> ub.
    x = ops.bs2rv(bits("00000000", "10000000"), [-1.0], [10.0], 8, gray=True)
    assert x[0, 0] == -1.0
    assert x[1, 0] == 10.0


def test_bs2rv_substrings_consecutive_msb_first():
    # computed: two 4-bit plain-binary variables, 0001 -> 1/15, 1000 -> 8/15 of [0, 15].
    x = ops.bs2rv(bits("00011000"), [0.0, 0.0], [15.0, 15.0], 4, gray=False)
    np.testing.assert_array_equal(x, [[1.0, 8.0]])


def test_gray_decoding_inverts_reflected_binary_code():
    # computed: reflected binary Gray code g = i XOR (i >> 1); decoding must give i back.
    i = np.arange(1024)
    g = i ^ (i >> 1)
    gray_bits = ((g[:, None] >> np.arange(9, -1, -1)) & 1).astype(np.uint8)
    binary = ops.gray_to_binary(gray_bits)
    back = binary @ (2 ** np.arange(9, -1, -1))
    np.testing.assert_array_equal(back, i)


def test_bs2rv_rejects_wrong_length():
    with pytest.raises(InputError, match="chrom"):
        ops.bs2rv(bits("0101010"), [0.0], [1.0], 8)


# -- ranking / selection ----------------------------------------------------------


def test_ranking_guide_example():
    # GA Toolbox guide ranking example, SP = 2 (docs/mpga.md §2; the guide prints the
    # values truncated).
    fit = ops.ranking(np.array([1, 2, 3, 4, 5, 10, 9, 8, 7, 6], dtype=float))
    expected = [2.0, 16 / 9, 14 / 9, 12 / 9, 10 / 9, 0.0, 2 / 9, 4 / 9, 6 / 9, 8 / 9]
    np.testing.assert_allclose(fit, expected, rtol=1e-12, atol=1e-15)
    assert fit.sum() == pytest.approx(10.0)  # mean fitness 1 (guide)


def test_ranking_ties_get_mean_fitness():
    # computed: ObjV [1, 1, 2]: positions worst->best give 0, 1, 2; the tied pair
    # (positions 2 and 3) share (1 + 2) / 2 = 1.5.
    np.testing.assert_allclose(ops.ranking(np.array([1.0, 1.0, 2.0])), [1.5, 1.5, 0.0])


def test_ranking_rejects_nan():
    with pytest.raises(InputError, match="objv"):
        ops.ranking(np.array([1.0, np.nan, 2.0]))


def test_nsel_paper_settings():
    # Toolbox select.m: NSel = max(floor(P GGAP + 0.5), 2); P = 20, GGAP = 0.9 -> 18.
    assert ops.n_selected(20, 0.9) == 18
    assert ops.n_selected(5, 0.1) == 2
    assert ops.n_selected(10, 0.85) == 9  # computed: floor(8.5 + 0.5) = 9


def test_sus_deterministic_counts_for_exact_shares():
    # computed: fitness [0, 2, 0, 2], 4 pointers spaced 1 apart -> rows 1 and 3 twice each
    # whatever r is (SUS has zero spread, Baker 1987).
    rng = np.random.default_rng(1)
    for _ in range(20):
        idx = ops.sus(np.array([0.0, 2.0, 0.0, 2.0]), 4, rng)
        assert sorted(idx.tolist()) == [1, 1, 3, 3]


def test_sus_minimum_spread_and_shuffle():
    # Baker 1987: each individual is selected floor(e) or ceil(e) times, e = NSel * f / sum f.
    rng = np.random.default_rng(7)
    fit = ops.ranking(rng.random(20))
    expected = 18 * fit / fit.sum()
    orders = set()
    for _ in range(200):
        idx = ops.sus(fit, 18, rng)
        counts = np.bincount(idx, minlength=20)
        assert np.all(counts >= np.floor(expected) - 1e-12)
        assert np.all(counts <= np.ceil(expected) + 1e-12)
        orders.add(tuple(idx))
    assert len(orders) > 150  # computed: the shuffle makes the order vary


# -- crossover / mutation -----------------------------------------------------------


def test_single_point_crossover_guide_example():
    # GA Toolbox guide, xovsp: 110101 / 101010, k = 3 -> 110010 / 101101.
    out = ops._cross_pairs(bits("110101", "101010"), np.array([True]), np.array([3]))
    assert as_str(out) == ["110010", "101101"]


def test_xovsp_pairs_neighbours_and_copies_odd_row():
    rng = np.random.default_rng(3)
    parents = rng.integers(0, 2, (7, 60), dtype=np.uint8)
    children = ops.xovsp(parents, 1.0, rng)
    # computed: with a single cut, each child pair holds the parents' bits column-wise
    for a in (0, 2, 4):
        np.testing.assert_array_equal(
            np.sort(children[a : a + 2], axis=0), np.sort(parents[a : a + 2], axis=0)
        )
        # a single cut: child 1 starts like parent 1 and ends like parent 2
        head = np.flatnonzero(children[a] != parents[a])
        if head.size:
            assert np.array_equal(children[a, head[0] :], parents[a + 1, head[0] :])
    np.testing.assert_array_equal(children[6], parents[6])  # odd last row copied
    np.testing.assert_array_equal(ops.xovsp(parents, 0.0, rng), parents)  # pc = 0


def test_mutation_rate():
    rng = np.random.default_rng(11)
    chrom = np.zeros((500, 200), dtype=np.uint8)
    assert ops.mut(chrom, 0.0, rng).sum() == 0
    assert ops.mut(chrom, 1.0, rng).sum() == chrom.size
    flipped = ops.mut(chrom, 0.05, rng).mean()
    # computed: binomial, n = 1e5, p = 0.05 -> sigma = 6.9e-4; allow 5 sigma
    assert abs(flipped - 0.05) < 5 * np.sqrt(0.05 * 0.95 / chrom.size)


def test_probabilities_validated():
    with pytest.raises(InputError, match="pm"):
        ops.mut(bits("0101"), 1.5, np.random.default_rng(0))


# -- reinsertion / immigration ------------------------------------------------------


def test_reins_guide_example_minimisation():
    # GA Toolbox guide, reins example: parents ObjV 21 ... 28, six offspring,
    # fitness-based full insertion -> parents 1 and 2 (ObjV 21, 22) survive.
    parents = np.unpackbits(np.arange(8, dtype=np.uint8)[:, None], axis=1)  # distinct rows
    objv = np.arange(21.0, 29.0)
    offspring = np.unpackbits(np.arange(100, 106, dtype=np.uint8)[:, None], axis=1)
    off_objv = np.arange(1.0, 7.0)
    chrom, new_objv = ops.reins(parents, objv, offspring, off_objv)
    np.testing.assert_array_equal(chrom[:2], parents[:2])
    assert new_objv[:2].tolist() == [21.0, 22.0]
    # worst parent first: ObjV 28 (row 7) gets offspring 0, 27 (row 6) offspring 1, ...
    np.testing.assert_array_equal(chrom[7], offspring[0])
    np.testing.assert_array_equal(chrom[2], offspring[5])
    assert sorted(new_objv.tolist()) == [1, 2, 3, 4, 5, 6, 21, 22]


def test_reins_partial_insertion_takes_best_offspring():
    # computed: INSR = 0.5 of 6 offspring -> NIns = floor(3 + 0.5) = 3 best offspring
    # (ObjV 1, 2, 3) replace the 3 worst parents (28, 27, 26).
    parents = np.unpackbits(np.arange(8, dtype=np.uint8)[:, None], axis=1)
    objv = np.arange(21.0, 29.0)
    offspring = np.unpackbits(np.arange(100, 106, dtype=np.uint8)[:, None], axis=1)
    off_objv = np.array([6.0, 1.0, 5.0, 2.0, 4.0, 3.0])
    _, new_objv = ops.reins(parents, objv, offspring, off_objv, insertion_rate=0.5)
    assert new_objv.tolist() == [21, 22, 23, 24, 25, 3, 2, 1]


def test_reins_textbook_call_overwrites_best():
    # textbook MPGA.m pitfall (docs/mpga.md §3): reins called with the raw maximisation
    # objective
    # replaces the parents with the largest objective, so with minimisation values
    # negated the two *worst* (27, 28) survive.
    parents = np.unpackbits(np.arange(8, dtype=np.uint8)[:, None], axis=1)
    objv = np.arange(21.0, 29.0)
    offspring = np.unpackbits(np.arange(100, 106, dtype=np.uint8)[:, None], axis=1)
    _, neg = ops.reins(parents, -objv, offspring, -np.arange(1.0, 7.0))
    assert sorted((-neg).tolist()) == [1, 2, 3, 4, 5, 6, 27, 28]


def test_immigrant_sequential_ring():
    # textbook immigrant.m, minimisation: best of i replaces worst of i + 1, in place.
    objv = np.array([[5.0, 1.0, 3.0], [4.0, 6.0, 2.0], [7.0, 0.5, 9.0]])
    chrom = np.unpackbits(np.arange(9, dtype=np.uint8).reshape(3, 3, 1), axis=2)
    new_chrom, new_objv = ops.immigrant(chrom, objv)
    # computed by hand: pop1[1] <- pop0[1] (1.0); pop2[2] <- pop1's best, which is now the
    # immigrant 1.0 (a synchronous ring would send 2.0); pop0[0] <- pop2[1] (0.5).
    np.testing.assert_array_equal(new_objv, [[0.5, 1.0, 3.0], [4.0, 1.0, 2.0], [7.0, 0.5, 1.0]])
    np.testing.assert_array_equal(new_chrom[1, 1], chrom[0, 1])
    np.testing.assert_array_equal(new_chrom[2, 2], chrom[0, 1])
    np.testing.assert_array_equal(new_chrom[0, 0], chrom[2, 1])
    np.testing.assert_array_equal(chrom[0, 0], np.unpackbits(np.uint8(0)))  # input untouched


def test_crtbp_shape_and_fair_bits():
    pop = ops.crtbp(20, 60, np.random.default_rng(0))
    assert pop.shape == (20, 60) and pop.dtype == np.uint8
    # computed: 1200 fair bits, mean 0.5 +- 5 sigma (sigma = 0.0144)
    assert abs(pop.mean() - 0.5) < 5 * 0.5 / np.sqrt(1200)


# -- rv2bs (the encoding that seeds initial populations) ----------------------


@pytest.mark.parametrize("gray", [True, False])
def test_rv2bs_inverts_bs2rv(gray):
    # every level of a 6-bit variable decodes back to itself (bs2rv's scaling,
    # Chipperfield et al. 1994), and arbitrary values to within half a level
    lower, upper = np.array([-1.0, 2.0]), np.array([10.0, 3.0])
    levels = np.arange(64) / 63.0
    x = lower + np.column_stack([levels, levels[::-1]]) * (upper - lower)
    chrom = ops.rv2bs(x, lower, upper, 6, gray=gray)
    assert chrom.shape == (64, 12) and chrom.dtype == np.uint8
    np.testing.assert_allclose(ops.bs2rv(chrom, lower, upper, 6, gray=gray), x, atol=1e-12)
    y = np.random.default_rng(0).uniform(lower, upper, size=(50, 2))
    back = ops.bs2rv(ops.rv2bs(y, lower, upper, 6, gray), lower, upper, 6, gray)
    assert np.all(np.abs(back - y) <= 0.5 * (upper - lower) / 63 + 1e-12)


def test_rv2bs_reproduces_the_guide_worked_example():
    # GA Toolbox guide, bs2rv worked example (FieldD = [8; -1; 10; 1; 0; 1; 1]): the
    # printed values encode back to the guide's Gray chromosomes
    x = [[-0.7843], [9.3961], [1.0706], [5.2980]]
    np.testing.assert_array_equal(ops.rv2bs(x, [-1.0], [10.0], 8, gray=True),
                                  bits("00000111", "10001001", "00101000", "11011011"))


def test_rv2bs_rejects_values_outside_the_bounds():
    with pytest.raises(InputError, match=r"x\[0, 1\]"):
        ops.rv2bs([[0.5, 1.5]], [0.0, 0.0], [1.0, 1.0], 8)
