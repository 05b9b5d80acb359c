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
    """
    z = np.roots(np.asarray(B, float))
    return z[is_nmp(z, margin)]


def polymul(*polys) -> np.ndarray:
    """Product of polynomials (descending powers)."""
    return reduce(np.convolve, [np.atleast_1d(np.asarray(p, float)) for p in polys])


def trim_leading_zeros(p, tol: float = 0.0) -> np.ndarray:
    """Drop leading coefficients with ``|c| <= tol * max|p|``.

    Raises
    ------
    ValueError
        If every coefficient is zero.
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

    Returns
    -------
    B, A : ndarray
        Descending powers of ``z``; ``A[0] == 1``.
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
    """
    theta = np.asarray(theta, float)
    if theta.shape != (n + m + 1,):
        raise ValueError(f"theta must have shape ({n + m + 1},), got {theta.shape}")
    A = np.concatenate(([1.0], theta[:n]))
    B = theta[n:].copy()
    return B, A


def polys_to_theta(B, A, n: int, m: int) -> np.ndarray:
    """Inverse of :func:`theta_to_polys` (``A`` normalised to monic)."""
    A = np.asarray(A, float)
    B = np.asarray(B, float) / A[0]
    A = A / A[0]
    if A.size != n + 1 or B.size != m + 1:
        raise ValueError(f"need deg A = {n} and deg B = {m}, got {A.size - 1} and {B.size - 1}")
    return np.concatenate((A[1:], B))


def dc_gain(B, A) -> float:
    """``B(1)/A(1)``."""
    return float(np.polyval(B, 1.0) / np.polyval(A, 1.0))


def freqresp(B, A, freqs_hz, dt: float) -> np.ndarray:
    """Complex frequency response ``B(e^{jwT})/A(e^{jwT})`` at ``freqs_hz``."""
    z = np.exp(2j * np.pi * np.asarray(freqs_hz, float) * dt)
    return np.polyval(B, z) / np.polyval(A, z)


def bandwidth_hz(B, A, dt: float, level_db: float = -3.0) -> float:
    """First frequency where ``|H|`` falls ``level_db`` below its DC value."""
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
