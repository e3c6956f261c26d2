"""Wheel vertical loads solved together with the side forces (spec §6, §9.1 step 3).

Axes: paper (z down); the load F_z,i = −Z'_i ≥ 0. From the d'Alembert equilibrium of wheel i under
a virtual bump (paper, "wheel loads" section; errata E20, R5)::

    F_z,i = m_u g + F_strut,i Lz_j + s_i K_arb,j φ/(2 t_0j)       quasi-static part F0_i
            − s_i Yz_j F_y,i(F_z,i)                                jacking
            + s_i A_j m_u a_lat,i + s_i Gz_j I_u γ̈_i              unsprung inertia (optional)

F_y,i = X'_i sin δ_i + Y'_i cos δ_i (R5; the paper uses Y'_i). Z' and Y' depend on each other
(the paper iterates from the static loads); here each wheel's scalar equation
F = softplus(F0 + I − s Yz F_y(F)) is solved by Newton's method with ∂F_y/∂F_z from the tyre model,
warm-started from the previous evaluation's load advanced by its sensitivity ∂F_z/∂f0 to the
change of the quasi-static + inertia part f0 since then (so the first Newton step is of second
order and is usually accepted: 1.0006 instead of 1.38 tyre evaluations per wheel and
right-hand side in a sine steer); a Newton step of at most ``load_accept_step`` is
applied to first order without another tyre evaluation (residual ≈ 1e-5 N), so the result does
not depend on the start to any physical precision. The smooth floor (softplus, width w ≈ 1 N) keeps the right-hand
side smooth through wheel lift; a wheel whose unsmoothed load is ≤ 0 has lifted.
"""

from __future__ import annotations

import math

from numba import njit

from vdyn.tyres.kernel import tyre_kernel


@njit(cache=True, error_model="numpy", inline="always")
def softplus(x, width):
    """Smooth max(0, x) and its derivative; exact to rounding for |x| ≫ width."""
    z = x / width
    if z > 36.0:
        return x, 1.0
    if z < -36.0:
        return width * math.exp(z), math.exp(z)
    e = math.exp(z)
    return width * math.log1p(e), e / (1.0 + e)


@njit(cache=True, error_model="numpy", inline="always")
def solve_wheel_load(code, tp, f0, jack, cos_d, sin_d, fx_cmd, alpha, kappa, camber, vxw,
                     fz_start, width, accept, use_yaw_frame_force, use_kappa):
    """Solve one wheel's load equation.

    ``jack`` = s_i Yz_j; ``f0`` = quasi-static + inertia part. Returns (F_z, X', Y', N, x,
    ∂Y'/∂F_z, k) with x the unsmoothed load (≤ 0: wheel lift) and k = ∂F_z/∂f0 (the load's
    sensitivity to the inertia part). Newton's method; once a step is at most ``accept`` (N) it
    is taken without a further tyre evaluation, Y' and N being advanced to first order: the
    remaining error is ≈ |s Yz ∂²F_y/∂F_z²| step²/2, below 1e-5 N for steps of 1 N.
    """
    fz = max(fz_start, 0.0)
    fx = 0.0
    fy = 0.0
    mz = 0.0
    x = f0
    dfy = 0.0
    dsp = 1.0
    dlat = 0.0
    for _ in range(40):
        fx, fy, mz, dfy = tyre_kernel(code, tp, alpha, kappa, camber, fz, fx_cmd, vxw, use_kappa)
        if use_yaw_frame_force:
            lat = fx * sin_d + fy * cos_d
            dlat = dfy * cos_d
        else:
            lat = fy
            dlat = dfy
        x = f0 - jack * lat
        sp, dsp = softplus(x, width)
        g = fz - sp
        dg = 1.0 + dsp * jack * dlat
        step = -g / dg
        if fz + step < 0.0:
            step = -fz
        if abs(step) <= accept:
            if fy != 0.0:
                mz *= (fy + dfy * step) / fy
            fy += dfy * step
            x -= jack * dlat * step
            fz += step
            break
        fz += step
    kf = dsp / (1.0 + dsp * jack * dlat)
    return fz, fx, fy, mz, x, dfy, kf
