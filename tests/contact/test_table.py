"""Contact tables: build, NaN-free arrays, save/load, interpolation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from treadopt.contact import (
    ContactTable,
    WheelsetGeometry,
    build_contact_table,
    default_y_grid,
    equivalent_conicity,
    interp_uniform,
)
from treadopt.errors import InputError
from treadopt.profiles import library
from treadopt.profiles.core import Line, Profile

POINT_FIELDS = ("s_wheel", "s_rail", "y_track", "r", "delta", "R_wheel", "R_rail", "gap")


@pytest.fixture(scope="module")
def table():
    # LM on CN60, Chinese set-up (paper section 3): the project's reference pair
    w, r = library.get("LM"), library.get("CN60")
    return build_contact_table(w, w, r, r)


def test_default_grid():
    # issue 2 / docs/conventions.md: -15 .. +15 mm in 0.05 mm steps
    y = default_y_grid()
    assert y.size == 601
    assert y[0] == pytest.approx(-0.015) and y[-1] == pytest.approx(0.015)
    np.testing.assert_allclose(np.diff(y), 0.05e-3, rtol=1e-9)
    assert y[300] == 0.0


def test_table_shapes_and_nan_free(table):
    n = 601
    for name in POINT_FIELDS:
        a = getattr(table, name)
        assert a.shape == (n, 2, 2)
        assert np.all(np.isfinite(a))
    for name in ("roll", "dz", "delta_r"):
        assert getattr(table, name).shape == (n,)
    assert table.valid.dtype == bool and table.valid[:, :, 0].all()
    assert table.names == ("LM", "LM", "CN60", "CN60")
    assert table.dy == pytest.approx(0.05e-3)
    np.testing.assert_allclose(table.delta_r, table.r[:, 0, 0] - table.r[:, 1, 0])
    # symmetric pair: dr antisymmetric (computed: mirror symmetry)
    np.testing.assert_allclose(table.delta_r, -table.delta_r[::-1], atol=1e-9)


def test_rolling_radius_is_r0_plus_profile_height(table):
    # docs/conventions.md: r = r0 + z(s_wheel)
    w = library.get("LM")
    s = table.s_wheel[:, 0, 0]
    np.testing.assert_allclose(table.r[:, 0, 0], 0.42 + w.height(s), atol=2e-8)


def test_save_load_round_trip(table, tmp_path):
    path = table.save(tmp_path / "sub" / "lm_cn60.npz")
    assert path.is_file()
    assert [p.name for p in path.parent.iterdir()] == ["lm_cn60.npz"]  # no temp left
    back = ContactTable.load(path)
    for f in dataclasses.fields(ContactTable):
        a, b = getattr(table, f.name), getattr(back, f.name)
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b)
        else:
            assert a == b, f.name
    assert back.geometry == WheelsetGeometry()


def test_load_rejects_foreign_files(tmp_path):
    other = tmp_path / "x.npz"
    np.savez(other, a=np.zeros(3))
    with pytest.raises(InputError):
        ContactTable.load(other)
    with pytest.raises(InputError):
        ContactTable.load(tmp_path / "missing.npz")


def test_save_needs_npz_suffix(table, tmp_path):
    with pytest.raises(InputError):
        table.save(tmp_path / "t.txt")


def test_interpolate(table):
    # computed: linear interpolation reproduces the nodes and averages midpoints
    y_nodes = table.y[100:110]
    at = table.interpolate(y_nodes)
    np.testing.assert_allclose(at.r, table.r[100:110], rtol=0, atol=1e-15)
    mid = table.interpolate(0.5 * (table.y[200:210] + table.y[201:211]))
    np.testing.assert_allclose(mid.delta_r, 0.5 * (table.delta_r[200:210] + table.delta_r[201:211]))
    np.testing.assert_allclose(mid.s_wheel, 0.5 * (table.s_wheel[200:210] + table.s_wheel[201:211]))
    with pytest.raises(InputError):
        table.interpolate([0.0, 0.02])
    with pytest.raises(InputError):
        table.interpolate([0.002, 0.001])


def test_interp_uniform_kernel_matches_numpy(table):
    # computed: the numba lookup equals np.interp inside and clamps outside
    flat = table.r.reshape(table.n_y, -1)
    for y in (-0.0123456, 0.0, 0.00321, 0.0149999):
        got = interp_uniform(table.y[0], table.dy, flat, y)
        want = [np.interp(y, table.y, flat[:, j]) for j in range(4)]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    assert interp_uniform(table.y[0], table.dy, table.delta_r, 0.1) == table.delta_r[-1]


def test_conicity_and_band_width(table):
    # same numbers as the conicity routine on the table's dr
    amps = np.arange(1, 11) * 1e-3
    np.testing.assert_array_equal(
        table.equivalent_conicity(amps), equivalent_conicity(table.y, table.delta_r, amps))
    band = table.band_width(3e-3)
    assert band.shape == (2,) and band[0] == pytest.approx(band[1], abs=1e-9)
    with pytest.raises(InputError):
        table.band_width(0.1)


def test_band_width_of_a_cone_equals_displacement_range():
    # computed: on a cone without roll the wheel contact moves exactly with y,
    # so over |y| <= 3 mm the band is 6 mm wide
    cone = Profile.from_segments([Line(-0.07, 0.065, 0.07 * 0.025, -0.025)], "wheel", "cone")
    r = library.get("60E1")
    t = build_contact_table(cone, cone, r, r, WheelsetGeometry(cant=0.0), y=np.arange(-80, 81)
                            * 0.05e-3, roll=False)
    np.testing.assert_allclose(t.band_width(3e-3), 6e-3, atol=1e-8)


def test_table_validation(table):
    bad = table.r.copy()
    bad[3, 1, 1] = np.nan
    kw = {f.name: getattr(table, f.name) for f in dataclasses.fields(ContactTable)}
    with pytest.raises(InputError) as err:
        ContactTable(**{**kw, "r": bad})
    assert err.value.name == "r"
    with pytest.raises(InputError):
        ContactTable(**{**kw, "y": table.y[::-1]})
    with pytest.raises(InputError):
        build_contact_table(*(library.get(n) for n in ("LM", "LM", "CN60", "CN60")),
                            y=np.array([0.0, 0.0]))
