"""Side-frame pendulum option and the scenario gauge-channel option."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.errors import InputError
from treadopt.vehicle import WagonParameters, scenario_inputs
from treadopt.vehicle.integrator import evaluate
from treadopt.vehicle.layout import NQ, NX
from treadopt.vehicle.model import assemble, set_track, static_loads
from treadopt.vehicle.simulate import TRACK_DX
from treadopt.vehicle.track_input import sample_track, station_offsets


def _lateral_force_on_wheelset(wagon, contact, dy):
    """Lateral force on wheelset 0 from its two axle boxes when the leading-bogie
    left side frame (body 3) is displaced laterally by ``dy`` from equilibrium."""
    arrays = assemble(wagon, contact, 25.0, 0)
    _, line, irr = scenario_inputs("paper-straight")
    offsets = station_offsets(0.5 * wagon.bogie_centre_distance, 0.5 * wagon.wheelbase)
    trk = sample_track(line, irr, offsets, -2.0, 20.0, dx=TRACK_DX)
    par = arrays.par
    set_track(par, -2.0, TRACK_DX, trk.shape[0], 0.0)
    out = []
    for d in (0.0, dy):
        X = arrays.x0.copy()
        X[6 * 3 + 1] += d
        dX, co, _, _ = evaluate(X, arrays.u0.copy(), 0.0, par, arrays.mass,
                                arrays.inv_mass, trk, arrays.ctab)
        assert dX.shape == (NX,)
        # force on wheelset 0 (body 7) minus its wheel-rail part; the difference
        # of the two states removes every other (unchanged) term
        out.append(dX[NQ + 6 * 7 + 1] * wagon.wheelset_mass - co[0, 1])
    return out[1] - out[0]


def test_pendulum_stiffness_is_box_load_over_length(lm_cn60):
    # computed: with the pendulum option each axle box pulls the wheelset toward
    # its side frame with (static box load / L) x displacement (gravitational
    # stiffness of a pendulum of length L); the leading wheelset has one box in
    # the displaced side frame
    length = 0.25
    wagon = WagonParameters(sideframe_pendulum_length=length)
    dy = 1e-3
    force = _lateral_force_on_wheelset(wagon, lm_cn60, dy)
    expected = static_loads(wagon).axle_box / length * dy
    assert force == pytest.approx(expected, rel=1e-6)


def test_default_adapter_lateral_stick_stiffness(lm_cn60):
    # the default (no pendulum) elasto-slip adapter sticks for small displacement:
    # force = primary_lateral_stiffness x displacement (parameters.py, 2.5 MN/m)
    wagon = WagonParameters()
    dy = 1e-4
    force = _lateral_force_on_wheelset(wagon, lm_cn60, dy)
    assert force == pytest.approx(wagon.primary_lateral_stiffness * dy, rel=1e-6)


def test_scenario_without_gauge_channel_keeps_alignment():
    _, _, full = scenario_inputs("paper-straight", seed=1)
    _, _, nog = scenario_inputs("paper-straight", seed=1, gauge_irregularity=False)
    np.testing.assert_array_equal(nog.lateral_left, nog.lateral_right)  # no gauge channel
    np.testing.assert_allclose(nog.lateral_left, 0.5 * (full.lateral_left + full.lateral_right))
    np.testing.assert_array_equal(nog.vertical_left, full.vertical_left)
    # handbook §1.1 / docs: the FRA class 5 gauge channel is a few mm RMS (1-50 m)
    assert 2e-3 < np.std(full.lateral_left - full.lateral_right) < 6e-3
    with pytest.raises(InputError, match="gauge_irregularity"):
        scenario_inputs("paper-straight", gauge_irregularity="no")


def test_pendulum_length_validated():
    with pytest.raises(InputError, match="sideframe_pendulum_length"):
        WagonParameters(sideframe_pendulum_length=0.01)
    with pytest.raises(InputError, match="sideframe_pendulum_length"):
        WagonParameters(sideframe_pendulum_length=-0.2)
