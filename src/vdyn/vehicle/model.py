"""One right-hand-side evaluation of the Sharp–Goodall model (spec §9.1), compiled with numba.

Axes: paper/yaw frame (x forward, y right, z down); wheels 1 fr, 2 fl, 3 rr, 4 rl.

Steps: (1) corner kinematics (:mod:`vdyn.vehicle.kinematics`); (2) aerodynamics and the
quasi-static load part; (3) per-wheel load/side-force solve (:mod:`vdyn.vehicle.loads`);
(4) generalised forces (spec §5) and the block-triangular solve (:mod:`vdyn.vehicle.eom`);
(5) with load inertia on, the inertia terms are linear in w: starting from the previous
evaluation's w, the coupled linear system for w is solved directly with the tyres linearised in
their loads (:func:`_couple_inertia`; spec §9.1 step 5, "one Newton step on the 10-unknown system
[w, F_z]"); the tyres are evaluated afresh when that moved the loads by more than the Newton
acceptance step. Generalised forces (spec §5, errata E18, R3)::

    F_x,i = X'_i cos δ_i − Y'_i sin δ_i,   F_y,i = X'_i sin δ_i + Y'_i cos δ_i
    F_X = Σ F_x,i + X_W,   F_Y = Σ F_y,i + Y_W,   Q_z0 = Σ s_i Yz_j F_y,i + Z_W
    Q_φ = Σ Yp_j F_y,i + L_W,   Q_θ = −Σ x_i s_i Yz_j F_y,i + (−z0 − h_X) Σ F_x,i + M_W
    Q_ψ = Σ (x_i F_y,i − s_i t_0j F_x,i) + Σ N_i + N_W

The body is :func:`evaluate_inline` (``inline="always"``): the fixed-step RK4 loop inlines it at
its single call site, which saves the call's argument passing and lets LLVM optimise across it
(13 % of a right-hand side with the §7 tyre, measured); everything else calls the compiled
wrapper :func:`evaluate`. Both run uncompiled with NUMBA_DISABLE_JIT=1.
"""

from __future__ import annotations

import math

from numba import njit

from vdyn.sim.layout import (
    IN_BRAKE,
    IN_DRIVE,
    IN_FX,
    IN_ROAD,
    IN_ROAD_ACC,
    IN_ROAD_RATE,
    IN_STEER,
    IN_WIND_DIR,
    IN_WIND_SPEED,
    O_AERO_N,
    O_AERO_X,
    O_AERO_Y,
    O_ALPHA,
    O_AX,
    O_AY,
    O_BETA,
    O_CAMBER,
    O_FX,
    O_KAPPA,
    O_FY,
    O_LOAD,
    O_MZ,
    O_PHIDD,
    O_RDOT,
    O_SPEED,
    O_SPRING,
    O_STEER,
    O_THETADD,
    O_ZETADD,
    S_ALPHA,
    S_PHI,
    S_PHID,
    S_PSI,
    S_R,
    S_THETA,
    S_THETAD,
    S_U,
    S_V,
    S_X,
    S_Y,
    S_ZETA,
    S_ZETAD,
)
from vdyn.tyres.kernel import relaxation_length_kernel, tyre_kernel
from vdyn.vehicle.aero import aero_forces
from vdyn.vehicle.eom import (G_FX, G_FY, G_QPHI, G_QPSI, G_QTHETA, G_QZ, assemble, solve_block)
from vdyn.vehicle.inertia import (couple_inertia, road_inertia, road_mass, store_inertia_rows,
                                  stored_inertia)
