"""The RLS prefilters of Fig. 6 (Section V-B) as block maps with a running state.

The low-pass filters on ``r`` and ``y`` run continuously over the seeks on
the absolute signals.  A fixed linear filter over a block of ``N`` samples is
two matrices (:func:`filter_maps`), so each seek's filtering of both signals
is one matrix product.  :class:`NoPrefilter` is the baseline's "LPFs set to
1" (Section V-A).
"""

from __future__ import annotations

import numpy as np


def filter_maps(b, a, n_samples: int):
    """``scipy.signal.lfilter`` over a block as two matrices.

    For ``u = [zi; x]`` (initial state of the transposed direct form II, then
    ``n_samples`` inputs): ``lfilter(b, a, x, zi=zi) == (out @ u, state @ u)``.
    A block of a fixed linear filter is one matrix-vector product.
    """
    from scipy import signal

    nz = max(len(a), len(b)) - 1
    dim = nz + n_samples
    out = np.empty((n_samples, dim))
    state = np.empty((nz, dim))
    for c in range(dim):
        e = np.zeros(dim)
        e[c] = 1.0
        yc, zc = signal.lfilter(b, a, e[nz:], zi=e[:nz])
        out[:, c], state[:, c] = yc, zc
    return out, state


class NoPrefilter:
    """The signals unfiltered, as absolute positions."""

    def __call__(self, y, r, start: float) -> np.ndarray:
        """``(2, N)`` (or ``(D, 2, N)`` for stacks of drives): ``y`` and ``r`` of one seek,
        absolute (seek start ``start``)."""
        return np.stack((y, r), axis=-2) + start


class ButterworthPrefilter:
    """Butterworth low-pass of ``order`` at ``corner_hz`` on ``y`` and ``r`` (Section V-B).

    The filter state is at rest at position ``rest`` before the first seek
    and carries over from seek to seek.  ``n_drives``: one state per drive of a
    batch (:mod:`.batched`), the signals then ``(D, N)``.
    """

    def __init__(
        self,
        order: int,
        corner_hz: float,
        dt: float,
        n_samples: int,
        rest: float,
        n_drives: int | None = None,
    ):
        from scipy import signal

        b, a = signal.butter(order, corner_hz, fs=1.0 / dt)
        out, state = filter_maps(b, a, n_samples)
        self._out_T, self._state_T = out.T.copy(), state.T.copy()
        zi0 = signal.lfilter_zi(b, a)
        self._nz = zi0.size
        batch = () if n_drives is None else (n_drives,)
        self._z = np.broadcast_to(np.vstack((zi0, zi0)) * rest, (*batch, 2, zi0.size)).copy()
        self._in = np.empty((*batch, 2, self._nz + n_samples))

    def __call__(self, y, r, start: float) -> np.ndarray:
        """``(2, N)`` (or ``(D, 2, N)``): ``y`` and ``r`` of one seek, absolute, filtered
        (one product for both)."""
        u = self._in
        u[..., : self._nz] = self._z
        u[..., 0, self._nz :] = y + start
        u[..., 1, self._nz :] = r + start
        self._z = u @ self._state_T
        return u @ self._out_T
