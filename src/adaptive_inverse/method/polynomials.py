"""Polynomials and transfer functions as coefficient arrays: the algebra every method shares.

Polynomials are numpy arrays of coefficients in ``z``, highest power first (the
``numpy.polyval`` / python-control convention); ``theta`` is the RLS parameter vector of
eq. (13).
"""

from __future__ import annotations

from functools import reduce
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # python-control is imported only where a TransferFunction is made
    import control

__all__ = [
    "UNIT_CIRCLE_TOL",
    "bandwidth_hz",
    "dc_gain",
    "freqresp",
    "is_nmp",
    "nmp_zeros",
    "polymul",
    "polys_to_theta",
    "tf_polys",
    "theta_to_polys",
    "trim_leading_zeros",
]


#: A zero within this of the unit circle counts as on it: the inverse treats it as NMP and
#: inverts it stably (:func:`is_nmp` with ``margin=-UNIT_CIRCLE_TOL``).
UNIT_CIRCLE_TOL = 1e-9


def is_nmp(zeros, margin: float = 0.0) -> np.ndarray:
    """Which zeros are nonminimum phase: ``|z| > 1 + margin`` (elementwise, any shape).

    Parameters
    ----------
    zeros : array_like of complex
        The zeros.
    margin : float
        ``0`` counts the zeros strictly outside the unit circle; a negative margin also
        counts those within ``|margin|`` of it (the inverse's choice, eq. 2: a zero on the
        circle cannot be inverted causally); a positive one leaves near-circle zeros out
        (the fit's report, ``fit.nmp_tol``).

    Returns
    -------
    ndarray of bool
    """
    return np.abs(zeros) > 1.0 + margin


def nmp_zeros(B, margin: float = 0.0) -> np.ndarray:
    """The zeros of ``B`` that :func:`is_nmp` counts.

    Parameters
    ----------
    B : array_like
        The numerator, descending powers of ``z``.
    margin : float
        As for :func:`is_nmp`.

    Returns
    -------
    ndarray of complex
        The roots of ``B`` (``numpy.roots``) with ``|z| > 1 + margin``.
    """
    z = np.roots(np.asarray(B, float))
    return z[is_nmp(z, margin)]


def polymul(*polys) -> np.ndarray:
    """Product of polynomials (descending powers).

    Parameters
    ----------
    *polys : array_like
        The factors' coefficients, descending powers (a scalar is a constant factor); at
        least one.

    Returns
    -------
    ndarray
        The product's coefficients, descending powers.
    """
    return reduce(np.convolve, [np.atleast_1d(np.asarray(p, float)) for p in polys])


def trim_leading_zeros(p, tol: float = 0.0) -> np.ndarray:
    """Drop leading coefficients with ``|c| <= tol * max|p|``.

    Parameters
    ----------
    p : array_like
        Coefficients, descending powers (a scalar is one coefficient).
    tol : float
        Relative threshold: ``0`` drops the exactly zero leading coefficients only.

    Returns
    -------
    ndarray
        ``p`` from its first coefficient with ``|c| > tol * max|p|`` on (``p`` itself, as a
        float array, when ``tol == 0`` and its first coefficient is nonzero).

    Raises
    ------
    ValueError
        If every coefficient is zero (or ``p`` is empty).
    """
    p = np.atleast_1d(np.asarray(p, dtype=float))
    if tol == 0.0 and p.size and p[0] != 0.0:
        return p  # fast path: nothing to trim
    scale = np.max(np.abs(p)) if p.size else 0.0
    if scale == 0.0:
        raise ValueError("polynomial is identically zero")
    nz = np.flatnonzero(np.abs(p) > tol * scale)
    return p[nz[0] :]


