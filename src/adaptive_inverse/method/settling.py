"""Settling time (Section I) and periodicity measures."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "Settling",
    "periodic_amplitude",
    "periodicity_peak_ratio",
    "settling_time",
    "summarise",
]


@dataclass(frozen=True)
class Settling:
    """Settling times of one or many responses.

    Attributes
    ----------
    samples : ndarray of int
        ``t_s`` in samples: the last index ``k`` with ``|y(k) - target| > w``
        (``k = 0`` is the command sample); ``-1`` when the response never
        leaves the band.  For a censored response the value is the last
        index of the record, a lower bound.
    censored : ndarray of bool
        True where the response is still outside the band at the last
        sample: it did not settle within the record.
    """

    samples: np.ndarray
    censored: np.ndarray


def settling_time(y, target=1.0, window: float = 0.05) -> Settling:
    """Settling time of responses ``y`` (..., N) with band ``|y - target| <= w``.

    Parameters
    ----------
    y : array_like, shape (..., N)
        Measured position relative to the seek start (tracks).
    target : float or array_like broadcastable to ``y[..., 0]``
        Final position (tracks); 1 for a single-track seek.
    window : float
        Half-width ``w`` of the settling band (tracks), ``w > 0``.

    Returns
    -------
    Settling
        ``samples`` and ``censored`` of shape ``y.shape[:-1]``.  A NaN sample counts as
        outside the band.

    Raises
    ------
    ValueError
        If ``window <= 0`` (or NaN), or ``y`` is a scalar or has no samples.
    """
    if not window > 0:
        raise ValueError(f"settling window must be > 0, got {window}")
    y = np.asarray(y, float)
    if y.ndim == 0 or y.shape[-1] == 0:
        raise ValueError(
            f"settling_time needs responses with at least one sample, got shape {y.shape}"
        )
    N = y.shape[-1]
    # NaN is outside the band: "not (inside)", since every comparison with NaN is False
    outside = ~(np.abs(y - np.asarray(target, float)[..., None]) <= window)
    any_out = outside.any(axis=-1)
    last = N - 1 - np.argmax(outside[..., ::-1], axis=-1)
    samples = np.where(any_out, last, -1).astype(int)
    censored = outside[..., -1]
    return Settling(samples=samples, censored=censored)


def periodic_amplitude(x, period: float, axis: int = -1) -> np.ndarray:
    """Amplitude of the sinusoid of the given period (in samples) in ``x``.

    Least-squares fit of ``c + a cos(2 pi k/period) + b sin(2 pi k/period)``
    (``k = 0, 1, ..`` along ``axis``); returns ``sqrt(a^2 + b^2)``.

    Parameters
    ----------
    x : array_like
        The signal(s), sampled along ``axis``.
    period : float
        The sinusoid's period, samples.
    axis : int
        The axis of ``x`` along which it is sampled.

    Returns
    -------
    ndarray
        The amplitude, in the units of ``x``, of each signal: ``x``'s shape without ``axis``
        (a 0-d array for a 1-D ``x``).
    """
    x = np.moveaxis(np.asarray(x, float), axis, -1)
    k = np.arange(x.shape[-1])
    w = 2 * np.pi * k / period
    X = np.column_stack([np.ones_like(w), np.cos(w), np.sin(w)])
    coef, *_ = np.linalg.lstsq(X, x.reshape(-1, x.shape[-1]).T, rcond=None)
    amp = np.hypot(coef[1], coef[2])
    return amp.reshape(x.shape[:-1])


def periodicity_peak_ratio(x, period: float) -> float:
    """Power at ``1/period`` cycles/sample over the median power of the others.

    ``x`` is demeaned, and its periodogram is evaluated on the FFT grid of
    the record plus the exact frequency ``1/period``.  "The others" are the FFT grid's
    nonzero frequencies more than ``1.5 / N`` cycles/sample from ``1/period``.

    Parameters
    ----------
    x : array_like, shape (N,)
        The signal, one record.
    period : float
        The period tested, samples.

    Returns
    -------
    float
        The ratio (dimensionless); large when ``x`` holds a sinusoid of that period.
    """
    x = np.asarray(x, float)
    x = x - x.mean()
    N = x.size
    k = np.arange(N)
    f0 = 1.0 / period
    p0 = np.abs(np.sum(x * np.exp(-2j * np.pi * f0 * k))) ** 2
    spec = np.abs(np.fft.rfft(x)) ** 2
    freqs = np.fft.rfftfreq(N)
    others = spec[(freqs > 0) & (np.abs(freqs - f0) > 1.5 / N)]
    return float(p0 / np.median(others))


def summarise(settling, censored) -> dict:
    """Summary statistics of per-seek settling times (samples).

    ``std`` is the sample standard deviation (``ddof = 1``).  Censored seeks
    (not settled within the record) enter with their lower bound and are
    counted in ``censored``.

    Parameters
    ----------
    settling : array_like of int
        Settling time ``t_s`` of each seek, samples (:attr:`Settling.samples`).
    censored : array_like of bool
        Which seeks did not settle within the record (:attr:`Settling.censored`).

    Returns
    -------
    dict
        ``n_seeks``, ``mean``, ``std`` (NaN for a single seek), ``median``, ``p90`` (the 90th
        percentile), ``max`` (int), ``censored`` (the count) and ``fraction_above_40`` (the
        fraction of seeks with ``t_s > 40`` samples).

    Raises
    ------
    ValueError
        If there are no settling times.
    """
    ts = np.asarray(settling, float)
    if ts.size == 0:
        raise ValueError("summarise needs at least one settling time")
    return {
        "n_seeks": int(ts.size),
        "mean": float(ts.mean()),
        "std": float(ts.std(ddof=1)) if ts.size > 1 else float("nan"),
        "median": float(np.median(ts)),
        "p90": float(np.percentile(ts, 90)),
        "max": int(ts.max()),
        "censored": int(np.sum(censored)),
        "fraction_above_40": float(np.mean(ts > 40)),
    }
