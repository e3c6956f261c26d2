"""Corner kinematics of the Sharp–Goodall model (spec §3; paper eqs. (11)–(13) and the slip-angle,
steer and camber expressions that follow the equations of motion).

Axes: yaw frame OX1Y1Z1 (x forward, y right, z down). Wheel i has side sign s_i (+1 right),
longitudinal position x_i (+a front, −b rear) and axle j (0 front, 1 rear). Corner bump
ζ_f = ζ − aθ, ζ_r = ζ + bθ (erratum E10: the paper's z0 is the deviation z0 + h0).

* steer: δ1 = δ2 = δ_f; rear δ_i = Rp φ + s_i Rz ζ_r (E19)
* camber: φ'_i = s_i φ'_0j + s_i Gz_j ζ_j + Gp_j φ + ε δ_i (castor term front only; E21)
* contact-patch velocity: V_x = u − s_i t_0j r, V_y = v + x_i r + s_i Yz_j ζ̇_j + Yp_j φ̇
* wheel axes: V_xw = V_x cos δ + V_y sin δ, V_yw = −V_x sin δ + V_y cos δ
* slip angle: α = atan2(V_yw, max(|V_xw|, V_min)) — equals the paper's tan⁻¹(V_y/V_x) − δ for
  V_x > V_min (spec §3, §9.3)
* spring compression c = Δl_j + Lz_j ζ_j + s_i Lp_j φ, rate ċ = Lz_j ζ̇_j + s_i Lp_j φ̇.
* non-flat road (spec §9.4 extension): with the road raised by h_i under wheel i the corner bump
  is ζ_j + h_i (and its rate ζ̇_j + ḣ_i) in all of the above; the wheel stays on the road.
"""

from __future__ import annotations

import math

from numba import njit

from vdyn.vehicle.packed import (
    P_A,
    P_B,
    P_CAMB0,
    P_CASTOR,
    P_DL,
    P_GP,
    P_GZ,
    P_LP,
    P_LZ,
    P_OPT_VMIN,
    P_RP,
    P_RZ,
    P_T0,
    P_YP,
    P_YZ,
)


@njit(cache=True, error_model="numpy", inline="always")
def wheel_geometry(i):
    """(side sign s_i, axle index j) of wheel i = 0..3 (paper wheels 1..4)."""
    side = 1.0 if i % 2 == 0 else -1.0
    return side, i // 2


@njit(cache=True, error_model="numpy", inline="always")
def corner(pv, i, steer_f, cos_f, sin_f, u, v, r, zeta, theta, phi, zetad, thetad, phid,
           road=0.0, road_rate=0.0):
    """Kinematics of wheel i, on a road raised by ``road`` (m, up +) under it.

    A road rise h lifts the rigid wheel, so the suspension sees the bump ζ_j + h (paper,
    concluding section: the non-flat road enters through the suspension motion). ``cos_f``,
    ``sin_f`` are cos δ_f and sin δ_f of the front steer ``steer_f`` (computed once for both
    front wheels). Returns (δ, φ', V_xw, V_yw, α_kin, c, ċ, cos δ, sin δ).
    """
    side, j = wheel_geometry(i)
    if j == 0:
        zj = zeta - pv[P_A] * theta + road
        zjd = zetad - pv[P_A] * thetad + road_rate
        xi = pv[P_A]
        delta = steer_f
    else:
        zj = zeta + pv[P_B] * theta + road
        zjd = zetad + pv[P_B] * thetad + road_rate
        xi = -pv[P_B]
        delta = pv[P_RP + 1] * phi + side * pv[P_RZ + 1] * zj
    camber = side * pv[P_CAMB0 + j] + side * pv[P_GZ + j] * zj + pv[P_GP + j] * phi
    if j == 0:
        camber += pv[P_CASTOR] * delta
    vx = u - side * pv[P_T0 + j] * r
    vy = v + xi * r + side * pv[P_YZ + j] * zjd + pv[P_YP + j] * phid
    if j == 0:
        cd = cos_f
        sd = sin_f
    else:
        cd = math.cos(delta)
        sd = math.sin(delta)
    vxw = vx * cd + vy * sd
    vyw = -vx * sd + vy * cd
    alpha = math.atan2(vyw, max(abs(vxw), pv[P_OPT_VMIN]))
    c = pv[P_DL + j] + pv[P_LZ + j] * zj + side * pv[P_LP + j] * phi
    cdot = pv[P_LZ + j] * zjd + side * pv[P_LP + j] * phid
    return delta, camber, vxw, vyw, alpha, c, cdot, cd, sd
