"""A primal-dual interior-point solve of the spline form's minimax, every sample included.

The problem (:mod:`pmc_core.scheduling.optimal`), in the coefficients ``w`` of C_t, the
epigraph variable ``Z`` and, with a jerk cap, its elastic violation ``V``::

    min Z + rho V  s.t.  +-y_km(w) - Z <= 0                     every sample k, motor m
                         +-j_km(w) - cap - V <= 0,  V >= 0       (with a jerk cap)
                         s1_min - s1_k(w) <= 0,   lo <= w <= hi,   cycle @ w = T

Every iterate keeps every row strictly inside (``Z``, ``V`` start above the start's peaks),
so the barrier function ``Z + rho V - mu sum log(-c)`` is the merit function of a
backtracking line search; the steps are primal-dual Newton steps on the barrier problem
(Nocedal & Wright, *Numerical Optimization*, 2nd ed., chapter 19; the barrier update, the
fraction to the boundary, the inertia correction and the error scaling are IPOPT's,
Waechter & Biegler, Math. Prog. 106, 2006). ``V`` makes a start that breaks the cap feasible;
``rho`` (:data:`JERK_PENALTY`) above the cap's multiplier makes the penalty exact, so
``V -> 0`` whenever the cap can be met.

The rows depend on ``w`` through the per-sample ``u = (s1, s2, s3)`` only
(:mod:`pmc_core.scheduling.lifted`), so the Newton system reduces to one symmetric system of
the size of ``(w, Z, V)``, banded in ``w`` and bordered by ``Z``, ``V`` and the cycle-time
row (:class:`BorderedFactor`): a step costs a few vectorised passes over the samples, and no
row is ever left out.

Deterministic: it stops on the KKT tolerance or on ``max_iterations`` (Newton steps, as
IPOPT's ``max_iter``), never on the clock; the status strings are IPOPT's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import LinAlgError, cho_solve_banded, cholesky_banded

from .lifted import Coefficients, RowFamily, SplineRows

Array = NDArray[np.float64]

__all__ = [
    "BUDGET",
    "IPM_TOL",
    "JERK_PENALTY",
    "STUCK",
    "SUCCESS",
    "IpmProblem",
    "BorderedFactor",
    "IpmResult",
    "NewtonMatrix",
    "Rows",
    "solve_ipm",
]

#: Stopping tolerance on the scaled KKT error. The barrier parameter ends at a tenth of it and
#: every row (about 17 000 at 1001 samples with a jerk cap) keeps ``s lam = mu``, so the gap
#: in ``Z`` is at most ``m mu``: 1e-7 moved the Adept cycle's peaks by less than 1e-5 from
#: IPOPT's 1e-8, in 15 % fewer steps (1e-6: 2e-4, 38 %).
IPM_TOL = 1e-7
#: ``rho``: the price of the jerk cap's violation ``V`` (jerk ratio) in units of ``Z``.
JERK_PENALTY = 100.0
#: The barrier parameter's decrease ``mu <- max(tol/10, min(KAPPA_MU mu, mu^THETA_MU))`` once
#: the barrier problem is solved to ``KAPPA_EPS mu`` (IPOPT's defaults).
KAPPA_MU, THETA_MU, KAPPA_EPS = 0.2, 1.5, 10.0
#: Fraction to the boundary at least, and the multipliers' distance to ``mu / s``.
TAU_MIN, KAPPA_SIGMA = 0.99, 1e10
#: Armijo's constant and the most halvings of one line search.
ARMIJO, MAX_BACKTRACKS = 1e-4, 50
#: The start is moved this far inside ``lo <= w`` and its ``Z``, ``V`` this far above the
#: start's peaks (relative).
START_MARGIN = 1e-2
#: Status strings (IPOPT's).
SUCCESS, BUDGET, STUCK = "Solve_Succeeded", "Maximum_Iterations_Exceeded", "Restoration_Failed"

_MOTOR_ROWS = ("tp", "tm", "jp", "jm")


@dataclass(frozen=True)
class IpmProblem:
    """The minimax of one spline form: its maps, the torque (or acceleration) rows scaled to
    about one, the jerk rows over the unscheduled peak jerk with the ``cap`` (both or
    neither), the floor of ``s1``, the bounds of every coefficient and the cycle time."""

    rows: SplineRows
    torque: RowFamily
    jerk: RowFamily | None
    cap: float | None
    s1_min: float
    lo: float
    hi: float
    T: float


@dataclass(frozen=True)
class IpmResult:
    """The last iterate ``w``, its peak ``max |y|`` over every sample, its peak jerk ratio
    (``None`` without a cap), the status and the Newton steps taken."""

    w: Array
    peak: float
    jerk: float | None
    status: str
    iterations: int


class Rows:
    """The rows ``c(x) <= 0`` of ``x = (w, Z[, V])`` in one vector, by group: torque
    (``tp``, ``tm``), jerk (``jp``, ``jm``) and ``V >= 0`` (``v``), the floor of ``s1``
    (``f``), the bounds (``lo``, ``hi``); their values and derivatives."""

    def __init__(self, p: IpmProblem):
        self.p = p
        n, self.K = p.rows.n, p.rows.K
        self.capped = p.cap is not None and p.jerk is not None
        self.finite_hi = bool(np.isfinite(p.hi))
        self.n_x = self.K + (2 if self.capped else 1)
        jn = 4 * n if self.capped else 0
        sizes = {"tp": 4 * n, "tm": 4 * n, "jp": jn, "jm": jn, "v": int(self.capped),
                 "f": n, "lo": self.K, "hi": self.K if self.finite_hi else 0}  # fmt: skip
        edges = np.r_[0, np.cumsum(list(sizes.values()))]
        self.sl = {k: slice(int(a), int(b)) for k, a, b in
                   zip(sizes, edges[:-1], edges[1:], strict=True)}  # fmt: skip
        self.m = int(edges[-1])
        self.families = [(p.torque, "tp", "tm", self.K)]
        if self.capped:
            assert p.jerk is not None
            self.families.append((p.jerk, "jp", "jm", self.K + 1))

    def part(self, v: Array, key: str) -> Array:
        """The part of a row vector ``v`` of one group, (4, N) for the motor rows."""
        out = v[self.sl[key]]
        return out.reshape(4, -1) if key in _MOTOR_ROWS else out

    def coefficients(self, x: Array, derivatives: bool = True) -> list[Coefficients]:
        """The per-sample coefficients of the torque (and jerk) rows at ``x``."""
        u = self.p.rows.u(x[: self.K])
        return [fam.coefficients(u, derivatives) for fam, *_ in self.families]

    def values(self, x: Array) -> tuple[Array, list[Array]]:
        """``(c, [y, j])`` at ``x``: the rows and the torque (and jerk) values (4, N)."""
        p, K = self.p, self.K
        w = x[:K]
        c = np.empty(self.m)
        signals = []
        coefs = self.coefficients(x, derivatives=False)
        for (fam, plus, minus, col), coef in zip(self.families, coefs, strict=True):
            y = fam.value(coef)
            bound = x[col] + (p.cap if col > K and p.cap is not None else 0.0)
            c[self.sl[plus]] = (y - bound).ravel()
            c[self.sl[minus]] = (-y - bound).ravel()
            signals.append(y)
        if self.capped:
            c[self.sl["v"]] = -x[K + 1]
        c[self.sl["f"]] = p.s1_min - p.rows.M[0] @ w
        c[self.sl["lo"]] = p.lo - w
        if self.finite_hi:
            c[self.sl["hi"]] = w - p.hi
        return c, signals

    def jac_t(self, v: Array, coefs: list[Coefficients]) -> Array:
        """``J' v`` (n_x,) for a row vector ``v``."""
        K = self.K
        per = np.zeros((3, self.p.rows.n))
        out = np.zeros(self.n_x)
        for (fam, plus, minus, col), coef in zip(self.families, coefs, strict=True):
            vp, vm = self.part(v, plus), self.part(v, minus)
            per += fam.gradient_sums(coef, vp - vm)
            out[col] = -(vp.sum() + vm.sum())
        per[0] -= self.part(v, "f")
        out[:K] = self.p.rows.pull(per) - self.part(v, "lo")
        if self.finite_hi:
            out[:K] += self.part(v, "hi")
        if self.capped:
            out[K + 1] -= v[self.sl["v"]].sum()
        return out

    def jac(self, dx: Array, coefs: list[Coefficients]) -> Array:
        """``J dx`` (m,) for a step ``dx``."""
        K = self.K
        du = self.p.rows.u(dx[:K])
        out = np.empty(self.m)
        for (fam, plus, minus, col), coef in zip(self.families, coefs, strict=True):
            ty = fam.along(coef, du)
            out[self.sl[plus]] = (ty - dx[col]).ravel()
            out[self.sl[minus]] = (-ty - dx[col]).ravel()
        if self.capped:
            out[self.sl["v"]] = -dx[K + 1]
        out[self.sl["f"]] = -du[0]
        out[self.sl["lo"]] = -dx[:K]
        if self.finite_hi:
            out[self.sl["hi"]] = dx[:K]
        return out

    def normal_matrix(self, D: Array, lam: Array, coefs: list[Coefficients]) -> NewtonMatrix:
        """``W + J' diag(D) J``: the Lagrangian's Hessian (multipliers ``lam``) and the
        barrier's, every row through its sample's 3 x 3 block; banded in ``w``."""
        K, nb = self.K, self.n_x - self.K
        border, corner = np.zeros((K, nb)), np.zeros((nb, nb))
        phi = np.zeros((6, self.p.rows.n))
        for (fam, plus, minus, col), coef in zip(self.families, coefs, strict=True):
            dp, dm = self.part(D, plus), self.part(D, minus)
            phi += fam.blocks(coef, dp + dm, self.part(lam, plus) - self.part(lam, minus))
            # w with Z (torque) or V (jerk): d c / d(Z or V) = -1 on both signs
            border[:, col - K] = self.p.rows.pull(fam.gradient_sums(coef, dm - dp))
            corner[col - K, col - K] = dp.sum() + dm.sum()
        phi[0] += self.part(D, "f")
        band = self.p.rows.lift(phi)
        band[-1] += self.part(D, "lo") + (self.part(D, "hi") if self.finite_hi else 0.0)
        if self.capped:
            corner[1, 1] += D[self.sl["v"]].sum()
        return NewtonMatrix(band, border, corner)


