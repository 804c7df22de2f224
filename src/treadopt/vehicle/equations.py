"""Right-hand side of the wagon equations of motion (numba).

Small-angle rigid-body dynamics of 11 bodies in track-following frames (one
frame per station along the line, moving at the speed V), after the
moving-frame formulation of e.g. Zhai, *Vehicle-Track Coupled Dynamics*
(Springer 2020, ch. 2-3) and Iwnicki (ed.), *Handbook of Railway Vehicle
Dynamics* (2nd ed., ch. 7): each body's coordinates are measured from its
nominal position in the track frame at its own station; curvature, cant and
their rates enter as centripetal / gravity components, reference yaw and roll
accelerations, and as the relative offset, yaw and twist between the frames of
connected bodies (versine and transition twist are exact, not approximated).

Force elements (one bogie): centre plate (two unilateral vertical contacts on
the plate rim, stiff lateral constraint), constant-contact side bearings,
centre-plate + side-bearing yaw friction (elasto-slip), spring nests
(vertical, lateral, longitudinal), variable-friction wedge dampers (Coulomb
friction proportional to the wedge-spring force, wedge statics of handbook
§4.3, elasto-slip in the vertical/lateral plane), bolster gib stops, bearing
adapter in the pedestal (unilateral vertical, elasto-slip friction
longitudinal/lateral, clearance stops), cross-bracing (two diagonal bars),
wheel-rail contact (:mod:`treadopt.vehicle.wheelrail`), optional lumped rails.

Sliders of the elasto-slip elements are internal states updated by return
mapping at the start of each step (a spring in series with a Coulomb slider:
force = clip(k (d - u), F_max), u <- d - force / k).
"""

from __future__ import annotations

import math

from numba import njit

from treadopt.vehicle.layout import (
    CAR,
    CO_SIDE0,
    CS_FYT,
    CS_FZT,
    IX_DIST,
    N_BOGIES,
    N_CO_SIDE,
    N_TP,
    N_TRK,
    N_TS,
    N_WHEELSETS,
    NQ,
    P_CBL,
    P_CCPY,
    P_CCPZ,
    P_CPZ,
    P_CRY,
    P_CRZ,
    P_DJ,
    P_DS,
    P_DSB,
    P_FCP0,
    P_FN0,
    P_FP0,
    P_FSB0,
    P_FWS0,
    P_G,
    P_GPX,
    P_GPY,
    P_HB,
    P_HC,
    P_HCP,
    P_HSF,
    P_HSP,
    P_IWY,
    P_KBAR,
    P_KBL,
    P_KCPY,
    P_KCPZ,
    P_KPS,
    P_KPSI,
    P_KPX,
    P_KPY,
    P_KPZ,
    P_KRY,
    P_KRZ,
    P_KSB,
    P_KSBS,
    P_KSX,
    P_KSY,
    P_KSZ,
    P_KWST,
    P_KWZ,
    P_LC,
    P_LCB,
    P_LPEND,
    P_LT,
    P_MUCP,
    P_MUP,
    P_MUSB,
    P_MUW,
    P_MW,
    P_R0,
    P_RAIL,
    P_RCP,
    P_TANB,
    P_TDX,
    P_TN,
    P_TSB,
    P_TX0,
    P_VN,
    P_VREG,
    P_VV0,
    P_VX0,
    RAIL0,
    TI_YL,
    TI_YR,
    TI_ZL,
    TI_ZR,
    TP_DDH,
    TP_DDTH,
    TP_DE,
    TP_DH,
    TP_DTH,
    TP_E,
    TRK_IRR0,
    TRK_PAIR0,
    TS_DDTHETA,
    TS_DKAPPA,
    TS_DTHETA,
    TS_KAPPA,
    TS_THETA,
    U_PRIM0,
    U_WEDGE0,
    U_YAW0,
)
from treadopt.vehicle.wheelrail import wheelset_contact