def tf_polys(sys: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    """Numerator ``B`` and monic denominator ``A`` of a SISO transfer function.

    Parameters
    ----------
    sys : control.TransferFunction
        The system; only its first output/input channel (``num[0][0]``, ``den[0][0]``) is read.

    Returns
    -------
    B, A : ndarray
        Descending powers of ``z``, leading zeros trimmed (:func:`trim_leading_zeros`), both
        divided by the denominator's leading coefficient; ``A[0] == 1``.
    """
    num = trim_leading_zeros(np.asarray(sys.num[0][0], float))
    den = trim_leading_zeros(np.asarray(sys.den[0][0], float))
    return num / den[0], den / den[0]


def theta_to_polys(theta, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Map the RLS parameter vector of eq. (13) to ``(B, A)``.

    ``theta = [a_1..a_n, b_0..b_m]`` describes
    ``y(j) = -sum a_l y(j-l) + sum b_l r(j-p-l)`` with relative degree
    ``p = n - m``, i.e. ``H(z) = B(z)/A(z)`` with ``A = z^n + a_1 z^{n-1}+..``
    (eq. 6) and ``B = b_0 z^m + .. + b_m`` (eq. 3).

    Parameters
    ----------
    theta : array_like, shape (n + m + 1,)
        The parameter vector ``[a_1..a_n, b_0..b_m]`` of eq. (13).
    n, m : int
        Degrees of ``A`` and ``B`` (model orders, ``n >= m``).

    Returns
    -------
    B : ndarray, shape (m + 1,)
        ``b_0 .. b_m``, descending powers of ``z`` (a copy).
    A : ndarray, shape (n + 1,)
        ``[1, a_1 .. a_n]``, monic.

    Raises
    ------
    ValueError
        If ``theta`` does not have shape ``(n + m + 1,)``.
    """
    theta = np.asarray(theta, float)
    if theta.shape != (n + m + 1,):
        raise ValueError(f"theta must have shape ({n + m + 1},), got {theta.shape}")
    A = np.concatenate(([1.0], theta[:n]))
    B = theta[n:].copy()
    return B, A


def polys_to_theta(B, A, n: int, m: int) -> np.ndarray:
    """Inverse of :func:`theta_to_polys` (``A`` normalised to monic).

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator, descending powers of ``z``; both are divided by ``A[0]``
        (leading zeros are not trimmed: the lengths must match the degrees).
    n, m : int
        Degrees of ``A`` and ``B``.

    Returns
    -------
    ndarray, shape (n + m + 1,)
        ``theta = [a_1..a_n, b_0..b_m]`` of eq. (13).

    Raises
    ------
    ValueError
        If ``A`` does not have ``n + 1`` coefficients or ``B`` not ``m + 1``.
    """
    A = np.asarray(A, float)
    B = np.asarray(B, float) / A[0]
    A = A / A[0]
    if A.size != n + 1 or B.size != m + 1:
        raise ValueError(f"need deg A = {n} and deg B = {m}, got {A.size - 1} and {B.size - 1}")
    return np.concatenate((A[1:], B))


def dc_gain(B, A) -> float:
    """``B(1)/A(1)``.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator, descending powers of ``z``.

    Returns
    -------
    float
        The DC gain (``inf`` or NaN, with a numpy warning, when ``A(1) = 0``).
    """
    return float(np.polyval(B, 1.0) / np.polyval(A, 1.0))


def freqresp(B, A, freqs_hz, dt: float) -> np.ndarray:
    """Complex frequency response ``B(e^{jwT})/A(e^{jwT})`` at ``freqs_hz``.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator, descending powers of ``z``.
    freqs_hz : array_like
        Frequencies, Hz (any shape).
    dt : float
        Sample time ``T``, seconds.

    Returns
    -------
    ndarray of complex
        ``H(e^{j 2 pi f T})``, the shape of ``freqs_hz``.
    """
    z = np.exp(2j * np.pi * np.asarray(freqs_hz, float) * dt)
    return np.polyval(B, z) / np.polyval(A, z)


def bandwidth_hz(B, A, dt: float, level_db: float = -3.0) -> float:
    """First frequency where ``|H|`` falls ``level_db`` below its DC value.

    The magnitude relative to ``|H(1)|`` (:func:`dc_gain`) is evaluated on 20001 points from
    1 Hz to the Nyquist frequency ``0.5 / dt``; the crossing is linearly interpolated (in dB)
    between the first grid point below ``level_db`` and the one before it.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator, descending powers of ``z``.
    dt : float
        Sample time, seconds.
    level_db : float
        The level relative to the DC gain, dB (negative: ``-3`` for the -3 dB bandwidth).

    Returns
    -------
    float
        The frequency, Hz; NaN if the magnitude never falls below ``level_db`` up to Nyquist,
        1.0 if it already is at 1 Hz.
    """
    f = np.linspace(1.0, 0.5 / dt, 20001)
    mag = 20 * np.log10(np.abs(freqresp(B, A, f, dt)) / abs(dc_gain(B, A)))
    idx = np.flatnonzero(mag < level_db)
    if idx.size == 0:
        return float("nan")
    i = idx[0]
    if i == 0:
        return float(f[0])
    # linear interpolation between the bracketing grid points
    return float(np.interp(level_db, [mag[i], mag[i - 1]], [f[i], f[i - 1]]))
