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

from .filtering import command_steps, convolve_rows, step_contributions
from .settling import settling_time


def model_in_delay_form(B, A):
    """``B/A`` (descending powers, rows) as ``num/den`` in powers of ``z^-1`` (``den = A``
    monic, ``num`` delayed by the relative degree ``n - m``)."""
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
    of ``d_values``; ``N`` where the prediction does not settle within the seek.  Rows are
    computed in groups of equal coefficient counts, trailing zeros dropped: a drive's numbers
    are the same alone and in a batch."""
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
        for j, d in enumerate(d_values):
            y = step_contributions(cn, cd, command_steps(int(d), N), N)
            st = settling_time(y, 1.0, window)
            out[rows, j] = np.where(st.censored, N, st.samples)
    return out


def choose_d(B, A, num, den, d_values, N: int, window: float) -> np.ndarray:
    """The smallest ``d`` of ``d_values`` whose predicted settling (:func:`predicted_settling`)
    is shortest, per row (D,)."""
    d_values = np.sort(np.asarray(d_values, int))
    pred = predicted_settling(B, A, num, den, d_values, N, window)
    return d_values[np.argmin(pred, axis=1)]  # argmin: the first, i.e. smallest, d
