"""The RLS prefilters of Fig. 6 (Section V-B) as block maps with a running state.

The low-pass filters on ``r`` and ``y`` run continuously over the seeks on
the absolute signals.  A fixed linear filter over a block of ``N`` samples is
two matrices (:func:`filter_maps`), so each seek's filtering of both signals
is one matrix product.  :class:`NoPrefilter` is the baseline's "LPFs set to
1" (Section V-A).
"""

from __future__ import annotations

import numpy as np


def filter_maps(sos, n_samples: int):
    """``scipy.signal.sosfilt`` over a block as two matrices.

    ``sos``: second-order sections (``(n_sections, 6)``).  For ``u = [zi; x]`` (the
    sections' initial states, transposed direct form II, flattened; then ``n_samples``
    inputs): ``sosfilt(sos, x, zi=zi) == (out @ u, state @ u)``.  A block of a fixed linear
    filter is one matrix-vector product.  Sections, not one polynomial: a high-order
    Butterworth at a low corner as ``(b, a)`` has poles outside the unit circle from
    round-off alone (order 8 at 25 Hz, T = 68 us: |p| = 1.0127), as sections it has the
    design's.
    """
    from scipy import signal

    sos = np.atleast_2d(np.asarray(sos, float))
    sections = sos.shape[0]
    nz = 2 * sections
    dim = nz + n_samples
    out = np.empty((n_samples, dim))
    state = np.empty((nz, dim))
    for c in range(dim):
        e = np.zeros(dim)
        e[c] = 1.0
        yc, zc = signal.sosfilt(sos, e[nz:], zi=e[:nz].reshape(sections, 2))
        out[:, c], state[:, c] = yc, zc.ravel()
    return out, state


#: The least fraction of a step the prefilter must pass within one seek (from rest): below
#: it the filtered regressors of a seek vary by less than a millionth of the seek's motion
#: (a 1-track seek at 2000 counts per track: 2e-3 counts on positions of ~2e6 counts),
#: and RLS fits round-off.
MIN_SEEK_STEP = 1e-6


def seek_step(order: int, corner_hz: float, dt: float, n_samples: int) -> float:
    """The prefilter's step response, from rest, at the end of one seek of ``n_samples``."""
    from scipy import signal

    sos = signal.butter(order, corner_hz, fs=1.0 / dt, output="sos")
    return float(signal.sosfilt(sos, np.ones(n_samples))[-1])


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

        self.sos = signal.butter(order, corner_hz, fs=1.0 / dt, output="sos")
        out, state = filter_maps(self.sos, n_samples)
        self._out_T, self._state_T = out.T.copy(), state.T.copy()
        zi0 = signal.sosfilt_zi(self.sos).ravel()  # at rest at a unit input, per section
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