# station of each body: car 0, bolsters / side frames at their bogie, wheelsets
BODY_STATION = (0, 1, 2, 1, 1, 2, 2, 3, 4, 5, 6)


@njit(cache=True)
def disp(q, b, px, py, pz):
    """Displacement (x, y, z) of the point at lever (px, py, pz) of body b."""
    i = 6 * b
    return (
        q[i] + q[i + 4] * pz - q[i + 5] * py,
        q[i + 1] + q[i + 5] * px - q[i + 3] * pz,
        q[i + 2] + q[i + 3] * py - q[i + 4] * px,
    )


@njit(cache=True)
def add_force(gf, q, b, px, py, pz, fx, fy, fz):
    """Add a force at lever (px, py, pz) of body b (lever rotated with the body)."""
    i = 6 * b
    rx = px + q[i + 4] * pz - q[i + 5] * py
    ry = py + q[i + 5] * px - q[i + 3] * pz
    rz = pz + q[i + 3] * py - q[i + 4] * px
    gf[i] += fx
    gf[i + 1] += fy
    gf[i + 2] += fz
    gf[i + 3] += ry * fz - rz * fy
    gf[i + 4] += rz * fx - rx * fz
    gf[i + 5] += rx * fy - ry * fx


@njit(cache=True)
def stop_force(d, clearance, k):
    """Piecewise-linear stop: zero inside +-clearance, k per metre beyond."""
    if d > clearance:
        return -k * (d - clearance)
    if d < -clearance:
        return -k * (d + clearance)
    return 0.0


@njit(cache=True)
def clip2(fa, fb, fmax):
    """Scale the 2-D force (fa, fb) to magnitude <= fmax (Coulomb slider)."""
    mag = math.sqrt(fa * fa + fb * fb)
    if mag > fmax:
        if mag > 0.0:
            s = fmax / mag
            return fa * s, fb * s, True
    return fa, fb, False


@njit(cache=True)
def slip_rate2(ta, tb, ka, kb, va, vb, saturated):
    """Slider rate (u_a', u_b') of a saturated 2-D elasto-slip element.

    Associative Coulomb flow along the force direction n = t/|t| that keeps
    |t| = |K (d - u)| constant while loading: u' = lam n with
    lam = n.K d' / n.K n; zero when sticking or unloading.
    """
    if not saturated:
        return 0.0, 0.0
    mag = math.sqrt(ta * ta + tb * tb)
    if mag <= 0.0:
        return 0.0, 0.0
    na = ta / mag
    nb = tb / mag
    load = na * ka * va + nb * kb * vb
    if load <= 0.0:
        return 0.0, 0.0
    lam = load / (na * na * ka + nb * nb * kb)
    return lam * na, lam * nb


@njit(cache=True)
def speed_at(par, x):
    """Speed V [m/s] and dV/dx [1/s] of the packed profile (layout.P_V*) at x."""
    n = int(par[P_VN])
    if n == 1 or x <= par[P_VX0]:
        return par[P_VV0], 0.0
    if x >= par[P_VX0 + n - 1]:
        return par[P_VV0 + n - 1], 0.0
    i = 0
    while x >= par[P_VX0 + i + 1]:
        i += 1
    x0 = par[P_VX0 + i]
    v0 = par[P_VV0 + i]
    k = (par[P_VV0 + i + 1] - v0) / (par[P_VX0 + i + 1] - x0)
    return v0 + k * (x - x0), k


@njit(cache=True, _nrt=False)
def interp_track(trk, par, x, tr):
    """Linear interpolation of the sampled track row at distance x into tr."""
    fi = (x - par[P_TX0]) / par[P_TDX]
    n = int(par[P_TN])
    if fi < 0.0:
        fi = 0.0
    if fi > n - 1.000001:
        fi = n - 1.000001
    i = int(fi)
    w = fi - i
    for c in range(N_TRK):
        tr[c] = (1.0 - w) * trk[i, c] + w * trk[i + 1, c]


