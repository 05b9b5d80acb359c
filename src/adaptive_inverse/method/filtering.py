"""Arithmetic shared by the single-drive seek loop and the batched one
(:mod:`~adaptive_inverse.stw.batched`).

Both loops compute these with the same operations in the same order, on a
(D, ...) stack of drives (D = 1 for the single-drive loop), so a drive's
numbers do not depend on how many drives are simulated with it:

* :func:`convolve_rows` -- polynomial products (the inverses' numerators and
  denominators), summed in a fixed order (``numpy.convolve`` may use a BLAS dot
  whose summation order is its own);
* :func:`impulse_responses` and :func:`step_contributions` -- a held inverse's
  response to the seek command ``y_d`` over its carried tail
  (:class:`~adaptive_inverse.stw.seeks.SeekCommand`):
  the impulse response from powers of the inverse's companion matrix by repeated
  doubling, convolved with the increments of ``y_d`` and summed.  Equal to
  ``scipy.signal.lfilter(num, den, y_d)`` to round-off (tested).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .compiled import wanted

__all__ = [
    "command_steps",
    "convolve_rows",
    "impulse_responses",
    "step_contributions",
    "step_responses",
    "trajectory_steps",
]


def convolve_rows(a, b) -> np.ndarray:
    """Row-wise ``numpy.convolve`` of (D, la) and (D, lb) (or 1-D ``a``, ``b``): output ``k``
    is ``sum_i a[i] b[k - i]`` added in increasing ``i`` from 0.0.

    Parameters
    ----------
    a : array_like, shape (D, la) or (la,)
        The first polynomials' coefficients, one row per drive.
    b : array_like, shape (D, lb) or (lb,)
        The second polynomials' coefficients (broadcast against ``a``'s leading axes).

    Returns
    -------
    ndarray, shape (D, la + lb - 1) or (la + lb - 1,)
        The products' coefficients, in float64.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    la, lb = a.shape[-1], b.shape[-1]
    if lb == 1:  # 0.0 + a[i] b[0] is a[i] b[0]
        return a * b[..., :1]
    out = np.zeros((*a.shape[:-1], la + lb - 1))
    for i in range(la):
        out[..., i : i + lb] += a[..., i, None] * b
    return out


def impulse_responses(
    num: np.ndarray, den: np.ndarray, K: int, compiled: bool | None = None
) -> np.ndarray:
    """The first ``K`` samples (D, K) of the impulse responses of the filters ``num/den``
    (D, L) in powers of ``z^-1`` (``den[:, 0] = 1``): ``h(0) = b_0``,
    ``h(k) = c Ac^(k-1) e_1`` with the companion matrix ``Ac`` of ``den`` and
    ``c = b[1:] - b_0 a[1:]``; the powers by repeated doubling, one matrix product per row
    of the stack (the same call for a row whatever the stack's length).

    Parameters
    ----------
    num : ndarray, shape (D, L)
        Numerators, coefficients of ``z^0, z^-1, ...``.
    den : ndarray, shape (D, L)
        Denominators, same layout, ``den[:, 0] = 1`` (not checked).
    K : int
        Number of samples of each impulse response (``>= 1``).
    compiled : bool or None
        Run :func:`.blas_kernels.impulse_responses` (the same matrix products, numpy's own
        BLAS calls made from compiled code: the same bits) where it is available; false:
        numpy, the reference; None: where the process runs compiled kernels
        (:func:`.compiled.wanted`).

    Returns
    -------
    ndarray, shape (D, K)
        ``h(0) .. h(K-1)`` of each filter.
    """
    if wanted(compiled):
        h = _kernels().impulse_responses(num, den, K)
        if h is not None:
            return h
    h, start = _companion_start(num, den, K)
    if start is None:
        return h
    c, AcT, W = start
    # rows of W: (Ac^j e_1)^T, j = 0 .. K-2, and W[:, w + i] = W[:, i] (Ac^w)^T
    w, PT = 1, AcT
    while w < K - 1:
        step = min(w, K - 1 - w)
        np.matmul(W[:, :step], PT, out=W[:, w : w + step])
        w += step
        if w < K - 1:
            PT = _rowmat(PT, PT)
    h[:, 1:] = _rowmat(W, c[:, :, None])[:, :, 0]
    return h


def _companion_start(num: np.ndarray, den: np.ndarray, K: int):
    """What :func:`impulse_responses` starts from: ``h`` (D, K) with ``h(0) = b_0`` (and the
    rest zero for a filter without state or ``K = 1``, returned with None), else with
    ``(c, Ac^T, W)``: ``c = b[1:] - b_0 a[1:]``, the companion matrices transposed (D, q, q) and
    ``W`` (D, K-1, q) with its first row ``e_1``, the other rows to be filled."""
    D, L = den.shape
    h = np.empty((D, K))
    h[:, 0] = num[:, 0]
    if L == 1 or K == 1:
        h[:, 1:] = 0.0
        return h, None
    q = L - 1
    c = num[:, 1:] - num[:, :1] * den[:, 1:]
    AcT = np.empty((D, q, q))
    AcT[:] = _shift(q)
    AcT[:, :, 0] = -den[:, 1:]
    W = np.empty((D, K - 1, q))
    W[:, 0] = _unit(q)
    return h, (c, AcT, W)


