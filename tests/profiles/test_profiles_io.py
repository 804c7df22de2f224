"""Tests of treadopt.profiles.io: readers, writers, round trips, malformed files."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.errors import InputError, ProfileFormatError
from treadopt.profiles import library
from treadopt.profiles.io import read_profile, write_csv, write_simpack

MM = 1e-3


def _points_mm(n=20):
    # computed: a parabola-like tread z = -0.05 s - 0.001 s^2 (mm) on -20 ... 30 mm
    s = np.linspace(-20.0, 30.0, n)
    return s, -0.05 * s - 0.001 * s**2


def _write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------- text


@pytest.mark.parametrize("sep", [",", ";", "\t", " ", "   "])
def test_text_any_delimiter_comments_and_header(tmp_path, sep):
    s, z = _points_mm()
    rows = [f"{a:.6f}{sep}{b:.6f}" for a, b in zip(s, z, strict=True)]
    text = "# a comment\n! another\n% matlab\n// c style\ns_mm" + sep + "z_mm\n" + "\n".join(rows)
    p = read_profile(_write(tmp_path / "tread.txt", text + "\n\n"), kind="wheel")
    assert p.kind == "wheel" and p.name == "tread"
    # written with 6 decimals in mm: 5e-10 m rounding
    np.testing.assert_allclose(p.segments[0].knots, s * MM, rtol=0, atol=6e-10)
    np.testing.assert_allclose(p.segments[0].values, z * MM, rtol=0, atol=6e-10)


def test_text_semicolon_with_decimal_comma(tmp_path):
    s, z = _points_mm()
    rows = [f"{a:.4f};{b:.4f}".replace(".", ",") for a, b in zip(s, z, strict=True)]
    p = read_profile(_write(tmp_path / "eu.csv", "\n".join(rows)), kind="rail")
    # 4-decimal mm values: 5e-8 m rounding of s and z
    assert p.height(s[3] * MM) == pytest.approx(z[3] * MM, abs=1e-7)


def test_text_options_units_sign_mirror_order_crop(tmp_path):
    s, z = _points_mm()
    rows = [f"{a / 1000:.9f} {-b / 1000:.9f}" for a, b in zip(s[::-1], z[::-1], strict=True)]
    f = _write(tmp_path / "m.dat", "\n".join(rows))
    # file in metres, z with the opposite sign, points field side first
    p = read_profile(f, kind="wheel", units="m", z_sign=-1)
    # 9-decimal values in metres: 5e-10 m rounding
    np.testing.assert_allclose(p.height(s * MM), z * MM, rtol=0, atol=1e-9)
    m = read_profile(f, kind="wheel", units=1.0, z_sign=-1, mirror=True)
    np.testing.assert_allclose(m.height(-s * MM), z * MM, rtol=0, atol=1e-9)
    c = read_profile(f, kind="wheel", units="m", z_sign=-1, crop_mm=(-10, 10))
    assert -0.010 <= c.s_min and c.s_max <= 0.010
    with pytest.raises(InputError, match="units"):
        read_profile(f, kind="wheel", units="furlong")
    with pytest.raises(InputError, match="z_sign"):
        read_profile(f, kind="wheel", z_sign=2)


def test_text_without_kind_is_an_input_error(tmp_path):
    s, z = _points_mm()
    f = _write(tmp_path / "x.txt", "\n".join(f"{a} {b}" for a, b in zip(s, z, strict=True)))
    with pytest.raises(InputError, match="kind"):
        read_profile(f)


@pytest.mark.parametrize(
    ("text", "line", "what"),
    [
        ("0 0\n1 0\n2 x\n3 0\n", 3, "column 2: 'x' is not a number"),
        ("0 0\n1 0\n2\n3 0\n", 3, "expected two numeric columns"),
        ("0 0\n1 0\n1 0\n3 0\n", 3, "duplicate lateral coordinate"),
        ("0 0\n2 0\n1 0\n3 0\n", 3, "non-monotone lateral coordinate"),
        ("0 0\n1 nan\n2 0\n3 0\n", 2, "not finite"),
        ("# only comments\n", None, "no data rows"),
        ("0 0\n1 0\n2 0\n", None, "at least 4 points"),
    ],
)
def test_malformed_text_names_file_and_line(tmp_path, text, line, what):
    f = _write(tmp_path / "bad.txt", text)
    with pytest.raises(ProfileFormatError) as err:
        read_profile(f, kind="rail")
    assert err.value.line == line
    assert str(f) in str(err.value) and what in str(err.value)
    if line is not None:
        assert f"line {line}" in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(ProfileFormatError, match="file not found"):
        read_profile(tmp_path / "nope.csv", kind="rail")


# --------------------------------------------------------------------------- SIMPACK

_PRR = """! test rail
  header.begin
    version = 1
    type = 0  ! rail
  header.end
  spline.begin
    comment = 'a rail ! with a bang'
    mirror.y = {mirror}
    inversion = {inv}
    units.len.f = 1000.0
    point.begin
{points}
    point.end
  spline.end
