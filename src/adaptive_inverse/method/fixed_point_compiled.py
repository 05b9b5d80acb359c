"""The fixed-point RLS of :class:`.fixed_point.FixedPointKernel` over a whole seek's rows,
compiled (numba): the same words, saturation count and lost updates as the numpy kernel's
``sample`` row by row, because every step is an exact integer operation whose result is defined
by the arithmetic itself (a product of words, an exact sum, one rounding to nearest with ties
towards ``+inf``, one saturation), not by the order it is done in.

Integers are int64.  A product of two words (``W <= 32``) fits (``< 2^62``); a sum of products
is held as the accumulator pair ``(hi, lo)`` with value ``2^16 hi + lo``, one factor split
into 16-bit halves (:func:`.fixed_point.accumulate`), which no sum of at most 256 products of
32-bit words overflows.  Where a left shift would leave int64 the result is known to saturate,
and is saturated (:func:`_round_word`).  :func:`compiled_block` declines (returns None) what it
cannot do exactly in int64 -- a reciprocal's scale ``f_rec + f_den`` outside ``-31 .. 60`` or
more than 256 parameters -- and the numpy kernel runs instead.

``tests/method/test_fixed_point.py`` compares both kernels on every word, on rows that
saturate, lose updates and forget, value for value and count for count.
"""

from __future__ import annotations

import numpy as np

__all__ = ["compiled_block", "available"]

try:  # numba is in the lock; without it the numpy kernel runs (same words, slower)
    from numba import njit
except ImportError:  # pragma: no cover - the lock installs numba
    njit = None

_SPLIT = 16
_MASK = (1 << _SPLIT) - 1
_TWO_45 = 1 << 45


def available() -> bool:
    """Whether the compiled kernel can run (numba imported)."""
    return njit is not None


def _clip(v, wlo, whi):
    """``v`` saturated to ``wlo .. whi``; returns ``(word, clipped)``."""
    if v > whi:
        return whi, 1
    if v < wlo:
        return wlo, 1
    return v, 0


def _round_word(t, s, wlo, whi):
    """``sat(round(t / 2^s))`` for ``|t| < 2^62``, ties towards ``+inf`` (``s > 0``), exact
    left shift (``s <= 0``), saturated to ``wlo .. whi``; returns ``(word, clipped)``."""
    if s > 62:  # |t| < 2^62 <= 2^(s - 1): rounds to 0
        v = 0
    elif s > 0:
        v = (t + (1 << (s - 1))) >> s
    elif s == 0:
        v = t
    else:  # t 2^-s: saturated where it would leave the word (and int64)
        k = -s
        if t == 0:
            v = 0
        elif k >= 32:
            return (whi, 1) if t > 0 else (wlo, 1)
        elif t > (whi >> k):
            return whi, 1
        elif t < -((-wlo) >> k):
            return wlo, 1
        else:
            v = t << k
    return _clip(v, wlo, whi)


def _acc_word(hi, lo, s, wlo, whi):
    """:func:`.fixed_point.store` of one accumulator pair: ``sat(round((2^16 hi + lo) / 2^s))``
    exactly; returns ``(word, clipped)``."""
    t_hi = hi + (lo >> _SPLIT)  # total = 2^16 t_hi + t_lo, 0 <= t_lo < 2^16
    t_lo = lo & _MASK
    if s > _SPLIT:  # t_lo cannot carry past a multiple of 2^s: round t_hi by s - 16
        return _round_word(t_hi, s - _SPLIT, wlo, whi)
    if s == _SPLIT:
        return _clip(t_hi + ((t_lo + (1 << (_SPLIT - 1))) >> _SPLIT), wlo, whi)
    if t_hi >= _TWO_45:  # |total| >= 2^61 - 2^16: saturates at any s < 16
        return whi, 1
    if t_hi <= -_TWO_45:
        return wlo, 1
    return _round_word(t_hi * (1 << _SPLIT) + t_lo, s, wlo, whi)


