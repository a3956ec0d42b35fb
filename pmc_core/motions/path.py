"""Paths by exact arc length: a polyline with G2 corners, ``phi`` along it, and the pose path
they make (docs/model.md section 8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .corners import corner_states, spiral_length
from .laws import smoothstep

__all__ = [
    "COLLINEAR_RAD",
    "BlendedPath",
    "PhiProfile",
    "MotionPath",
    "blended_path",
    "deflection",
]

Array = NDArray[np.float64]

#: A deflection below this (rad) is no corner: the point is on the line through its neighbours.
COLLINEAR_RAD = 1e-12


def deflection(u1: Array, u2: Array) -> tuple[float, float, float]:
    """The angle (rad, in [0, pi]) between unit 3-vectors ``u1`` and ``u2``, its sine and its
    cosine, in plain floats (numpy's cross and norm cost ~30 us on two 3-vectors)."""
    (a1, a2, a3), (b1, b2, b3) = u1.tolist(), u2.tolist()
    cx, cy, cz = a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1
    sin_d = math.sqrt(cx * cx + cy * cy + cz * cz)
    cos_d = a1 * b1 + a2 * b2 + a3 * b3
    return math.atan2(sin_d, cos_d), sin_d, cos_d


@dataclass(frozen=True)
class BlendedPath:
    """A polyline whose corners are rounded by clothoid pairs, by exact arc length ``s``.

    Pieces ``k = 0 .. K-1`` (straight lines and corners, in order) span
    ``[breaks[k], breaks[k+1]]``; a line is ``start + (s - breaks[k]) u1``, a corner the pair of
    :mod:`pmc_core.motions.corners`. Built by :func:`blended_path`.

    Attributes
    ----------
    breaks : ndarray (K+1,)
        Arc length at each junction of two pieces (m), ``breaks[0] = 0``.
    corner : ndarray of bool (K,)
        Whether each piece is a corner.
    start, end : ndarray (K, 3)
        Each piece's first and last point (m).
    u1, n, u2, m : ndarray (K, 3)
        A line's direction (``u1``; the others zero); a corner's frame (module
        :mod:`~pmc_core.motions.corners`).
    delta, half : ndarray (K,)
        A corner's deflection (rad) and spiral length ``Ls`` (m); zero on lines.
    stations : ndarray (P,)
        Arc length at each of the polyline's points: 0, the middle of each corner (or the
        point itself where there is none) and the length.
    spans : ndarray (P, 2)
        Arc length where each point's rounding starts and ends (a junction of ``breaks``;
        both its station where it has none).
    """

    breaks: Array
    corner: NDArray[np.bool_]
    start: Array
    end: Array
    u1: Array
    n: Array
    u2: Array
    m: Array
    delta: Array
    half: Array
    stations: Array
    spans: Array

    @property
    def length(self) -> float:
        """Arc length of the whole path (m)."""
        return float(self.breaks[-1])

    def evaluate(
        self, s: Array, out: tuple[Array, Array, Array, Array] | None = None
    ) -> tuple[Array, Array, Array, Array]:
        """Position and its first three derivatives in arc length at ``s``.

        Parameters
        ----------
        s : ndarray, shape (N,)
            Arc length (m), clipped to ``[0, length]``; at a junction, the later piece's.
        out : 4 ndarrays, shape (N, 3), optional
            Where to write them (e.g. views of the pose path's (N, 4) arrays).

        Returns
        -------
        P, P', P'', P''' : ndarray, shape (N, 3)
            m, 1 (the unit tangent), 1/m (curvature times normal), 1/m².
        """
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        k = np.searchsorted(self.breaks, s, side="right") - 1
        np.clip(k, 0, len(self.corner) - 1, out=k)
        if out is None:
            out = tuple(np.empty((len(s), 3)) for _ in range(4))  # type: ignore[assignment]
        assert out is not None
        P, P1, P2, P3 = out
        sigma = s - self.breaks[k]
        u1 = self.u1[k]
        np.multiply(sigma[:, None], u1, out=P)
        P += self.start[k]
        P1[...] = u1
        P2[...] = 0.0
        P3[...] = 0.0
        on = self.corner[k]
        if on.any():
            kc = k[on]
            frame = (u1[on], self.n[kc], self.u2[kc], self.m[kc])
            states = corner_states(
                sigma[on], self.half[kc], self.delta[kc], self.start[kc], self.end[kc], frame
            )
            for target, value in zip(out, states, strict=True):
                target[on] = value
        return P, P1, P2, P3


def blended_path(points: Array, blends: Array) -> BlendedPath:
    """The polyline through ``points`` with each corner rounded within its blend.

    Parameters
    ----------
    points : ndarray, shape (P, 3)
        At least 2 points (m), consecutive ones distinct, no corner a reversal (checked by
        the caller).
    blends : ndarray, shape (P - 2,)
        Blend of each interior point (m), > 0 and at most half of each segment meeting there
        (checked by the caller); ignored at a point on the line of its neighbours
        (deflection below :data:`COLLINEAR_RAD`).

    Returns
    -------
    BlendedPath
    """
    seg = np.diff(points, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    u = seg / lengths[:, None]
    b = np.zeros(len(points))
    frames: dict[int, tuple[Array, Array, Array, float, float]] = {}
    for i in range(1, len(points) - 1):
        u1, u2 = u[i - 1], u[i]
        delta, sin_d, cos_d = deflection(u1, u2)
        if delta < COLLINEAR_RAD:
            continue
        b[i] = blends[i - 1]
        n = (u2 - cos_d * u1) / sin_d
        m = math.sin(delta) * u1 - math.cos(delta) * n
        frames[i] = (n, u2, m, delta, float(spiral_length(b[i], delta)))
    pieces: list[tuple[bool, float, Array, Array, Array, Array, Array, Array, float, float]] = []
    zero = np.zeros(3)
    cursor = points[0]
    stations, spans, breaks = [0.0], [(0.0, 0.0)], [0.0]
    s = 0.0
    for i in range(1, len(points)):
        line = lengths[i - 1] - b[i - 1] - b[i]
        if line > 1e-15 * lengths[i - 1]:
            end = cursor + line * u[i - 1]
            pieces.append((False, line, cursor, end, u[i - 1], zero, zero, zero, 0.0, 0.0))
            s += line
            breaks.append(s)
        if i in frames:
            n, u2, m, delta, half = frames[i]
            first, cursor = points[i] - b[i] * u[i - 1], points[i] + b[i] * u[i]
            pieces.append((True, 2.0 * half, first, cursor, u[i - 1], n, u2, m, delta, half))
            stations.append(s + half)
            spans.append((s, s + 2.0 * half))
            s += 2.0 * half
            breaks.append(s)
        else:
            cursor = points[i]
            stations.append(s)
            spans.append((s, s))
    cols = list(zip(*pieces, strict=True))
    arr = [np.array(c, dtype=float) for c in cols[2:]]
    return BlendedPath(
        breaks=np.array(breaks),
        corner=np.array(cols[0], dtype=bool),
        start=arr[0], end=arr[1], u1=arr[2], n=arr[3], u2=arr[4], m=arr[5],
        delta=arr[6], half=arr[7], stations=np.array(stations), spans=np.array(spans),
    )  # fmt: skip


@dataclass(frozen=True)
class PhiProfile:
    """``phi`` as a function of arc length: from knot to knot the law's smoothstep.

    ``phi(s) = values[k] + (values[k+1] - values[k]) sigma((s - knots[k]) / h_k)`` on
    ``[knots[k], knots[k+1]]``, ``h_k`` its length and ``sigma`` the law's polynomial
    (:func:`pmc_core.motions.laws.smoothstep`): its rates vanish at every knot (C² for the
    quintic, C³ for the septic), it never leaves the range of the two knots' values, and it
    is constant between two knots of the same value.

    Attributes
    ----------
    knots : ndarray (K,)
        Strictly increasing arc lengths (m), K >= 2.
    values : ndarray (K,)
        ``phi`` at the knots (rad).
    law : str
        A key of :data:`pmc_core.motions.laws.LAWS`.
    """

    knots: Array
    values: Array
    law: str

    def evaluate(
        self, s: Array, out: tuple[Array, Array, Array, Array] | None = None
    ) -> tuple[Array, Array, Array, Array]:
        """``phi`` and its first three derivatives in arc length at ``s`` (N,): rad, rad/m,
        rad/m², rad/m³, each (N,) (written into ``out`` when given, e.g. column views)."""
        k = np.searchsorted(self.knots, s, side="right") - 1
        np.clip(k, 0, len(self.knots) - 2, out=k)
        lo = self.knots[k]
        inv_h = 1.0 / (self.knots[k + 1] - lo)
        u = (s - lo) * inv_h
        np.clip(u, 0.0, 1.0, out=u)
        base = self.values[k]
        d = self.values[k + 1] - base
        f, f1, f2, f3 = smoothstep(self.law, u)
        d1 = d * inv_h
        res = (base + d * f, d1 * f1, d1 * inv_h * f2, d1 * inv_h * inv_h * f3)
        if out is None:
            return res
        for target, value in zip(out, res, strict=True):
            target[...] = value
        return out


@dataclass(frozen=True)
class MotionPath:
    """A pose path ``x(s) = [P(s), phi(s)]`` by the arc length ``s`` of its positions.

    Attributes
    ----------
    geometry : BlendedPath
        The positions.
    phi : PhiProfile
        The orientation on the same ``s``.
    """

    geometry: BlendedPath
    phi: PhiProfile

    @property
    def length(self) -> float:
        """Arc length (m)."""
        return self.geometry.length

    def evaluate(self, s: Array) -> tuple[Array, Array, Array, Array]:
        """The pose and its first three derivatives in arc length at ``s`` (N,), each (N, 4)
        (position columns m, 1, 1/m, 1/m²; ``phi`` rad, rad/m, rad/m², rad/m³)."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        x = np.empty((4, len(s), 4))  # the pose and its three derivatives, filled in place
        self.geometry.evaluate(s, out=(x[0, :, :3], x[1, :, :3], x[2, :, :3], x[3, :, :3]))
        self.phi.evaluate(s, out=(x[0, :, 3], x[1, :, 3], x[2, :, 3], x[3, :, 3]))
        return x[0], x[1], x[2], x[3]
