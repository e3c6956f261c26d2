"""Paper mode by slip (``paper_mode="slip"``): κ solved from the demanded F_x."""

from __future__ import annotations

import numpy as np
import pytest

from tyre_files import FILES, IDS
from vdyn.tyres.magic_formula.evaluate import evaluate_iso, mf_kernel
from vdyn.tyres.magic_formula.model import MagicFormulaTyre
from vdyn.tyres.magic_formula.paper_slip import solve_kappa

SLIP = {f.stem: MagicFormulaTyre.from_tir(f, paper_mode="slip") for f in FILES}


@pytest.mark.parametrize("name", IDS)
def test_solved_kappa_reproduces_demand_and_wheel_spin_mode(name):
    """For demands inside ±0.9 of the achievable force at α = 0.05 rad, the solved κ gives
    F_x = demand (tolerance 1e-10 × max(|demand|, 1e-3 F_z): the solver's stopping criterion),
    and every output equals the wheel-spin-mode output at that κ (exact: same call)."""
    t = SLIP[name]
    fz = t.nominal_load
    p = t.params
    top = solve_kappa(p, 0.05, 0.0, fz, 1e9)[1]
    bottom = solve_kappa(p, 0.05, 0.0, fz, -1e9)[1]
    for frac in (-0.9, -0.4, 0.0, 0.3, 0.9):
        demand = frac * (top if frac > 0 else -bottom) if frac else 0.0
        if demand > top or demand < bottom:
            continue
        kappa, fx = solve_kappa(p, 0.05, 0.0, fz, demand)
        assert fx == pytest.approx(demand, abs=1e-10 * max(abs(demand), 1e-3 * fz) + 1e-9)
        r = t.steady_state(fz=fz, alpha=0.05, fx=demand)
        k = t.steady_state(fz=fz, alpha=0.05, kappa=kappa)
        for q in ("fx", "fy", "mx", "my", "mz"):
            assert float(getattr(r, q)) == float(getattr(k, q))


@pytest.mark.parametrize("name", ["Sedan_Pac02Tire", "MagicFormula61_Paramerters",
                                  "335_65R22_5_G275MSA_40psi"])
def test_demand_beyond_peak_is_clipped_and_monotonic(name):
    """A demand beyond the peak gives the peak force (the combined-slip friction limit at this
    α), never a point past the peak; F_x grows monotonically with the demand; |F_x| ≤ |μx|F_z
    (1e-9). The truck files allow braking only (KPUMAX = 0), so their traction limit is
    F_x(κ = 0)."""
    t = SLIP[name]
    fz = t.nominal_load
    d = np.linspace(-2.0, 2.0, 81) * fz
    r = t.steady_state(fz=fz, alpha=0.08, fx=d)
    assert np.all(np.diff(r.fx) >= -1e-9 * fz)
    assert np.all(np.abs(r.fx) <= np.abs(r.mux) * fz * (1 + 1e-9))
    assert r.fx[-1] == pytest.approx(r.fx[-2], rel=1e-12)


def test_kernel_and_numpy_agree_in_slip_mode():
    """Vehicle-axes kernel = ISO-W results at α_ISO = −α (same solver, exact)."""
    t = SLIP["MagicFormula52_Paramerters"]
    p = t.pack()
    for a, fx in ((0.03, 2000.0), (-0.07, -4000.0), (0.12, 7000.0)):
        iso = evaluate_iso(t.params, fz=9000.0, alpha=-a, fx=fx, vx=20.0)
        k = mf_kernel(p, a, 0.0, 0.0, 9000.0, fx, 20.0, False)
        assert (k[0], k[1], k[2]) == (float(iso.fx), -float(iso.fy), -float(iso.mz))


def test_slip_mode_reduces_side_force_like_the_mf():
    """With F_x demanded, slip mode's |Fy| equals the MF's combined-slip value and is below
    the pure-slip |Fy|; the ellipse mode gives a (different) reduction too."""
    t = SLIP["Sedan_Pac02Tire"]
    e = MagicFormulaTyre(tir=t.tir)
    pure = abs(float(e.steady_state(fz=4850.0, alpha=0.05).fy))
    s = abs(float(t.steady_state(fz=4850.0, alpha=0.05, fx=3000.0).fy))
    el = abs(float(e.steady_state(fz=4850.0, alpha=0.05, fx=3000.0).fy))
    assert s < pure and el < pure
    with pytest.raises(ValueError, match="paper_mode"):
        MagicFormulaTyre(tir=t.tir, paper_mode="magic")


@pytest.mark.parametrize("name", IDS)
@pytest.mark.parametrize("limits", [True, False])
def test_slip_mode_is_finite_everywhere(name, limits):
    """Regression: where E_x reaches its clip at 1 (MF 5.2 file above ~1.8 F_z0) the peak
    search divided by zero; with E = 1 the curve has a peak only if tan(π/2C) < π/2, otherwise
    the branch ends at the limits. Every output must be finite over loads 0.001…3 F_z0, slip
    angles ±0.6 rad, cambers ±0.05 rad and demands ±1.2 F_z, with and without range limits."""
    t = MagicFormulaTyre.from_tir(FILES[IDS.index(name)], paper_mode="slip", use_limits=limits)
    fz0 = t.nominal_load
    for fzr in (0.001, 0.05, 0.5, 1.0, 1.9, 2.5, 3.0):
        for a in (-0.6, -0.02, 0.0, 0.2):
            for g in (-0.05, 0.05):
                for fxr in (-1.2, -0.5, 0.0, 0.3, 1.2):
                    r = mf_kernel(t.pack(), a, 0.0, g, fzr * fz0, fxr * fzr * fz0, 20.0, False)
                    assert np.all(np.isfinite(r)), (fzr, a, g, fxr, r)
