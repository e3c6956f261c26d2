"""Spec §11 C12: the compiled equations of motion equal an independent symbolic derivation.

tests/support/symbolic_sg.py builds T, F, V with sympy exactly as spec §4.1–4.2 state them,
applies Lagrange's equations and truncates by the spec's ordering. The implementation's mass
matrix and right-hand side (:func:`vdyn.vehicle.eom.yaw_frame_system`, with the per-wheel strut
forces of the compiled kinematics) are compared at random states, 1e-10 relative:
* ``"lagrangian"`` equals the corrected derivation exactly;
* ``"corrected"`` equals it minus the closed-form residual terms (spec_eqs.lagrangian_residuals:
  the spec's §4.5 form drops them);
* ``"paper"`` equals the paper-mode derivation exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

from support.spec_eqs import lagrangian_residuals
from support.symbolic_sg import derive
from support.vehicle_params import params_from_vehicle
from vdyn.vehicle.eom import yaw_frame_system
from vdyn.vehicle.kinematics import corner
from vdyn.vehicle.packed import ModelOptions, pack


def _strut(pm, car, s: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    for i in range(4):
        _, _, _, _, _, c, cdot, _, _ = corner(pm.pv, i, 0.0, 1.0, 0.0, *s[3:12], 0.0, 0.0)
        j = i // 2
        k = (car.front_spring, car.rear_spring)[j].rate
        h = (car.front_damper, car.rear_damper)[j].coefficient
        out[i] = k * c + h * cdot
    return out


@pytest.mark.parametrize("fidelity", ["lagrangian", "corrected", "paper"])
def test_c12_matches_symbolic_lagrangian(car, fidelity) -> None:
    """C12 at 20 random states (ζ, θ, φ and rates ~0.02, O(1) u, v, r, random generalised
    forces), both built-ins, C_xzs = 0 and 50 kg m²."""
    from conftest import replace

    rng = np.random.default_rng(12)
    for cxz in (0.0, 50.0):
        v = replace(car, body={"roll_yaw_product": cxz})
        pm = pack(v, ModelOptions(fidelity=fidelity))
        params = params_from_vehicle(v)
        sym = derive("paper" if fidelity == "paper" else "corrected")
        for _ in range(10):
            s = np.zeros(12)
            s[:3] = rng.uniform(-5, 5, 3)
            s[3:6] = rng.uniform([5.0, -2.0, -0.6], [35.0, 2.0, 0.6])
            s[6:12] = rng.uniform(-0.02, 0.02, 6)
            gen = rng.uniform(-3000, 3000, 6)
            M, f = yaw_frame_system(s, gen, _strut(pm, v, s), pm.pv)
            Ms = sym.mass_matrix(params, s)
            fs = sym.forcing(params, s, gen)
            if fidelity == "corrected":
                dM, df = lagrangian_residuals(params, s, "corrected")
                Ms = Ms - np.array(dM, dtype=float)
                fs = fs - np.array(df, dtype=float)
            scale_m = np.max(np.abs(Ms))
            np.testing.assert_allclose(M, Ms, rtol=0, atol=1e-10 * scale_m)
            scale_f = np.max(np.abs(fs)) + 1.0
            np.testing.assert_allclose(f, fs, rtol=0, atol=1e-10 * scale_f)
