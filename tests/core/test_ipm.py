"""The interior point of the spline form (pmc_core.scheduling.ipm, .lifted), piece by piece.

Every closed form is checked against an independent evaluation: the per-sample derivatives
of the torque and jerk rows against central differences of their values, the lifting against
the dense sum it stands for, the Newton system (``J dx``, ``J' v``, ``W + J' D J``) against
differences of the rows, and the solve against the KKT conditions it claims.
"""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import adept_cycle
from pmc_core.scheduling.ipm import SUCCESS, BorderedFactor, IpmProblem, Rows, solve_ipm
from pmc_core.scheduling.lifted import (
    PAIRS,
    RowFamily,
    SplineRows,
    jerk_coefficients,
    torque_coefficients,
)
from pmc_core.scheduling.nlp import retiming_coefficients, spline_basis

KNOTS = 16


@pytest.fixture(scope="module")
def problem() -> IpmProblem:
    tr = adept_cycle(2.0, samples=201)
    t, T = tr.times, tr.duration
    abcf = retiming_coefficients(tr, tr.params, None, "torque")
    ref = float(np.abs(abcf[2]).max())
    J = tr.joints
    j0 = float(np.abs(J.psi_dddot).max())
    rows = SplineRows(t, spline_basis(t[:-1] - t[0], T, KNOTS))
    torque = RowFamily(np.stack(abcf) / ref, torque_coefficients)
    jerk = RowFamily(np.stack((J.psi_dot, J.psi_ddot, J.psi_dddot)) / j0, jerk_coefficients)
    return IpmProblem(rows, torque, jerk, 3.0, 0.005, 0.01, 5.0, T)


def _point(p: IpmProblem, seed: int = 0) -> np.ndarray:
    w = 1.0 + 0.1 * np.random.default_rng(seed).standard_normal(p.rows.K)
    return np.r_[w, 0.9, 0.2]


@pytest.mark.parametrize("coefficients", [torque_coefficients, jerk_coefficients])
def test_row_coefficients_are_the_derivatives_of_the_values(problem, coefficients):
    u = problem.rows.u(_point(problem)[: problem.rows.K])
    value, grad, hess = coefficients(u)
    for a in range(3):
        h = 1e-6 * np.abs(u[a]).mean()
        up, um = u.copy(), u.copy()
        up[a] += h
        um[a] -= h
        cp, cm = coefficients(up), coefficients(um)
        fd = (cp[0] - cm[0]) / (2 * h)
        np.testing.assert_allclose(grad[a], fd, rtol=1e-6, atol=1e-8 * np.abs(fd).max())
        for b in range(3):
            fd2 = (cp[1][b] - cm[1][b]) / (2 * h)
            got = hess[PAIRS.index((min(a, b), max(a, b)))]
            np.testing.assert_allclose(got, fd2, rtol=1e-5, atol=1e-7 * np.abs(fd2).max() + 1e-30)


def test_torque_rows_are_the_closed_form_torque(problem):
    u = problem.rows.u(_point(problem)[: problem.rows.K])
    y = problem.torque.value(torque_coefficients(u))
    a, b, c, f = problem.torque.data  # motor-major (4, N) each
    s1, s2 = u[0], u[1]
    np.testing.assert_allclose(y, a * (-s2 / s1**3) + b / s1**2 + c + f / s1, rtol=1e-12)


def test_lift_is_the_sum_of_the_per_sample_blocks(problem):
    rows = problem.rows
    phi = np.random.default_rng(1).standard_normal((6, rows.n))
    M = [m.toarray() for m in rows.M]
    dense = np.zeros((rows.K, rows.K))
    for i, (a, b) in enumerate(PAIRS):
        block = M[a].T @ (phi[i][:, None] * M[b])
        dense += block if a == b else block + block.T
    band, u = rows.lift(phi), rows.bandwidth
    i, j = np.nonzero(dense)
    assert np.abs(i - j).max() <= u  # banded
    got = np.zeros_like(dense)
    for d in range(u + 1):
        got[np.arange(rows.K - d), np.arange(d, rows.K)] = band[u - d, d:]
    got = got + np.triu(got, 1).T
    np.testing.assert_allclose(got, dense, rtol=0, atol=1e-12 * np.abs(dense).max())


def test_the_newton_system_is_that_of_the_rows(problem):
    R = Rows(problem)
    x = _point(problem)
    rng = np.random.default_rng(2)
    dx = rng.standard_normal(R.n_x)
    coefs = R.coefficients(x)
    h = 1e-6
    fd = (R.values(x + h * dx)[0] - R.values(x - h * dx)[0]) / (2 * h)
    jdx = R.jac(dx, coefs)
    np.testing.assert_allclose(jdx, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())
    v = rng.random(R.m)
    assert R.jac_t(v, coefs) @ dx == pytest.approx(v @ jdx, rel=1e-10)  # the adjoint
    # W + J' D J: the Lagrangian's Hessian by differences of J' lam, plus J' D J column-wise
    lam, D = rng.random(R.m), rng.random(R.m)
    Q = R.normal_matrix(D, lam, coefs).dense()
    cols = []
    for i in range(R.n_x):
        e = np.zeros(R.n_x)
        e[i] = h
        hess = (R.jac_t(lam, R.coefficients(x + e)) - R.jac_t(lam, R.coefficients(x - e))) / (2 * h)
        cols.append(hess + R.jac_t(D * R.jac(e / h, coefs), coefs))
    ref = np.array(cols).T
    np.testing.assert_allclose(Q, ref, rtol=1e-5, atol=1e-6 * np.abs(ref).max())


def test_the_bordered_banded_factor_solves_the_dense_system(problem):
    R = Rows(problem)
    rng = np.random.default_rng(3)
    x = _point(problem)
    lam = rng.random(R.m) * 1e-2
    Q = R.normal_matrix(lam / (1.0 + rng.random(R.m)), lam, R.coefficients(x))
    r = rng.standard_normal(R.n_x)
    got = BorderedFactor(Q, 1e-3).solve(r)  # 1e-3 on the w diagonal: positive definite
    dense = Q.dense() + np.diag(np.r_[np.full(R.K, 1e-3), np.zeros(R.n_x - R.K)])
    np.testing.assert_allclose(got, np.linalg.solve(dense, r), rtol=1e-8, atol=1e-10)
    Q.corner[0, 0] = -1.0  # indefinite in Z: no factor
    with pytest.raises(np.linalg.LinAlgError):
        BorderedFactor(Q, 1e-3)


def test_the_solve_meets_what_it_claims(problem):
    res = solve_ipm(problem, np.ones(problem.rows.K), 200)
    assert res.status == SUCCESS and 0 < res.iterations <= 200
    R = Rows(problem)
    c, (y, j) = R.values(np.r_[res.w, res.peak, 0.0])
    assert res.peak == pytest.approx(float(np.abs(y).max()), rel=1e-12)
    assert res.jerk is not None and res.jerk <= problem.cap * (1 + 1e-6)
    assert problem.rows.cycle @ res.w == pytest.approx(problem.T, rel=1e-10)
    assert problem.lo < res.w.min() and res.w.max() < problem.hi
    assert (problem.rows.u(res.w)[0] > problem.s1_min).all()
    # the same problem from another start reaches the same peak (the minimax is benign here)
    other = solve_ipm(problem, 1.0 + 0.2 * np.sin(np.arange(problem.rows.K)), 200)
    assert other.peak == pytest.approx(res.peak, rel=1e-5)