from vdyn.vehicle.kinematics import corner
from vdyn.vehicle.loads import softplus, solve_wheel_load
from vdyn.vehicle.packed import (
    P_A,
    P_B,
    P_CLOW,
    P_G,
    P_H0,
    P_IYU,
    P_CT,
    P_DT0,
    P_KARB_AX,
    P_KT,
    P_LZ,
    P_MU,
    P_OPT_ACCEPT,
    P_OPT_FZ_WIDTH,
    P_OPT_FLEX,
    P_OPT_HX,
    P_OPT_INERTIA,
    P_OPT_R5,
    P_OPT_RELAX,
    P_OPT_SPIN,
    P_R,
    P_OPT_VKMIN,
    P_OPT_VLOW,
    P_OPT_VMIN,
    P_SIGMA,
    P_T0,
    P_TYRE_CODE,
    P_YP,
    P_YZ,
)
from vdyn.vehicle.suspension import strut_force
from vdyn.vehicle.work import (
    W_AERO,
    W_ALPHA,
    W_C,
    W_CAMB,
    W_CD,
    W_DELTA,
    W_DFY,
    W_F0,
    W_FX,
    W_FY,
    W_F0PREV,
    W_FZ,
    W_HOP,
    W_HOPD,
    W_GEN,
    W_IUSED,
    W_KAPPA,
    W_KF,
    W_MZ,
    W_SD,
    W_STRUT,
    W_VXW,
    W_VYW,
    W_W,
    W_XLOAD,
)


@njit(cache=True, error_model="numpy", inline="always")
def _tyres(pv, tp0, tp1, uin, wk, fzw):
    """Per-wheel load/side-force solve with the inertia part wk[W_IUSED:] (spec §9.1 step 3)."""
    width = pv[P_OPT_FZ_WIDTH]
    accept = pv[P_OPT_ACCEPT]
    r5 = pv[P_OPT_R5] > 0.5
    relax = pv[P_OPT_RELAX] > 0.5
    spin = pv[P_OPT_SPIN] > 0.5
    flex = pv[P_OPT_FLEX] > 0.5
    vmin = pv[P_OPT_VMIN]
    for i in range(4):
        side = 1.0 if i % 2 == 0 else -1.0
        j = i // 2
        vxw = wk[W_VXW + i]
        # no camber thrust without rolling: camber fades in over |V_xw| < V_min (spec C1)
        gamma = wk[W_CAMB + i] * min(1.0, abs(vxw) / vmin)
        jack = side * pv[P_YZ + j]
        if flex:
            # flexible tyre: the load is the tyre's spring and damper force (a state function)
            xload = pv[P_KT + j] * (pv[P_DT0 + j] + wk[W_HOP + i]) + pv[P_CT + j] * wk[W_HOPD + i]
            fz, _ = softplus(xload, width)
            fx, fy, mz, dfy = tyre_kernel(int(pv[P_TYRE_CODE + j]), tp0 if j == 0 else tp1,
                                          wk[W_ALPHA + i], wk[W_KAPPA + i], gamma, fz,
                                          uin[IN_FX + i], vxw, spin)
            kf = 0.0
        else:
            # warm start: the previous load moved by its sensitivity k = ∂F_z/∂f0 to the change
            # of the quasi-static + inertia part since then (first order; the Newton loop then
            # usually accepts its first step without a second tyre evaluation)
            f0 = wk[W_F0 + i] + wk[W_IUSED + i]
            start = fzw[i] + wk[W_KF + i] * (f0 - wk[W_F0PREV + i])
            fz, fx, fy, mz, xload, dfy, kf = solve_wheel_load(
                int(pv[P_TYRE_CODE + j]), tp0 if j == 0 else tp1, f0, jack, wk[W_CD + i],
                wk[W_SD + i], uin[IN_FX + i], wk[W_ALPHA + i], wk[W_KAPPA + i], gamma, vxw,
                start, width, accept, r5, spin)
            wk[W_F0PREV + i] = f0
        if relax:
            vlow = pv[P_OPT_VLOW]
            fade = max(0.0, 1.0 - abs(vxw) / vlow) if vlow > 0.0 else 0.0
            fy -= pv[P_CLOW + j] * wk[W_VYW + i] * fade
        fzw[i] = fz
        wk[W_FZ + i] = fz
        wk[W_FX + i] = fx
        wk[W_FY + i] = fy
        wk[W_MZ + i] = mz
        wk[W_XLOAD + i] = xload
        wk[W_DFY + i] = dfy
        wk[W_KF + i] = kf


