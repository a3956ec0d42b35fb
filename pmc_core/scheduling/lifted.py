"""The spline form's minimax rows, sample by sample, for a structured interior-point solve.

Every row of the optimal C_t's NLP (:mod:`pmc_core.scheduling.optimal`) at sample ``k``, the
torque (or acceleration) of a motor, its jerk, the floor of ``s1``, depends on the spline's
coefficients ``w`` only through the time map's derivatives at that sample,
``u_k = (s1_k, s2_k, s3_k) = (M1 w, M2 w, M3 w)_k``: ``M_n = D_n B dt`` are the banded linear
maps of :class:`~pmc_core.scheduling.timemap.TimeMap` composed with the spline's design
matrix. The Jacobian of the rows is ``(dc/du) M``, and the Hessian of any weighted sum of
rows is ``sum_k M_k' Phi_k M_k`` with ``Phi_k`` a 3 x 3 matrix per sample.

Each row is moreover linear in fixed per-motor data with per-sample coefficients: the torque
``y = a (-s2/s1^3) + b/s1^2 + c + f/s1`` in ``(a, b, c, f)``, the jerk in the original
``(psi_dot, psi_ddot, psi_dddot)`` (:class:`RowFamily`). So the values, the products with
the Jacobian and the blocks ``Phi`` are a few contractions over the samples: a Newton step
of the whole NLP, every sample and motor included, costs a few vectorised passes and one
dense solve of the size of ``w`` (:mod:`pmc_core.scheduling.ipm`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from .timemap import TimeMap

Array = NDArray[np.float64]
Coefficients = tuple[Array, Array, Array]

__all__ = ["PAIRS", "RowFamily", "SplineRows", "jerk_coefficients", "torque_coefficients"]

#: The (a, b) entries of the symmetric 3 x 3 blocks ``Phi``, in the order of their stacking.
PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
_EMPTY = np.zeros(0)


def torque_coefficients(u: Array, derivatives: bool = True) -> Coefficients:
    """Per-sample coefficients of ``y = a (-s2/s1^3) + b/s1^2 + c + f/s1`` on ``(a, b, c, f)``
    at ``u = (s1, s2, s3)`` (3, N): the value (4, N), the gradient in ``u`` (3, 4, N) and the
    Hessian (6, 4, N, by :data:`PAIRS`); the last two empty without ``derivatives``."""
    i1 = 1.0 / u[0]
    s2 = u[1]
    i2 = i1 * i1
    i3 = i2 * i1
    one, zero = np.ones_like(i1), np.zeros_like(i1)
    value = np.stack((-s2 * i3, i2, one, i1))
    if not derivatives:
        return value, _EMPTY, _EMPTY
    i4 = i2 * i2
    grad = np.zeros((3, 4, i1.size))
    grad[0] = (3.0 * s2 * i4, -2.0 * i3, zero, -i2)
    grad[1, 0] = -i3
    hess = np.zeros((6, 4, i1.size))
    hess[0] = (-12.0 * s2 * i4 * i1, 6.0 * i4, zero, 2.0 * i3)
    hess[1, 0] = 3.0 * i4
    return value, grad, hess


def jerk_coefficients(u: Array, derivatives: bool = True) -> Coefficients:
    """Per-sample coefficients of the motor jerk
    ``P3/s1^3 - 3 P2 s2/s1^4 - P1 s3/s1^4 + 3 P1 s2^2/s1^5`` on the original
    ``(P1, P2, P3) = (psi_dot, psi_ddot, psi_dddot)`` (the chain rule of
    :func:`pmc_core.scheduling.retime_profiles`), as :func:`torque_coefficients`."""
    i1 = 1.0 / u[0]
    s2, s3 = u[1], u[2]
    i3 = i1 * i1 * i1
    i4 = i3 * i1
    i5 = i4 * i1
    value = np.stack((-s3 * i4 + 3.0 * s2 * s2 * i5, -3.0 * s2 * i4, i3))
    if not derivatives:
        return value, _EMPTY, _EMPTY
    i6 = i5 * i1
    zero = np.zeros_like(i1)
    grad = np.stack((
        (4.0 * s3 * i5 - 15.0 * s2 * s2 * i6, 12.0 * s2 * i5, -3.0 * i4),
        (6.0 * s2 * i5, -3.0 * i4, zero),
        (-i4, zero, zero),
    ))  # fmt: skip
    hess = np.zeros((6, 3, i1.size))
    hess[0] = (-20.0 * s3 * i6 + 90.0 * s2 * s2 * i6 * i1, -60.0 * s2 * i6, 12.0 * i5)
    hess[1, :2] = (-30.0 * s2 * i6, 12.0 * i5)
    hess[2, 0] = 4.0 * i5
    hess[3, 0] = 6.0 * i5
    return value, grad, hess


class RowFamily:
    """Rows linear in per-motor ``data`` (C, N, 4) with per-sample coefficients
    ``coefficients(u)`` (value (C, N), gradient (3, C, N), Hessian (6, C, N)). Rows and row
    weights are motor-major, (4, N): the contractions then run along the samples."""

    def __init__(self, data: Array, coefficients: Callable[[Array, bool], Coefficients]):
        self.data = np.ascontiguousarray(np.swapaxes(data, 1, 2))  # (C, 4, N)
        self.coefficients = coefficients
        # the products of the data per motor, summed in :meth:`blocks` with the row weights
        self._square: Array = np.einsum("cmk,dmk->cdmk", self.data, self.data)

    def value(self, coef: Coefficients) -> Array:
        """The rows (4, N)."""
        return np.einsum("ck,cmk->mk", coef[0], self.data)

    def along(self, coef: Coefficients, du: Array) -> Array:
        """The rows' change (4, N) along ``du`` (3, N), to first order."""
        return np.einsum("ck,cmk->mk", np.einsum("ack,ak->ck", coef[1], du), self.data)

    def gradient_sums(self, coef: Coefficients, v: Array) -> Array:
        """``sum_m v_mk d(row_mk)/du_a`` (3, N) for row weights ``v`` (4, N)."""
        return np.einsum("ack,ck->ak", coef[1], np.einsum("mk,cmk->ck", v, self.data))

    def blocks(self, coef: Coefficients, d: Array, lam: Array) -> Array:
        """``Phi`` (6, N, by :data:`PAIRS`): ``sum_m d g_a g_b + lam h_ab`` per sample for
        weights ``d`` and multipliers ``lam`` (4, N), ``g``, ``h`` the rows' gradient and
        Hessian in ``u``."""
        sq = np.einsum("cdmk,mk->cdk", self._square, d)
        half = np.einsum("ack,cdk->adk", coef[1], sq)
        full = np.einsum("adk,bdk->abk", half, coef[1])
        a, b = zip(*PAIRS, strict=True)
        curv = np.einsum("pck,ck->pk", coef[2], np.einsum("mk,cmk->ck", lam, self.data))
        return full[list(a), list(b)] + curv


