"""Recursive least squares, eq. (11)-(16) (Section IV).

Parameter vector (eq. 13) ``theta = [a_1..a_n, b_0..b_m]`` and regressor
(eq. 12, equation-error form)

    phi(j) = [-y(j-1) .. -y(j-n), r(j-p) .. r(j-p-m)],   p = n - m,

so ``y(j) = phi(j)^T theta`` for ``H = B/A`` (eq. 3, 6).  With ``n = 7``,
``m = 5``: ``theta0 = [0_7, 1, 0_5]`` is ``y(j) = r(j-2)``, "unity gain".

Units of ``P``: ``P`` has the units of ``1/phi^2``.  ``P0 = I`` with ``phi``
in tracks is a very strong prior (the estimate barely moves from
``theta0``); the same ``P0 = I`` with ``phi`` in encoder counts (2000 per
track) equals ``4e6 I`` in tracks.  ``P0`` is therefore always a parameter.

Two implementations that agree to round-off:

* :func:`rls_reference` -- eq. (14)-(16) sample by sample (``P`` kept
  symmetric), the definition.
* :func:`rls_seek_update` -- with the inverse held fixed over a seek,
  RLS over the seek's ``N`` samples equals one regularised least-squares
  update from the previous seek's ``(theta, P)``::

      P_N^{-1} = lambda^N P_0^{-1} + sum_j lambda^{N-j} phi_j phi_j^T

  evaluated in covariance form through the matrix-inversion lemma
  (an ``N x N`` system, well conditioned: ``D + Phi P Phi^T`` with
  ``D = diag(lambda^j)``), so ``P`` never has to be inverted.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .compiled import wanted
from .libraries import scipy_module

linalg = scipy_module("linalg")
lapack = linalg.lapack


__all__ = [
    "covariance",
    "covariance_trace",
    "fixed_gain_block",
    "fixed_gain_step",
    "regressors",
    "rls_reference",
    "rls_reference_rows",
    "rls_seek_update",
    "rls_step",
    "rls_ud",
    "sqrt_information",
    "stacked_regressors",
    "ud_step",
    "unity_gain_theta",
]


def unity_gain_theta(n: int, m: int) -> np.ndarray:
    """``theta0 = [0_n, 1, 0_m]``: the extremely poor initial estimate of V-A,
    ``y(j) = r(j - p)`` for relative degree ``p = n - m``.

    Parameters
    ----------
    n, m : int
        Model orders: degrees of ``A`` and ``B`` (eq. 3, 6).

    Returns
    -------
    ndarray, shape (n + m + 1,)
        ``theta0`` (eq. 13): ``b_0 = 1``, every other parameter 0.
    """
    th = np.zeros(n + m + 1)
    th[n] = 1.0
    return th


@lru_cache(maxsize=64)
def _regressor_index(N: int, n: int, m: int, start: int):
    """Gather indices into ``concat(y, r)`` and signs for :func:`regressors`."""
    p = n - m
    j = np.arange(start, N)[:, None]
    iy = j - np.arange(1, n + 1)[None, :]  # y(j-1) .. y(j-n)
    ir = N + j - p - np.arange(0, m + 1)[None, :]  # r(j-p) .. r(j-p-m)
    idx = np.concatenate((iy, ir), axis=1)
    sign = np.concatenate((-np.ones(n), np.ones(m + 1)))
    idx.setflags(write=False)
    sign.setflags(write=False)
    return idx, sign


def regressors(r, y, n: int, m: int, start: int | None = None):
    """Regressor matrix and targets over one seek, eq. (12).

    Parameters
    ----------
    r, y : array_like, shape (N,)
        Closed-loop input and output of one seek, samples ``j = 0..N-1``.
    n, m : int
        Model orders (``n >= m``).
    start : int, optional
        First sample used; default ``n`` (the paper skips the first ``n``
        samples so that ``phi`` holds data of this seek only).

    Returns
    -------
    Phi : ndarray, shape (N - start, n + m + 1)
        Row ``j - start`` is ``phi(j)^T``.
    Y : ndarray, shape (N - start,)
        The targets ``y(j)``, ``j = start .. N-1``.

    Raises
    ------
    ValueError
        If ``start < n``, or ``r`` and ``y`` differ in length.
    """
    r = np.asarray(r)
    y = np.asarray(y)
    p = n - m
    if start is None:
        start = n
    if start < n or start < p + m:
        raise ValueError(f"start must be >= {max(n, p + m)} so phi uses this seek's data only")
    N = y.size
    if r.size != N:
        raise ValueError("r and y must have the same length")
    return stacked_regressors(np.concatenate((y, r)), N, n, m, start)


def stacked_regressors(yr, N: int, n: int, m: int, start: int | None = None):
    """:func:`regressors` from ``concat(y, r)`` (length ``2N``; or ``(D, 2N)`` for a stack
    of drives), without checks.

    Parameters
    ----------
    yr : ndarray, shape (2N,) or (D, 2N)
        ``y`` then ``r`` of one seek, samples ``0..N-1`` each.
    N : int
        Samples of the seek.
    n, m : int
        Model orders (``n >= m``).
    start : int, optional
        First sample used; default ``n`` (not checked: see :func:`regressors`).

    Returns
    -------
    Phi : ndarray, shape (..., N - start, n + m + 1)
        Row ``j - start`` is ``phi(j)^T`` (eq. 12).
    Y : ndarray, shape (..., N - start)
        The targets ``y(j)``, ``j = start .. N-1`` (a copy).
    """
    start = n if start is None else start
    idx, sign = _regressor_index(N, n, m, start)
    return yr[..., idx] * sign, yr[..., start:N].copy()


def rls_step(theta, P, phi, y, forgetting: float = 1.0):
    """One RLS step, eq. (14)-(16).  Returns new ``(theta, P)``.

    Parameters
    ----------
    theta : ndarray, shape (q,)
        The estimate before the sample (eq. 13), ``q = n + m + 1``.
    P : ndarray, shape (q, q)
        The covariance matrix before the sample, units ``1/phi^2``.
    phi : ndarray, shape (q,)
        The regressor ``phi(j)`` (eq. 12).
    y : float
        The output ``y(j)``.
    forgetting : float
        Forgetting factor ``lambda`` in (0, 1]; 1 is none.

    Returns
    -------
    theta : ndarray, shape (q,)
        Eq. (14) with the gain of eq. (15).
    P : ndarray, shape (q, q)
        Eq. (16), symmetrised (``(P + P^T) / 2``).
    """
    Pphi = P @ phi
    denom = forgetting + phi @ Pphi
    L = Pphi / denom  # eq. (15)
    theta = theta + L * (y - phi @ theta)  # eq. (14)
    P = (P - np.outer(Pphi, Pphi) / denom) / forgetting  # eq. (16)
    P = 0.5 * (P + P.T)
    return theta, P


def _float_dtype(a) -> np.dtype:
    """``a``'s dtype if it is floating (float32, long double stay what they are), else float64."""
    dtype = np.asarray(a).dtype
    return dtype if np.issubdtype(dtype, np.floating) else np.dtype(np.float64)


