"""``vdyn warmup`` compiles ahead of time what a simulation would compile on first use.

The warm-up only saves time if it compiles exactly the signatures that real runs use (numba
compiles a new specialisation for any other argument type, e.g. a read-only or non-contiguous
array, and the warm-up would then have been wasted). These tests check that equality against
the signatures a whole ``vdyn.simulate`` run leaves in the dispatchers, and that the command runs.
"""

from __future__ import annotations

import numba
import pytest

import vdyn
from vdyn.cli import main
from vdyn.sim import warmup
from vdyn.sim.integrate import rk4_loop
from vdyn.vehicle.model import evaluate

pytestmark = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="needs the JIT")


@pytest.mark.parametrize("name, dispatcher", [("evaluate", evaluate), ("rk4_loop", rk4_loop)])
def test_warmup_signatures_are_those_of_a_simulation(name, dispatcher) -> None:  # noqa: ANN001
    # a whole run (equilibrium search → evaluate, fixed-step loop → rk4_loop) on another
    # vehicle than the warm-up's: the types must not depend on the vehicle
    vdyn.simulate("suv", vdyn.Inputs(), 0.01, speed=10.0)
    sig = warmup._signature(warmup.target_arguments(name))
    assert sig in dispatcher.signatures, (sig, dispatcher.signatures)


def test_unknown_target_is_rejected() -> None:
    with pytest.raises(ValueError, match="unknown warm-up target 'rk5'"):
        warmup.compile_target("rk5")


def test_warmup_command_in_process(capsys) -> None:  # noqa: ANN001
    # --jobs 1 compiles in this process; the functions are cached by the tests above
    assert main(["warmup", "--jobs", "1"]) == 0
    out = capsys.readouterr().out
    assert "evaluate:" in out and "rk4_loop:" in out and "done in" in out


def test_failed_compilation_process_is_reported(monkeypatch) -> None:  # noqa: ANN001
    # two processes for targets that do not exist: each exits with an error, and the warm-up
    # reports it with the target named instead of carrying on as if compiled
    monkeypatch.setattr(warmup, "PHASES", (("bogus_a", "bogus_b"),))
    with pytest.raises(warmup.WarmupError, match="(?s)compiling bogus_a failed .*unknown warm-up"):
        warmup.warm_up(jobs=2, echo=lambda _: None)
