"""Real-time factor of one 10 s manoeuvre at 1 ms (compiled RK4), per fidelity and tyre model.

Run: ``python benchmarks/realtime.py`` (or ``make bench``). Prints one line per case with
``real-time factor: <simulated seconds per wall second>``, plus the cost of one right-hand-side
evaluation. The compile time is excluded (a warm-up run first); the median of 5 runs is shown.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import vdyn
from vdyn.params.vehicle import TyreChoice
from vdyn.sim.integrate import rk4_loop
from vdyn.sim.simulate import equilibrium_state, model_for

T_END = 10.0
DT = 1e-3


def _inputs():
    return vdyn.Inputs(steer=lambda t: 0.03 * np.sin(2 * np.pi * 0.5 * t) * (t > 1.0))


def _with_tyre(car, model: str, **params):
    import dataclasses

    t = TyreChoice(model=model, parameters=params)
    return dataclasses.replace(car, front_tyre=t, rear_tyre=t)


def _linear(car):
    return _with_tyre(car, "linear", cornering_stiffness=36700.0, camber_stiffness=2500.0)


def _spec7(car):
    """The spec §7 simplified Magic Formula tyre (Pacejka 2006 Table A3.1, 205/60R15)."""
    return _with_tyre(car, "simplified_mf", nominal_load=4000.0, unloaded_radius=0.313)


def bench(car, fidelity: str, relaxation: bool = False, runs: int = 5) -> tuple[float, float]:
    opts = vdyn.ModelOptions(fidelity=fidelity, relaxation=relaxation)
    pm = model_for(car, options=opts)
    n = int(round(T_END / DT))
    utab = _inputs().sample(np.arange(2 * n + 1) * DT / 2, car.steering.ratio)
    s0, fz0 = equilibrium_state(car, pm, 80 / 3.6, utab[0])
    rk4_loop(s0, utab, DT, 10, 1, pm.pv, pm.tp, pm.tab, fz0)  # compile / load cache
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        rk4_loop(s0, utab, DT, n, 1, pm.pv, pm.tp, pm.tab, fz0)
        times.append(time.perf_counter() - t0)
    wall = statistics.median(times)
    return T_END / wall, wall / (4 * n) * 1e9


def bench_adaptive(car, fidelity: str, runs: int = 5) -> tuple[float, int]:
    """Whole ``vdyn.simulate`` call (input sampling and equilibrium included), dopri5."""
    kw = {"speed": 80 / 3.6, "fidelity": fidelity, "method": "dopri5", "rtol": 1e-6,
          "atol": 1e-8, "save_every": 10}
    res = vdyn.simulate(car, _inputs(), T_END, **kw)  # compile / load cache
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        res = vdyn.simulate(car, _inputs(), T_END, **kw)
        times.append(time.perf_counter() - t0)
    return T_END / statistics.median(times), res.rhs_evaluations


def main() -> None:
    car = vdyn.load_vehicle("default")
    print(f"vdyn {vdyn.__version__}: 10 s sine steer at 80 km/h, RK4 at 1 ms, one core "
          f"(wall time; median of 5)")
    spec = _spec7(car)
    cases = [("spec §7 simplified_mf", spec, f, False) for f in ("corrected", "paper",
                                                                 "lagrangian")]
    cases += [("spec §7 simplified_mf + relax", spec, "corrected", True),
              ("linear", _linear(car), "corrected", False)]
    cases += [("MF 6.1 file (default car)", car, f, False) for f in ("corrected", "paper")]
    for tyre, v, fidelity, relax in cases:
        rtf, ns = bench(v, fidelity, relax)
        print(f"fidelity {fidelity:10s} tyre {tyre:30s} real-time factor: {rtf:8.1f}   "
              f"({ns:6.0f} ns per right-hand side)")
    print("compiled adaptive Dormand-Prince 5(4), rtol 1e-6, atol 1e-8, outputs every 10 ms:")
    for tyre, v in (("spec §7 simplified_mf", spec), ("MF 6.1 file (default car)", car)):
        for fidelity in ("corrected", "paper"):
            rtf, nrhs = bench_adaptive(v, fidelity)
            print(f"fidelity {fidelity:10s} tyre {tyre:30s} real-time factor: {rtf:8.1f}   "
                  f"({nrhs} right-hand sides, method dopri5)")


if __name__ == "__main__":
    main()
