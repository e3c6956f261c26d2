"""Closed-loop simulation: the driver and speed controller inside a compiled RK4 loop.

Axes: paper (x forward, y right, z down; earth X0, Y0 at the start heading, Y0 right). The loop
calls :func:`vdyn.vehicle.model.evaluate` at each RK4 stage. At the start of every step (dt) the
steering driver and the speed controller (:mod:`vdyn.manoeuvres.driver`) read the state and set
the steer and the tractive/braking forces, held over the step. Open-loop inputs (pre-sampled at
half steps) are used for any channel no controller drives; the speed controller's forces are
added to the open-loop ones. A wind gust section (wind speed/direction over an earth-fixed X0
range, with linear ramps) replaces the wind inputs while O is inside it (ISO 12021-style).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path as FsPath

import numpy as np
from numba import njit

from vdyn.analysis._model import as_vehicle
from vdyn.analysis.trim import trim
from vdyn.manoeuvres.driver import Path, PathDriver, SpeedController
from vdyn.params.vehicle import Vehicle
from vdyn.sim.borrow import borrow, keep_alive
from vdyn.sim.inputs import Inputs
from vdyn.sim.layout import (
    IN_FX,
    IN_STEER,
    IN_WIND_DIR,
    IN_WIND_SPEED,
    N_INPUTS,
    N_OUTPUTS,
    S_PHI,
    S_PSI,
    S_THETA,
    S_U,
    S_X,
    S_Y,
    StateLayout,
)
from vdyn.sim.integrate import rk4_advance, rk4_scratch
from vdyn.sim.result import SimulationResult
from vdyn.vehicle.model import evaluate
from vdyn.vehicle.packed import ModelOptions, pack


@dataclass(frozen=True, kw_only=True)
class WindGust:
    """Crosswind section: wind of ``speed`` (m/s) towards ``direction`` (rad from X0; π/2 blows
    to the right) for x_start ≤ X0 ≤ x_end, ramped in and out over ``ramp`` m."""

    speed: float
    direction: float = math.pi / 2
    x_start: float = 0.0
    x_end: float = 30.0
    ramp: float = 2.0

    def pack(self) -> np.ndarray:
        return np.array([1.0, self.speed, self.direction, self.x_start, self.x_end, self.ramp])


@njit(cache=True)
def _preview_offset(px, py, qx, qy, hint):
    """Signed offset (+ right) of point q from the polyline, searching near segment ``hint``."""
    n = px.shape[0] - 1
    lo = max(0, hint - 20)
    hi = min(n, hint + 400)
    best = 1e300
    bi = hint
    be = 0.0
    for i in range(lo, hi):
        dx = px[i + 1] - px[i]
        dy = py[i + 1] - py[i]
        l2 = dx * dx + dy * dy
        tp = ((qx - px[i]) * dx + (qy - py[i]) * dy) / l2
        tp = min(1.0, max(0.0, tp))
        cx = px[i] + tp * dx
        cy = py[i] + tp * dy
        d2 = (qx - cx) ** 2 + (qy - cy) ** 2
        if d2 < best:
            best = d2
            bi = i
            cr = dx * (qy - cy) - dy * (qx - cx)
            be = math.sqrt(d2) if cr >= 0 else -math.sqrt(d2)
    return be, bi


@njit(cache=True, error_model="numpy")
def closed_loop_rk4(s0, utab, vref, dt, nsteps, save_every, pv, tp, tab, fz0, px, py, drv, spd,
                    gust, steer0, integ0):
    """RK4 with driver/controller at each step; returns (states, outputs, applied inputs,
    n_saved, status). Status 0 ok, 1 non-finite, 2 roll or pitch beyond 1 rad."""
    ns = s0.shape[0]
    nsave = nsteps // save_every + 1
    states = np.empty((nsave, ns))
    outputs = np.empty((nsave, N_OUTPUTS))
    applied = np.empty((nsave, N_INPUTS))
    s, k1, k2, k3, k4, tmp, wk, M, fzw, dummy = rk4_scratch(s0, fz0)
    ua = np.empty(N_INPUTS)
    ub = np.empty(N_INPUTS)
    uc = np.empty(N_INPUTS)
    steer = steer0
    integ = integ0
    hint = 0
    isave = 0
    status = 0
    # non-owning views for the right-hand side (no atomic reference counting, vdyn.sim.borrow)
    s_, k1_, k2_, k3_, k4_, tmp_, wk_, M_, fzw_ = (borrow(s), borrow(k1), borrow(k2), borrow(k3),
                                                   borrow(k4), borrow(tmp), borrow(wk), borrow(M),
                                                   borrow(fzw))
    dummy_, ua_, ub_, uc_ = borrow(dummy), borrow(ua), borrow(ub), borrow(uc)
    pv_, tp_, tab_ = borrow(pv), borrow(tp), borrow(tab)
    for n in range(nsteps + 1):
        # --- controllers, from the state at the start of the step (zero-order hold)
        fx_add0 = 0.0
        fx_add1 = 0.0
        fx_add2 = 0.0
        fx_add3 = 0.0
        if spd[0] > 0.5:
            e = vref[n] - s[S_U]
            ad = spd[1] * e + spd[2] * integ
            if ad > spd[3]:
                ad = spd[3]
            elif ad < -spd[4]:
                ad = -spd[4]
            else:
                integ += e * dt
            f = spd[5] * ad
            if f >= 0.0:
                fx_add0 = f * spd[6]
                fx_add1 = f * spd[7]
                fx_add2 = f * spd[8]
                fx_add3 = f * spd[9]
            else:
                fx_add0 = f * spd[10]
                fx_add1 = f * spd[11]
                fx_add2 = f * spd[12]
                fx_add3 = f * spd[13]
        if drv[0] > 0.5:
            dp = max(s[S_U] * drv[1], drv[3])
            qx = s[S_X] + dp * math.cos(s[S_PSI])
            qy = s[S_Y] + dp * math.sin(s[S_PSI])
            e, hint = _preview_offset(px, py, qx, qy, hint)
            dcmd = -drv[2] * 2.0 * drv[7] * e / (dp * dp)
            dcmd = min(drv[6], max(-drv[6], dcmd))
            rate = (dcmd - steer) / drv[4] if drv[4] > 0.0 else (dcmd - steer) / dt
            rmax = drv[5]
            rate = min(rmax, max(-rmax, rate))
            steer += rate * dt
        wind_on = False
        wspd = 0.0
        if gust[0] > 0.5:
            x = s[S_X]
            ramp = max(gust[5], 1e-9)
            w = min(1.0, max(0.0, (x - gust[3]) / ramp), max(0.0, (gust[4] - x) / ramp))
            wind_on = True
            wspd = gust[1] * w
        for k, uu in ((0, ua), (1, ub), (2, uc)):
            row = utab[2 * n + k] if 2 * n + k < utab.shape[0] else utab[utab.shape[0] - 1]
            for c in range(N_INPUTS):
                uu[c] = row[c]
            if drv[0] > 0.5:
                uu[IN_STEER] = steer
            uu[IN_FX] += fx_add0
            uu[IN_FX + 1] += fx_add1
            uu[IN_FX + 2] += fx_add2
            uu[IN_FX + 3] += fx_add3
            if wind_on:
                uu[IN_WIND_SPEED] = wspd
                uu[IN_WIND_DIR] = gust[2]
        save = n % save_every == 0
        if save:
            evaluate(s_, ua_, pv_, tp_, tab_, fzw_, wk_, M_, k1_, dummy_, np.bool_(True))
            outputs[isave, :] = dummy_
            states[isave, :] = s_
            applied[isave, :] = ua_
            isave += 1
        else:
            evaluate(s_, ua_, pv_, tp_, tab_, fzw_, wk_, M_, k1_, dummy_, np.bool_(False))
        if n == nsteps:
            break
        if not rk4_advance(s_, k1_, ub_, uc_, dt, pv_, tp_, tab_, fzw_, wk_, M_, k2_, k3_, k4_,
                           tmp_, dummy_):
            status = 1
            break
        if abs(s_[S_PHI]) > 1.0 or abs(s_[S_THETA]) > 1.0:
            status = 2
            break
    keep_alive(s, k1, k2, k3, k4, tmp, wk, M, fzw, dummy, ua, ub, uc)
    return states, outputs, applied, isave, status


def run(vehicle: Vehicle | str | FsPath, t_end: float, *, speed: float,
        inputs: Inputs | None = None, path: Path | None = None, driver: PathDriver | None = None,
        speed_control: SpeedController | None = None, speed_reference=None,  # noqa: ANN001
        gust: WindGust | None = None, initial_state: np.ndarray | None = None,
        initial_steer: float = 0.0, hold_throttle: bool = True, dt: float = 1e-3, save_every: int = 1,
        options: ModelOptions | None = None, name: str = "") -> SimulationResult:
    """Simulate with optional path-following ``driver`` (needs ``path``), ``speed_control``
    (holding ``speed`` or following ``speed_reference``: a number, a function of time, or a
    (times, speeds) table) and ``gust``. Starts from the straight-running trim at ``speed``
    (drive force balancing drag) unless ``initial_state`` is given; without a speed controller
    that trim drive force stays applied (throttle held, ``hold_throttle``) or is released
    (coasting, ``hold_throttle=False``). The applied inputs (the
    driver's steer, total X' per wheel, the wind) are the result's input channels.
    """
    veh = as_vehicle(vehicle)
    opts = options if options is not None else ModelOptions()
    pm = pack(veh, opts)
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end = {t_end!r} s: must be > 0")
    nsteps = int(round(t_end / dt))
    t_half = np.arange(2 * nsteps + 3) * (dt / 2)
    inputs = inputs if inputs is not None else Inputs()
    utab = np.ascontiguousarray(inputs.sample(t_half, veh.steering.ratio))
    tn = np.arange(nsteps + 1) * dt
    ref = speed if speed_reference is None else speed_reference
    if callable(ref):
        vref = np.asarray(ref(tn), dtype=float) * np.ones_like(tn)
    elif isinstance(ref, tuple):
        vref = np.interp(tn, np.asarray(ref[0], float), np.asarray(ref[1], float))
    else:
        vref = np.full(tn.size, float(ref))
    layout = StateLayout(relaxation=opts.relaxation)
    if initial_state is None:
        p0 = trim(veh, speed, lateral_acceleration=0.0, options=opts,
                  drive=speed_control.drive if speed_control else "rear")
        s0 = p0.state.copy()
        integ0 = p0.drive_force / veh.derived.total_mass / speed_control.ki \
            if speed_control and speed_control.ki > 0 else 0.0
        if speed_control is None and hold_throttle:  # throttle held at the trim's drive force
            utab[:, IN_FX:IN_FX + 4] += p0.inputs[IN_FX:IN_FX + 4]
    else:
        s0 = np.asarray(initial_state, dtype=float).copy()
        integ0 = 0.0
    if s0.shape != (layout.size,):
        raise ValueError(f"initial_state has shape {s0.shape}, expected ({layout.size},)")
    if driver is not None and path is None:
        raise ValueError("a path-following driver needs a path")
    drv = driver.pack(veh.steering.ratio, veh.derived.wheelbase) if driver else np.zeros(8)
    spd = speed_control.pack(veh.derived.total_mass) if speed_control else np.zeros(14)
    gp = gust.pack() if gust else np.zeros(6)
    px = path.x if path is not None else np.array([0.0, 1.0])
    py = path.y if path is not None else np.array([0.0, 0.0])
    st, out, app, nsave, status = closed_loop_rk4(
        s0, utab, vref, dt, nsteps, save_every, pm.pv, pm.tp, pm.tab,
        veh.derived.static_loads.copy(), px, py, drv, spd, gp, float(initial_steer),
        float(integ0))
    code = {0: "ok", 1: "diverged", 2: "out_of_range"}[int(status)]
    return SimulationResult(
        time=np.arange(nsave) * dt * save_every, states=st[:nsave], inputs=app[:nsave],
        outputs=out[:nsave], layout=layout, status=code,
        message="reached t_end" if status == 0 else f"stopped early ({code})",
        vehicle=veh.name, fidelity=opts.fidelity, method="rk4-closed-loop",
        meta={"dt": dt, "speed": speed, "name": name, "options": opts})