@dataclass(frozen=True)
class NewtonMatrix:
    """The symmetric Newton matrix ``[[A, B], [B', C]]``: ``A`` over ``w`` in LAPACK's upper
    band storage (``band[u + i - j, j] = A[i, j]``), the border ``B`` (K, n_b) to ``Z`` (and
    ``V``) and the corner ``C`` (n_b, n_b)."""

    band: Array
    border: Array
    corner: Array

    def dense(self) -> Array:
        """The full matrix (K + n_b, K + n_b)."""
        u, K = self.band.shape[0] - 1, self.band.shape[1]
        A = np.zeros((K, K))
        for d in range(u + 1):
            A[np.arange(K - d), np.arange(d, K)] = self.band[u - d, d:]
        A = A + np.triu(A, 1).T
        return np.block([[A, self.border], [self.border.T, self.corner]])


def _start(p: IpmProblem, w0: Array) -> Array:
    """``w0`` moved strictly inside its bounds and above twice the floor of ``s1``: toward
    the uniform C_t (``w = 1``, ``s1 = 1``), along which ``s1`` is linear."""
    span = p.hi - p.lo if np.isfinite(p.hi) else 1.0
    margin = START_MARGIN * min(1.0, span)
    w = np.clip(w0, p.lo + margin, p.hi - margin)
    s1 = p.rows.u(w)[0]
    need = 2.0 * p.s1_min
    low = s1 < need
    if low.any():  # theta s1 + (1 - theta) >= need on every sample
        w = float(np.min((1.0 - need) / (1.0 - s1[low]))) * (w - 1.0) + 1.0
    return w


