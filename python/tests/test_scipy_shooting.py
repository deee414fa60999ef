"""A shooting written here in Python, on the module's right-hand side and propagation, starting
from lt3b.guess(...): scipy.optimize.root on the minimum-time residuals of shooting/README.md,
r(tf) - rf, v(tf) - vf, lm(tf) and H(0). It must land on the extremal lt3b.shoot finds: the
costate guess is usable outside lt3b.

The unknowns are shooting/README.md's: the unit costate z = [lambda0, lr, lv, lm] / |.| (lambda0
the cost multiplier) and tf, with |z|^2 - 1 as the ninth residual. With the multiplier fixed to 1
instead (lambda(0) and tf, 8 x 8), the same solver from the same guess stalls at |r| ~ 0.1 (and
MINPACK's Levenberg-Marquardt does so in both forms); Powell's hybrid method on the unit form
converges."""

import numpy as np
import scipy.optimize

import lt3b

# The residuals at convergence: shooting/README.md's converged is 1e-9 LU and VU at the end.
RESIDUAL_TOLERANCE = 1e-9
# Two solutions of one system to ~1e-12 in the residuals, on a well-conditioned extremal (Ceres
# and scipy end within 1e-13 TU of each other); the margin covers another machine's round-off.
SAME_EXTREMAL_TF_TOLERANCE = 1e-10
# The costates of the two solutions, multiplier 1: |[lr, lv]| ~ 25 here, so 1e-10 in tf becomes
# ~1e-8 relative in lambda(0) through the Jacobian's conditioning.
SAME_EXTREMAL_COSTATE_TOLERANCE = 1e-6
# Forward differences: the square root of the propagation's 1e-13 accuracy, scaled by |z_j|.
RELATIVE_STEP = 1e-7
# The propagation inside the residuals: RKF78 at the tolerance of lt3b.shoot's solve.
PROPAGATION_TOLERANCE = 1e-13


def test_scipy_shooting_from_the_guess_converges_to_lt3bs_extremal(case10, stored_guess,
                                                                  unconstrained_extremal):
    extremal = unconstrained_extremal
    x0 = np.concatenate([case10.initial, [1.0]])
    rf = case10.target

    def residuals(z):
        unit, tf = z[:8], z[8]
        system = lt3b.MinTimeSystem(case10, lambda0=unit[0])
        y0 = np.concatenate([x0, unit[1:]])
        end = lt3b.propagate(system, y0, tf, t_eval=[tf], rtol=PROPAGATION_TOLERANCE,
                             atol=PROPAGATION_TOLERANCE)
        assert end.ok, end.message
        y = end.y_end
        return np.concatenate([y[:6] - rf, [y[13], system.hamiltonian(y0), unit @ unit - 1.0]])

    def jacobian(z):
        f0 = residuals(z)
        columns = []
        for j in range(9):
            step = RELATIVE_STEP * max(1.0, abs(z[j]))
            dz = np.zeros(9)
            dz[j] = step
            columns.append((residuals(z + dz) - f0) / step)
        return np.column_stack(columns)

    unit = np.concatenate([[1.0], stored_guess.lambda0])
    z0 = np.concatenate([unit / np.linalg.norm(unit), [stored_guess.tf]])
    solution = scipy.optimize.root(residuals, z0, jac=jacobian, method="hybr",
                                   options={"xtol": 1e-13})
    final = residuals(solution.x)
    lambda0 = solution.x[1:8] / solution.x[0]
    print(f"\nscipy.optimize.root (hybr) from lt3b.guess: {solution.njev} Jacobians, "
          f"{solution.nfev} residual evaluations, max |r| {np.max(np.abs(final)):.3e}, "
          f"tf {solution.x[8]!r} against lt3b.shoot's {extremal.tf!r}")
    assert solution.success, solution.message
    assert np.max(np.abs(final)) < RESIDUAL_TOLERANCE
    assert abs(solution.x[8] - extremal.tf) < SAME_EXTREMAL_TF_TOLERANCE * extremal.tf
    scale = np.max(np.abs(extremal.lambda0))  # the absolute floor for the near-zero lv_z
    np.testing.assert_allclose(lambda0, extremal.lambda0, rtol=SAME_EXTREMAL_COSTATE_TOLERANCE,
                               atol=SAME_EXTREMAL_COSTATE_TOLERANCE * scale)
