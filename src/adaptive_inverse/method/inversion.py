"""Stable approximate NMP inversion, eq. (2)-(9) (Section II-B).

The closed loop ``H = B/A`` is split as ``B = B_m B_n`` (eq. 2): ``B_m``
holds the leading coefficient ``b_0`` and every minimum-phase zero,
``B_n`` is monic and holds the nonminimum-phase zeros.  The noncausal
Taylor-series approximation of ``1/B_n`` (eq. 8) and ``k_p`` samples of
delay give the causal, exactly proper inverse (eq. 7)

    H_inv(z) = A(z) sum_i alpha_i z^i / (z^{k_p} B_m(z) B_n(1) sum_i alpha_i),

and the FIR transfer function from ``y_d`` to ``y`` (eq. 9)

    Y/Y_d = B_n(z) sum_i alpha_i z^i / (z^{k_p} B_n(1) sum_i alpha_i),
    k_p = p + m_n + m_T.

Defined behaviour at the edges
------------------------------
* Leading zero coefficients of ``B`` or ``A`` are dropped (they do not
  change the polynomial); an all-zero ``B`` raises :class:`InversionError`.
* A zero counts as NMP when ``|z| > 1 - unit_circle_tol`` (default 1e-9):
  zeros on (or within the tolerance of) the unit circle cannot be cancelled
  by a stable inverse pole, so they are approximated with the NMP factor.
* No NMP zeros: ``B_n = 1``, the Taylor order is irrelevant and the
  effective ``m_T`` is 0, so ``k_p = p`` (exact inverse of a MP model).
* ``|B_n(1) sum alpha_i|`` below ``dc_tol`` (a zero at or near ``z = 1``)
  makes the DC normalisation of eq. (8) undefined: :class:`InversionError`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InversionError
from .compiled import wanted
from .filtering import convolve_rows
from .libraries import scipy_module
from .polynomials import UNIT_CIRCLE_TOL, is_nmp, trim_leading_zeros

lapack = scipy_module("linalg.lapack")

__all__ = [
    "Inverse",
    "InversionError",
    "split_zeros",
    "taylor_coefficients",
    "taylor_inverse",
]


@dataclass(frozen=True)
class Inverse:
    """A causal inverse filter ``r = H_inv y_d`` in ``z^{-1}`` form.

    Attributes
    ----------
    num, den : ndarray, shape (L,)
        Coefficients of ``z^0, z^-1, ...`` for ``scipy.signal.lfilter``;
        ``den[0] = 1``.
    delay : int
        ``k_p`` of eq. (7), samples.
    n_nmp : int
        ``m_n``, the number of zeros treated as NMP.
    taylor_order : int
        The effective ``m_T`` (0 when there are no NMP zeros).
    Bn : ndarray
        The monic NMP factor ``B_n(z)`` (descending powers).
    alpha : ndarray, shape (m_T + 1,)
        Taylor coefficients ``alpha_0 .. alpha_mT`` of eq. (8).
    dc_gain : float
        ``H_inv(1)``: the final value of ``r`` for a unit ``y_d`` (``A(1)/B(1)``).
    method : str
        How it was made (:data:`adaptive_inverse.method.nmp_inverses.METHODS`); the other
        methods reuse ``Bn`` for their NMP factor and have ``alpha = [1]``.
    """

    num: np.ndarray
    den: np.ndarray
    delay: int
    n_nmp: int
    taylor_order: int
    Bn: np.ndarray
    alpha: np.ndarray
    dc_gain: float
    method: str = "taylor"

    def ideal_response_fir(self) -> np.ndarray:
        """Impulse response of eq. (9), ``Y/Y_d``, coefficients of ``z^-k`` (Taylor only)."""
        if self.method != "taylor":
            raise InversionError(f"eq. (9) is the Taylor inverse's response, not {self.method}'s")
        # B_n(z) sum alpha_i z^i / (z^kp c): numerator in descending powers
        poly = np.convolve(self.Bn, self.alpha[::-1])
        c = np.polyval(self.Bn, 1.0) * np.sum(self.alpha)
        fir = np.zeros(self.delay + 1)
        # z^deg(poly)-l / z^kp -> z^-(kp - deg + l)
        deg = poly.size - 1
        for l, coef in enumerate(poly):
            fir[self.delay - deg + l] += coef / c
        return fir


_NOT_FINITE = "the model has non-finite coefficients (NaN or inf): nothing to invert"
_B_ZERO = "B is identically zero: the model has no gain"
_A_ZERO = "A is identically zero"
_NO_CONVERGENCE = "eigenvalue computation for the zeros did not converge"
_BN0_ZERO = "B_n(0) = 0: a zero at the origin is not NMP"


def _improper(B, A) -> str:
    return f"improper model: deg B = {B.size - 1} > deg A = {A.size - 1}"


def _dc_undefined(norm: float) -> str:
    return (
        f"B_n(1)*sum(alpha) = {norm:.3g}: a zero at or near z = 1 makes the "
        "DC normalisation of eq. (8) undefined"
    )


def _compiled_inverse(done, B, A) -> Inverse:
    """The :class:`Inverse` of :func:`.blas_kernels.taylor_inverse`'s result, or the
    :class:`InversionError` :func:`taylor_inverse` raises for its status."""
    from . import blas_kernels as k

    status, num, den, k_p, m_n, m_T, Bn, alpha, dc, norm = done
    if status == k.OK:
        return Inverse(
            num=num,
            den=den,
            delay=int(k_p),
            n_nmp=int(m_n),
            taylor_order=int(m_T),
            Bn=Bn,
            alpha=alpha,
            dc_gain=float(dc),
        )
    if status == k.IMPROPER:
        message = _improper(trim_leading_zeros(B), trim_leading_zeros(A))
    elif status == k.DC_UNDEFINED:
        message = _dc_undefined(float(norm))
    else:
        message = {
            k.NOT_FINITE: _NOT_FINITE,
            k.B_ZERO: _B_ZERO,
            k.A_ZERO: _A_ZERO,
            k.NO_CONVERGENCE: _NO_CONVERGENCE,
            k.BN0_ZERO: _BN0_ZERO,
        }[status]
    raise InversionError(message)


def split_zeros(B, unit_circle_tol: float = UNIT_CIRCLE_TOL):
    """Partition ``B`` into ``B_m`` (with ``b_0``) and monic ``B_n`` (eq. 2-5).

    Parameters
    ----------
    B : array_like
        The numerator (descending powers of ``z``); leading zero coefficients are dropped.
    unit_circle_tol : float
        Zeros with ``|z| > 1 - unit_circle_tol`` go to ``B_n`` (NMP).

    Returns
    -------
    Bm, Bn : ndarray
        Descending-power polynomials with ``B = Bm * Bn`` up to round-off.
    zeros_mp, zeros_nmp : ndarray (complex)
        The zeros of ``Bm`` and of ``Bn``.

    Raises
    ------
    ValueError
        If ``B`` is identically zero.
    """
    return _split(trim_leading_zeros(B), unit_circle_tol)


def _split(B, unit_circle_tol):
    """:func:`split_zeros` of a polynomial with nonzero leading coefficient."""
    zeros = _roots(B)
    nmp = is_nmp(zeros, -unit_circle_tol)
    zeros_mp, zeros_nmp = zeros[~nmp], zeros[nmp]
    Bm = B[0] * _poly(zeros_mp)
    Bn = _poly(zeros_nmp)
    return Bm, Bn, zeros_mp, zeros_nmp


def _roots(p) -> np.ndarray:
    """Roots of a polynomial with nonzero leading coefficient (companion matrix
    and LAPACK ``dgeev``: ``numpy.roots`` without its per-call overhead); exact
    zeros at the origin are split off first."""
    p = np.asarray(p, float)
    trailing = 0
    while p.size > 1 and p[-1] == 0.0:
        p = p[:-1]
        trailing += 1
    deg = p.size - 1
    if deg == 0:
        r = np.zeros(0, complex)
    elif deg == 1:
        r = np.array([-p[1] / p[0]], complex)
    else:
        C = np.zeros((deg, deg))
        C[0] = -p[1:] / p[0]
        C.flat[deg :: deg + 1] = 1.0
        wr, wi, _, _, info = lapack.dgeev(C, compute_vl=0, compute_vr=0)
        if info != 0:
            raise InversionError(_NO_CONVERGENCE)
        r = wr + 1j * wi
    if trailing:
        r = np.concatenate((r, np.zeros(trailing, complex)))
    return r


def _poly(zeros) -> np.ndarray:
    """Monic real polynomial with the given (conjugate-closed) zeros.

    Plain Python arithmetic: for the handful of zeros of a 7th-order model it
    is several times faster than ``numpy.poly``."""
    c = [1.0 + 0j]
    for z in zeros.tolist():
        c = [c[0]] + [c[i] - z * c[i - 1] for i in range(1, len(c))] + [-z * c[-1]]
    return np.array([v.real for v in c])


def taylor_coefficients(Bn, order: int) -> np.ndarray:
    """Maclaurin coefficients of ``1/B_n(z)`` up to ``z^order`` (eq. 8).

    With every zero of ``B_n`` outside the unit circle the series
    ``1/B_n(z) = sum_i alpha_i z^i`` converges on ``|z| <= 1``; truncated at
    ``m_T`` it is the noncausal polynomial approximation of the paper.

    Parameters
    ----------
    Bn : array_like
        The NMP factor ``B_n(z)`` (descending powers of ``z``).
    order : int
        ``m_T``, the highest power kept.

    Returns
    -------
    ndarray, shape (order + 1,)
        ``alpha_0 .. alpha_mT``.

    Raises
    ------
    InversionError
        If ``B_n(0) = 0``.
    """
    asc = np.asarray(Bn, float)[::-1].tolist()  # ascending powers: c_0 + c_1 z + ...
    if asc[0] == 0.0:
        raise InversionError(_BN0_ZERO)
    alpha = []
    for i in range(order + 1):
        acc = 1.0 if i == 0 else 0.0
        for l in range(1, min(i, len(asc) - 1) + 1):
            acc -= asc[l] * alpha[i - l]
        alpha.append(acc / asc[0])
    return np.array(alpha)


def taylor_inverse(
    B,
    A,
    taylor_order: int = 0,
    unit_circle_tol: float = UNIT_CIRCLE_TOL,
    dc_tol: float = 1e-9,
    compiled: bool | None = None,
) -> Inverse:
    """The zero-order (or ``m_T``-order) Taylor NMP inverse, eq. (7)-(8).

    Parameters
    ----------
    B, A : array_like
        Closed-loop numerator and denominator (descending powers of ``z``),
        ``deg A = n >= deg B``.
    taylor_order : int
        ``m_T >= 0``; the paper uses 0.
    unit_circle_tol : float
        Zeros with ``|z| > 1 - unit_circle_tol`` are treated as NMP.
    dc_tol : float
        Smallest admissible ``|B_n(1) sum alpha|`` relative to ``max|B_n|``.
    compiled : bool or None
        Run :func:`.blas_kernels.taylor_inverse` (the same operations compiled, the zeros by
        the same LAPACK call: the same bits) where it is available; false: numpy, the
        reference; None: where the process runs compiled kernels (:func:`.compiled.wanted`).

    Returns
    -------
    Inverse
        The causal filter, with ``delay = k_p = p + m_n + m_T``.  Without NMP zeros the
        effective ``m_T`` is 0 and ``num``, ``den`` are padded with ``taylor_order`` zeros (the
        same coefficient count for every estimate).

    Raises
    ------
    InversionError
        If ``taylor_order < 0``, a coefficient is not finite, ``B`` or ``A`` is identically
        zero, ``deg B > deg A``, or the DC normalisation is below ``dc_tol`` (module doc).
    """
    if taylor_order < 0:
        raise InversionError(f"taylor_order must be >= 0, got {taylor_order}")
    if wanted(compiled):
        from . import blas_kernels

        done = blas_kernels.taylor_inverse(B, A, taylor_order, unit_circle_tol, dc_tol)
        if done is not None:
            return _compiled_inverse(done, B, A)
    if not (np.all(np.isfinite(B)) and np.all(np.isfinite(A))):
        raise InversionError(_NOT_FINITE)
    try:
        B = trim_leading_zeros(B)
    except ValueError as exc:
        raise InversionError(_B_ZERO) from exc
    try:
        A = trim_leading_zeros(A)
    except ValueError as exc:
        raise InversionError(_A_ZERO) from exc
    if A[0] != 1.0:
        B, A = B / A[0], A / A[0]
    n = A.size - 1
    if B.size - 1 > n:
        raise InversionError(_improper(B, A))
    Bm, Bn, _, zeros_nmp = _split(B, unit_circle_tol)
    m_n = zeros_nmp.size
    m_m = Bm.size - 1
    m_T = int(taylor_order) if m_n > 0 else 0
    alpha = taylor_coefficients(Bn, m_T) if m_n > 0 else np.array([1.0])
    norm = float(Bn.sum() * alpha.sum())  # B_n(1) sum alpha_i
    if abs(norm) < dc_tol * np.abs(Bn).max():
        raise InversionError(_dc_undefined(norm))
    p = n - m_m - m_n
    k_p = p + m_n + m_T
    num = convolve_rows(A, alpha[::-1])  # degree n + m_T
    den = np.concatenate((Bm, np.zeros(k_p))) * norm  # degree k_p + m_m = n + m_T
    assert num.size == den.size
    # without NMP zeros m_T is 0: trailing zeros (absent powers of z^-1, the same filter)
    # keep the coefficient count n + taylor_order + 1 of every estimate's inverse
    pad = int(taylor_order) - m_T
    if pad:
        num, den = np.concatenate((num, np.zeros(pad))), np.concatenate((den, np.zeros(pad)))
    return Inverse(
        num=num / den[0],
        den=den / den[0],
        delay=k_p,
        n_nmp=m_n,
        taylor_order=m_T,
        Bn=Bn,
        alpha=alpha,
        dc_gain=float(num.sum() / den.sum()),
    )
