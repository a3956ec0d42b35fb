"""The time map of a re-timing as linear maps of the scheduled time steps."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from ..differentiation import STENCIL, GridDerivative

Array = NDArray[np.float64]

__all__ = ["TimeMap"]


class TimeMap:
    """The time map's grid derivatives as linear maps of the scheduled steps.

    For the grid ``times`` (N,) and scheduled steps ``h = C dt`` (N-1,), the new grid is
    ``t' = t_0 + cumsum(h)`` and ``s_n = GridDerivative(times)(t')[n-1] = D_n h`` (n = 1, 2, 3)
    with ``D_n`` sparse (N, N-1): row ``k`` only touches the four steps of its five-sample
    stencil (the stencil's weights sum to zero, so the constant ``t_0`` drops out).

    Parameters
    ----------
    times : ndarray, shape (N,)
        The original grid (strictly increasing).
    """

    def __init__(self, times: Array):
        n = times.shape[0]
        # stencil weights w_kj on nodes start_k + j, read off the public operator with five
        # indicator signals (each stencil has five consecutive nodes, distinct modulo 5)
        ind = (np.arange(n)[:, None] % STENCIL == np.arange(STENCIL)).astype(float)
        W = np.stack(GridDerivative(times)(ind))  # (3, N, 5): by residue
        start = np.clip(np.arange(n) - STENCIL // 2, 0, n - STENCIL)
        nodes = start[:, None] + np.arange(STENCIL)  # (N, 5)
        Wn = np.take_along_axis(W, (nodes % STENCIL)[None], axis=2)  # (3, N, 5): by node
        # t'_{start+j} - t'_start = sum_{i<j} h_{start+i}  =>  D[k, start+i] = sum_{j>i} w_kj
        tail = np.cumsum(Wn[..., ::-1], axis=2)[..., ::-1][..., 1:]  # (3, N, 4)
        rows = np.repeat(np.arange(n), STENCIL - 1)
        cols = (start[:, None] + np.arange(STENCIL - 1)).ravel()
        self.D = [
            sparse.csr_matrix((tail[p].ravel(), (rows, cols)), shape=(n, n - 1)) for p in range(3)
        ]

    def __call__(self, steps: Array) -> list[Array]:
        """``[s1, s2, s3]`` for the scheduled steps ``steps`` (N-1,)."""
        return [D @ steps for D in self.D]