def rls_reference(theta, P, Phi, Y, forgetting: float = 1.0):
    """RLS over a block of samples, one :func:`rls_step` per row, in ``P``'s floating dtype
    (float64 for any other: float32 and long double stay what they are).

    Parameters
    ----------
    theta : array_like, shape (q,)
        The estimate before the block.
    P : array_like, shape (q, q)
        The covariance matrix before the block; its dtype sets the arithmetic.
    Phi : array_like, shape (N, q)
        The regressors, one row per sample (:func:`regressors`).
    Y : array_like, shape (N,)
        The targets.
    forgetting : float
        Forgetting factor ``lambda`` in (0, 1].

    Returns
    -------
    theta, P : ndarray
        The estimate and covariance matrix after the block (copies; the inputs are not
        changed).
    """
    dtype = _float_dtype(P)
    theta = np.array(theta, dtype)
    P = np.array(P, dtype)
    Phi, Y = np.asarray(Phi, dtype), np.asarray(Y, dtype)
    for phi, y in zip(Phi, Y, strict=True):
        theta, P = rls_step(theta, P, phi, y, forgetting)
    return theta, P


def rls_reference_rows(theta, P, Phi, Y, forgetting):
    """:func:`rls_reference` for a stack of drives at once: each sample's :func:`rls_step`
    on every drive's row, with the single drive's products -- ``P phi`` one BLAS gemv and each
    inner product one BLAS dot per drive (``numpy.matmul`` on (D, q, q) @ (D, q, 1) and
    (D, 1, q) @ (D, q, 1)), the outer product, divisions and symmetrisation elementwise -- so a
    drive's row is what :func:`rls_reference` gives for it alone, bit for bit (tested).

    Parameters
    ----------
    theta : ndarray, shape (D, q)
        The estimates before the block.
    P : ndarray, shape (D, q, q)
        The covariance matrices before the block; their floating dtype sets the arithmetic
        (as :func:`rls_reference`'s).
    Phi : ndarray, shape (D, N, q)
        Each drive's regressors, one row per sample.
    Y : ndarray, shape (D, N)
        The targets.
    forgetting : array_like, shape (D,) or scalar
        Each drive's ``lambda`` in (0, 1] (eq. 15-16).

    Returns
    -------
    theta : ndarray, shape (D, q)
    P : ndarray, shape (D, q, q)
        After the block (new arrays; the inputs are not changed).
    """
    dtype = _float_dtype(P)
    theta = np.array(theta, dtype)
    P = np.array(P, dtype)
    # contiguous rows: numpy hands a product to BLAS only if its operands' strides allow it
    # (a strided regressor would be summed by numpy's own loop, in another order)
    Phi, Y = np.ascontiguousarray(Phi, dtype), np.asarray(Y, dtype)
    D = P.shape[0]
    # the single drive's lambda is a Python float: weak, so it computes in P's dtype
    lam = np.broadcast_to(np.asarray(forgetting, float).astype(dtype), (D,))
    lam_mat = lam[:, None, None]
    for j in range(Phi.shape[1]):
        phi = Phi[:, j]
        Pphi = np.matmul(P, phi[:, :, None])[:, :, 0]
        denom = lam + np.matmul(phi[:, None, :], Pphi[:, :, None])[:, 0, 0]
        L = Pphi / denom[:, None]  # eq. (15)
        e = Y[:, j] - np.matmul(phi[:, None, :], theta[:, :, None])[:, 0, 0]
        theta = theta + L * e[:, None]  # eq. (14)
        P = (P - Pphi[:, :, None] * Pphi[:, None, :] / denom[:, None, None]) / lam_mat  # (16)
        P = 0.5 * (P + P.transpose(0, 2, 1))
    return theta, P