def _max_step(v: Array, dv: Array, tau: float) -> float:
    """The largest ``alpha <= 1`` with ``v + alpha dv >= (1 - tau) v``."""
    neg = dv < 0
    if not neg.any():
        return 1.0
    return float(min(1.0, tau * np.min(-v[neg] / dv[neg])))


class BorderedFactor:
    """The factor of a :class:`NewtonMatrix` ``[[A, B], [B', C]]`` with ``delta_w`` added to
    the diagonal of ``A``: a banded Cholesky of ``A`` and the Schur complement
    ``C - B' A^-1 B`` (1 x 1 or 2 x 2). O(K bandwidth^2), and no multithreaded BLAS (a dense
    Cholesky of the whole matrix let OpenBLAS start threads that cost 60 % of the wall time
    on a loaded 2-core machine). Raises LinAlgError when the matrix is not positive
    definite."""

    def __init__(self, Q: NewtonMatrix, delta_w: float):
        band = Q.band.copy()
        band[-1] += delta_w
        self.K = band.shape[1]
        self.chol = cholesky_banded(band, check_finite=False)
        self.AinvB = cho_solve_banded((self.chol, False), Q.border, check_finite=False)
        self.S = np.linalg.cholesky(Q.corner - Q.border.T @ self.AinvB)

    def solve(self, r: Array) -> Array:
        """The matrix's inverse times ``r``."""
        K = self.K
        y = cho_solve_banded((self.chol, False), r[:K], check_finite=False)
        rz = r[K:] - self.AinvB.T @ r[:K]
        dz = np.linalg.solve(self.S.T, np.linalg.solve(self.S, rz))
        return np.r_[y - self.AinvB @ dz, dz]


def _factor(Q: NewtonMatrix, delta: float) -> tuple[BorderedFactor, float]:
    """The factor of ``Q + delta_w I_w`` with ``delta_w`` the first of IPOPT's trial
    regularisations (from ``delta``, the last one) that makes it positive definite."""
    trial = 0.0
    first = max(delta / 3.0, 1e-20) if delta > 0 else 1e-4
    while True:
        try:
            return BorderedFactor(Q, trial), trial
        except LinAlgError:
            trial = first if trial == 0.0 else trial * (8.0 if delta > 0 else 100.0)
            if trial > 1e40:
                raise


