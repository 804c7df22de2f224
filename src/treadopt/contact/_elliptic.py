"""Carlson symmetric elliptic integrals R_F and R_D as numba kernels.

The Hertz kernels need complete elliptic integrals inside ``@njit`` code,
where scipy is not available.  Carlson's duplication algorithm converges to
machine precision and, written in terms of R_F and R_D, avoids the
cancellation of ``K(m) - E(m)`` near ``m = 0`` (circular contact):
``K(m) = R_F(0, 1-m, 1)`` and ``K(m) - E(m) = (m/3) R_D(0, 1-m, 1)``.

References
----------
.. [1] Carlson, B. C. (1995). Numerical computation of real or complex
   elliptic integrals. Numerical Algorithms 10, 13-26.
.. [2] DLMF 19.36 (duplication algorithm), https://dlmf.nist.gov/19.36
"""

from __future__ import annotations

import math

from numba import njit

# Relative error target r of Carlson (1995): series truncation error < r.
_R_TOL = 1.0e-16


@njit(cache=True)
def carlson_rf(x: float, y: float, z: float) -> float:
    """Carlson's R_F(x, y, z) for x, y, z >= 0, at most one of them zero.

    References
    ----------
    Carlson (1995), algorithm for R_F, eq. (2.2)-(2.4).
    """
    x0, y0 = x, y
    a0 = (x + y + z) / 3.0
    q = (3.0 * _R_TOL) ** (-1.0 / 6.0) * max(abs(a0 - x), abs(a0 - y), abs(a0 - z))
    am = a0
    scale = 1.0  # 4**-m
    for _ in range(60):
        if scale * q < abs(am):
            break
        sx = math.sqrt(x)
        sy = math.sqrt(y)
        sz = math.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        x = 0.25 * (x + lam)
        y = 0.25 * (y + lam)
        z = 0.25 * (z + lam)
        am = 0.25 * (am + lam)
        scale *= 0.25
    xx = (a0 - x0) * scale / am
    yy = (a0 - y0) * scale / am
    zz = -(xx + yy)
    e2 = xx * yy - zz * zz
    e3 = xx * yy * zz
    return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / math.sqrt(am)


@njit(cache=True)
def carlson_rd(x: float, y: float, z: float) -> float:
    """Carlson's R_D(x, y, z) for x, y >= 0 (not both zero), z > 0.

    References
    ----------
    Carlson (1995), algorithm for R_D, eq. (2.28)-(2.30).
    """
    x0, y0 = x, y
    a0 = (x + y + 3.0 * z) / 5.0
    q = (0.25 * _R_TOL) ** (-1.0 / 6.0) * max(abs(a0 - x), abs(a0 - y), abs(a0 - z))
    am = a0
    scale = 1.0
    acc = 0.0
    for _ in range(60):
        if scale * q < abs(am):
            break
        sx = math.sqrt(x)
        sy = math.sqrt(y)
        sz = math.sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        acc += scale / (sz * (z + lam))
        x = 0.25 * (x + lam)
        y = 0.25 * (y + lam)
        z = 0.25 * (z + lam)
        am = 0.25 * (am + lam)
        scale *= 0.25
    xx = (a0 - x0) * scale / am
    yy = (a0 - y0) * scale / am
    zz = -(xx + yy) / 3.0
    xy = xx * yy
    z2 = zz * zz
    e2 = xy - 6.0 * z2
    e3 = (3.0 * xy - 8.0 * z2) * zz
    e4 = 3.0 * (xy - z2) * z2
    e5 = xy * z2 * zz
    series = (
        1.0
        - 3.0 * e2 / 14.0
        + e3 / 6.0
        + 9.0 * e2 * e2 / 88.0
        - 3.0 * e4 / 22.0
        - 9.0 * e2 * e3 / 52.0
        + 3.0 * e5 / 26.0
    )
    return scale * series / (am * math.sqrt(am)) + 3.0 * acc