@njit(cache=True, error_model="numpy", inline="always")
def _generalised(s, pv, wk):
    """Generalised forces of spec §5 into wk[W_GEN:]."""
    a = pv[P_A]
    b = pv[P_B]
    fxs = 0.0
    fys = 0.0
    qz = 0.0
    qphi = 0.0
    qth = 0.0
    qpsi = 0.0
    for i in range(4):
        side = 1.0 if i % 2 == 0 else -1.0
        j = i // 2
        xi = a if j == 0 else -b
        cd = wk[W_CD + i]
        sd = wk[W_SD + i]
        fxi = wk[W_FX + i] * cd - wk[W_FY + i] * sd
        fyi = wk[W_FX + i] * sd + wk[W_FY + i] * cd
        fxs += fxi
        fys += fyi
        qz += side * pv[P_YZ + j] * fyi
        qphi += pv[P_YP + j] * fyi
        qth -= xi * side * pv[P_YZ + j] * fyi
        qpsi += xi * fyi - side * pv[P_T0 + j] * fxi + wk[W_MZ + i]
    lever = pv[P_H0] - s[S_ZETA] - pv[P_OPT_HX]  # −z0 − h_X
    wk[W_GEN + G_FX] = fxs + wk[W_AERO]
    wk[W_GEN + G_FY] = fys + wk[W_AERO + 1]
    wk[W_GEN + G_QZ] = qz + wk[W_AERO + 2]
    wk[W_GEN + G_QPHI] = qphi + wk[W_AERO + 3]
    wk[W_GEN + G_QTHETA] = qth + lever * fxs + wk[W_AERO + 4]
    wk[W_GEN + G_QPSI] = qpsi + wk[W_AERO + 5]


@njit(cache=True, error_model="numpy")
def evaluate(s, uin, pv, tp, tab, fzw, wk, M, ds, out, fill_out):
    """ṡ = f(s, inputs) into ``ds``; with ``fill_out`` also the output channels into ``out``.

    The compiled, callable form of :func:`evaluate_inline` (arguments and result as there).
    Compiled callers pass ``fill_out`` as ``np.bool_(True/False)``: a literal True or False is a
    numba type of its own and compiled this function once more for each (≈ 90 s cold each).
    """
    return evaluate_inline(s, uin, pv, tp, tab, fzw, wk, M, ds, out, fill_out)


