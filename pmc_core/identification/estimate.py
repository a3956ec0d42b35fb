"""Identification of the base parameters from a logged motion (docs/model.md section 3.5).

A log at a fixed period of motor angles and motor torques; the same zero-phase Butterworth
low-pass on both, velocities and accelerations by differentiating the filtered angles, the
base regressor of :mod:`pmc_core.identification.regressor` on the filtered motion, and weighted
least squares (one weight per motor from a first-pass residual).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ..dynamics.inputs import wrench_force
from ..dynamics.noc import LUMPED_NAMES, noc_torques
from ..errors import DimensionError, ParameterError, TrajectoryError
from ..params import PMCParameters, or_default
from .regressor import BASE_NAMES, base_vector, motor_to_pose, parameters_from_base, regressor

Array = NDArray[np.float64]

__all__ = [
    "DEFAULT_CUTOFF_HZ",
    "FILTER_ORDER",
    "IDENTIFICATION_MESSAGES",
    "Identification",
    "IdentificationStatus",
    "MIN_LOG_SAMPLES",
    "PERIOD_RTOL",
    "RANK_RTOL",
    "STRUCTURAL",
    "check_log",
    "identify",
]

#: Default low-pass cutoff (Hz), or a fifth of the sampling rate when that is lower. Ten
#: times the excitation motion's highest harmonic (:mod:`pmc_core.identification.excitation`, 2 Hz),
#: so the zero-phase filter (gain ``1 / (1 + (f / f_c)^8)``) leaves the motion unchanged to
#: 1e-8, while white noise keeps only ``sqrt(2 f_c / f_s)`` of its RMS (0.2 at 1 kHz).
DEFAULT_CUTOFF_HZ = 20.0
#: Order of the Butterworth low-pass (applied forward and backward: twice the order).
FILTER_ORDER = 4
#: Largest relative deviation of a time step from the log's period (its median step).
PERIOD_RTOL = 0.01
#: Fewest samples a log may have.
MIN_LOG_SAMPLES = 100
#: Samples dropped at each end, in periods of the cutoff (the filter's start-up transients).
EDGE_CUTOFF_PERIODS = 2.0
#: Fewest samples left for the fit after trimming and decimating.
MIN_FIT_SAMPLES = 20
#: A base parameter is not determined by the log when its pivoted-QR diagonal (columns scaled
#: by the prior's values: each a torque contribution) is below this fraction of the largest:
#: the part of its torque no other parameter explains is then under 1e-4 of the dominant one,
#: below any torque sensor's noise, and filtering a motion that lacks a coordinate leaves a
#: residue of about 1e-6 in its column.
RANK_RTOL = 1e-4

#: What no motion tells apart (docs/model.md section 3.5), by the member that keeps the
#: prior's value.
STRUCTURAL: dict[str, str] = {
    "I_arm": "m_arm, c_arm, I_arm and J_screw enter only as m_drive, I_drive and mc_arm; "
    "the prior's I_arm is kept and m_arm, c_arm, J_screw follow",
    "m_nut": "the nuts move with C: m_nut enters only m_C and I_C; the prior's m_nut is kept",
    "payload": "the payload and the peppermill are one mass at C (m_C); the prior's payload "
    "(the one carried while logging) is kept and m_pm follows",
}


class IdentificationStatus(StrEnum):
    """Outcome of :func:`identify` (:attr:`Identification.status`)."""

    OK = "ok"
    NOT_PHYSICAL = "not_physical"


#: What each :class:`IdentificationStatus` means (the result's ``message`` names the parameters).
IDENTIFICATION_MESSAGES: dict[IdentificationStatus, str] = {
    IdentificationStatus.OK: "every identified base parameter maps back to a valid robot",
    IdentificationStatus.NOT_PHYSICAL: "some estimates give a robot parameter out of its range; "
    "their members keep the prior's values in parameters",
}


@dataclass(frozen=True)
class Identification:
    """Result of :func:`identify`.

    Attributes
    ----------
    base : dict of str to float
        Estimates of the base parameters the log determines (SI, :data:`BASE_NAMES`).
    std_errors : dict of str to float
        Their standard errors (same units), from the weighted residual.
    condition_number : float
        Of the weighted base regressor with each column scaled by the prior's value of its
        parameter (every column a torque contribution, N m); ``inf`` if a column is zero.
    residual_rms : ndarray, shape (4,)
        RMS of the filtered measured torque minus the fitted one, per motor (N m).
    unidentifiable : dict of str to str
        What the log cannot tell apart, each with why; those keep the prior's values:
        the structural splits (:data:`STRUCTURAL`) and the base parameters this log does not
        excite.
    parameters : PMCParameters
        The prior with the identified values mapped back
        (:func:`~pmc_core.identification.regressor.parameters_from_base`).
    status : IdentificationStatus
    message : str
    weights : ndarray, shape (4,)
        Least-squares weight of each motor's rows (1 / first-pass residual RMS, 1 / N m).
    cutoff_hz : float
    period : float
        The log's sampling period (s).
    samples : int
        Samples in the fit (after trimming the ends and decimating to twice the cutoff).
    """

    base: dict[str, float]
    std_errors: dict[str, float]
    condition_number: float
    residual_rms: Array
    unidentifiable: dict[str, str]
    parameters: PMCParameters
    status: IdentificationStatus
    message: str
    weights: Array = field(repr=False)
    cutoff_hz: float
    period: float
    samples: int

    @property
    def relative_std_errors(self) -> dict[str, float]:
        """``std_error / |estimate|`` by base parameter (``inf`` for a zero estimate)."""
        return {
            k: (self.std_errors[k] / abs(v) if v != 0 else math.inf) for k, v in self.base.items()
        }


def check_log(
    times: ArrayLike, psi: ArrayLike, torque: ArrayLike
) -> tuple[Array, Array, Array, float]:
    """Validate a log: ``(t, psi, torque, period)`` or an error naming the field and sample.

    ``times`` (N,) strictly increasing at a fixed period (each step within
    :data:`PERIOD_RTOL` of the median step), N >= :data:`MIN_LOG_SAMPLES`; ``psi`` and
    ``torque`` (N, 4), finite.
    """
    t = np.asarray(times, dtype=float)
    if t.ndim != 1:
        raise DimensionError("times", "(N,)", t.shape)
    n = t.shape[0]
    arrays = []
    for name, v in (("psi", psi), ("torque", torque)):
        a = np.asarray(v, dtype=float)
        if a.shape != (n, 4):
            raise DimensionError(name, f"({n}, 4)", a.shape)
        arrays.append(a)
    if n < MIN_LOG_SAMPLES:
        raise TrajectoryError(
            f"times: at least {MIN_LOG_SAMPLES} samples are needed, got {n}", field="times"
        )
    for name, a in (("times", t), ("psi", arrays[0]), ("torque", arrays[1])):
        finite = np.isfinite(a) if a.ndim == 1 else np.isfinite(a).all(axis=1)
        if not finite.all():
            i = int(np.argmin(finite))
            raise TrajectoryError(f"{name}[{i}]: NaN or inf", field=name, index=i)
    step = np.diff(t)
    period = float(np.median(step))
    bad = ~(np.abs(step - period) <= PERIOD_RTOL * period) | (step <= 0)
    if period <= 0 or bad.any():
        i = int(np.argmax(bad)) + 1 if bad.any() else 1
        raise TrajectoryError(
            f"times[{i}]: step {t[i] - t[i - 1]:.9g} s is not the log's period "
            f"{period:.9g} s (within {PERIOD_RTOL:.0%}): a log must be sampled at a fixed period",
            field="times",
            index=i,
        )
    return t, arrays[0], arrays[1], period


def _cutoff(cutoff_hz: float | None, period: float) -> float:
    fs = 1.0 / period
    if cutoff_hz is None:
        return min(DEFAULT_CUTOFF_HZ, 0.2 * fs)
    fc = float(cutoff_hz)
    if not (math.isfinite(fc) and 0.0 < fc < 0.5 * fs):
        raise ParameterError(
            f"cutoff_hz: must be in (0, {0.5 * fs:.6g}) Hz (half the sampling rate), got "
            f"{cutoff_hz!r}",
            field="cutoff_hz",
        )
    return fc


def _fit(A: Array, y: Array, cols: list[int]) -> tuple[Array, Array, Array]:
    """Least squares on columns ``cols``: estimates, their covariance factor, residual."""
    z, _, _, _ = scipy.linalg.lstsq(A[:, cols], y, lapack_driver="gelsd")
    _, s, vt = scipy.linalg.svd(A[:, cols], full_matrices=False)
    cov = (vt.T / (s * s)) @ vt
    return z, cov, y - A[:, cols] @ z


def identify(
    times: ArrayLike,
    psi: ArrayLike,
    torque: ArrayLike,
    *,
    params: PMCParameters | None = None,
    cutoff_hz: float | None = None,
    wrench: ArrayLike | None = None,
) -> Identification:
    """Identify the base parameters of the 11-body model from a logged motion.

    Parameters
    ----------
    times : array_like, shape (N,)
        Sample times (s) at a fixed period, N >= :data:`MIN_LOG_SAMPLES`.
    psi : array_like, shape (N, 4)
        Measured motor angles (rad), order ``1L, 1R, 2L, 2R``.
    torque : array_like, shape (N, 4)
        Measured motor torques (N m).
    params : PMCParameters, optional
        The prior: its geometry and ``g`` are taken as known; its values keep what the log
        cannot tell apart, and scale the regressor's columns.
    cutoff_hz : float, optional
        Low-pass cutoff (Hz); default :data:`DEFAULT_CUTOFF_HZ` (at most a fifth of the
        sampling rate).
    wrench : array_like, shape (6,) or (N, 6), optional
        Known wrench on the peppermill at C while logging (its torques are subtracted).

    Returns
    -------
    Identification

    Raises
    ------
    DimensionError, TrajectoryError, ParameterError, UnreachablePoseError
        A bad log (with the field and the first offending sample) or option.

    Notes
    -----
    Angles and torques go through the same Butterworth low-pass of order
    :data:`FILTER_ORDER`, forward and backward (``scipy.signal.sosfiltfilt``: zero phase);
    rates and accelerations are central differences of the filtered angles. The ends
    (:data:`EDGE_CUTOFF_PERIODS` periods of the cutoff) are dropped and the rest decimated to
    twice the cutoff, the rate at which the filtered noise is about uncorrelated, so the
    standard errors are not overstated. Weighted least squares: a first pass gives each
    motor's residual RMS, the second weights its rows by the inverse (scipy.linalg.lstsq).
    """
    P = or_default(params)
    t, q, tau, period = check_log(times, psi, torque)
    n = t.shape[0]
    fc = _cutoff(cutoff_hz, period)
    edge = int(math.ceil(EDGE_CUTOFF_PERIODS / (fc * period)))
    step = max(1, int(1.0 / (2.0 * fc * period)))
    sel = np.arange(edge, n - edge, step)
    if sel.shape[0] < MIN_FIT_SAMPLES:
        raise TrajectoryError(
            f"times: {n} samples leave {sel.shape[0]} for the fit at a cutoff of {fc:.6g} Hz "
            f"(at least {MIN_FIT_SAMPLES} needed: log longer or raise cutoff_hz)",
            field="times",
        )
    fext = wrench_force(wrench, n)
    from scipy.signal import butter, sosfiltfilt  # heavy: loaded by the first identification

    sos = butter(FILTER_ORDER, fc, fs=1.0 / period, output="sos")
    qf = sosfiltfilt(sos, q, axis=0)
    tauf = sosfiltfilt(sos, tau, axis=0)[sel]
    qd = np.gradient(qf, period, axis=0, edge_order=2)
    qdd = np.gradient(qd, period, axis=0, edge_order=2)
    x, xd, xdd = motor_to_pose(qf[sel], qd[sel], qdd[sel], P)
    Y = regressor(x, xd, xdd, P, check=False)
    if fext is not None:
        zero = np.zeros(len(LUMPED_NAMES))
        tauf = tauf - noc_torques(x, xd, xdd, P, 0.0, fext[sel], False, 0.0, zero)
    return _solve(Y, tauf, P, fc, period)


def _solve(Y: Array, tau: Array, P: PMCParameters, fc: float, period: float) -> Identification:
    """Weighted least squares of ``tau = Y theta`` (Y (n, 4, 7), tau (n, 4)) and the result."""
    prior = base_vector(P)
    scale = np.where(prior > 0, prior, 1.0)
    m = Y.shape[0]
    A = (Y * scale).reshape(-1, len(BASE_NAMES))
    motor = np.tile(np.arange(4), m)
    y = tau.reshape(-1)
    # which columns the log determines: pivoted QR on the scaled regressor
    _, R, piv = scipy.linalg.qr(A, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > RANK_RTOL * diag[0])) if diag[0] > 0 else 0
    cols = sorted(int(j) for j in piv[:rank])
    fixed = [j for j in range(len(BASE_NAMES)) if j not in cols]
    y = y - A[:, fixed] @ (prior[fixed] / scale[fixed])
    # first pass: unweighted; the weights: 1 / residual RMS per motor
    _, _, res = _fit(A, y, cols)
    rms1 = np.sqrt(np.bincount(motor, res * res, 4) / m)
    floor = max(float(rms1.max()) * 1e-9, 1e-300)
    weights = 1.0 / np.maximum(rms1, floor)
    w = weights[motor]
    z, cov, res_w = _fit(A * w[:, None], y * w, cols)
    dof = max(A.shape[0] - len(cols), 1)
    sigma2 = float(res_w @ res_w) / dof
    est = z * scale[cols]
    std = np.sqrt(np.maximum(np.diag(cov), 0.0) * sigma2) * scale[cols]
    res = res_w / w
    s = scipy.linalg.svdvals(A * w[:, None])
    cond = float(s[0] / s[-1]) if s[-1] > 0 else math.inf
    names = [BASE_NAMES[j] for j in cols]
    base = dict(zip(names, (float(v) for v in est), strict=True))
    unident = dict(STRUCTURAL)
    for j in fixed:
        unident[BASE_NAMES[j]] = (
            "not excited by this log (its column is a combination of the others); the prior's "
            "value is kept"
        )
    params, bad = parameters_from_base(base, P)
    status = IdentificationStatus.NOT_PHYSICAL if bad else IdentificationStatus.OK
    message = IDENTIFICATION_MESSAGES[status]
    if bad:
        message += ": " + ", ".join(f"{b} = {base[b]:.6g}" for b in bad)
    return Identification(
        base=base,
        std_errors=dict(zip(names, (float(v) for v in std), strict=True)),
        condition_number=cond,
        residual_rms=np.sqrt(np.bincount(motor, res * res, 4) / m),
        unidentifiable=unident,
        parameters=params,
        status=status,
        message=message,
        weights=weights,
        cutoff_hz=fc,
        period=period,
        samples=m,
    )
