"""Random poses of the reachable, non-singular workspace, shared by the core tests."""

import numpy as np

from pmc_core import UnreachablePoseError, validate_poses


def workspace_poses(n, seed=0, params=None):
    """``n`` random poses that pass :func:`validate_poses` (rejection sampling in a box)."""
    rng = np.random.default_rng(seed)
    out, count = [], 0
    while count < n:
        x = np.column_stack(
            [
                rng.uniform(0.05, 0.6, 4 * n),
                rng.uniform(0.05, 0.6, 4 * n),
                rng.uniform(-0.7, -0.15, 4 * n),
                rng.uniform(-7, 7, 4 * n),
            ]
        )
        ok = np.ones(len(x), bool)
        for i in range(len(x)):
            try:
                validate_poses(x[i], params)
            except UnreachablePoseError:
                ok[i] = False
        out.append(x[ok])
        count += int(ok.sum())
    return np.concatenate(out)[:n]