def fixed_gain_step(theta, P, phi, y, forgetting: float = 1.0):
    """Eq. (14)-(15) with ``P`` held, one sample, on the trailing axes (a stack of drives
    (D, q), (D, q, q), (D, q), (D,) or one drive): the gain ``P phi / (lambda + phi^T P phi)``
    and ``theta + gain (y - phi^T theta)``, every product summed over the last axis (the same
    sums for one drive and for a stack).

    Parameters
    ----------
    theta : ndarray, shape (q,) or (D, q)
        The estimate before the sample.
    P : ndarray, shape (q, q) or (D, q, q)
        The fixed covariance matrix (not updated).
    phi : ndarray, shape (q,) or (D, q)
        The regressor ``phi(j)``.
    y : float or ndarray, shape (D,)
        The output ``y(j)``.
    forgetting : float
        ``lambda`` in the gain's denominator.

    Returns
    -------
    ndarray, shape of ``theta``
        The new estimate.
    """
    Pphi = np.sum(P * phi[..., None, :], axis=-1)
    e = y - np.sum(phi * theta, axis=-1)
    return theta + Pphi * (e / (forgetting + np.sum(phi * Pphi, axis=-1)))[..., None]


def fixed_gain_block(theta, P, Phi, Y, forgetting: float = 1.0, compiled: bool = True):
    """Eq. (14)-(15) over a block with ``P`` held (the paper's "fixed covariance matrices",
    Section VI): :func:`fixed_gain_step` per row, no eq. (16) -- the per-sample cost drops from
    ``~1.5 p^2`` to ``p^2`` MAC (``adaptive_inverse.studies.dsp``).

    Parameters
    ----------
    theta : array_like, shape (q,) or (D, q)
        The estimate before the block.
    P : array_like, shape (q, q) or (D, q, q)
        The fixed covariance matrix; its floating dtype (float64 for any other) sets the
        dtype of ``theta``, ``Phi`` and ``Y``.
    Phi : array_like, shape (N, q) or (D, N, q)
        The regressors, one row per sample.
    Y : array_like, shape (N,) or (D, N)
        The targets.
    forgetting : float
        ``lambda`` in the gain's denominator.
    compiled : bool
        In float64, run the rows through :func:`.rls_compiled.fixed_gain_block_compiled` (the
        same bits: numpy's products and its summation order); false: numpy, the reference.

    Returns
    -------
    ndarray, shape of ``theta``
        The estimate after the block.
    """
    P = np.asarray(P)
    dtype = _float_dtype(P)
    theta = np.array(theta, dtype)
    Phi, Y = np.asarray(Phi, dtype), np.asarray(Y, dtype)
    if compiled and dtype == np.float64:
        from .rls_compiled import fixed_gain_block_compiled

        done = fixed_gain_block_compiled(theta, P, Phi, Y, forgetting)
        if done is not None:
            return done
    # the gains do not depend on theta: every row's P phi and denominator at once, each the
    # same elementwise products and last-axis sums as fixed_gain_step's (so the same bits)
    Pphi = np.sum(P[..., None, :, :] * Phi[..., :, None, :], axis=-1)  # (..., N, q)
    den = forgetting + np.sum(Phi * Pphi, axis=-1)  # (..., N)
    for j in range(Phi.shape[-2]):
        e = Y[..., j] - np.sum(Phi[..., j, :] * theta, axis=-1)
        theta = theta + Pphi[..., j, :] * (e / den[..., j])[..., None]
    return theta