class SplineRows:
    """The maps ``w -> u_k`` of a spline form and the lifting of per-sample blocks.

    Parameters
    ----------
    times : ndarray, shape (N,)
        The original grid.
    design : ndarray, shape (N-1, K)
        The spline's design matrix at the steps' start times: ``C = design @ w``.
    """

    def __init__(self, times: Array, design: Array):
        dt = np.diff(times)
        steps = sparse.csr_matrix(design * dt[:, None])
        self.M = [sparse.csr_matrix(D @ steps) for D in TimeMap(times).D]
        self.n, self.K = self.M[0].shape
        self._stacked = sparse.vstack(self.M, format="csr")  # (3 N, K): one product for u
        self._stacked_t = self._stacked.T.tocsr()
        self.cycle = dt @ design  # sum_k C_k dt_k = cycle @ w
        self.bandwidth = 0
        self._lift = self._lifting_t().T.tocsr()  # row-major: one CSR product per Newton step

    def u(self, w: Array) -> Array:
        """``(s1, s2, s3)`` (3, N) at the coefficients ``w``."""
        return np.asarray(self._stacked @ w).reshape(3, self.n)

    def pull(self, v: Array) -> Array:
        """``sum_a M_a' v_a`` (K,) for per-sample derivatives ``v`` (3, N) in ``u``."""
        return np.asarray(self._stacked_t @ v.ravel())

    def lift(self, phi: Array) -> Array:
        """``sum_k M_k' Phi_k M_k`` for the symmetric per-sample blocks ``phi`` (6, N, by
        :data:`PAIRS`), a banded (K, K) matrix in LAPACK's upper band storage
        (:attr:`bandwidth` + 1, K): ``band[u + i - j, j] = A[i, j]`` for ``i <= j``."""
        return np.asarray(self._lift @ phi.ravel()).reshape(self.bandwidth + 1, self.K)

    def _lifting_t(self) -> sparse.csr_matrix:
        """The transpose (6 N, (u + 1) K) of the map of :meth:`lift`: row ``(pair, k)``
        holds the upper band of ``M_a[k]' M_b[k] + M_b[k]' M_a[k]`` (one term for
        ``a = b``). Sets :attr:`bandwidth` ``u``, the farthest two coefficients one sample
        couples (a stencil's steps times the spline's support)."""
        n, K = self.n, self.K
        union = (abs(self.M[0]) + abs(self.M[1]) + abs(self.M[2])).tocsr()
        union.sort_indices()
        counts = np.diff(union.indptr)
        width = int(counts.max())
        first, last = union.indices[union.indptr[:-1]], union.indices[union.indptr[1:] - 1]
        u = self.bandwidth = int((last - first).max())
        rows = np.repeat(np.arange(n), counts)
        slot = np.arange(rows.size) - union.indptr[rows]
        key = rows * K + union.indices
        idx = np.full((n, width), -1, dtype=np.int64)
        idx[rows, slot] = union.indices
        vals = []
        for m in self.M:
            c = m.tocoo()
            v = np.zeros((n, width))
            pos = np.searchsorted(key, c.row * K + c.col)
            v[rows[pos], slot[pos]] = c.data
            vals.append(v)
        p, q = (g.ravel() for g in np.meshgrid(np.arange(width), np.arange(width), indexing="ij"))
        i, j = idx[:, p], idx[:, q]  # (n, width^2): entry (i, j) of sample k's block
        keep = (i >= 0) & (i <= j)  # the upper half of each block, its padding left out
        cols = ((u + i - j) * K + j)[keep]
        per_row = keep.sum(axis=1)
        data = []
        for a, b in PAIRS:
            va = vals[a][:, p] * vals[b][:, q]
            if a != b:
                va = va + vals[b][:, p] * vals[a][:, q]
            data.append(va[keep])
        indptr = np.r_[0, np.cumsum(np.tile(per_row, len(PAIRS)))]
        return sparse.csr_matrix(
            (np.concatenate(data), np.tile(cols, len(PAIRS)), indptr),
            shape=(len(PAIRS) * n, (u + 1) * K),
        )
