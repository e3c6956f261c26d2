"""Full steady-state Magic Formula evaluation: range limits, combined slip, all six outputs.

Axes: ISO-W (x forward, y left, z up). The vehicle-axes kernel and the vectorised entry are in
:mod:`vdyn.tyres.magic_formula.evaluate`.

Range limits (``USE_LIMITS``): κ, α, γ and the inflation pressure are clipped to
[KPUMIN, KPUMAX], [ALPMIN, ALPMAX], [CAMMIN, CAMMAX], [PRESMIN, PRESMAX]; F_z above FZMAX is
clipped; below FZMIN the tyre is evaluated at FZMIN and every force and moment is scaled by
F_z/FZMIN, so they fade linearly to zero with the load (continuous at FZMIN and at 0). Every
clip sets a bit of ``flags`` (see the ``FLAG_*`` constants).

Mirroring (``MIRROR``, a tyre mounted on the other vehicle side than its file's TYRESIDE):
the file's characteristic is evaluated at (−α, −γ) and Fy, Mx, Mz change sign, so conicity and
ply-steer act mirror-symmetrically on left and right wheels.

Paper mode (``use_kappa`` false): the longitudinal force is an input. It is clipped to the
friction limit |D_x| = |μ_x| F_z, and the lateral force and residual torque of pure side slip are
reduced by the friction ellipse w = √(1 − (F_x/D_x)²); the moment arm s of F_x in Mz is kept.
(:mod:`vdyn.tyres.magic_formula.paper_slip` offers the alternative of solving for κ.)
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.extending import register_jitable

from vdyn.tyres.magic_formula import layout as L
from vdyn.tyres.magic_formula.forces import basics, fx_pure, fy_pure, gxa, gyk, mux_peak
from vdyn.tyres.magic_formula.moments import aligning, overturning, rolling

FLAG_FZ_HIGH, FLAG_FZ_LOW, FLAG_KAPPA, FLAG_ALPHA, FLAG_GAMMA, FLAG_PRESSURE = 1, 2, 4, 8, 16, 32


@register_jitable
def _clip(x, lo, hi):
    return np.minimum(np.maximum(x, lo), hi)


@register_jitable
def limited_inputs(p, kappa, alpha, gamma, fz, use_kappa):
    """Apply the range limits; returns (κ, α, γ, F_z used, load fade factor, flags, dpi)."""
    fzp = np.maximum(fz, 0.0)
    flags = 0 * (fzp > 0.0)
    scale = 1.0 + 0.0 * fzp
    if p[L.USE_LIMITS] > 0.5:
        flags = (flags + FLAG_FZ_HIGH * (fzp > p[L.FZMAX]) + FLAG_FZ_LOW * (fzp < p[L.FZMIN])
                 + FLAG_KAPPA * ((kappa < p[L.KPUMIN]) | (kappa > p[L.KPUMAX]))
                 + FLAG_ALPHA * ((alpha < p[L.ALPMIN]) | (alpha > p[L.ALPMAX]))
                 + FLAG_GAMMA * ((gamma < p[L.CAMMIN]) | (gamma > p[L.CAMMAX])))
        if p[L.PRESSURE] < p[L.PRESMIN] or p[L.PRESSURE] > p[L.PRESMAX]:
            flags = flags + FLAG_PRESSURE
        if p[L.FZMIN] > 0.0:
            scale = np.minimum(fzp / p[L.FZMIN], 1.0)
        fze = _clip(fzp, p[L.FZMIN], p[L.FZMAX])
        kappa = _clip(kappa, p[L.KPUMIN], p[L.KPUMAX])
        alpha = _clip(alpha, p[L.ALPMIN], p[L.ALPMAX])
        gamma = _clip(gamma, p[L.CAMMIN], p[L.CAMMAX])
    else:
        fze = fzp
    if not use_kappa:
        kappa = 0.0 * alpha
    dpi = 0.0
    if p[L.NOMPRES] > 0.0:
        prc = p[L.PRESSURE]
        if p[L.USE_LIMITS] > 0.5:
            prc = min(max(prc, p[L.PRESMIN]), p[L.PRESMAX])
        dpi = (prc - p[L.NOMPRES]) / p[L.NOMPRES]
    return kappa, alpha, gamma, fze, scale, flags, dpi


@register_jitable
def star_inputs(p, alpha, gamma):
    """(α*, γ*): α and γ as TNO MF-Tyre uses them (default), or Pacejka's (4.E3, 4.E4)
    α* = tan α, γ* = sin γ when ALPHA_STAR is set."""
    if p[L.ALPHA_STAR] > 0.5:
        return np.tan(alpha), np.sin(gamma)
    return alpha, gamma


@register_jitable
def _ellipse(fx_cmd, dx, scale):
    """Paper mode: clipped F_x (unscaled by the load fade) and the ellipse factor w."""
    dmax = np.abs(dx) * scale
    fx_s = _clip(fx_cmd, -dmax, dmax)
    r = fx_s / np.maximum(dmax, 1e-12)
    return fx_s / np.maximum(scale, 1e-12), np.sqrt(np.maximum(1.0 - r * r, 0.0))


@register_jitable
def mf_iso(p, kappa, alpha, gamma, fz, vx, fx_cmd, use_kappa, moments=True):
    """Steady-state MF in ISO-W. Returns (Fx, Fy, Mx, My, Mz, mux, muy, flags).

    Works on scalars (compiled) and on numpy arrays of one common shape (vectorised).
    ``use_kappa`` false: paper mode, κ ignored and F_x = clip(fx_cmd). ``moments`` false skips
    Mx and My (returned as 0) — the vehicle kernel needs only Fx, Fy, Mz.
    """
    sm = 1.0 - 2.0 * (p[L.MIRROR] > 0.5)
    alpha = sm * alpha
    gamma = sm * gamma
    kappa, alpha, gamma, fze, scale, flags, dpi = limited_inputs(p, kappa, alpha, gamma, fz,
                                                                 use_kappa)
    fz0p, dfz, _ = basics(p, fze)
    alpha_s, gs = star_inputs(p, alpha, gamma)
    fy0, muy, kya, shy, svy, by, cy = fy_pure(p, alpha_s, gs, fze, dfz, dpi)
    if use_kappa:
        fx0, mux, dx, kxk = fx_pure(p, kappa, gs, fze, dfz, dpi)
        g_yk, svyk = gyk(p, kappa, alpha_s, gs, fze, dfz, muy)
    else:  # paper mode: κ = 0, so G_yκ = 1, S_Vyκ = 0, and of Fx only the peak D_x is used
        mux = mux_peak(p, gs, dfz, dpi)
        dx = mux * fze
        kxk = 0.0 * fze
        g_yk = 1.0 + 0.0 * fze
        svyk = 0.0 * fze
    if p[L.VERSION] < 10.0:
        fy0_g0 = fy0
    else:
        fy0_g0 = fy_pure(p, alpha_s, 0.0 * gs, fze, dfz, dpi)[0]
    if use_kappa:
        fx = gxa(p, kappa, alpha_s, gs, dfz) * fx0
        fy = g_yk * fy0 + svyk
        w = 1.0 + 0.0 * fy
        if p[L.VERSION] < 10.0:
            fyp = fy - svyk
        else:
            fyp = g_yk * fy0_g0
    else:
        fx, w = _ellipse(fx_cmd, dx, scale)
        fy = w * fy0
        fyp = w * fy0_g0
    mz, t, mzr = aligning(p, kappa, alpha, alpha_s, gs, gamma, fze, dfz, dpi, kya, shy, svy,
                          by, cy, kxk, fy, fx, fyp, use_kappa)
    if not use_kappa:
        mz = mz - (1.0 - w) * mzr
    if moments:
        mx = overturning(p, gamma, fze, fy, dpi)
        my = rolling(p, gamma, fze, fx, vx)
    else:
        mx = 0.0 * fy
        my = 0.0 * fy
    return (fx * scale, sm * fy * scale, sm * mx * scale, my * scale, sm * mz * scale, mux, muy,
            flags)


@register_jitable
def mf_fy(p, kappa, alpha, gamma, fz, fx_cmd, use_kappa):
    """Only the lateral force Fy (ISO-W) of :func:`mf_iso` — the cheap second evaluation of
    the kernel's ∂Fy/∂F_z."""
    sm = 1.0 - 2.0 * (p[L.MIRROR] > 0.5)
    kappa, alpha, gamma, fze, scale, flags, dpi = limited_inputs(p, kappa, sm * alpha,
                                                                 sm * gamma, fz, use_kappa)
    _, dfz, _ = basics(p, fze)
    alpha_s, gs = star_inputs(p, alpha, gamma)
    fy0, muy = fy_pure(p, alpha_s, gs, fze, dfz, dpi)[:2]
    if use_kappa:
        g_yk, svyk = gyk(p, kappa, alpha_s, gs, fze, dfz, muy)
        return sm * (g_yk * fy0 + svyk) * scale
    dx = mux_peak(p, gs, dfz, dpi) * fze
    return sm * _ellipse(fx_cmd, dx, scale)[1] * fy0 * scale


@njit(cache=True)
def mf_iso_scalar(p, kappa, alpha, gamma, fz, vx, fx_cmd, use_kappa):
    """Compiled scalar :func:`mf_iso` (ISO-W)."""
    return mf_iso(p, kappa, alpha, gamma, fz, vx, fx_cmd, use_kappa)
