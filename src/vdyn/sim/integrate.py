"""Integrators: a compiled fixed-step RK4 loop and scipy's ``solve_ivp`` (spec §9.2).

The RK4 loop runs entirely in compiled code (no Python per step). Inputs are pre-sampled at
half steps (``utab[2k]`` at t_k, ``utab[2k+1]`` at t_k + Δt/2), so the stage inputs are exact.
Outputs at saved steps come from the first-stage evaluation, at no extra cost. The loop stops
early, keeping everything computed so far, if the state becomes non-finite or leaves the range
where the small-angle model could possibly recover (|φ| or |θ| > 1 rad).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vdyn.sim.borrow import borrow, keep_alive
from vdyn.sim.layout import N_OUTPUTS, S_PHI, S_THETA
from vdyn.vehicle.model import evaluate, evaluate_inline
from vdyn.vehicle.work import WORK_SIZE

STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_OUT_OF_RANGE = 2


@njit(cache=True, error_model="numpy", inline="always")
def rk4_advance(s, k1, uh, u1, dt, pv, tp, tab, fzw, wk, M, k2, k3, k4, tmp, out):
    """Finish one classical RK4 step from the first-stage slope ``k1``: stages 2–4 with the
    mid-step inputs ``uh`` and end-of-step inputs ``u1``, then update ``s`` in place. Returns
    False if the new state is not finite. Shared by every compiled fixed-step loop."""
    ns = s.shape[0]
    for k in range(ns):
        tmp[k] = s[k] + 0.5 * dt * k1[k]
    evaluate(tmp, uh, pv, tp, tab, fzw, wk, M, k2, out, np.bool_(False))
    for k in range(ns):
        tmp[k] = s[k] + 0.5 * dt * k2[k]
    evaluate(tmp, uh, pv, tp, tab, fzw, wk, M, k3, out, np.bool_(False))
    for k in range(ns):
        tmp[k] = s[k] + dt * k3[k]
    evaluate(tmp, u1, pv, tp, tab, fzw, wk, M, k4, out, np.bool_(False))
    return rk4_combine(s, k1, k2, k3, k4, dt)


@njit(cache=True, error_model="numpy", inline="always")
def rk4_combine(s, k1, k2, k3, k4, dt):
    """s += Δt/6 (k1 + 2k2 + 2k3 + k4) in place; False if the new state is not finite."""
    ok = True
    for k in range(s.shape[0]):
        s[k] += dt / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k])
        if not math.isfinite(s[k]):
            ok = False
    return ok


@njit(cache=True, error_model="numpy", inline="always")
def rk4_scratch(s0, fz0):
    """Fresh working arrays of one compiled RK4 run: (state, k1, k2, k3, k4, stage state, work
    buffer, 6×6 matrix, warm-start loads, outputs), shared by every fixed-step loop."""
    ns = s0.shape[0]
    return (s0.copy(), np.empty(ns), np.empty(ns), np.empty(ns), np.empty(ns), np.empty(ns),
            np.zeros(WORK_SIZE), np.zeros((6, 6)), fz0.copy(), np.empty(N_OUTPUTS))


@njit(cache=True, error_model="numpy")
def rk4_loop(s0, utab, dt, nsteps, save_every, pv, tp, tab, fz0):
    """Integrate ``nsteps`` RK4 steps; returns (states, outputs, n_saved, status, n_done).

    The four stages run through one loop with a single, inlined right-hand-side call
    (:func:`~vdyn.vehicle.model.evaluate_inline`): one copy of the model in the compiled loop,
    no call overhead. Same arithmetic as :func:`rk4_advance` (bit-identical results).
    """
    ns = s0.shape[0]
    nsave = nsteps // save_every + 1
    nin = utab.shape[1]
    states = np.empty((nsave, ns))
    outputs = np.empty((nsave, N_OUTPUTS))
    s, _, _, _, _, tmp, wk, M, fzw, out = rk4_scratch(s0, fz0)
    slopes = np.empty((4, ns))  # k1 … k4
    stage_in = np.empty((3, nin))  # inputs at t_n, t_n + dt/2, t_n + dt (copied: no views)
    # non-owning views: no atomic reference counting in the loop (see vdyn.sim.borrow)
    s_, tmp_, k_, u_ = borrow(s), borrow(tmp), borrow(slopes), borrow(stage_in)
    wk_, M_, fzw_, out_ = borrow(wk), borrow(M), borrow(fzw), borrow(out)
    pv_, tp_, tab_ = borrow(pv), borrow(tp), borrow(tab)
    isave = 0
    status = 0
    done = 0
    for n in range(nsteps + 1):
        save = n % save_every == 0
        last = n == nsteps
        for c in range(nin):
            u_[0, c] = utab[2 * n, c]
            if not last:
                u_[1, c] = utab[2 * n + 1, c]
                u_[2, c] = utab[2 * n + 2, c]
        for stage in range(4):
            if stage == 0:
                for k in range(ns):
                    tmp_[k] = s_[k]
            else:
                h = dt if stage == 3 else 0.5 * dt
                for k in range(ns):
                    tmp_[k] = s_[k] + h * k_[stage - 1, k]
            row = 0 if stage == 0 else (2 if stage == 3 else 1)
            # outputs at saved steps come from the first stage, at no extra cost
            evaluate_inline(tmp_, u_[row], pv_, tp_, tab_, fzw_, wk_, M_, k_[stage], out_,
                            save and stage == 0)
            if stage == 0:
                if save:
                    for c in range(N_OUTPUTS):
                        outputs[isave, c] = out_[c]
                    for c in range(ns):
                        states[isave, c] = s_[c]
                    isave += 1
                if last:
                    break
        if last:
            break
        ok = rk4_combine(s_, k_[0], k_[1], k_[2], k_[3], dt)
        done = n + 1
        if not ok:
            status = 1
            break
        if abs(s_[S_PHI]) > 1.0 or abs(s_[S_THETA]) > 1.0:
            status = 2
            break
    keep_alive(s, tmp, slopes, stage_in, wk, M, fzw, out)
    return states, outputs, isave, status, done


def solve_ivp_run(s0, t_eval, inputs_fn, pv, tp, tab, fz0, method: str, rtol: float,
                  atol: float, max_step: float):
    """Integrate with :func:`scipy.integrate.solve_ivp`; returns (sol, outputs)."""
    from scipy.integrate import solve_ivp

    wk = np.zeros(WORK_SIZE)
    M = np.zeros((6, 6))
    fzw = fz0.copy()
    out = np.empty(N_OUTPUTS)
    ds = np.empty(s0.shape[0])

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        evaluate(np.ascontiguousarray(y), inputs_fn(t), pv, tp, tab, fzw, wk, M, ds, out, False)
        return ds.copy()

    sol = solve_ivp(fun, (t_eval[0], t_eval[-1]), s0, method=method, t_eval=t_eval, rtol=rtol,
                    atol=atol, max_step=max_step)
    outputs = np.empty((sol.t.size, N_OUTPUTS))
    for k in range(sol.t.size):
        evaluate(np.ascontiguousarray(sol.y[:, k]), inputs_fn(sol.t[k]), pv, tp, tab, fzw, wk,
                 M, ds, outputs[k], True)
    return sol, outputs
