"""The dynamics for users' own solvers, checked against values derived independently: finite
differences, the conserved quantities, and the closed form of the equations."""

import numpy as np
import pytest

import lt3b


@pytest.fixture(scope="module")
def y0(case10, stored_guess):
    return np.concatenate([case10.initial, [1.0], stored_guess.lambda0])


def test_cr3bp_rhs_is_eq_8_by_hand(case10):
    mu = case10.mu
    system = lt3b.Cr3bpSystem(case10)
    y = np.array([0.3, 0.2, 0.1, 0.01, -0.02, 0.03, 0.9])
    alpha = np.array([0.0, 0.6, 0.8])
    r1 = np.linalg.norm(y[:3] - [-mu, 0, 0])
    r2 = np.linalg.norm(y[:3] - [1 - mu, 0, 0])
    x, yy, z, vx, vy = y[0], y[1], y[2], y[3], y[4]
    ax = x - (1 - mu) * (x + mu) / r1**3 - mu * (x - 1 + mu) / r2**3 + 2 * vy
    ay = yy - (1 - mu) * yy / r1**3 - mu * yy / r2**3 - 2 * vx
    az = -(1 - mu) * z / r1**3 - mu * z / r2**3
    accel = case10.engine.tmax / y[6]
    expected = [vx, vy, y[5], ax, ay + accel * 0.6, az + accel * 0.8, -case10.engine.mass_flow]
    # Round-off of a dozen operations on O(1) numbers.
    np.testing.assert_allclose(system.rhs(y, alpha, 1.0), expected, rtol=0, atol=1e-13)


def test_min_time_jacobian_matches_central_differences(case10, y0):
    system = lt3b.MinTimeSystem(case10)
    h = 1e-6
    # Central differences: h^2 truncation times third derivatives of O(100) near the Earth.
    fd_tolerance = 1e-6
    jacobian = system.jacobian(y0)
    fd = np.empty((14, 14))
    for j in range(14):
        step = np.zeros(14)
        step[j] = h
        fd[:, j] = (system.rhs(y0 + step) - system.rhs(y0 - step)) / (2 * h)
    scale = np.maximum(1.0, np.abs(fd))
    assert np.max(np.abs(jacobian - fd) / scale) < fd_tolerance


def test_hamiltonian_is_constant_along_a_propagation(case10, stored_guess, y0):
    # RKF78 at 1e-12 over ~1.7 TU: the drift shooting/README.md reports for H is ~1e-11.
    h_drift_tolerance = 1e-9
    system = lt3b.MinTimeSystem(case10)
    result = lt3b.propagate(system, y0, stored_guess.tf)
    assert result.ok, result.message
    assert result.t[-1] == result.t_end == stored_guess.tf
    h = [system.hamiltonian(y) for y in result.y]
    assert max(abs(v - h[0]) for v in h) < h_drift_tolerance


def test_jacobi_constant_is_kept_by_a_ballistic_arc(case10):
    # Ballistic RKF78 at 1e-12 over 1 TU from the GTO perigee, at the accepted steps (exact
    # states, not the cubic Hermite interpolant between them): integration-error-level drift.
    jacobi_tolerance = 1e-9
    system = lt3b.Cr3bpSystem(case10)
    y0 = np.concatenate([case10.initial, [1.0]])
    result = lt3b.propagate(system, y0, 1.0)
    assert result.ok, result.message
    assert result.y.shape == (result.steps + 1, 7)
    c = [system.jacobi_constant(y[:6]) for y in result.y]
    assert max(abs(v - c[0]) for v in c) < jacobi_tolerance
    np.testing.assert_array_equal(result.y[-1], result.y_end)
    # Mass stays 1 without thrust.
    assert np.all(result.y[:, 6] == 1.0)


def test_samples_on_the_interpolant_leave_the_steps_alone(case10, stored_guess, y0):
    # t_eval is served from the steps' interpolants: the same steps, the same end point.
    system = lt3b.MinTimeSystem(case10)
    full = lt3b.propagate(system, y0, stored_guess.tf)
    times = np.linspace(0.0, stored_guess.tf, 7)
    sampled = lt3b.propagate(system, y0, stored_guess.tf, t_eval=times)
    np.testing.assert_array_equal(sampled.y_end, full.y_end)
    assert sampled.steps == full.steps
    np.testing.assert_array_equal(sampled.t, times)
    assert sampled.y.shape == (7, 14)
    np.testing.assert_array_equal(sampled.y[0], y0)