@njit(cache=True, error_model="numpy", inline="always")
def evaluate_inline(s, uin, pv, tp, tab, fzw, wk, M, ds, out, fill_out):
    """ṡ = f(s, inputs) into ``ds``; with ``fill_out`` also the output channels into ``out``.

    ``fzw`` (4) holds the loads of the previous evaluation and ``wk`` (see
    :mod:`vdyn.vehicle.work`) its accelerations: warm starts, updated in place. ``M`` is a 6×6
    scratch matrix. Returns the number of equation-of-motion solves used.
    """
    u = s[S_U]
    v = s[S_V]
    r = s[S_R]
    psi = s[S_PSI]
    relax = pv[P_OPT_RELAX] > 0.5
    spin = pv[P_OPT_SPIN] > 0.5
    som = S_ALPHA + 4 if relax else S_ALPHA  # first wheel-speed state
    flex = pv[P_OPT_FLEX] > 0.5
    shop = som + 4 if spin else som  # first wheel-hop state (tyre flexibility)
    g = pv[P_G]
    steer = uin[IN_STEER]
    cdf = math.cos(steer)
    sdf = math.sin(steer)
    for i in range(4):
        j = i // 2
        side = 1.0 if i % 2 == 0 else -1.0
        road = uin[IN_ROAD + i]
        road_rate = uin[IN_ROAD_RATE + i]
        if flex:  # the wheel sits w_i into its tyre: the suspension sees ζ_j + h_i − w_i
            wk[W_HOP + i] = s[shop + i]
            wk[W_HOPD + i] = s[shop + 4 + i]
            road -= s[shop + i]
            road_rate -= s[shop + 4 + i]
        delta, camb, vxw, vyw, alpha, c, cdot, cd, sd = corner(
            pv, i, steer, cdf, sdf, u, v, r, s[S_ZETA], s[S_THETA], s[S_PHI], s[S_ZETAD],
            s[S_THETAD], s[S_PHID], road, road_rate)
        if relax:
            alpha = s[S_ALPHA + i]
        wk[W_CD + i] = cd
        wk[W_SD + i] = sd
        wk[W_DELTA + i] = delta
        wk[W_CAMB + i] = camb
        wk[W_VXW + i] = vxw
        wk[W_VYW + i] = vyw
        wk[W_ALPHA + i] = alpha
        if spin:
            # κ = (ωR − V_xw)/max(|V_xw|, V_κ,min) (wheel-spin mode)
            wk[W_KAPPA + i] = (s[som + i] * pv[P_R] - vxw) / max(abs(vxw), pv[P_OPT_VKMIN])
        else:
            wk[W_KAPPA + i] = 0.0
        wk[W_C + i] = c
        st = strut_force(pv, tab, j, c, cdot)
        wk[W_STRUT + i] = st
        # rigid tyre: the wheel follows the road, its vertical inertia m_u ḧ adds to the load
        # (with flexible tyres the wheel-hop equation carries it instead)
        hdd = 0.0 if flex else uin[IN_ROAD_ACC + i]
        wk[W_F0 + i] = (pv[P_MU] * (g + hdd) + st * pv[P_LZ + j]
                        + side * pv[P_KARB_AX + j] * s[S_PHI] / (2.0 * pv[P_T0 + j]))
    xw, yw, zw, lw, mw, nw = aero_forces(pv, u, v, psi, uin[IN_WIND_SPEED], uin[IN_WIND_DIR])
    wk[W_AERO] = xw
    wk[W_AERO + 1] = yw
    wk[W_AERO + 2] = zw
    wk[W_AERO + 3] = lw
    wk[W_AERO + 4] = mw
    wk[W_AERO + 5] = nw
    inertia_on = pv[P_OPT_INERTIA] > 0.5
    use_inertia = inertia_on and not flex  # rigid tyres: the inertia terms act through the loads
    accept = pv[P_OPT_ACCEPT]
    tp0 = tp[0]  # views made once per evaluation (each costs atomic reference counting)
    tp1 = tp[1]
    if inertia_on:  # the rows of I_i = J_i·w + c_i, for the loads or the wheel-hop equations
        store_inertia_rows(pv, s, wk)
    for i in range(4):
        wk[W_IUSED + i] = stored_inertia(wk, i) if use_inertia else 0.0
        if use_inertia and uin[IN_ROAD_ACC + i] != 0.0:  # s A m_u (s A ḧ) + s Gz I_u (s Gz ḧ)
            wk[W_F0 + i] += road_mass(pv, i // 2) * uin[IN_ROAD_ACC + i]
    _tyres(pv, tp0, tp1, uin, wk, fzw)
    _generalised(s, pv, wk)
    assemble(s, wk, pv, M)
    road_inertia(pv, uin, wk)
    solve_block(M, wk)
    solves = 1
    if use_inertia:
        for _ in range(8):
            drift = couple_inertia(s, pv, wk, M)
            solves += 1
            if drift <= accept:
                break
            # the loads moved further than the tyre linearisation allows: evaluate them again
            _tyres(pv, tp0, tp1, uin, wk, fzw)
            _generalised(s, pv, wk)
            assemble(s, wk, pv, M)
            road_inertia(pv, uin, wk)
            solve_block(M, wk)
        for i in range(4):  # the loads after the coupling, and the f0 they belong to
            fzw[i] = wk[W_FZ + i]
            wk[W_F0PREV + i] = wk[W_F0 + i] + wk[W_IUSED + i]
    cp = math.cos(psi)
    sp = math.sin(psi)
    ds[S_X] = u * cp - v * sp
    ds[S_Y] = u * sp + v * cp
    ds[S_PSI] = r
    ds[S_U] = wk[W_W]
    ds[S_V] = wk[W_W + 1]
    ds[S_R] = wk[W_W + 2]
    ds[S_ZETA] = s[S_ZETAD]
    ds[S_THETA] = s[S_THETAD]
    ds[S_PHI] = s[S_PHID]
    ds[S_ZETAD] = wk[W_W + 3]
    ds[S_THETAD] = wk[W_W + 4]
    ds[S_PHID] = wk[W_W + 5]
    if relax:
        for i in range(4):
            j = i // 2
            vx = abs(wk[W_VXW + i])
            # σ(F_z) from the tyre model (load-dependent for Magic Formula files)
            sigma = relaxation_length_kernel(int(pv[P_TYRE_CODE + j]), tp0 if j == 0 else tp1,
                                             wk[W_FZ + i])
            if not sigma > 0.0:
                sigma = pv[P_SIGMA + j]
            ds[S_ALPHA + i] = (wk[W_VYW + i] - vx * s[S_ALPHA + i]) / sigma
    if flex:
        # m_u (ẅ_i − ḧ_i) = m_u g + S_i Lz + s K_arb φ/(2t_0) − s Yz F_y,i + I_i − F_z,i
        r5 = pv[P_OPT_R5] > 0.5
        for i in range(4):
            j = i // 2
            side = 1.0 if i % 2 == 0 else -1.0
            lat = (wk[W_FX + i] * wk[W_SD + i] + wk[W_FY + i] * wk[W_CD + i]) if r5 \
                else wk[W_FY + i]
            net = wk[W_F0 + i] - side * pv[P_YZ + j] * lat - wk[W_FZ + i]
            if inertia_on:
                net += stored_inertia(wk, i)
            ds[shop + i] = s[shop + 4 + i]
            ds[shop + 4 + i] = uin[IN_ROAD_ACC + i] + net / pv[P_MU]
    if spin:
        # I_yu ω̇ = T_drive − T_brake sgn(ω) − R X' (brake sign smoothed over |ω| ≲ 0.1 rad/s)
        for i in range(4):
            om = s[som + i]
            brake = uin[IN_BRAKE + i] * math.tanh(om / 0.1)
            ds[som + i] = (uin[IN_DRIVE + i] - brake - pv[P_R] * wk[W_FX + i]) / pv[P_IYU]
    if fill_out:
        _fill_outputs(s, wk, out)
    return solves


@njit(cache=True, error_model="numpy", inline="always")
def _fill_outputs(s, wk, out):
    u = s[S_U]
    v = s[S_V]
    r = s[S_R]
    out[O_SPEED] = math.sqrt(u * u + v * v)
    out[O_AX] = wk[W_W] - v * r
    out[O_AY] = wk[W_W + 1] + u * r
    out[O_RDOT] = wk[W_W + 2]
    out[O_BETA] = math.atan2(v, u) if (u != 0.0 or v != 0.0) else 0.0
    out[O_ZETADD] = wk[W_W + 3]
    out[O_THETADD] = wk[W_W + 4]
    out[O_PHIDD] = wk[W_W + 5]
    out[O_AERO_X] = wk[W_AERO]
    out[O_AERO_Y] = wk[W_AERO + 1]
    out[O_AERO_N] = wk[W_AERO + 5]
    for i in range(4):
        out[O_LOAD + i] = wk[W_FZ + i]
        out[O_ALPHA + i] = wk[W_ALPHA + i]
        out[O_CAMBER + i] = wk[W_CAMB + i]
        out[O_STEER + i] = wk[W_DELTA + i]
        out[O_FY + i] = wk[W_FY + i]
        out[O_FX + i] = wk[W_FX + i]
        out[O_MZ + i] = wk[W_MZ + i]
        out[O_SPRING + i] = wk[W_C + i]
        out[O_KAPPA + i] = wk[W_KAPPA + i]
