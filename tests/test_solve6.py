"""The 6×6 solver of the load-inertia coupling (vdyn.vehicle.solve6) against numpy.

The written-out elimination skips row exchanges; it must agree with LAPACK's pivoted solve to
rounding on matrices like the coupled mass matrix (strongly diagonally dominant), and must fall
back to pivoting on matrices where skipping row exchanges would fail (a zero leading pivot)."""

from __future__ import annotations

import numpy as np
import pytest

from vdyn.vehicle.solve6 import solve6


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    wk = np.zeros(20)
    wk[7:13] = b
    A_copy = A.copy()
    solve6(A_copy, wk, 7)
    return wk[7:13].copy()


@pytest.mark.parametrize("seed", range(20))
def test_diagonally_dominant_matrices_match_lapack(seed: int) -> None:
    """Mass-matrix-like systems (diagonal 1e2…3e3, off-diagonal entries up to 10 % of it): the
    residual relative to ‖b‖ is at rounding level (1e-13 allows a few ulp per operation)."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(1e2, 3e3, 6)
    A = np.diag(d) + rng.uniform(-0.1, 0.1, (6, 6)) * d.min()
    b = rng.normal(size=6) * 1e3
    x = _solve(A, b)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("seed", range(10))
def test_general_matrices_use_the_pivoting_fallback(seed: int) -> None:
    """A zero (or tiny) leading diagonal entry makes elimination without row exchanges
    impossible: the solver must detect it and still return LAPACK's solution (1e-10 relative,
    these random matrices have condition numbers up to ~1e3)."""
    rng = np.random.default_rng(100 + seed)
    A = rng.normal(size=(6, 6))
    A[0, 0] = 0.0
    A[3, 3] = 1e-14 * (seed % 2)
    b = rng.normal(size=6)
    x = _solve(A, b)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)


def test_matrix_is_left_unchanged_on_the_fast_path() -> None:
    """The fast path reads A once and writes only the solution (the caller re-uses nothing of
    A, but an unexpected write would be a bug)."""
    A = np.diag(np.arange(1.0, 7.0)) + 0.01
    A0 = A.copy()
    wk = np.zeros(6)
    wk[:] = 1.0
    solve6(A, wk, 0)
    np.testing.assert_array_equal(A, A0)