@njit(cache=True, _nrt=False)
def rhs(t, X, U, par, mass, inv_m, trk, ctab, dX, Unew, dU, gf, tr, co, rail_buf):
    """Time derivative dX of the state X = [q, v] at time t.

    ``U`` are the slider states (integrated with the state by the RK
    stages); the return-mapped sliders for the current state are written to
    ``Unew`` and the slider rates of the Coulomb flow rule to ``dU``.  ``co`` (4, N_CO)
    receives the wheel-rail contact results of every wheelset.  All other
    arguments are work arrays (no allocation in the time loop).  Compiled
    without the NRT (``_nrt=False``): nothing here allocates, and the
    reference counts of its array arguments and views would be atomic
    operations (with ``wheelset_contact``'s, ~30 % of the run time, measured).
    """
    g = par[P_G]
    x = X[IX_DIST]
    V, dvdx = speed_at(par, x)
    acc = V * dvdx  # longitudinal acceleration of the moving frames
    dX[IX_DIST] = V
    interp_track(trk, par, x, tr)
    q = X[:NQ]
    v = X[NQ:IX_DIST]
    for i in range(NQ):
        gf[i] = 0.0
        dX[i] = v[i]

    lc = par[P_LC]
    lt = par[P_LT]
    dj = par[P_DJ]
    ds = par[P_DS]
    dsb = par[P_DSB]
    rcp = par[P_RCP]
    hc = par[P_HC]
    hb = par[P_HB]
    hsf = par[P_HSF]
    hsp = par[P_HSP]
    hcp = par[P_HCP]
    r0 = par[P_R0]

    for j in range(N_BOGIES):
        lj = lc if j == 0 else -lc
        bol = 1 + j
        pc = TRK_PAIR0 + N_TP * j
        e = tr[pc + TP_E]
        ed = V * tr[pc + TP_DE]
        dth = tr[pc + TP_DTH]
        dthd = V * tr[pc + TP_DDTH]
        dh = tr[pc + TP_DH]
        dhd = V * tr[pc + TP_DDH]

        # --- centre plate: two unilateral contacts on the rim ---------------
        w_cp = 0.0
        for c in range(2):
            yn = rcp if c == 0 else -rcp
            ua = disp(q, CAR, lj, yn, hcp - hc)
            va = disp(v, CAR, lj, yn, hcp - hc)
            ub = disp(q, bol, 0.0, yn, hcp - hb)
            vb = disp(v, bol, 0.0, yn, hcp - hb)
            comp = -(ua[2] - dth * yn - ub[2])
            compd = -(va[2] - dthd * yn - vb[2])
            f_el = par[P_FCP0] + par[P_KCPZ] * comp
            fn = f_el + par[P_CCPZ] * compd
            if fn < 0.0:
                fn = 0.0
            if f_el > 0.0:
                w_cp += f_el
            add_force(gf, q, CAR, lj, yn, hcp - hc, 0.0, 0.0, fn)
            add_force(gf, q, bol, 0.0, yn, hcp - hb, 0.0, 0.0, -fn)
        # lateral constraint of the plate
        ua = disp(q, CAR, lj, 0.0, hcp - hc)
        va = disp(v, CAR, lj, 0.0, hcp - hc)
        ub = disp(q, bol, 0.0, 0.0, hcp - hb)
        vb = disp(v, bol, 0.0, 0.0, hcp - hb)
        dyy = ua[1] - e + dth * hcp - ub[1]
        dyyd = va[1] - ed + dthd * hcp - vb[1]
        fy = par[P_KCPY] * dyy + par[P_CCPY] * dyyd
        add_force(gf, q, bol, 0.0, 0.0, hcp - hb, 0.0, fy, 0.0)
        add_force(gf, q, CAR, lj, 0.0, hcp - hc, 0.0, -fy, 0.0)

        # --- side bearings -------------------------------------------------
        f_sb = 0.0
        for c in range(2):
            yn = dsb if c == 0 else -dsb
            ua = disp(q, CAR, lj, yn, hcp - hc)
            ub = disp(q, bol, 0.0, yn, hcp - hb)
            defl = par[P_FSB0] / par[P_KSB] - (ua[2] - dth * yn - ub[2])
            fn = 0.0
            if defl > 0.0:
                fn = par[P_KSB] * defl
                if defl > par[P_TSB]:
                    fn += par[P_KSBS] * (defl - par[P_TSB])
            f_sb += fn
            add_force(gf, q, CAR, lj, yn, hcp - hc, 0.0, 0.0, fn)
            add_force(gf, q, bol, 0.0, yn, hcp - hb, 0.0, 0.0, -fn)

        # --- yaw friction of centre plate and side bearings (elasto-slip) ---
        iu = U_YAW0 + j
        rel = q[6 * CAR + 5] - dh - q[6 * bol + 5]
        m_max = (2.0 / 3.0) * par[P_MUCP] * w_cp * rcp + par[P_MUSB] * f_sb * dsb
        reld = v[6 * CAR + 5] - dhd - v[6 * bol + 5]
        tq = par[P_KPSI] * (rel - U[iu])
        dU[iu] = 0.0
        if tq >= m_max:
            tq = m_max
            if reld > 0.0:
                dU[iu] = reld
        elif tq <= -m_max:
            tq = -m_max
            if reld < 0.0:
                dU[iu] = reld
        Unew[iu] = rel - tq / par[P_KPSI]
        gf[6 * bol + 5] += tq
        gf[6 * CAR + 5] -= tq

        for s in range(2):
            sg = 1.0 if s == 0 else -1.0
            sf = 3 + 2 * j + s
            # --- spring nest + wedges between side frame and bolster end ----
            la_y = sg * (ds - dj)
            ua = disp(q, sf, 0.0, la_y, hsp - hsf)
            va = disp(v, sf, 0.0, la_y, hsp - hsf)
            ub = disp(q, bol, 0.0, sg * ds, hsp - hb)
            vb = disp(v, bol, 0.0, sg * ds, hsp - hb)
            d_x = ua[0] - ub[0]
            d_y = ua[1] - ub[1]
            d_z = ua[2] - ub[2]
            dd_y = va[1] - vb[1]
            dd_z = va[2] - vb[2]
            fbx = par[P_KSX] * d_x
            fby = par[P_KSY] * d_y
            fbz = par[P_FN0] + par[P_KSZ] * d_z  # compression = d_z
            # wedge: column normal force from wedge statics (handbook §4.3)
            f_ws = par[P_FWS0] + par[P_KWZ] * d_z
            if f_ws < 0.0:
                f_ws = 0.0
            direction = math.tanh(dd_z / par[P_VREG])  # +1 compression
            n_col = f_ws / (par[P_TANB] - par[P_MUW] * direction)
            f_max = par[P_MUW] * n_col
            iu = U_WEDGE0 + 2 * (2 * j + s)
            tz = par[P_KWST] * (d_z - U[iu])
            ty = par[P_KWST] * (d_y - U[iu + 1])
            tz, ty, sat = clip2(tz, ty, f_max)
            kw = par[P_KWST]
            dU[iu], dU[iu + 1] = slip_rate2(tz, ty, kw, kw, dd_z, dd_y, sat)
            Unew[iu] = d_z - tz / par[P_KWST]
            Unew[iu + 1] = d_y - ty / par[P_KWST]
            fbz += tz
            fby += ty
            fby -= stop_force(d_y, par[P_CBL], par[P_KBL])
            add_force(gf, q, bol, 0.0, sg * ds, hsp - hb, fbx, fby, fbz)
            add_force(gf, q, sf, 0.0, la_y, hsp - hsf, -fbx, -fby, -fbz)

            # --- primary: bearing adapter in the pedestal --------------------
            for k in range(2):
                wi = 2 * j + k
                ws = 7 + wi
                lk = lt if k == 0 else -lt
                pp = TRK_PAIR0 + N_TP * (2 + wi)
                pe = tr[pp + TP_E]
                ped = V * tr[pp + TP_DE]
                pth = tr[pp + TP_DTH]
                pthd = V * tr[pp + TP_DDTH]
                ph = tr[pp + TP_DH]
                phd = V * tr[pp + TP_DDH]
                yn = sg * dj
                ua = disp(q, sf, lk, 0.0, r0 - hsf)
                va = disp(v, sf, lk, 0.0, r0 - hsf)
                ub = disp(q, ws, 0.0, yn, 0.0)
                vb = disp(v, ws, 0.0, yn, 0.0)
                d_x = ua[0] + ph * yn - ub[0]
                d_y = ua[1] - pe + pth * r0 - ub[1]
                d_z = ua[2] - pth * yn - ub[2]
                dd_x = va[0] + phd * yn - vb[0]
                dd_y = va[1] - ped + pthd * r0 - vb[1]
                dd_z = va[2] - pthd * yn - vb[2]
                f_el = par[P_FP0] - par[P_KPZ] * d_z
                fpz = f_el - par[P_CPZ] * dd_z
                if fpz < 0.0:
                    fpz = 0.0
                if f_el < 0.0:
                    f_el = 0.0
                iu = U_PRIM0 + 2 * (4 * j + 2 * k + s)
                tx = par[P_KPX] * (d_x - U[iu])
                if par[P_LPEND] > 0.0:
                    # side-frame pendulum: gravitational stiffness box load /
                    # pendulum length (no slider); adapter friction longitudinal
                    ty = f_el / par[P_LPEND] * d_y
                    fmax = par[P_MUP] * f_el
                    sat = False
                    if tx > fmax:
                        tx = fmax
                        sat = True
                    elif tx < -fmax:
                        tx = -fmax
                        sat = True
                    dU[iu], dU[iu + 1] = slip_rate2(tx, 0.0, par[P_KPX], 1.0, dd_x, 0.0, sat)
                    Unew[iu] = d_x - tx / par[P_KPX]
                    Unew[iu + 1] = 0.0
                else:
                    ty = par[P_KPY] * (d_y - U[iu + 1])
                    tx, ty, sat = clip2(tx, ty, par[P_MUP] * f_el)
                    dU[iu], dU[iu + 1] = slip_rate2(tx, ty, par[P_KPX], par[P_KPY], dd_x, dd_y,
                                                    sat)
                    Unew[iu] = d_x - tx / par[P_KPX]
                    Unew[iu + 1] = d_y - ty / par[P_KPY]
                tx -= stop_force(d_x, par[P_GPX], par[P_KPS])
                ty -= stop_force(d_y, par[P_GPY], par[P_KPS])
                add_force(gf, q, ws, 0.0, yn, 0.0, tx, ty, -fpz)
                add_force(gf, q, sf, lk, 0.0, r0 - hsf, -tx, -ty, fpz)

        # --- cross-bracing: two diagonal bars between the side frames -------
        sl = 3 + 2 * j
        sr = sl + 1
        lcb = par[P_LCB]
        half = math.sqrt(lcb * lcb + dj * dj)
        for bar in range(2):
            sx = 1.0 if bar == 0 else -1.0  # left joint at +lcb (bar 0) or -lcb
            ex = -sx * lcb / half
            ey = -dj / half
            ul = disp(q, sl, sx * lcb, 0.0, 0.0)
            ur = disp(q, sr, -sx * lcb, 0.0, 0.0)
            elong = (ur[0] - ul[0]) * ex + (ur[1] - ul[1]) * ey
            tension = par[P_KBAR] * elong
            add_force(gf, q, sl, sx * lcb, 0.0, 0.0, tension * ex, tension * ey, 0.0)
            add_force(gf, q, sr, -sx * lcb, 0.0, 0.0, -tension * ex, -tension * ey, 0.0)

    # --- wheel-rail contact ----------------------------------------------------
    rail_on = par[P_RAIL] > 0.5
    p_static = par[P_FP0] + 0.5 * par[P_MW] * g
    for wi in range(N_WHEELSETS):
        ws = 7 + wi
        st = 3 + wi
        kap = tr[N_TS * st + TS_KAPPA]
        ir = TRK_IRR0 + 8 * wi
        rail_buf[0] = tr[ir + TI_YL]
        rail_buf[1] = tr[ir + TI_YR]
        rail_buf[2] = tr[ir + TI_ZL]
        rail_buf[3] = tr[ir + TI_ZR]
        rail_buf[4] = V * tr[ir + 4 + TI_YL]
        rail_buf[5] = V * tr[ir + 4 + TI_YR]
        rail_buf[6] = V * tr[ir + 4 + TI_ZL]
        rail_buf[7] = V * tr[ir + 4 + TI_ZR]
        if rail_on:
            for s in range(2):
                ir_q = RAIL0 + 4 * wi + 2 * s
                rail_buf[s] += q[ir_q]
                rail_buf[2 + s] += q[ir_q + 1]
                rail_buf[4 + s] += v[ir_q]
                rail_buf[6 + s] += v[ir_q + 1]
        i = 6 * ws
        row = co[wi]
        wheelset_contact(
            ctab[wi], par, V, kap, q[i + 1], q[i + 2], q[i + 3], q[i + 5],
            v[i + 1], v[i + 2], v[i + 3], v[i + 5], v[i + 4],
            rail_buf, row,
        )
        for c in range(6):
            gf[i + c] += row[c]
        if rail_on:
            for s in range(2):
                ir_q = RAIL0 + 4 * wi + 2 * s
                o = CO_SIDE0 + s * N_CO_SIDE
                gf[ir_q] += -row[o + CS_FYT] - par[P_KRY] * q[ir_q] - par[P_CRY] * v[ir_q]
                gf[ir_q + 1] += (
                    -row[o + CS_FZT] + p_static - par[P_KRZ] * q[ir_q + 1] - par[P_CRZ] * v[ir_q + 1]
                )
        # gyroscopic moments of the spinning wheelset
        omega = V / r0 + v[i + 4]
        gf[i + 3] += par[P_IWY] * omega * (v[i + 5] + V * kap)
        gf[i + 5] -= par[P_IWY] * omega * (v[i + 3] + V * tr[N_TS * st + TS_DTHETA])

    # --- gravity and moving-frame (centripetal, reference rotation) terms ----
    for b in range(11):
        st = BODY_STATION[b]
        kap = tr[N_TS * st + TS_KAPPA]
        th = tr[N_TS * st + TS_THETA]
        i = 6 * b
        cth = math.cos(th)
        sth = math.sin(th)
        gf[i + 1] -= mass[i + 1] * (V * V * kap * cth + g * sth)
        gf[i + 2] -= mass[i + 2] * (g * cth - V * V * kap * sth)
        # reference roll and yaw accelerations d/dt(V theta') and d/dt(V kappa)
        gf[i + 3] -= mass[i + 3] * (V * V * tr[N_TS * st + TS_DDTHETA]
                                    + acc * tr[N_TS * st + TS_DTHETA])
        gf[i + 5] -= mass[i + 5] * (V * V * tr[N_TS * st + TS_DKAPPA] + acc * kap)
        # d'Alembert force of the decelerating frame (bodies with an x coordinate)
        gf[i] -= mass[i] * acc
    # spin reference V / r0 changes with the speed: I_y d(V/r0)/dt
    for wi in range(N_WHEELSETS):
        gf[6 * (7 + wi) + 4] -= mass[6 * (7 + wi) + 4] * acc / r0

    for i in range(NQ):
        dX[NQ + i] = gf[i] * inv_m[i]


__all__ = ["BODY_STATION", "add_force", "disp", "rhs", "speed_at", "stop_force"]
