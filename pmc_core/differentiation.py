"""Derivatives of sampled signals on non-uniform time grids.

Each derivative at ``t_k`` is that of the degree-4 polynomial interpolating the five samples
``k-2 .. k+2`` (shifted inward at both ends), i.e. Lagrange weights evaluated vectorised over
samples: the first derivative is 4th-order accurate, the second 3rd-order and the third
2nd-order, on any strictly increasing grid (no smoothness of the grid is assumed).

A motion known in closed form carries its exact derivatives instead (:func:`check_derivatives`);
they stay exact through a uniform re-timing, a grid that is an affine map of theirs
(:func:`affine_factor`, :func:`scale_derivatives`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .errors import DimensionError, TrajectoryError

__all__ = ["AFFINE_RTOL", "STENCIL", "Derivatives", "GridDerivative", "affine_factor"]
__all__ += ["check_derivatives", "derivatives", "scale_derivatives"]

#: Number of samples of the stencil (polynomial degree + 1).
STENCIL = 5
#: Relative tolerance (of the duration) within which a grid is an affine map of another
#: (:func:`affine_factor`): a grid rebuilt by a cumulative sum of N steps carries ~N eps.
AFFINE_RTOL = 1e-12
#: Per stencil node ``j``, the other four in order (5, 4): the differences of ``den_j``.
_OTHERS = np.array([[i for i in range(STENCIL) if i != j] for j in range(STENCIL)])

Array = NDArray[np.float64]
#: Exact pose derivatives ``(velocities, accelerations, jerks)``, each (N, 4).
Derivatives = tuple[Array, Array, Array]


def _lagrange_weights(Ts: Array, te: Array) -> Array:
    """Weights (3, 5, M) of the 1st-3rd derivative at ``te`` of the interpolant on the nodes
    ``Ts`` (5, M) (order, node, evaluation point: the sample axis innermost).

    ``L_j(te + e) = prod_{i!=j} (a_i + e) / prod_{i!=j} (T_j - T_i)`` with ``a_i = te - T_i``;
    its ``p``-th derivative at ``e = 0`` is ``p! e_{4-p}({a_i}_{i!=j}) / den_j``, with the
    elementary symmetric polynomials ``e_m`` from Newton's identities. Each ``den_j`` is the
    product of its four differences in node order, one (5, M) factor at a time: no block over
    (5, 5, M) or (5, 4, M), whose allocation (past glibc's mmap threshold) costs more than
    the arithmetic.
    """
    n = Ts.shape[0]
    a = te[None, :] - Ts
    s1 = a.sum(axis=0)
    sq = a * a
    p2 = sq.sum(axis=0)
    p3 = (sq * a).sum(axis=0)
    e2 = 0.5 * (s1 * s1 - p2)
    e3 = (s1 * (s1 * s1 - 3.0 * p2) + 2.0 * p3) / 6.0
    den = Ts - Ts[_OTHERS[:, 0]]  # (5, M), in node order: the old (5, 5, M) product's
    for i in range(1, STENCIL - 1):
        den *= Ts - Ts[_OTHERS[:, i]]
    inv = 1.0 / den
    e1j = s1 - a
    e2j = e2 - a * e1j
    e3j = e3 - a * e2j
    W = np.empty((3, n, te.shape[0]))
    np.multiply(e3j, inv, out=W[0])
    np.multiply(2.0 * e2j, inv, out=W[1])
    np.multiply(6.0 * e1j, inv, out=W[2])
    return W


class GridDerivative:
    """Differentiation operator of one time grid, reusable for many signals.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Strictly increasing sample times, N >= 5 (validated by the caller).
    """

    def __init__(self, t: Array):
        t = np.asarray(t, dtype=float)
        n = t.shape[0]
        self.t = t
        m = n - STENCIL + 1
        self._m = m
        edge_rows = np.array([0, 1, n - 2, n - 1])
        edge_start = np.array([0, 0, n - STENCIL, n - STENCIL])
        self._edge_rows = edge_rows
        self._edge_index = edge_start[:, None] + np.arange(STENCIL)
        # one evaluation for the M centred stencils and the 4 edge rows (their stencils
        # shifted inward): the nodes (5, M + 4), the points their middle nodes then the edges'
        starts = np.concatenate((np.arange(m), edge_start))
        Ts = t[np.arange(STENCIL)[:, None] + starts]
        te = np.concatenate((Ts[2, :m], t[edge_rows]))
        W = _lagrange_weights(Ts, te)
        # (3, 5, 1, M): one row per order and stencil term (of W's, no copy)
        self._weights = W[:, :, None, :m]
        self._edge = np.ascontiguousarray(W[:, :, m:].transpose(0, 2, 1))  # (3, 4, 5)

    def __call__(self, f: Array, orders: tuple[int, ...] = (1, 2, 3)) -> list[Array]:
        """Derivatives of ``f`` (shape (N,) or (N, k)) of the given orders (1 to 3).

        All orders and all columns in one pass, with the sample axis innermost: each of the
        five stencil terms is one broadcast product ``(orders, 1, M) * (1, k, M)`` accumulated
        in place, in the same order per element as order by order (the same to the last bit).
        The results are transposed views (N, k) of one (orders, k, N) block.
        """
        f = np.asarray(f, dtype=float)
        flat = f.ndim == 1
        fT = f[None, :] if flat else np.ascontiguousarray(f.T)  # (k, N)
        m = self._m
        rows = [p - 1 for p in orders]
        w = self._weights if rows == [0, 1, 2] else self._weights[rows]  # (q, 5, 1, M)
        out = np.empty((len(rows),) + fT.shape)
        acc = out[:, :, 2:-2]
        np.multiply(w[:, 0], fT[:, 0:m], out=acc)
        tmp = np.empty_like(acc)
        for j in range(1, STENCIL):
            np.multiply(w[:, j], fT[:, j : j + m], out=tmp)
            acc += tmp
        ge = fT[:, self._edge_index]  # (k, 4, 5)
        edge = self._edge if rows == [0, 1, 2] else self._edge[rows]
        out[:, :, self._edge_rows] = np.einsum("pnj,knj->pkn", edge, ge)
        return [o[0] for o in out] if flat else [o.T for o in out]


def derivatives(t: Array, f: Array, orders: tuple[int, ...] = (1, 2, 3)) -> list[Array]:
    """Derivatives of samples ``f`` on grid ``t``; see :class:`GridDerivative`."""
    return GridDerivative(t)(f, orders)


def affine_factor(reference: Array, t: Array, rtol: float = AFFINE_RTOL) -> float | None:
    """The factor ``k`` when ``t = t[0] + k (reference - reference[0])``, else ``None``.

    Parameters
    ----------
    reference, t : ndarray, shape (N,)
        Strictly increasing grids (s); of different lengths they are not affine maps.
    rtol : float
        Largest deviation of ``t`` from the affine map, relative to its duration.

    Returns
    -------
    float or None
        ``k > 0`` (exactly 1.0 when both grids are the same array or equal); a signal ``x``
        sampled on ``reference`` has on ``t`` the derivatives ``x^(n) / k^n``.
    """
    if t is reference:
        return 1.0
    if t.shape != reference.shape:
        return None
    span = float(t[-1] - t[0])
    k = span / float(reference[-1] - reference[0])
    if not (np.isfinite(k) and k > 0.0):
        return None
    if np.array_equal(t, reference):
        return 1.0
    deviation = np.abs((t - t[0]) - k * (reference - reference[0])).max()
    return k if deviation <= rtol * span else None


def check_derivatives(derivatives: object, n: int) -> Derivatives:
    """``derivatives=(v, a, j)`` of the constructor: three finite (N, 4) arrays, read-only."""
    names = ("velocities", "accelerations", "jerks")
    if not isinstance(derivatives, tuple | list) or len(derivatives) != 3:
        raise TrajectoryError(
            "derivatives: expected (velocities, accelerations, jerks), each (N, 4)",
            field="derivatives",
        )
    out = []
    for name, value in zip(names, derivatives, strict=True):
        d = np.array(value, dtype=float)
        if d.shape != (n, 4):
            raise DimensionError(f"derivatives.{name}", f"({n}, 4)", d.shape)
        finite = np.isfinite(d).all(axis=1)
        if not finite.all():
            i = int(np.argmin(finite))
            raise TrajectoryError(
                f"derivatives.{name}[{i}]: NaN or inf", field=f"derivatives.{name}", index=i
            )
        d.setflags(write=False)
        out.append(d)
    return out[0], out[1], out[2]


def scale_derivatives(exact: Derivatives, k: float) -> Derivatives:
    """The derivatives of a motion re-timed by ``t' = t0' + k (t - t0)``: ``x^(n) / k^n``."""
    if k == 1.0:
        return exact
    out = tuple(d / k**n for n, d in enumerate(exact, start=1))
    for d in out:
        d.setflags(write=False)
    return out[0], out[1], out[2]
