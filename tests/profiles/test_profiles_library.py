"""Tests of the built-in profiles against their published constructions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from treadopt.errors import InputError
from treadopt.profiles import library, measures
from treadopt.profiles.core import Arc, Line
from treadopt.profiles.lm import (
    FLANGE_SLOPE,
    conical_tread,
    joint_slope_jumps,
    lm_construction,
    lma_construction,
)

MM = 1e-3


def _arcs(profile):
    return [seg for seg in profile.segments if isinstance(seg, Arc)]


def _arc_with_radius(profile, radius_mm, side=+1):
    found = [a for a in _arcs(profile)
             if abs(a.radius - radius_mm * MM) < 1e-12 and side * a.cs >= 0]
    assert found, f"no R{radius_mm} arc"
    return found[0] if side > 0 else found[-1]


def _side_s(profile, depth, lo, hi):
    return brentq(lambda s: profile.height(s) + depth, lo, hi, xtol=1e-14)


# --------------------------------------------------------------------------- names / get


def test_names_get_and_aliases():
    assert library.names() == ["S1002", "60E1", "LMA", "CN60N", "LM", "CN60"]
    assert library.get("uic60") is library.get("60E1")  # alias, conventions.md
    assert library.get("s1002").name == "S1002"
    assert library.get(" 60n ").name == "CN60N"
    kinds = {n: library.get(n).kind for n in library.names()}
    assert kinds == {"S1002": "wheel", "60E1": "rail", "LMA": "wheel", "CN60N": "rail",
                     "LM": "wheel", "CN60": "rail"}
    for n in library.names():
        assert library.get(n).provenance  # every built-in states where it comes from


def test_unknown_name_lists_valid_names():
    with pytest.raises(InputError, match=r"S1002, 60E1, LMA, CN60N, LM, CN60"):
        library.get("S1003")
    with pytest.raises(InputError):
        library.get(42)


# --------------------------------------------------------------------------- S1002


def test_s1002_derived_checks():
    p = library.get("S1002")
    # handbook geometry.md §2, "Derived checks" table
    assert p.height(0.0) == pytest.approx(0.0, abs=1e-15)
    assert p.height(-0.055) == pytest.approx(28.000 * MM, abs=1e-9)
    assert p.height(0.060) == pytest.approx(-2.6357 * MM, abs=1e-7)
    assert p.height(-0.070) == pytest.approx(9.5193 * MM, abs=1e-7)
    for s_mm, f_mm in ((32.15796, -0.7795), (-26.0, 2.7410), (-35.0, 6.8674)):
        assert p.height(s_mm * MM) == pytest.approx(f_mm * MM, abs=1e-7)
    assert p.slope(0.0) == pytest.approx(-0.03358537058, rel=1e-9)  # -BB
    assert p.slope(0.05) == pytest.approx(-1 / 15, rel=1e-8)  # field side 1:15
    assert math.degrees(math.atan(-p.slope(-0.039))) == pytest.approx(70.00, abs=0.005)


def test_s1002_flange_dimensions():
    p = library.get("S1002")
    # handbook geometry.md §2: Sh 28.000, face at 10 mm S = -37.500, back at -69.994,
    # Sd = 32.49 (surface), qR = 10.79
    assert measures.flange_height(p) == pytest.approx(28.000 * MM, abs=1e-9)
    assert measures.face_position(p, 10 * MM) == pytest.approx(-37.500 * MM, abs=1e-6)
    assert measures.back_position(p, 10 * MM) == pytest.approx(-69.994 * MM, abs=1e-6)
    assert measures.flange_thickness(p, back_face="surface") == pytest.approx(32.49 * MM,
                                                                             abs=0.006 * MM)
    # EN 15313 plane reference: nominal Sd = 32.5 mm
    assert measures.flange_thickness(p) == pytest.approx(32.50 * MM, abs=1e-6)
    assert measures.face_position(p, 26 * MM) == pytest.approx(-48.294 * MM, abs=1e-6)
    assert measures.qr(p) == pytest.approx(10.79 * MM, abs=0.006 * MM)


# --------------------------------------------------------------------------- 60E1, CN60


def test_60e1_construction():
    p = library.get("60E1")
    assert p.height(0.0) == 0.0
    r80 = _arc_with_radius(p, 80)
    r13 = _arc_with_radius(p, 13)
    # handbook geometry.md §3 (z down there, up here)
    assert (r80.cs / MM, r80.cz / MM) == pytest.approx((7.700, -80.135), abs=5e-4)
    assert (r13.cs / MM, r13.cz / MM) == pytest.approx((23.016, -14.909), abs=5e-4)
    assert r80.s0 / MM == pytest.approx(10.50, abs=1e-9)
    assert (r13.s0 / MM, p.height(r13.s0) / MM) == pytest.approx((25.99, -2.253), abs=5e-3)
    assert (r13.s1 / MM, p.height(r13.s1) / MM) == pytest.approx((36.00, -14.26), abs=5e-3)
    # computed tangencies: |c300 - c80| = 220, |c80 - c13| = 67 (handbook §3)
    assert math.hypot(r80.cs, r80.cz + 0.300) == pytest.approx(0.220, abs=1e-12)
    assert math.hypot(r13.cs - r80.cs, r13.cz - r80.cz) == pytest.approx(0.067, abs=1e-12)
    assert np.all(joint_slope_jumps(p) < 1e-9)
    side = p.segments[-1]
    assert isinstance(side, Line) and side.slope == -20.0  # 1:20 head side
    # head width 72.0, half-width 35.98 at 14 mm and 36.09 at 16 mm (handbook §3)
    assert (r13.s1 - _arc_with_radius(p, 13, side=-1).s0) / MM == pytest.approx(72.0, abs=1e-9)
    assert _side_s(p, 14 * MM, 0.03, p.s_max) / MM == pytest.approx(35.98, abs=0.005)
    assert _side_s(p, 16 * MM, 0.03, p.s_max) / MM == pytest.approx(36.09, abs=0.005)
    assert -_side_s(p, 14 * MM, p.s_min, -0.03) / MM == pytest.approx(35.98, abs=0.005)
    # sides run to 40 mm below the top (task: ~40 mm)
    assert p.height(p.s_max) == pytest.approx(-0.040, abs=1e-12)


def test_cn60_is_60e1_with_73mm_head():
    e, c = library.get("60E1"), library.get("CN60")
    r13 = _arc_with_radius(c, 13)
    # reconstruction documented in rail_cn60: R13/side tangency at +-36.5 mm
    assert 2 * r13.s1 / MM == pytest.approx(73.0, abs=1e-9)
    assert math.hypot(r13.cs - 7.7 * MM, r13.cz - _arc_with_radius(c, 80).cz) == pytest.approx(
        0.067, abs=1e-12)
    assert np.all(joint_slope_jumps(c) < 1e-9)
    # same running band as 60E1 (crown and R80 unchanged) up to the R13 start
    t = np.linspace(-0.025, 0.025, 51)
    np.testing.assert_allclose(c.height(t), e.height(t), atol=1e-15)


# --------------------------------------------------------------------------- CN60N


def test_cn60n_construction():
    p = library.get("CN60N")
    # handbook geometry.md §4.5 (z down there), gauge side = negative s
    r60 = _arc_with_radius(p, 60, side=-1)
    r16 = _arc_with_radius(p, 16, side=-1)
    r8 = _arc_with_radius(p, 8, side=-1)
    assert (r60.cs / MM, r60.cz / MM) == pytest.approx((-6.300, -60.142), abs=5e-4)
    assert (r16.cs / MM, r16.cz / MM) == pytest.approx((-20.405, -18.464), abs=5e-4)
    # (fit values to 3 decimals; the construction from the rounded centre abscissae
    # lands 1e-3 mm off in z)
    assert (r8.cs / MM, r8.cz / MM) == pytest.approx((-27.410, -14.599), abs=1.5e-3)
    assert r60.s1 / MM == pytest.approx(-9.0, abs=1e-9)
    assert (r16.s1 / MM, p.height(r16.s1) / MM) == pytest.approx((-25.534, -3.308), abs=1e-3)
    # (z = 2 z_c8 - z_c16 inherits the 3-decimal rounding of the centres: 3e-3 mm)
    assert (r8.s1 / MM, p.height(r8.s1) / MM) == pytest.approx((-34.415, -10.734), abs=3e-3)
    assert (r8.s0 / MM, p.height(r8.s0) / MM) == pytest.approx((-35.40, -14.20), abs=5e-3)
    # tangency checks of §4.5: 140 = 200-60, 44 = 60-16, 8 = 16-8
    assert math.hypot(r60.cs, r60.cz + 0.200) == pytest.approx(0.140, abs=1e-12)
    assert math.hypot(r16.cs - r60.cs, r16.cz - r60.cz) == pytest.approx(0.044, abs=1e-12)
    assert math.hypot(r8.cs - r16.cs, r8.cz - r16.cz) == pytest.approx(0.008, abs=1e-12)
    assert np.all(joint_slope_jumps(p) < 1e-9)
    # side x = -34.69 - 0.05 z_down (handbook §4.5); half-width 35.49 at 16 mm
    assert _side_s(p, 20 * MM, p.s_min, -0.03) / MM == pytest.approx(-34.69 - 1.0, abs=0.01)
    assert -_side_s(p, 16 * MM, p.s_min, -0.03) / MM == pytest.approx(35.49, abs=0.005)


# --------------------------------------------------------------------------- LMA


def test_lma_reproduces_handbook_table():
    p = library.get("LMA")
    c = lma_construction()
    # handbook geometry.md §4.3 table (x ranges and centres, mm, 3 decimals)
    expected = [
        (25, -70.000, -62.308, (-45.000, 6.619)),
        (12, -62.308, -52.557, (-54.000, 16.000)),
        (15, -52.557, -40.265, (-54.361, 13.022)),
        (14, -38.053, -28.471, (-24.898, 16.863)),
        (90, -28.471, -10.750, (-5.500, 90.346)),
        (450, -10.750, 4.2535, (15.500, 449.733)),
    ]
    arcs = _arcs(p)
    assert len(arcs) == len(expected)
    for arc, (r, s0, s1, centre) in zip(arcs, expected, strict=True):
        assert arc.radius / MM == pytest.approx(r, abs=1e-12)
        assert (arc.s0 / MM, arc.s1 / MM) == pytest.approx((s0, s1), abs=6e-4)
        assert (arc.cs / MM, arc.cz / MM) == pytest.approx(centre, abs=6e-4)
    line = p.segments[3]
    assert line.slope == pytest.approx(-2.74748, abs=5e-6)  # 70.0 degrees
    assert (p.height(line.s0) / MM, p.height(line.s1) / MM) == pytest.approx((18.152, 12.075),
                                                                           abs=6e-4)
    slopes = [seg.slope for seg in p.segments[-3:]]
    assert slopes == pytest.approx([-1 / 40, -1 / 15, -1.0])
    assert [seg.s0 / MM for seg in p.segments[-3:]] == pytest.approx([4.2535, 30, 60], abs=1e-4)
    assert (p.s_min, p.s_max) == pytest.approx((-0.070, 0.065))  # rim 135 mm
    # flange height 28.0 at x = -54; R450 through (0, 0); tread slope -0.0345 at 0
    assert measures.flange_tip(p) == pytest.approx((-0.054, 0.028), abs=1e-9)
    assert p.height(0.0) == pytest.approx(0.0, abs=1e-15)
    assert p.slope(0.0) == pytest.approx(-0.0345, abs=5e-5)
    # face at z = 10 mm at x = -37.10; back face z(-70) = 6.619 (handbook §4.3)
    assert measures.face_position(p, 10 * MM) / MM == pytest.approx(-37.10, abs=5e-4)
    assert p.height(-0.070) / MM == pytest.approx(6.619, abs=5e-4)
    # tangencies |c25-c12| = 13, |c12-c15| = 3, |c14-c90| = 76, |c90-c450| = 360
    f = c.flange
    assert math.dist(f.c25, f.c12) == pytest.approx(0.013, abs=1e-12)
    assert math.dist(f.c12, f.c15) == pytest.approx(0.003, abs=1e-12)
    assert math.dist(c.c14, c.c90) == pytest.approx(0.076, abs=1e-12)
    assert math.dist(c.c90, c.c450) == pytest.approx(0.360, abs=1e-12)
    jumps = joint_slope_jumps(p)
    # C1 everywhere except the deliberate 1:40/1:15 and 1:15/45 degree kinks
    assert np.all(jumps[:-2] < 1e-9)
    assert jumps[-2:] == pytest.approx([1 / 15 - 1 / 40, 1 - 1 / 15])


# --------------------------------------------------------------------------- LM


def test_lm_reconstruction_geometry():
    p = library.get("LM")
    c = lm_construction()
    # handbook geometry.md §4.1a: O3 ~ (42.73, 498.17), O2 ~ (1.145, 100.338),
    # O1 ~ (-25.5, 18.570), B ~ (-29.84, 5.26); slopes -0.086 at 0 and -0.105 at C
    assert np.array(c.O3) / MM == pytest.approx((42.73, 498.17), abs=0.01)
    assert np.array(c.O2) / MM == pytest.approx((1.145, 100.338), abs=1e-3)
    assert np.array(c.O1) / MM == pytest.approx((-25.5, 18.570), abs=1e-3)
    assert np.array(c.B) / MM == pytest.approx((-29.84, 5.26), abs=0.01)
    assert p.slope(0.0) == pytest.approx(-0.086, abs=5e-4)
    assert p.slope(c.C[0]) == pytest.approx(-0.105, abs=5e-4)
    assert p.height(0.0) == pytest.approx(0.0, abs=1e-15)
    assert p.height(c.C[0]) == pytest.approx(0.88 * MM, abs=1e-12)
    # task: tangencies C1 at every joint to 1e-9 (the 1:8 / chamfer corner is a chamfer)
    jumps = joint_slope_jumps(p)
    assert np.all(jumps[:-1] < 1e-9)
    assert jumps[-1] == pytest.approx(1 - 1 / 8)
    # internal tangencies of the paper's construction: |O1O2| = R2-R1, |O2O3| = R3-R2,
    # reverse curvature |O3O4| = R3+R4 (paper §2.1, Fig. 1)
    assert math.dist(c.O1, c.O2) == pytest.approx(0.086, abs=1e-12)
    assert math.dist(c.O2, c.O3) == pytest.approx(0.400, abs=1e-12)
    assert math.dist(c.O3, c.O4) == pytest.approx(0.720, abs=1e-12)
    # ordering x_A < x_B < x_C < x_D < x_E (handbook §4.2 reading of g1)
    assert c.A[0] < c.B[0] < c.C[0] < c.D[0] < c.E[0]
    assert c.D[0] == pytest.approx(0.016)  # chosen x_D, documented in lm_construction


def test_lm_dimensions():
    p = library.get("LM")
    c = lm_construction()
    # task / handbook §4.1: flange height 27, rim 135 (-70 ... +65), 70 degree line,
    # 1:8 outer slope
    assert measures.flange_height(p) == pytest.approx(27.0 * MM, abs=1e-9)
    assert (p.s_min, p.s_max) == pytest.approx((-0.070, 0.065), abs=1e-15)
    flange_lines = [s for s in p.segments if isinstance(s, Line) and s.slope < -2]
    assert len(flange_lines) == 1
    assert math.degrees(math.atan(-flange_lines[0].slope)) == pytest.approx(70.0, abs=1e-12)
    outer = [s for s in p.segments if isinstance(s, Line) and s.slope == pytest.approx(-1 / 8)]
    assert len(outer) == 1 and outer[0].s0 == pytest.approx(c.E[0])
    # 32.00 mm thickness at the stated height 12.265 mm (lm_construction step 4)
    assert c.flange_thickness_height / MM == pytest.approx(12.265, abs=1e-3)
    assert measures.flange_thickness(p, c.flange_thickness_height) / MM == pytest.approx(
        32.0, abs=1e-6)
    # computed: at exactly 12 mm the face is on R14: 32.14 mm; the 70 degree line extended
    # to 12 mm gives 31.99 mm (handbook §4.1a)
    assert measures.flange_thickness(p, 12 * MM) / MM == pytest.approx(32.14, abs=0.005)
    line = flange_lines[0]
    s_line_12 = line.s0 + (12 * MM - line.z0) / line.slope
    assert (s_line_12 + 0.070) / MM == pytest.approx(31.99, abs=0.005)
    # arcs BC and CD whose spans the paper's Z1 / Z2 (-/+3 mm contact points) refer to
    bc, cd = c.arc_span("BC"), c.arc_span("cd")
    assert bc[1] == cd[0] == c.C[0]
    with pytest.raises(InputError):
        c.arc_span("EF")


def test_lm_can_be_overridden_by_a_file(tmp_path, monkeypatch):
    from treadopt.profiles.io import write_csv

    official = tmp_path / "lm_official.csv"
    write_csv(library.get("LMA"), official, step=2e-4)  # any valid wheel file
    monkeypatch.setenv("TREADOPT_LM_FILE", str(official))
    from_env = library.get("LM")
    assert from_env.name == "LM" and "lm_official.csv" in from_env.provenance
    # LMA flange height 28 mm (handbook §4.3) proves the file was used
    assert measures.flange_height(from_env) == pytest.approx(28 * MM, abs=1e-5)
    monkeypatch.delenv("TREADOPT_LM_FILE")
    assert measures.flange_height(library.get("LM")) == pytest.approx(27 * MM, abs=1e-9)
    library.register("lm", official)
    try:
        assert measures.flange_height(library.get("LM")) == pytest.approx(28 * MM, abs=1e-5)
    finally:
        library.unregister("LM")
    assert measures.flange_height(library.get("LM")) == pytest.approx(27 * MM, abs=1e-9)


# --------------------------------------------------------------------------- cones


@pytest.mark.parametrize("slope", [0.032, 0.05, 0.107, 0.16])  # paper §3 / Fig. 3 conicities
def test_conical_tread(slope):
    p = conical_tread(slope)
    lm = library.get("LM")
    t = np.linspace(-0.02, 0.055, 31)
    # computed: a straight cone through the tape-circle point
    np.testing.assert_allclose(p.height(t), -slope * t, atol=1e-15)
    np.testing.assert_allclose(p.slope(t), -slope)
    jumps = joint_slope_jumps(p)
    assert np.all(jumps[:-1] < 1e-9)  # C1 up to the outer chamfer
    root = [a for a in _arcs(p) if abs(a.radius - 14 * MM) < 1e-12]
    assert len(root) == 1  # the re-fitted R14 root arc
    # flange (left of the root) identical to LM: same height and flange line
    flange_s = np.linspace(-0.070, -0.0405, 40)
    np.testing.assert_allclose(p.height(flange_s), lm.height(flange_s), atol=1e-15)
    assert measures.flange_height(p) == pytest.approx(27 * MM, abs=1e-9)
    assert p.segments[3].slope == pytest.approx(FLANGE_SLOPE)
    assert (p.s_min, p.s_max) == pytest.approx((-0.070, 0.065))


@pytest.mark.parametrize("slope", [0.0, 0.005, 0.26, math.nan, "x"])
def test_conical_tread_rejects_bad_slope(slope):
    with pytest.raises(InputError, match=r"slope = .*0\.01 \.\.\. 0\.25"):
        conical_tread(slope)


def test_measures_reject_non_wheels_and_bad_options():
    with pytest.raises(InputError, match="wheel"):
        measures.flange_height(library.get("60E1"))
    with pytest.raises(InputError, match="back_face"):
        measures.flange_thickness(library.get("S1002"), back_face="plane")
    with pytest.raises(InputError, match="height"):
        measures.face_position(library.get("S1002"), 0.030)  # above the 28 mm flange