@lru_cache(maxsize=16)
def _shift(q: int) -> np.ndarray:
    """The companion matrix's transposed shift part: ones above the diagonal."""
    m = np.eye(q, k=1)
    m.setflags(write=False)
    return m


@lru_cache(maxsize=16)
def _unit(q: int) -> np.ndarray:
    e = np.zeros(q)
    e[0] = 1.0
    e.setflags(write=False)
    return e


def _kernels():
    """:mod:`.blas_kernels`, imported at the first compiled call (numba's import and cache
    load are paid only by the processes that use it)."""
    from . import blas_kernels

    return blas_kernels


def _rowmat(X, M):
    """``X @ M`` for stacks (D, r, q) @ (D, q, k): one matrix product per row of the
    stack, the same call for the same data whatever the stack's length."""
    return np.matmul(X, M)


def trajectory_steps(yd) -> list[tuple[int, float]]:
    """The nonzero increments ``(k, y_d(k) - y_d(k-1))`` of a seek command.

    Parameters
    ----------
    yd : array_like, shape (K,)
        The command ``y_d(k)`` (tracks), ``k = 0 .. K-1``; ``y_d(-1) = 0``.

    Returns
    -------
    list of (int, float)
        Sample index and increment (tracks) of every nonzero increment, in increasing ``k``.
    """
    dyd = np.diff(np.asarray(yd, float), prepend=0.0)
    return [(int(k), float(dyd[k])) for k in np.flatnonzero(dyd)]


@lru_cache(maxsize=64)
def command_steps(d: int, K: int) -> tuple[tuple[int, float], ...]:
    """:func:`trajectory_steps` of eq. (1)'s ``y_d`` with ``d`` over ``K`` samples, computed
    once per ``(d, K)``: the seek loops ask for it at every seek that changes ``d``.

    Parameters
    ----------
    d : int
        Half-duration (samples) of eq. (1)'s acceleration pulse.
    K : int
        Number of samples of ``y_d`` (the seek's length).

    Returns
    -------
    tuple of (int, float)
        The increments (:func:`trajectory_steps`), as a tuple (cached; do not modify).
    """
    from .trajectory import desired_trajectory

    return tuple(trajectory_steps(desired_trajectory(int(d), K)))


def step_contributions(
    num: np.ndarray, den: np.ndarray, steps, K: int, compiled: bool | None = None
) -> np.ndarray:
    """The responses (D, K) of the filters ``num/den`` (D, L) to the command whose
    increments are ``steps`` (:func:`trajectory_steps`): its impulse responses
    convolved with the increments, then summed over time.

    Parameters
    ----------
    num, den : ndarray, shape (D, L)
        The filters (:func:`impulse_responses`), coefficients of ``z^0, z^-1, ...``,
        ``den[:, 0] = 1``.
    steps : iterable of (int, float)
        The command's increments ``(k, y_d(k) - y_d(k-1))`` (:func:`trajectory_steps`,
        :func:`command_steps`), each with ``0 <= k < K``.
    K : int
        Number of samples of the responses.
    compiled : bool or None
        Whether the responses run compiled (:func:`impulse_responses`' and
        :func:`step_responses`' ``compiled``: the same bits); None: the process's choice.

    Returns
    -------
    ndarray, shape (D, K)
        Each filter's response to the command, ``lfilter(num, den, y_d)`` to round-off.
    """
    compiled = wanted(compiled)  # one choice for both steps
    return step_responses(impulse_responses(num, den, K, compiled), steps, compiled)


def step_responses(h: np.ndarray, steps, compiled: bool | None = None) -> np.ndarray:
    """The responses (D, K) of filters with impulse responses ``h`` (D, K) to the command
    whose increments are ``steps``: :func:`step_contributions` after its
    :func:`impulse_responses`, for a caller that tries several commands on the same filters.

    Parameters
    ----------
    h : ndarray, shape (D, K)
        The filters' impulse responses (:func:`impulse_responses`).
    steps : sequence of (int, float)
        The command's increments ``(k, y_d(k) - y_d(k-1))``, each with ``0 <= k < K``.
    compiled : bool or None
        Run :func:`.blas_kernels.step_responses` (the same products and sums, compiled) where
        numba is available; false: numpy, the reference; None: where the process runs
        compiled kernels (:func:`.compiled.wanted`).

    Returns
    -------
    ndarray, shape (D, K)
        Each filter's response to the command.
    """
    if wanted(compiled):
        g = _kernels().step_responses(h, steps)
        if g is not None:
            return g
    K = h.shape[1]
    g = np.zeros_like(h)
    for lag, step in steps:
        g[:, lag:] += step * h[:, : K - lag]
    return np.cumsum(g, axis=1)
