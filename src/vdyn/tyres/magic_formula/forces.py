"""Magic Formula forces, steady state, ISO-W axes: pure slip Fx0, Fy0 and combined Fx, Fy.

Axes: ISO-W (x forward along the wheel heading, y left, z up). Inputs: κ slip ratio
(−1 locked, positive driving), α slip angle (positive when the contact patch slides to +y, i.e.
to the *left*; ISO-W cornering stiffness Kya is negative), γ inclination (rotation about x),
F_z load (N, ≥ 0), p the parameter vector of :mod:`layout`. ``alpha_s`` and ``gs`` are the
slip angle and inclination as the MF uses them: α and γ themselves (TNO MF-Tyre), or
α* = tan α and γ* = sin γ with the ``ALPHA_STAR`` option (Pacejka 2012, 4.E3–4.E4).

Equation numbers refer to Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. (2012), §4.3.2
("4.E…"); MF 5.x deviations follow the MF-Tyre 5.2 equation manual as implemented by MFeval 4.0.
One source serves both execution paths: the functions are ``register_jitable``, so Python calls
with numpy arrays run them vectorised, and the compiled kernel inlines them for scalars.
Data-dependent branches are written with ufuncs (``np.minimum``, comparisons times floats).
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

from vdyn.tyres.magic_formula import layout as L

EPS = 1e-6
"""ε of (4.E6a) guarding divisions by D and K at zero load."""


@register_jitable
def sgn1(x):
    """sign(x) with sign(0) = +1 (MFeval's convention for divisors)."""
    return 2.0 * (x >= 0.0) - 1.0


@register_jitable
def cos_atan(x):
    """cos(atan x) = 1/√(1 + x²) (exact identity; one square root instead of two calls)."""
    return 1.0 / np.sqrt(1.0 + x * x)


@register_jitable
def magic(b, c, d, e, x):
    """The Magic Formula D sin(C atan(Bx − E(Bx − atan Bx)))."""
    bx = b * x
    return d * np.sin(c * np.arctan(bx - e * (bx - np.arctan(bx))))


@register_jitable
def weight(b, c, e, x, shift):
    """Combined-slip weighting G = cos(C atan(B x − E(B x − atan B x))) / (same at x = shift)."""
    bx = b * x
    bs = b * shift
    g0 = np.cos(c * np.arctan(bs - e * (bs - np.arctan(bs))))
    return np.cos(c * np.arctan(bx - e * (bx - np.arctan(bx)))) / g0


@register_jitable
def basics(p, fz):
    """(F_z0', dfz, dpi): scaled nominal load (4.E1), load (4.E2a) and pressure (4.E2b) increments."""
    fz0p = p[L.FNOMIN] * p[L.LFZO]
    dfz = (fz - fz0p) / fz0p
    if p[L.NOMPRES] > 0.0:
        dpi = (p[L.PRESSURE] - p[L.NOMPRES]) / p[L.NOMPRES]
    else:
        dpi = 0.0
    return fz0p, dfz, dpi


@register_jitable
def mux_peak(p, gs, dfz, dpi):
    """Peak longitudinal friction coefficient μ_x (4.E13), all the paper mode needs of Fx."""
    gx = gs * p[L.LGAX]
    return ((p[L.PDX1] + p[L.PDX2] * dfz) * (1.0 + p[L.PPX3] * dpi + p[L.PPX4] * dpi * dpi)
            * (1.0 - p[L.PDX3] * gx * gx) * p[L.LMUX])


@register_jitable
def fx_coefficients(p, gs, fz, dfz, dpi):
    """Pure longitudinal-slip coefficients (4.E10–4.E17): (C_x, μ_x, D_x, K_xκ, B_x, S_Hx)."""
    cx = p[L.PCX1] * p[L.LCX]
    mux = mux_peak(p, gs, dfz, dpi)
    dx = mux * fz
    kxk = (fz * (p[L.PKX1] + p[L.PKX2] * dfz) * np.exp(p[L.PKX3] * dfz)
           * (1.0 + p[L.PPX1] * dpi + p[L.PPX2] * dpi * dpi) * p[L.LKX])
    bx = kxk / (cx * dx + EPS * sgn1(dx))
    shx = (p[L.PHX1] + p[L.PHX2] * dfz) * p[L.LHX]
    return cx, mux, dx, kxk, bx, shx


@register_jitable
def fx_pure(p, kappa, gs, fz, dfz, dpi):
    """Pure longitudinal slip (4.E9–4.E18). Returns (Fx0, mux, Dx, Kxk)."""
    cx, mux, dx, kxk, bx, shx = fx_coefficients(p, gs, fz, dfz, dpi)
    svx = fz * (p[L.PVX1] + p[L.PVX2] * dfz) * p[L.LVX] * p[L.LMUX]
    kx = kappa + shx
    ex = np.minimum((p[L.PEX1] + p[L.PEX2] * dfz + p[L.PEX3] * dfz * dfz)
                    * (1.0 - p[L.PEX4] * np.sign(kx)) * p[L.LEX], 1.0)
    return magic(bx, cx, dx, ex, kx) + svx, mux, dx, kxk


@register_jitable
def cornering_stiffness(p, gs, fz, dpi):
    """K_yα (4.E25): PKY1 F_z0' (1+PPY1 dpi)(1−PKY3|γ*|) sin(PKY4 atan((F_z/F_z0')/
    ((PKY2+PKY5 γ*²)(1+PPY2 dpi)))) λ_Ky. MF 5.x files have PKY4 = 2, PKY5 = PPY* = 0."""
    fz0p = p[L.FNOMIN] * p[L.LFZO]
    gy = gs * p[L.LGAY]
    return (p[L.PKY1] * fz0p * (1.0 + p[L.PPY1] * dpi) * (1.0 - p[L.PKY3] * np.abs(gy))
            * np.sin(p[L.PKY4] * np.arctan((fz / fz0p) / ((p[L.PKY2] + p[L.PKY5] * gy * gy)
                                                       * (1.0 + p[L.PPY2] * dpi))))
            * p[L.LKY])


@register_jitable
def fy_pure(p, alpha_s, gs, fz, dfz, dpi):
    """Pure side slip (4.E19–4.E30). Returns (Fy0, muy, Kya, SHy, SVy, By, Cy)."""
    gy = gs * p[L.LGAY]
    kya = cornering_stiffness(p, gs, fz, dpi)
    svyg = fz * (p[L.PVY3] + p[L.PVY4] * dfz) * gy * p[L.LKYC] * p[L.LMUY]
    if p[L.VERSION] < 10.0:
        # MF 5.x: camber shifts the curve horizontally through PHY3 (MF-Tyre 5.2 manual).
        shy = (p[L.PHY1] + p[L.PHY2] * dfz) * p[L.LHY] + p[L.PHY3] * gy * p[L.LKYC]
    else:
        kyg0 = fz * (p[L.PKY6] + p[L.PKY7] * dfz) * (1.0 + p[L.PPY5] * dpi) * p[L.LKYC]
        shy = ((p[L.PHY1] + p[L.PHY2] * dfz) * p[L.LHY]
               + (kyg0 * gy - svyg) / (kya + EPS * sgn1(kya)))
    svy = fz * (p[L.PVY1] + p[L.PVY2] * dfz) * p[L.LVY] * p[L.LMUY] + svyg
    ay = alpha_s + shy
    cy = p[L.PCY1] * p[L.LCY]
    muy = ((p[L.PDY1] + p[L.PDY2] * dfz) * (1.0 + p[L.PPY3] * dpi + p[L.PPY4] * dpi * dpi)
           * (1.0 - p[L.PDY3] * gy * gy) * p[L.LMUY])
    dy = muy * fz
    ey = np.minimum((p[L.PEY1] + p[L.PEY2] * dfz)
                    * (1.0 + p[L.PEY5] * gy * gy - (p[L.PEY3] + p[L.PEY4] * gy) * sgn1(ay))
                    * p[L.LEY], 1.0)
    by = kya / (cy * dy + EPS * sgn1(dy))
    return magic(by, cy, dy, ey, ay) + svy, muy, kya, shy, svy, by, cy


@register_jitable
def gxa(p, kappa, alpha_s, gs, dfz):
    """Combined-slip weight of Fx, G_xα (4.E50–4.E57)."""
    bxa = ((p[L.RBX1] + p[L.RBX3] * gs * gs) * cos_atan(p[L.RBX2] * kappa)
           * p[L.LXAL])
    exa = np.minimum(p[L.REX1] + p[L.REX2] * dfz, 1.0)
    return weight(bxa, p[L.RCX1], exa, alpha_s + p[L.RHX1], p[L.RHX1])


@register_jitable
def gyk(p, kappa, alpha_s, gs, fz, dfz, muy):
    """Combined-slip weight of Fy, G_yκ, and the κ-induced side force S_Vyκ (4.E58–4.E67)."""
    gy = gs * p[L.LGAY]
    dvyk = (muy * fz * (p[L.RVY1] + p[L.RVY2] * dfz + p[L.RVY3] * gy)
            * cos_atan(p[L.RVY4] * alpha_s))
    svyk = dvyk * np.sin(p[L.RVY5] * np.arctan(p[L.RVY6] * kappa)) * p[L.LVYKA]
    shyk = p[L.RHY1] + p[L.RHY2] * dfz
    eyk = np.minimum(p[L.REY1] + p[L.REY2] * dfz, 1.0)
    byk = ((p[L.RBY1] + p[L.RBY4] * gy * gy) * cos_atan(p[L.RBY2] * (alpha_s - p[L.RBY3]))
           * p[L.LYKA])
    return weight(byk, p[L.RCY1], eyk, kappa + shyk, shyk), svyk