def _solve(factor: BorderedFactor, e: Array, rhs: Array, r_e: float) -> tuple[Array, float]:
    """``(dx, d_eta)`` of ``[[Q, e], [e', 0]] (dx, d_eta) = (rhs, -r_e)`` by the factor of
    ``Q`` and the Schur complement of the one bordering row."""
    qr, qe = factor.solve(rhs), factor.solve(e)
    d_eta = (e @ qr + r_e) / (e @ qe)
    return qr - d_eta * qe, float(d_eta)


def _kkt_error(r_d: Array, r_e: float, comp: Array, lam: Array) -> float:
    """IPOPT's scaled KKT error: the dual residual and the complementarity over ``s_d``."""
    s_d = max(100.0, float(lam.sum()) / lam.size) / 100.0
    return max(float(np.abs(r_d).max()) / s_d, abs(r_e), float(np.abs(comp).max()) / s_d)


def solve_ipm(p: IpmProblem, w0: Array, max_iterations: int, tol: float = IPM_TOL) -> IpmResult:
    """Minimise the peak of the rows of ``p`` from ``w0`` (module doc).

    Parameters
    ----------
    p : IpmProblem
        The problem.
    w0 : ndarray, shape (K,)
        The start; moved inside the bounds and above the floor of ``s1`` (:func:`_start`).
    max_iterations : int
        The budget of Newton steps.
    tol : float
        Tolerance on the scaled KKT error.

    Returns
    -------
    IpmResult
        The last iterate, with ``status`` :data:`SUCCESS`, :data:`BUDGET` or :data:`STUCK`
        (the line search found no decrease of the barrier function).
    """
    R = Rows(p)
    K = R.K
    e = np.zeros(R.n_x)
    e[:K] = p.rows.cycle
    grad = np.zeros(R.n_x)
    grad[K] = 1.0
    x = np.zeros(R.n_x)
    x[:K] = _start(p, w0)
    _, signals = R.values(x)
    x[K] = float(np.abs(signals[0]).max()) * (1.0 + START_MARGIN)
    if R.capped:
        assert p.cap is not None
        grad[K + 1] = JERK_PENALTY
        x[K + 1] = max(float(np.abs(signals[1]).max()) - p.cap, 0.0) + START_MARGIN * p.cap
    c, signals = R.values(x)
    s = -c
    # the barrier parameter that makes the torque rows' multipliers mu / s sum to one (the
    # dual of Z): the start is on the central path in Z
    mu = 1.0 / float((1.0 / R.part(s, "tp")).sum() + (1.0 / R.part(s, "tm")).sum())
    lam = mu / s
    delta, eta = 0.0, 0.0
    status, it = BUDGET, 0
    while True:
        d = R.coefficients(x)
        r_e = float(e @ x - p.T)
        r_d = grad + R.jac_t(lam, d) + eta * e
        if _kkt_error(r_d, r_e, s * lam, lam) <= tol:
            status = SUCCESS
            break
        while mu > tol / 10.0 and _kkt_error(r_d, r_e, s * lam - mu, lam) <= KAPPA_EPS * mu:
            mu = max(tol / 10.0, min(KAPPA_MU * mu, mu**THETA_MU))
        if it >= max_iterations:
            break
        it += 1
        D = lam / s
        factor, delta = _factor(R.normal_matrix(D, lam, d), delta)
        jmu = R.jac_t(mu / s, d)  # J' mu/s: the gradient of -mu sum log(-c)
        dx, d_eta = _solve(factor, e, -grad - eta * e - jmu, r_e)
        ds = -R.jac(dx, d)  # the rows' slacks -c, linearised
        dlam = (mu - s * lam) / s - D * ds
        tau = max(TAU_MIN, 1.0 - mu)
        alpha, a_d = _max_step(s, ds, tau), _max_step(lam, dlam, tau)
        phi0 = float(grad @ x) - mu * float(np.log(s).sum())
        slope = float((grad + jmu) @ dx)  # of the merit Z + rho V - mu sum log(-c)
        for _ in range(MAX_BACKTRACKS):
            xt = x + alpha * dx
            ct, st_signals = R.values(xt)
            if (ct < 0).all():
                phi = float(grad @ xt) - mu * float(np.log(-ct).sum())
                if phi <= phi0 + ARMIJO * alpha * min(slope, 0.0):
                    break
            alpha *= 0.5
        else:
            status = STUCK
            break
        x, c, signals = xt, ct, st_signals
        s = -c
        lam = np.clip(lam + a_d * dlam, mu / (KAPPA_SIGMA * s), KAPPA_SIGMA * mu / s)
        eta += a_d * d_eta
    jerk = float(np.abs(signals[1]).max()) if R.capped else None
    return IpmResult(x[:K], float(np.abs(signals[0]).max()), jerk, status, it)
