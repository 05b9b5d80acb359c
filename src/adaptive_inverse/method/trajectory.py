"""Desired output trajectory, eq. (1): double integral of a bang-bang pulse."""

from __future__ import annotations

import numpy as np

__all__ = ["desired_trajectory"]


def desired_trajectory(d: int, length: int | None = None) -> np.ndarray:
    """Samples of the desired single-track trajectory ``y_d(k)`` of eq. (1).

    ``Y_D(z) = (1/(2 d^2)) (z+1)/(z-1) (sum_{i<d} z^i)^2 / z^{2d-1}``: the
    sampled double integral of an acceleration pulse of ``d`` samples up and
    ``d`` samples down, moving one track in ``2d`` samples.

    Parameters
    ----------
    d : int
        Half-duration of the pulse in samples (``d >= 1``, taken as ``int(d)``); the paper
        uses 3.
    length : int, optional
        Number of samples returned, ``k = 0 .. length-1``; default ``2d+1``.
        Samples from ``k = 2d`` on are exactly 1.

    Returns
    -------
    ndarray, shape (length,)
        ``y_d(k)`` in tracks; ``y_d(0) = 0`` is the command sample.
        For ``d = 3``: ``18 y_d = 0, 1, 4, 9, 14, 17, 18, 18, ...``.

    Raises
    ------
    ValueError
        If ``d < 1`` or ``length < 1``.
    """
    d = int(d)
    if d < 1:
        raise ValueError(f"d must be a positive integer, got {d}")
    if length is None:
        length = 2 * d + 1
    if length < 1:
        raise ValueError("length must be >= 1")
    ones = np.ones(d)
    # (z+1)(sum z^i)^2 / z^{2d-1}: coefficients of z^0, z^-1, ..., z^-(2d-1)
    c = np.convolve([1.0, 1.0], np.convolve(ones, ones))
    # times z^-1/(1 - z^-1): one delay, then a running sum
    y = np.zeros(length)
    incr = np.zeros(length)
    n = min(c.size, length - 1)
    incr[1 : 1 + n] = c[:n]
    y = np.cumsum(incr) / (2.0 * d * d)
    y[2 * d :] = 1.0  # exact (removes summation round-off)
    return y
