"""The RLS prefilters of Fig. 6 (Section V-B) as block maps with a running state.

The low-pass filters on ``r`` and ``y`` run continuously over the seeks on
the absolute signals.  A fixed linear filter over a block of ``N`` samples is
two matrices (:func:`filter_maps`), so each seek's filtering of both signals
is one matrix product.  :class:`NoPrefilter` is the baseline's "LPFs set to
1" (Section V-A).
"""

from __future__ import annotations

import numpy as np

__all__ = ["ButterworthPrefilter", "MIN_SEEK_STEP", "NoPrefilter", "filter_maps", "seek_step"]


def filter_maps(sos, n_samples: int):
    """``scipy.signal.sosfilt`` over a block as two matrices.

    For ``u = [zi; x]`` (the sections' initial states, transposed direct form II, flattened;
    then ``n_samples`` inputs): ``sosfilt(sos, x, zi=zi) == (out @ u, state @ u)``.  A block
    of a fixed linear filter is one matrix-vector product.  Sections, not one polynomial: a
    high-order Butterworth at a low corner as ``(b, a)`` has poles outside the unit circle
    from round-off alone (order 8 at 25 Hz, T = 68 us: |p| = 1.0127), as sections it has the
    design's.  The matrices are built column by column, one ``sosfilt`` of each unit vector.

    Parameters
    ----------
    sos : array_like, shape (n_sections, 6)
        Second-order sections, as ``scipy.signal`` designs them (``output="sos"``).
    n_samples : int
        Length ``N`` of the block, samples.

    Returns
    -------
    out : ndarray, shape (n_samples, 2 n_sections + n_samples)
        Maps ``u`` to the block's filtered output.
    state : ndarray, shape (2 n_sections, 2 n_sections + n_samples)
        Maps ``u`` to the sections' final states (flattened as ``zi``).
    """
    from .libraries import scipy_signal

    signal = scipy_signal()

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
    """The prefilter's step response, from rest, at the end of one seek of ``n_samples``.

    Parameters
    ----------
    order : int
        Order of the Butterworth low-pass (Section V-B).
    corner_hz : float
        Its corner frequency, Hz.
    dt : float
        Sample time, seconds.
    n_samples : int
        Samples of one seek.

    Returns
    -------
    float
        The filter's response to a unit step from zero state at sample ``n_samples - 1``:
        the fraction of a step passed within the seek (compared with :data:`MIN_SEEK_STEP`).
    """
    from .libraries import scipy_signal

    signal = scipy_signal()

    sos = signal.butter(order, corner_hz, fs=1.0 / dt, output="sos")
    return float(signal.sosfilt(sos, np.ones(n_samples))[-1])


class NoPrefilter:
    """The signals unfiltered, as absolute positions."""

    def __call__(self, y, r, start: float) -> np.ndarray:
        """``(2, N)`` (or ``(D, 2, N)`` for stacks of drives): ``y`` and ``r`` of one seek,
        absolute (seek start ``start``).

        Parameters
        ----------
        y, r : ndarray, shape (N,) or (D, N)
            Output and input of one seek relative to its start, tracks.
        start : float
            Absolute position of the seek start, tracks; added to both.
        """
        return np.stack((y, r), axis=-2) + start


class ButterworthPrefilter:
    """Butterworth low-pass of ``order`` at ``corner_hz`` on ``y`` and ``r`` (Section V-B).

    The filter state is at rest at position ``rest`` before the first seek
    and carries over from seek to seek.  The same filter runs on both signals, each with its
    own state; a seek is one matrix product (:func:`filter_maps`).

    Parameters
    ----------
    order : int
        Order of the Butterworth low-pass.
    corner_hz : float
        Its corner frequency, Hz.
    dt : float
        Sample time, seconds.
    n_samples : int
        Samples ``N`` of every seek (the block length of each call).
    rest : float
        Absolute position, tracks, at which both filters are at rest before the first seek
        (their state is the steady state for a constant input ``rest``).
    n_drives : int, optional
        One state per drive of a batch (:mod:`~adaptive_inverse.stw.batched`), the signals then
        ``(D, N)``;
        ``None``: one drive, signals ``(N,)``.

    Attributes
    ----------
    sos : ndarray, shape (n_sections, 6)
        The filter's second-order sections (``scipy.signal.butter``).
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
        from .libraries import scipy_signal

        signal = scipy_signal()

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
        (one product for both).  The filters' states after the seek are kept for the next.

        Parameters
        ----------
        y, r : ndarray, shape (N,) or (D, N)
            Output and input of one seek relative to its start, tracks.
        start : float
            Absolute position of the seek start, tracks; added to both before filtering.
        """
        u = self._in
        u[..., : self._nz] = self._z
        u[..., 0, self._nz :] = y + start
        u[..., 1, self._nz :] = r + start
        self._z = u @ self._state_T
        return u @ self._out_T