def _block(theta, P, Phi, Y, f, lam, inv_lam, has_inv, f_lam, wlo, whi, update_p):
    """Rows of eq. (14)-(16) (``update_p``) or (14)-(15) on words; ``theta`` and ``P`` are
    updated in place.  ``f``: the binary points in the order of
    :data:`.fixed_point.QUANTITIES` (phi, theta, P, Pphi, den, rec, k, e).  Returns
    ``(saturations, lost updates)``."""
    f_phi, f_theta, f_p, f_pphi, f_den, f_rec, f_k, f_e = f
    q = theta.shape[0]
    count = 0
    lost = 0
    pphi = np.empty(q, np.int64)
    k = np.empty(q, np.int64)
    dp = np.empty((q, q), np.int64)
    s_pphi = f_p + f_phi - f_pphi
    s_den = f_phi + f_pphi - f_den
    s_k = f_pphi + f_rec - f_k
    s_e = f_phi + f_theta - f_e
    s_th = f_k + f_e - f_theta
    s_dp = f_k + f_pphi - f_p
    e_rec = f_rec + f_den
    for r in range(Phi.shape[0]):
        phi = Phi[r]
        # P phi, stored
        for i in range(q):
            hi = 0
            lo = 0
            for j in range(q):
                hi += P[i, j] * (phi[j] >> _SPLIT)
                lo += P[i, j] * (phi[j] & _MASK)
            pphi[i], c = _acc_word(hi, lo, s_pphi, wlo, whi)
            count += c
        # the denominator lambda + phi^T (P phi), stored, then saturated with lambda
        hi = 0
        lo = 0
        for j in range(q):
            hi += phi[j] * (pphi[j] >> _SPLIT)
            lo += phi[j] * (pphi[j] & _MASK)
        d, c = _acc_word(hi, lo, s_den, wlo, whi)
        count += c
        den, c = _clip(lam + d, wlo, whi)
        count += c
        if den <= 0:  # P not positive definite in the words: the update is skipped
            lost += 1
            continue
        # the reciprocal round(2^f_rec / (den 2^-f_den)), ties up
        if e_rec >= 0:
            num = np.int64(1) << e_rec
            dd = den
        else:
            num = np.int64(1)
            dd = den << (-e_rec)
        rec, c = _clip((2 * num + dd) // (2 * dd), wlo, whi)
        count += c
        for i in range(q):  # the gain, eq. (15)
            k[i], c = _round_word(pphi[i] * rec, s_k, wlo, whi)
            count += c
        # the error y - phi^T theta (y aligned in the accumulator), stored
        hi = 0
        lo = 0
        for j in range(q):
            hi -= phi[j] * (theta[j] >> _SPLIT)
            lo -= phi[j] * (theta[j] & _MASK)
        if f_theta >= _SPLIT:
            hi += Y[r] << (f_theta - _SPLIT)
        else:
            lo += Y[r] << f_theta
        e, c = _acc_word(hi, lo, s_e, wlo, whi)
        count += c
        for i in range(q):  # eq. (14)
            x, c = _round_word(k[i] * e, s_th, wlo, whi)
            count += c
            theta[i], c = _clip(theta[i] + x, wlo, whi)
            count += c
        if not update_p:
            continue
        # eq. (16) on the upper triangle, mirrored; every product is stored (and counted)
        for i in range(q):
            for j in range(q):
                dp[i, j], c = _round_word(k[i] * pphi[j], s_dp, wlo, whi)
                count += c
        for i in range(q):
            for j in range(q):
                sub = dp[i, j] if i <= j else dp[j, i]
                P[i, j], c = _clip(P[i, j] - sub, wlo, whi)
                count += c
        if has_inv:
            for i in range(q):
                for j in range(q):
                    P[i, j], c = _round_word(P[i, j] * inv_lam, f_lam, wlo, whi)
                    count += c
    return count, lost


if njit is not None:  # compiled at the first call, then cached beside this file
    _clip = njit(cache=True)(_clip)
    _round_word = njit(cache=True)(_round_word)
    _acc_word = njit(cache=True)(_acc_word)
    _block = njit(cache=True)(_block)


def compiled_block(theta, P, Phi, Y, binary_points, lam, inv_lam, f_lam, word, update_p=True):
    """:meth:`.fixed_point.FixedPointKernel.block` (``update_p``) or its rows with ``P`` held,
    compiled; None where it cannot be done exactly in int64 (the numpy kernel then runs).

    Parameters
    ----------
    theta : array_like of int64, shape (q,)
        The estimate's words.
    P : array_like of int64, shape (q, q)
        The covariance's words (held when ``update_p`` is false).
    Phi : array_like of int64, shape (N, q)
        The rows' regressor words.
    Y : array_like of int64, shape (N,)
        The rows' target words.
    binary_points : sequence of int
        The binary points of the quantities, in the order of
        :data:`.fixed_point.QUANTITIES` (phi, theta, P, Pphi, den, rec, k, e).
    lam : int
        ``lambda`` in the denominator's format.
    inv_lam : int or None
        ``1 / lambda`` in its own format (None for ``lambda = 1``).
    f_lam : int
        ``1 / lambda``'s binary point.
    word : WordFormat
        The word (``lo``, ``hi``).
    update_p : bool
        Eq. (16) after each row (the covariance form); false: ``P`` held.

    Returns
    -------
    tuple or None
        ``(theta, P, saturations, lost)``: the words after the rows (new arrays) and the
        counts the rows added; None if the compiled kernel does not apply.
    """
    if njit is None:
        return None
    f = tuple(int(b) for b in binary_points)
    theta = np.array(theta, np.int64)
    P = np.array(P, np.int64)
    if not -31 <= f[5] + f[4] <= 60 or theta.shape[0] > 256 or word.word_bits > 32:
        return None
    Phi = np.ascontiguousarray(Phi, np.int64)
    Y = np.ascontiguousarray(Y, np.int64)
    inv = 0 if inv_lam is None else int(inv_lam)
    count, lost = _block(
        theta,
        P,
        Phi,
        Y,
        f,
        int(lam),
        inv,
        inv_lam is not None,
        int(f_lam),
        int(word.lo),
        int(word.hi),
        bool(update_p),
    )
    return theta, P, int(count), int(lost)