def ud_step(U, D, theta, phi, y, forgetting: float = 1.0):
    """One RLS step, eq. (14)-(16), on the factors ``P = U diag(D) U^T`` (``U`` unit upper
    triangular): Bierman's measurement update (G. J. Bierman, *Factorization Methods for
    Discrete Sequential Estimation*, 1977), square-root-free, with the measurement variance
    ``lambda`` and ``P / lambda`` after it for forgetting.  Returns new ``(U, D, theta)``;
    ``U D U^T`` equals :func:`rls_step`'s ``P`` up to round-off.

    Parameters
    ----------
    U : ndarray, shape (q, q)
        Unit upper-triangular factor of ``P`` before the sample (not changed).
    D : ndarray, shape (q,)
        Diagonal factor of ``P`` before the sample (not changed).
    theta : ndarray, shape (q,)
        The estimate before the sample.
    phi : ndarray, shape (q,)
        The regressor ``phi(j)``.
    y : float
        The output ``y(j)``.
    forgetting : float
        Forgetting factor ``lambda`` in (0, 1].

    Returns
    -------
    U, D, theta : ndarray
        The factors and the estimate after the sample.
    """
    U, D = U.copy(), D.copy()
    f = U.T @ phi
    v = D * f
    p = f.size
    alpha = forgetting + v[0] * f[0]
    D[0] *= forgetting / alpha
    b = np.zeros_like(v)
    b[0] = v[0]
    for j in range(1, p):
        beta = alpha
        alpha = alpha + v[j] * f[j]
        lam = -f[j] / beta
        D[j] *= beta / alpha
        col = U[:j, j].copy()
        U[:j, j] = col + b[:j] * lam
        b[:j] = b[:j] + v[j] * col
        b[j] = v[j]
    theta = theta + b * ((y - phi @ theta) / alpha)
    if forgetting != 1.0:
        D = D / forgetting
    return U, D, theta


def rls_ud(theta, UD, Phi, Y, forgetting: float = 1.0, compiled: bool = True):
    """RLS over a block on the stacked factors ``UD = [U | D]`` (``q x (q + 1)``), one
    :func:`ud_step` per row, in ``UD``'s floating dtype.

    Parameters
    ----------
    theta : array_like, shape (q,)
        The estimate before the block.
    UD : array_like, shape (q, q + 1)
        ``U`` (unit upper triangular) with ``D`` as its last column, ``P = U diag(D) U^T``;
        its floating dtype (float64 for any other) sets the arithmetic.
    Phi : array_like, shape (N, q)
        The regressors, one row per sample.
    Y : array_like, shape (N,)
        The targets.
    forgetting : float
        Forgetting factor ``lambda`` in (0, 1].
    compiled : bool
        In float64 or float32, each row's scalar recursion compiled
        (:func:`.rls_compiled.ud_rows_compiled`: the same operations, the same bits); false:
        :func:`_ud_steps_scalar` in Python, the reference.

    Returns
    -------
    theta : ndarray, shape (q,)
        The estimate after the block.
    UD : ndarray, shape (q, q + 1)
        The stacked factors after the block.
    """
    dtype = _float_dtype(UD)
    UD = np.asarray(UD, dtype)
    q = UD.shape[0]
    U, D = UD[:, :q].copy(), UD[:, q].copy()
    theta = np.array(theta, dtype)
    Phi, Y = np.asarray(Phi, dtype), np.asarray(Y, dtype)
    if Phi.shape[0] != Y.shape[0]:
        raise ValueError(f"Phi has {Phi.shape[0]} rows, Y {Y.shape[0]} targets")
    if dtype in (np.float64, np.float32):
        from .rls_compiled import ud_rows_compiled

        done = ud_rows_compiled(U, D, theta, Phi, Y, forgetting) if compiled else None
        if done is None:  # numba missing, or the Python reference asked for
            done = _ud_steps_scalar(U, D, theta, Phi, Y, forgetting)
        U, D, theta = done
    else:
        for phi, y in zip(Phi, Y, strict=True):
            U, D, theta = ud_step(U, D, theta, phi, y, forgetting)
    return theta, np.column_stack((U, D))