"""


@pytest.mark.parametrize(("mirror", "inv"), [(0, 0), (1, 0), (0, 1), (1, 1)])
def test_simpack_flags_are_honoured(tmp_path, mirror, inv):
    # computed: a 1:20-like rail top z_down = 0.001 y^2 (mm); the flags change only the
    # file representation, the profile read must be the same
    y = np.linspace(-20, 20, 41)
    zdown = 0.001 * y**2
    yf = -y if mirror else y
    order = slice(None, None, -1) if inv else slice(None)
    pts = "\n".join(f"{a:.6f}  {b:.9f}" for a, b in zip(yf[order], zdown[order], strict=True))
    f = _write(tmp_path / "r.prr", _PRR.format(mirror=mirror, inv=inv, points=pts))
    p = read_profile(f)
    assert p.kind == "rail"
    np.testing.assert_allclose(p.height(y * MM), -zdown * MM, atol=1e-14)


@pytest.mark.parametrize(
    ("points", "line", "what"),
    [
        ("1.0 2.0\n2.0 q\n3.0 1.0\n4.0 0.0", 13, "z: 'q' is not a number"),
        ("1.0\n2.0 2.0\n3.0 1.0\n4.0 0.0", 12, r"expected 'y z \[weight\]'"),
    ],
)
def test_malformed_simpack_names_line(tmp_path, points, line, what):
    f = _write(tmp_path / "r.prr", _PRR.format(mirror=0, inv=0, points=points))
    with pytest.raises(ProfileFormatError, match=what) as err:
        read_profile(f)
    assert err.value.line == line and "r.prr" in str(err.value)


def test_simpack_structure_errors(tmp_path):
    good = _PRR.format(mirror=0, inv=0, points="0 0\n1 0\n2 0\n3 0")
    f = _write(tmp_path / "a.prr", good.replace("  spline.end\n", ""))
    with pytest.raises(ProfileFormatError, match="not closed"):
        read_profile(f)
    f = _write(tmp_path / "b.prr", good.replace("mirror.y = 0", "mirror.y = 3"))
    with pytest.raises(ProfileFormatError, match=r"line 8: mirror.y must be 0 or 1"):
        read_profile(f)
    f = _write(tmp_path / "c.prw", good)  # rail data in a wheel file name
    with pytest.raises(ProfileFormatError, match="holds a rail profile"):
        read_profile(f, kind="wheel")


# --------------------------------------------------------------------------- MiniProf


def test_miniprof_rail_and_wheel(tmp_path):
    # rail: X positive toward the gauge side, Y down (as MBench_UIC60_v3.ban vs .prr);
    # '"' marks excluded points
    y = np.linspace(-20, 20, 21)
    zdown = 0.002 * y**2
    rows = [f"  {-a:.5f}\t{b:.6f}" for a, b in zip(y, zdown, strict=True)]
    rows[0] = '"' + rows[0]
    text = "Filename=x.ban\nXYPoints=21\nColumnDef=X,Y\n\n" + "\n".join(rows) + "\n"
    rail = read_profile(_write(tmp_path / "x.ban", text))
    assert rail.kind == "rail" and rail.s_min == pytest.approx(-0.018)
    np.testing.assert_allclose(rail.height(y[1:] * MM), -zdown[1:] * MM, atol=1e-14)
    # old-style wheel: X from the back face, Y = radius increase, tape circle at 70 mm
    x = np.linspace(5, 130, 26)
    rise = -0.05 * (x - 70)
    wtext = "MINIPROF 101 148 1994 3 24\nw.prd\n32.5 28.0 10.8  (Sd/Sh/qR)\n\n" + "\n".join(
        f"{a:.2f} {b:.4f} 0.000" for a, b in zip(x, rise, strict=True))
    wheel = read_profile(_write(tmp_path / "w.whl", wtext))
    assert wheel.kind == "wheel"
    assert (wheel.s_min, wheel.s_max) == pytest.approx((-0.065, 0.060))
    assert wheel.height(0.0) == pytest.approx(0.0, abs=1e-15)
    bad = _write(tmp_path / "b.whl", wtext.replace("130.00", "130.x0"))
    with pytest.raises(ProfileFormatError, match=r"b.whl, line 30: X"):
        read_profile(bad)


def test_miniprof_column_def(tmp_path):
    text = "ColumnDef=A,Y,X\n\n" + "\n".join(f"0.1 {0.01 * i} {i}" for i in range(6))
    p = read_profile(_write(tmp_path / "c.ban", text))
    # rail: s = -X, z = -Y
    assert p.height(-0.003) == pytest.approx(-0.03 * MM)


# --------------------------------------------------------------------------- writers


@pytest.mark.parametrize("name", ["S1002", "60E1", "LM"])
def test_csv_and_simpack_round_trip(tmp_path, name):
    prof = library.get(name)
    t = np.linspace(prof.s_min + 1e-3, prof.s_max - 1e-3, 501)
    csv = write_csv(prof, tmp_path / f"{name}.csv", step=1e-4)
    back = read_profile(csv)  # kind and name from the comment header
    assert back.kind == prof.kind and back.name == name
    # computed: PCHIP through 0.1 mm samples, compared along the normal; largest next
    # to corners (LM chamfer kink of slope jump 0.875: h * jump / 8 = 1.1e-5 m; 60E1
    # R13 / 1:20 side joint), tiny elsewhere
    d = (back.height(t) - prof.height(t)) / np.sqrt(1 + prof.slope(t) ** 2)
    assert np.max(np.abs(d)) < 1.2e-5
    assert np.median(np.abs(d)) < 1e-9
    ext = ".prw" if prof.kind == "wheel" else ".prr"
    sp = write_simpack(prof, tmp_path / f"{name}{ext}")
    again = read_profile(sp)
    assert again.kind == prof.kind
    np.testing.assert_allclose(again.segments[0].knots, back.segments[0].knots, atol=1e-12)
    np.testing.assert_allclose(again.segments[0].values, back.segments[0].values, atol=1e-12)
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write left no temp file


def test_writers_reject_bad_arguments(tmp_path):
    with pytest.raises(InputError, match="prw"):
        write_simpack(library.get("S1002"), tmp_path / "x.prr")
    with pytest.raises(InputError, match="step"):
        write_csv(library.get("S1002"), tmp_path / "x.csv", step=0.0)
    with pytest.raises(InputError, match="profile"):
        write_csv("S1002", tmp_path / "x.csv")
