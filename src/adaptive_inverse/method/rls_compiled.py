"""Eq. (14)-(15) with ``P`` held (:func:`.rls.fixed_gain_block`), compiled (numba), in
exactly numpy's float64 arithmetic: every product and quotient is one IEEE operation (the same
in both), and every sum over the parameters is numpy's own summation order --
``np.sum(..., axis=-1)`` of a contiguous row is its pairwise sum, eight accumulators unrolled
for rows of 8 to 128 entries (``_pairwise``) -- so the estimates are
:func:`.rls.fixed_gain_block`'s bit for bit, for one drive and for a stack.

No sum here goes through BLAS (whose order depends on the machine's kernel), which is what
makes this form, unlike the RLS forms that use ``@``, reproducible by a compiled loop.
:func:`fixed_gain_block_compiled` declines (returns None) what it does not cover -- another
dtype, more than 128 parameters, shapes that broadcast -- and numpy runs instead.
``tests/method/test_rls.py`` compares the two bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fixed_gain_block_compiled", "ud_rows_compiled"]

try:  # numba is in the lock; without it numpy runs (the same bits, slower)
    from numba import njit
except ImportError:  # pragma: no cover - the lock installs numba
    njit = None

#: Rows up to this length are summed in one unrolled block by numpy (``PW_BLOCKSIZE``).
MAX_PARAMETERS = 128


def _pairwise(a, n):
    """numpy's pairwise sum of ``a[:n]`` for ``n <= 128``: a plain loop from 0 below 8 entries;
    eight accumulators over the multiples of 8, combined as ``((r0 + r1) + (r2 + r3)) +
    ((r4 + r5) + (r6 + r7))``, then the rest added in order."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
    r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
    m = n - n % 8
    for i in range(8, m, 8):
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for i in range(m, n):
        res += a[i]
    return res


def _fixed_gain(theta, P, Phi, Y, forgetting):
    """:func:`.rls.fixed_gain_block` on ``theta`` (D, q) in place: every row's ``P phi`` and
    denominator first (they do not depend on ``theta``), then eq. (14) row by row."""
    D, N, q = Phi.shape
    tmp = np.empty(q)
    pphi = np.empty((N, q))
    den = np.empty(N)
    for d in range(D):
        for j in range(N):
            for i in range(q):
                for k in range(q):
                    tmp[k] = P[d, i, k] * Phi[d, j, k]
                pphi[j, i] = _pairwise(tmp, q)
            for k in range(q):
                tmp[k] = Phi[d, j, k] * pphi[j, k]
            den[j] = forgetting + _pairwise(tmp, q)
        for j in range(N):
            for k in range(q):
                tmp[k] = Phi[d, j, k] * theta[d, k]
            g = (Y[d, j] - _pairwise(tmp, q)) / den[j]
            for i in range(q):
                theta[d, i] = theta[d, i] + pphi[j, i] * g


def _bierman(U, D, theta, f, y_minus, forgetting, b):
    """One sample of :func:`.rls.ud_step` after its two dot products (``f = U^T phi`` and
    ``phi^T theta``, which stay numpy's: they are BLAS's), in place on ``U``, ``D``,
    ``theta``: the column recursion on scalars, the estimate and ``D / lambda``, in the arrays'
    dtype (float32 operands give float32 operations, as numpy's scalars do).  ``y_minus``:
    ``y - phi^T theta``."""
    p = D.shape[0]
    v0 = D[0] * f[0]
    alpha = forgetting + v0 * f[0]
    D[0] *= forgetting / alpha
    b[0] = v0
    for j in range(1, p):
        vj = D[j] * f[j]
        beta = alpha
        alpha = alpha + vj * f[j]
        lam = -f[j] / beta
        D[j] *= beta / alpha
        for i in range(j):
            c = U[i, j]
            U[i, j] = c + b[i] * lam
            b[i] = b[i] + vj * c
        b[j] = vj
    g = y_minus / alpha
    for i in range(p):
        theta[i] = theta[i] + b[i] * g
    if forgetting != 1.0:
        for i in range(p):
            D[i] = D[i] / forgetting


if njit is not None:  # compiled at the first call, then cached beside this file
    _pairwise = njit(cache=True)(_pairwise)
    _fixed_gain = njit(cache=True)(_fixed_gain)
    _bierman = njit(cache=True)(_bierman)


def ud_rows_compiled(U, D, theta, Phi, Y, forgetting: float = 1.0):
    """:func:`.rls.ud_step` over every row, the same operations in the same order and dtype
    (float64 or float32): each row's ``U^T phi`` and ``phi^T theta`` by numpy, the rest
    compiled; None without numba or in another dtype.

    Parameters
    ----------
    U : ndarray, shape (q, q)
        Unit upper-triangular factor of ``P`` before the rows.
    D : ndarray, shape (q,)
        Diagonal factor of ``P`` before the rows.
    theta : ndarray, shape (q,)
        The estimate before the rows.
    Phi : ndarray, shape (N, q)
        The regressors, one row per sample.
    Y : ndarray, shape (N,)
        The targets.
    forgetting : float
        ``lambda`` in (0, 1], in the arrays' dtype.

    Returns
    -------
    tuple or None
        ``(U, D, theta)`` after the rows (new arrays), or None.
    """
    dtype = np.asarray(U).dtype
    if njit is None or dtype not in (np.float64, np.float32):
        return None
    if any(np.asarray(a).dtype != dtype for a in (D, theta, Phi, Y)):
        return None
    U, D, theta = (np.array(a, dtype) for a in (U, D, theta))
    lam = dtype.type(forgetting)
    b = np.empty(D.shape[0], dtype)
    for phi, y in zip(Phi, Y, strict=True):
        f = U.T @ phi
        _bierman(U, D, theta, f, y - phi @ theta, lam, b)
    return U, D, theta


def fixed_gain_block_compiled(theta, P, Phi, Y, forgetting: float = 1.0):
    """:func:`.rls.fixed_gain_block` compiled, bit for bit; None where it does not apply.

    Parameters
    ----------
    theta : ndarray, shape (q,) or (D, q)
        The estimate before the block.
    P : ndarray, shape (q, q) or (D, q, q)
        The fixed covariance matrix.
    Phi : ndarray, shape (N, q) or (D, N, q)
        The regressors, one row per sample.
    Y : ndarray, shape (N,) or (D, N)
        The targets.
    forgetting : float
        ``lambda`` in the gain's denominator.

    Returns
    -------
    ndarray or None
        The estimate after the block (shape of ``theta``); None if numba is missing, an
        array is not float64, ``q > 128`` or the shapes are not one drive's or one stack's.
    """
    if njit is None:
        return None
    arrays = (theta, P, Phi, Y)
    if any(np.asarray(a).dtype != np.float64 for a in arrays):
        return None
    single = np.ndim(theta) == 1
    theta, P, Phi, Y = (np.asarray(a)[None] if single else np.asarray(a) for a in arrays)
    if theta.ndim != 2:
        return None
    D, q = theta.shape
    N = Phi.shape[-2] if Phi.ndim == 3 else -1
    if q > MAX_PARAMETERS or P.shape != (D, q, q) or Phi.shape != (D, N, q) or Y.shape != (D, N):
        return None
    out = np.array(theta, np.float64)  # a copy, C-contiguous
    _fixed_gain(out, P, Phi, Y, float(forgetting))
    return out[0] if single else out