def _ud_steps_scalar(U, D, theta, Phi, Y, forgetting: float):
    """:func:`ud_step` over every row, in ``U``'s float64 or float32: the same operations in
    the same order, the recursion over the columns on scalars (Python floats for float64, IEEE
    double as numpy's float64 elementwise; numpy float32 scalars for float32, whose operations
    with a Python float are float32 ones, as the arrays' are) and the two dot products
    (``U^T phi``, ``phi^T theta``) in numpy as there, so the results are :func:`ud_step`'s bit
    for bit (tested), a few times faster for a dozen parameters."""
    p, dtype = D.size, U.dtype
    scalars = np.ndarray.tolist if dtype == np.float64 else list  # a vector's elements
    Ul, Dl = [scalars(row) for row in U], scalars(D)
    for phi, y in zip(Phi, Y, strict=True):
        f = scalars(U.T @ phi)
        v = [d * fi for d, fi in zip(Dl, f, strict=True)]
        alpha = forgetting + v[0] * f[0]
        Dl[0] *= forgetting / alpha
        b = [0.0] * p
        b[0] = v[0]
        for j in range(1, p):
            beta = alpha
            alpha = alpha + v[j] * f[j]
            lam = -f[j] / beta
            Dl[j] *= beta / alpha
            vj = v[j]
            for i in range(j):
                row = Ul[i]
                c = row[j]
                row[j] = c + b[i] * lam
                b[i] = b[i] + vj * c
            b[j] = vj
        theta = theta + np.array(b, dtype) * ((y - phi @ theta) / alpha)
        if forgetting != 1.0:
            Dl = [d / forgetting for d in Dl]
        U = np.array(Ul, dtype)
    return U, np.array(Dl, dtype), theta


@lru_cache(maxsize=8)
def _upper_mask(n: int) -> np.ndarray:
    mask = np.triu(np.ones((n, n)))
    mask.setflags(write=False)
    return mask


def covariance_trace(R):
    """``trace(P) = ||R^{-1}||_F^2`` from square-root information factor(s).

    Parameters
    ----------
    R : array_like, shape (q, q) or (S, q, q)
        Upper-triangular factor(s) with ``R^T R = P^{-1}``.

    Returns
    -------
    float or ndarray, shape (S,)
        ``trace(P)``, one per factor of a stack.
    """
    R = np.asarray(R, float)
    Rinv = np.linalg.inv(R)
    return np.sum(Rinv**2, axis=(-2, -1)) if R.ndim == 3 else float(np.sum(Rinv**2))


def sqrt_information(P) -> np.ndarray:
    """Upper-triangular ``R`` with ``R^T R = P^{-1}`` (square-root information).

    Parameters
    ----------
    P : array_like, shape (q, q)
        A symmetric positive definite covariance matrix.

    Returns
    -------
    ndarray, shape (q, q)
        ``R``, from the QR of the inverse Cholesky factor of ``P`` (its diagonal's signs are
        QR's, not forced positive).

    Raises
    ------
    numpy.linalg.LinAlgError
        If ``P`` is not positive definite (the Cholesky factorisation fails).
    """
    P = np.asarray(P, float)
    # P = L L^T, so P^-1 = L^-T L^-1 = (L^-1)^T (L^-1); the QR of L^-1 gives an
    # upper-triangular R with R^T R = P^-1, without ever forming P^-1.
    Linv = linalg.solve_triangular(linalg.cholesky(P, lower=True), np.eye(P.shape[0]), lower=True)
    return linalg.qr(Linv, mode="r")[0]


def covariance(R) -> np.ndarray:
    """``P = (R^T R)^{-1}`` from a square-root information factor.

    Parameters
    ----------
    R : ndarray, shape (q, q)
        Upper-triangular factor with ``R^T R = P^{-1}`` (an array: its ``shape`` is read
        before conversion).

    Returns
    -------
    ndarray, shape (q, q)
        ``P = R^{-1} R^{-T}``, symmetrised.
    """
    Rinv = linalg.solve_triangular(np.asarray(R, float), np.eye(R.shape[0]))
    P = Rinv @ Rinv.T
    return 0.5 * (P + P.T)


