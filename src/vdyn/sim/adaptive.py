"""Compiled adaptive integrator: Dormand–Prince 5(4) with error control (``method="dopri5"``).

The pair, the error estimate, the step-size controller, the initial-step choice and the
4th-order dense output are those of scipy's ``solve_ivp(method="RK45")`` (Dormand & Prince
1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–II.6; Shampine 1986 for the dense
output), so the two take the same steps on the same problem — but the whole loop runs in
compiled code, with no Python call per right-hand side (scipy's solver costs ≈ 30–100 µs of
Python per step, 10–50× vdyn's right-hand side).

Inputs come from the table the fixed-step path uses (rows every ``du`` = Δt/2 from t = 0) and
are interpolated linearly in time, so an input is resolved to the table's spacing whatever the
step. Outputs at the save times come from the dense output of the step that spans them plus one
right-hand-side evaluation there (counted in ``nfev``). The run stops early, keeping what it
computed, when the state becomes non-finite, the step falls below 10 ulp of t, or roll or pitch
exceeds 1 rad (the statuses of :mod:`vdyn.sim.integrate`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vdyn.sim.borrow import borrow, keep_alive
from vdyn.sim.integrate import STATUS_OUT_OF_RANGE
from vdyn.sim.layout import N_OUTPUTS, S_PHI, S_THETA
from vdyn.vehicle.model import evaluate
from vdyn.vehicle.work import WORK_SIZE

# Butcher tableau of the Dormand–Prince pair (as scipy.integrate.RK45)
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1 / 5, 0.0, 0.0, 0.0, 0.0],
    [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
    [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
])
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
# error estimate y5 − y4 as a combination of the 7 stages (the 7th is f(y_new), FSAL)
_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# dense output: y(t_old + xh) = y_old + h Σ_k K_k Σ_j P[k, j] x^(j+1)
_P = np.array([
    [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408,
     701980252875 / 199316789632],
    [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 5.0  # −1/(order of the error estimator + 1)

STATUS_STEP_TOO_SMALL = 3
STATUS_TOO_MANY_EVALUATIONS = 4


@njit(cache=True, error_model="numpy", inline="always")
def inputs_at(utab, du, t, u):
    """Inputs at time t into ``u``: linear interpolation between table rows ``du`` apart."""
    x = t / du
    last = utab.shape[0] - 1
    k = int(math.floor(x))
    if k >= last:
        for c in range(u.shape[0]):
            u[c] = utab[last, c]
        return
    if k < 0:
        k = 0
    w = x - k
    for c in range(u.shape[0]):
        u[c] = utab[k, c] + w * (utab[k + 1, c] - utab[k, c])


@njit(cache=True, error_model="numpy", inline="always")
def _rms(v, scale):
    acc = 0.0
    for k in range(v.shape[0]):
        q = v[k] / scale[k]
        acc += q * q
    return math.sqrt(acc / v.shape[0])


@njit(cache=True, error_model="numpy")
def dopri5_loop(s0, utab, du, t_save, rtol, atol, max_step, max_rhs, pv, tp, tab, fz0):
    """Integrate from t = 0 through the increasing times ``t_save`` (t_save[0] = 0).

    Returns (states, outputs, n_saved, status, nfev, n_accepted, n_rejected, t_reached).
    """
    ns = s0.shape[0]
    nsave = t_save.shape[0]
    t_end = t_save[nsave - 1]
    states = np.empty((nsave, ns))
    outputs = np.empty((nsave, N_OUTPUTS))
    y = s0.copy()
    ynew = np.empty(ns)
    ytmp = np.empty(ns)
    scale = np.empty(ns)
    dsave = np.empty(ns)  # slope at a saved point (discarded; the outputs are wanted)
    K = np.zeros((7, ns))
    u = np.empty(utab.shape[1])
    wk = np.zeros(WORK_SIZE)
    M = np.zeros((6, 6))
    fzw = fz0.copy()
    out = np.empty(N_OUTPUTS)
    y_, ynew_, ytmp_, K_, u_, dsave_ = (borrow(y), borrow(ynew), borrow(ytmp), borrow(K), borrow(u),
                                        borrow(dsave))
    wk_, M_, fzw_, out_ = borrow(wk), borrow(M), borrow(fzw), borrow(out)
    pv_, tp_, tab_ = borrow(pv), borrow(tp), borrow(tab)
    k0 = K_[0]
    k6 = K_[6]
    # t = 0: the first slope and the first saved point
    inputs_at(utab, du, 0.0, u_)
    evaluate(y_, u_, pv_, tp_, tab_, fzw_, wk_, M_, k0, out_, np.bool_(True))
    nfev = 1
    for c in range(ns):
        states[0, c] = y_[c]
    for c in range(N_OUTPUTS):
        outputs[0, c] = out_[c]
    isave = 1
    # initial step (Hairer, Nørsett & Wanner II.4, as scipy's select_initial_step, order 4)
    for c in range(ns):
        scale[c] = atol + abs(y_[c]) * rtol
    d0 = _rms(y_, scale)
    d1 = _rms(k0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_end)
    for c in range(ns):
        ytmp_[c] = y_[c] + h0 * k0[c]
    inputs_at(utab, du, h0, u_)
    evaluate(ytmp_, u_, pv_, tp_, tab_, fzw_, wk_, M_, k6, out_, np.bool_(False))
    nfev += 1
    for c in range(ns):
        ytmp_[c] = k6[c] - k0[c]
    d2 = _rms(ytmp_, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    h_abs = min(100.0 * h0, h1, t_end, max_step)
    t = 0.0
    status = 0
    n_acc = 0
    n_rej = 0
    while t < t_end and isave < nsave:
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        h_abs = min(max(h_abs, min_step), max_step)
        rejected = False
        while True:
            if h_abs < min_step:
                status = STATUS_STEP_TOO_SMALL
                break
            t_new = min(t + h_abs, t_end)
            h = t_new - t
            for s in range(1, 6):
                for c in range(ns):
                    dy = 0.0
                    for m in range(s):
                        dy += _A[s, m] * K_[m, c]
                    ytmp_[c] = y_[c] + h * dy
                inputs_at(utab, du, t + _C[s] * h, u_)
                evaluate(ytmp_, u_, pv_, tp_, tab_, fzw_, wk_, M_, K_[s], out_, np.bool_(False))
            for c in range(ns):
                dy = 0.0
                for m in range(6):
                    dy += _B[m] * K_[m, c]
                ynew_[c] = y_[c] + h * dy
            inputs_at(utab, du, t_new, u_)
            evaluate(ynew_, u_, pv_, tp_, tab_, fzw_, wk_, M_, k6, out_, np.bool_(False))
            nfev += 6
            acc = 0.0
            finite = True
            for c in range(ns):
                err = 0.0
                for m in range(7):
                    err += _E[m] * K_[m, c]
                sc = atol + max(abs(y_[c]), abs(ynew_[c])) * rtol
                q = err * h / sc
                acc += q * q
                if not math.isfinite(ynew_[c]):
                    finite = False
            err_norm = math.sqrt(acc / ns)
            if finite and err_norm < 1.0:
                factor = MAX_FACTOR if err_norm == 0.0 else \
                    min(MAX_FACTOR, SAFETY * err_norm ** ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            # rejected (or non-finite trial: shrink as hard as allowed)
            h_abs *= MIN_FACTOR if not finite else max(MIN_FACTOR,
                                                       SAFETY * err_norm ** ERROR_EXPONENT)
            rejected = True
            n_rej += 1
            if nfev > max_rhs:
                status = STATUS_TOO_MANY_EVALUATIONS
                break
        if status != 0:
            break
        n_acc += 1
        # saved points inside (t, t_new]: dense output, then the outputs there
        while isave < nsave and t_save[isave] <= t_new:
            x = (t_save[isave] - t) / h
            for c in range(ns):
                q = 0.0
                xp = 1.0
                for j in range(4):
                    xp *= x
                    coef = 0.0
                    for m in range(7):
                        coef += K_[m, c] * _P[m, j]
                    q += coef * xp
                ytmp_[c] = y_[c] + h * q
                states[isave, c] = ytmp_[c]
            inputs_at(utab, du, t_save[isave], u_)
            evaluate(ytmp_, u_, pv_, tp_, tab_, fzw_, wk_, M_, dsave_, out_, np.bool_(True))
            nfev += 1
            for c in range(N_OUTPUTS):
                outputs[isave, c] = out_[c]
            isave += 1
        t = t_new
        for c in range(ns):
            y_[c] = ynew_[c]
            k0[c] = k6[c]  # first same as last
        if abs(y_[S_PHI]) > 1.0 or abs(y_[S_THETA]) > 1.0:
            status = STATUS_OUT_OF_RANGE
            break
        if nfev > max_rhs:
            status = STATUS_TOO_MANY_EVALUATIONS
            break
    keep_alive(y, ynew, ytmp, K, u, dsave, wk, M, fzw, out)
    return states, outputs, isave, status, nfev, n_acc, n_rej, t
