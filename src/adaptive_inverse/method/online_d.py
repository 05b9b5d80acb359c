"""The trajectory's ``d`` chosen on-line from the running estimate (the paper's [14]).

Eq. (1) moves one track in ``2d`` samples: a small ``d`` asks the loop for a fast move, and
through the inverse for a large ``r``; a large ``d`` settles later but asks less.  The paper
fixes ``d = 3`` for its STW and cites the selection of ``d`` on-line for each unit as a next
step.  Here, after every seek, each candidate ``d`` is tried on the estimate itself: the
response the estimate ``B_hat / A_hat`` predicts for the inverse held next (eq. 9's ideal
response when the inverse is the estimate's own) to the command ``y_d`` of that ``d``, and its
settling time in the band (:func:`.settling.settling_time`); the next seek uses the smallest
``d`` whose predicted settling is shortest.

One function serves one drive and a batch of them (rows), so a drive's choice does not depend
on how many are simulated with it (:mod:`.filtering`).
"""

from __future__ import annotations

import numpy as np

from .filtering import command_steps, convolve_rows, impulse_responses, step_responses
from .settling import settling_time

__all__ = ["choose_d", "model_in_delay_form", "predicted_settling"]


def model_in_delay_form(B, A):
    """``B/A`` (descending powers, rows) as ``num/den`` in powers of ``z^-1`` (``den = A``
    monic, ``num`` delayed by the relative degree ``n - m``).

    Parameters
    ----------
    B : array_like, shape (m + 1,) or (D, m + 1)
        Numerator(s) ``b_0 .. b_m`` of the model(s), descending powers of ``z`` (eq. 3).
    A : array_like, shape (n + 1,) or (D, n + 1)
        Denominator(s), descending powers of ``z``, monic (eq. 6); not normalised here.

    Returns
    -------
    num, den : ndarray, shape (D, n + 1)
        Coefficients of ``z^0, z^-1, ..`` (one row for 1-D input): ``num`` is ``B`` after
        ``n - m`` leading zeros, ``den`` is ``A`` as float rows.
    """
    B, A = np.atleast_2d(np.asarray(B, float)), np.atleast_2d(np.asarray(A, float))
    num = np.zeros_like(A)
    num[:, A.shape[1] - B.shape[1] :] = B
    return num, A


def _length(c) -> np.ndarray:
    """Per row, the coefficient count without trailing zeros (the batch pads with them)."""
    nz = np.asarray(c) != 0.0
    return np.where(nz.any(axis=1), c.shape[1] - np.argmax(nz[:, ::-1], axis=1), 1)


def predicted_settling(B, A, num, den, d_values, N: int, window: float) -> np.ndarray:
    """Settling times (D, len(d_values)) the estimates ``B/A`` (rows) predict for the inverses
    ``num/den`` (rows, powers of ``z^-1``) held over a seek of ``N`` samples with each ``d``
    of ``d_values``; ``N`` where the prediction does not settle within the seek.

    For each row and ``d``, the predicted response is that of ``(B/A) (num/den)`` to eq. (1)'s
    command ``y_d`` of that ``d`` (:func:`.filtering.command_steps`), over ``N`` samples, and
    its settling time is :func:`.settling.settling_time` about the one-track target.  Rows are
    computed in groups of equal coefficient counts, trailing zeros dropped: a drive's numbers
    are the same alone and in a batch.

    Parameters
    ----------
    B, A : array_like, shape (m + 1,) and (n + 1,), or (D, m + 1) and (D, n + 1)
        The estimated closed-loop model(s), descending powers of ``z``, ``A`` monic
        (:func:`model_in_delay_form`).
    num, den : array_like, shape (L,) or (D, L)
        The inverse(s) held next, coefficients of ``z^0, z^-1, ..`` (as in
        :class:`.inversion.Inverse`); rows may be padded with trailing zeros.
    d_values : sequence of int
        The candidate half-durations ``d`` of eq. (1), samples.
    N : int
        Samples of one seek (``kf + 1``); the prediction's record length.
    window : float
        Half-width ``w`` of the settling band, tracks.

    Returns
    -------
    ndarray of int, shape (D, len(d_values))
        Predicted settling time ``t_s`` in samples for each row and each ``d`` (in the order
        of ``d_values``); ``N`` where the prediction is still outside the band at the last
        sample.
    """
    bn, an = model_in_delay_form(B, A)
    num, den = np.atleast_2d(np.asarray(num, float)), np.atleast_2d(np.asarray(den, float))
    ln, ld = _length(num), _length(den)
    out = np.empty((num.shape[0], len(d_values)), int)
    for key in sorted(set(zip(ln.tolist(), ld.tolist(), strict=True))):
        rows = (ln == key[0]) & (ld == key[1])
        cn = convolve_rows(bn[rows], num[rows, : key[0]])
        cd = convolve_rows(an[rows], den[rows, : key[1]])
        L = max(cn.shape[1], cd.shape[1])  # the filter's coefficients, both of length L
        cn = np.pad(cn, ((0, 0), (0, L - cn.shape[1])))
        cd = np.pad(cd, ((0, 0), (0, L - cd.shape[1])))
        h = impulse_responses(cn, cd, N)  # the same filter for every d: computed once
        # every d's predictions stacked (row by row, the same numbers as one d at a time)
        y = np.concatenate([step_responses(h, command_steps(int(d), N)) for d in d_values])
        st = settling_time(y, 1.0, window)
        out[rows] = np.where(st.censored, N, st.samples).reshape(len(d_values), -1).T
    return out


def choose_d(B, A, num, den, d_values, N: int, window: float) -> np.ndarray:
    """The smallest ``d`` of ``d_values`` whose predicted settling (:func:`predicted_settling`)
    is shortest, per row (D,).

    Parameters
    ----------
    B, A : array_like, shape (m + 1,) and (n + 1,), or (D, m + 1) and (D, n + 1)
        The estimated closed-loop model(s), descending powers of ``z``, ``A`` monic.
    num, den : array_like, shape (L,) or (D, L)
        The inverse(s) held next, coefficients of ``z^0, z^-1, ..``.
    d_values : sequence of int
        The candidate half-durations ``d`` of eq. (1), samples; sorted here, so ties go to
        the smallest.
    N : int
        Samples of one seek; the prediction's record length.
    window : float
        Half-width ``w`` of the settling band, tracks.

    Returns
    -------
    ndarray of int, shape (D,)
        The chosen ``d`` per row.
    """
    d_values = np.sort(np.asarray(d_values, int))
    pred = predicted_settling(B, A, num, den, d_values, N, window)
    return d_values[np.argmin(pred, axis=1)]  # argmin: the first, i.e. smallest, d