_SINGULAR_FACTOR = "singular information factor: no data and no prior in some direction"


def rls_seek_update(
    theta, R, Phi, Y, forgetting: float = 1.0, dtype=np.float64, compiled: bool | None = None
):
    """RLS over a block of samples as one least-squares update (see module doc).

    Works on the square-root information factor ``R`` (``R^T R = P^{-1}``):
    one Householder QR of the stacked ``[sqrt(lambda^N) [R, R theta];
    sqrt(lambda^(N-j)) [phi_j^T, y_j]]`` gives the new ``[R, R theta]``.
    QR is backward stable, so the estimate keeps ~``eps sqrt(cond P)``
    accuracy even when ``P`` is extremely ill-conditioned (regressors in
    absolute encoder counts), where the covariance recursion loses it.

    Parameters
    ----------
    theta : ndarray, shape (q,)
        The estimate before the block (eq. 13).
    R : ndarray, shape (q, q)
        Upper-triangular square-root information factor before the block.
    Phi : ndarray, shape (N, q)
        The regressors, one row per sample (:func:`regressors`).
    Y : ndarray, shape (N,)
        The targets.
    forgetting : float
        Forgetting factor ``lambda`` in (0, 1]; 1 is none.
    dtype : ``np.float64`` or ``np.float32``
        The arithmetic of the QR and the back substitution (LAPACK's d- or s-routines).
    compiled : bool or None
        In float64 without forgetting, run :func:`.blas_kernels.seek_update` (the same LAPACK
        and BLAS calls made from compiled code: the same bits) where it is available; false:
        numpy, the reference; None: where the process runs compiled kernels
        (:func:`.compiled.wanted`).

    Returns
    -------
    theta : ndarray, shape (q,)
        The estimate after the block.
    R : ndarray, shape (q, q)
        The factor after the block.  Both equal, up to round-off, :func:`rls_reference`'s
        from ``P = covariance(R)``; for ``N = 0`` the inputs, as copies in ``dtype``.

    Raises
    ------
    ValueError
        If ``dtype`` is neither float64 nor float32.
    numpy.linalg.LinAlgError
        If the QR fails, or the new factor is singular (no data and no prior in some
        direction).
    """
    dtype = np.dtype(dtype)
    if dtype not in (np.float64, np.float32):
        raise ValueError(f"dtype must be float64 or float32, got {dtype}")
    Phi = np.asarray(Phi, dtype)
    Y = np.asarray(Y, dtype)
    N, q = Phi.shape
    if N == 0:
        return np.array(theta, dtype), np.array(R, dtype)
    if wanted(compiled) and dtype == np.float64:
        from . import blas_kernels

        done = blas_kernels.seek_update(theta, R, Phi, Y, forgetting)
        if done is not None:
            status, info, theta_new, Rn = done
            if status == blas_kernels.QR_FAILED:
                raise np.linalg.LinAlgError(f"geqrf failed (info={info})")
            if status == blas_kernels.SINGULAR:
                raise np.linalg.LinAlgError(_SINGULAR_FACTOR)
            return theta_new, Rn
    M = np.empty((q + N, q + 1), dtype)
    M[:q, :q] = R
    M[:q, q] = R @ theta
    M[q:, :q] = Phi
    M[q:, q] = Y
    if forgetting != 1.0:
        M[:q] *= np.sqrt(forgetting**N)
        M[q:] *= np.sqrt(forgetting ** np.arange(N - 1, -1, -1.0))[:, None]
    # LAPACK directly: the wrappers' checks cost more than the 56 x 14 QR itself
    geqrf, trtrs = (
        (lapack.dgeqrf, lapack.dtrtrs) if dtype == np.float64 else (lapack.sgeqrf, lapack.strtrs)
    )
    qr, _tau, _work, info = geqrf(M, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"geqrf failed (info={info})")
    # R factor (Householder vectors below removed), in the arithmetic's own dtype
    T = (qr[: q + 1] * _upper_mask(q + 1)).astype(dtype, copy=False)
    Rn = T[:q, :q]
    theta_new, info = trtrs(Rn, T[:q, q])
    if info != 0:
        raise np.linalg.LinAlgError(_SINGULAR_FACTOR)
    return theta_new, Rn
