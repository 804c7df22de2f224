"""Wheel-rail kernel: the fast SHE path equals the contact module's law; fast cube root."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.contact.creep import she_kernel
from treadopt.contact.kalker import creep_coefficients_kernel
from treadopt.vehicle.wheelrail import cbrt_from, she_saturate


@pytest.mark.parametrize("seed", range(5))
def test_she_fast_path_matches_contact_kernel(seed):
    rng = np.random.default_rng(seed)
    g, nu, mu = 2.06e11 / 2.6, 0.3, 0.3  # docs/conventions.md material defaults
    for _ in range(50):
        xi_x, xi_y = rng.normal(0.0, 3e-3, 2)
        phi = rng.normal(0.0, 0.5)
        n = rng.uniform(1e3, 8e4)
        a, b = rng.uniform(2e-3, 8e-3, 2)
        f11, f22, f23, f33 = creep_coefficients_kernel(a, b, g, nu)
        fast = she_saturate(-f11 * xi_x, -f22 * xi_y - f23 * phi, f23 * xi_y - f33 * phi, mu * n)
        ref = she_kernel(xi_x, xi_y, phi, n, a, b, mu, g, nu)
        # computed: identical law, so equal to round-off
        np.testing.assert_allclose(fast, ref, rtol=1e-12, atol=1e-9)


def test_cbrt_from_matches_libm_cube_root():
    # the time loop's Halley cube root against numpy's cbrt, from the elastic
    # estimate (start within a factor 2) and from far-off starts
    rng = np.random.default_rng(0)
    x = 10.0 ** rng.uniform(-3.0, 6.0, 2000)  # normal forces 1 mN .. 1 MN
    for factor in (1.0, 0.5, 2.0, 1e-3, 1e3):
        y = np.array([cbrt_from(v, factor * np.cbrt(v) * rng.uniform(0.9, 1.1)) for v in x])
        np.testing.assert_allclose(y, np.cbrt(x), rtol=1e-15, atol=0.0)  # a few ulp
