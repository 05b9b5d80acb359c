"""Frequency-response identification by pseudo-random sinusoidal injection (Section III-A).

A periodic multisine ``r`` (one period of ``P`` samples, flat amplitude
spectrum on the FFT lines of one period inside a band) is injected as the
closed-loop reference at a fixed track.  After ``n_transient`` periods the
response is periodic up to noise; every steady-state period is Fourier
transformed and the frequency response on the excited lines is

    H(f_k) = mean_p Y_p(k) / R(k),

with the variance of that mean estimated from the period-to-period scatter,
``var_p(Y_p(k) / R(k)) / n_periods``.  Because the excitation and the
analysis window are both exactly one period, there is no leakage: for a
noise-free LTI system whose transient has died out the estimate equals the
true frequency response on the excited lines.

Units: positions in tracks, time in samples of ``dt`` seconds (the loop's
sample time), frequencies in Hz.  Defaults are the config schema's
(``identification`` section).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..config.defaults import DEFAULTS

if TYPE_CHECKING:  # the plant (scipy.signal) only where one is simulated: the DAG imports band_hz
    from .plant import Plant

__all__ = [
    "BAND_HIGH_NYQUIST_FRACTION",
    "FRFEstimate",
    "Multisine",
    "TrackFRFs",
    "band_hz",
    "estimate_frf",
    "excited_lines",
    "identify_from_config",
    "identify_tracks",
    "magnitude_vs_track",
    "multisine",
    "nearest_lines",
]

_I = DEFAULTS["identification"]

#: Fraction of the Nyquist frequency where the band ends when ``band_high_hz`` is null.
BAND_HIGH_NYQUIST_FRACTION = 0.993


@dataclass(frozen=True)
class Multisine:
    """One period of a periodic multisine excitation.

    Attributes
    ----------
    signal : ndarray, shape (P,)
        One period of the reference (track).
    lines : ndarray of int, shape (F,)
        Excited FFT lines ``k`` of a ``P``-sample period (``0 < k < P/2``).
    freqs_hz : ndarray, shape (F,)
        Their frequencies ``k / (P dt)`` (Hz).
    dt : float
        Sample time (s).
    """

    signal: np.ndarray
    lines: np.ndarray
    freqs_hz: np.ndarray
    dt: float

    @property
    def period(self) -> int:
        """``P``, samples per period."""
        return self.signal.size


@dataclass(frozen=True)
class FRFEstimate:
    """Nonparametric frequency-response estimate on the excited lines.

    Attributes
    ----------
    freqs_hz : ndarray, shape (F,)
        Frequencies of the excited lines, ``k / (P dt)`` (Hz).
    H : ndarray of complex, shape (F,)
        ``mean_p Y_p / R`` (track/track).
    variance : ndarray, shape (F,)
        Variance of ``H`` (of its complex value, ``E|H - E H|^2``), from the
        period-to-period scatter.
    """

    freqs_hz: np.ndarray
    H: np.ndarray
    variance: np.ndarray


@dataclass(frozen=True)
class TrackFRFs:
    """Frequency responses identified at several tracks.

    Attributes
    ----------
    tracks : ndarray, shape (n_tracks,)
        Track of each experiment.
    freqs_hz : ndarray, shape (F,)
        Frequencies of the excited lines (Hz).
    H : ndarray of complex, shape (n_tracks, F)
        Each track's estimate (:attr:`FRFEstimate.H`).
    variance : ndarray, shape (n_tracks, F)
        Its variance (:attr:`FRFEstimate.variance`).
    """

    tracks: np.ndarray
    freqs_hz: np.ndarray
    H: np.ndarray
    variance: np.ndarray


def band_hz(identification: dict, dt: float) -> tuple[float, float]:
    """The excited band of the config's ``identification`` section at sample time ``dt``.

    Parameters
    ----------
    identification : dict
        The config's ``identification`` section: ``band_low_hz`` and ``band_high_hz``
        (Hz); ``band_high_hz`` null or absent means :data:`BAND_HIGH_NYQUIST_FRACTION`
        of Nyquist.
    dt : float
        Sample time (s).

    Returns
    -------
    f_lo, f_hi : float
        The band's edges (Hz), unchecked.
    """
    high = identification.get("band_high_hz")
    if high is None:
        high = BAND_HIGH_NYQUIST_FRACTION * 0.5 / dt
    return float(identification["band_low_hz"]), float(high)


def excited_lines(period_samples: int, band_hz: tuple[float, float], dt: float) -> np.ndarray:
    """FFT lines ``k`` with ``band_hz[0] <= k/(P dt) <= band_hz[1]``, excluding DC and Nyquist.

    Parameters
    ----------
    period_samples : int
        ``P``, samples per period.
    band_hz : (float, float)
        ``[f_lo, f_hi]`` (Hz), both ends included.
    dt : float
        Sample time (s).

    Returns
    -------
    ndarray of int
        The lines ``k``, ascending, with ``0 < k < P/2`` (empty when none lies in the band).
    """
    P = int(period_samples)
    k = np.arange(1, (P + 1) // 2)  # strictly between DC and Nyquist
    f = k / (P * dt)
    return k[(f >= band_hz[0]) & (f <= band_hz[1])]


def schroeder_phases(n_lines: int) -> np.ndarray:
    """Schroeder phases ``-pi k (k - 1) / F``, ``k = 1..F``: a low crest factor."""
    k = np.arange(1, n_lines + 1)
    return -np.pi * k * (k - 1) / n_lines


def multisine(
    period_samples: int,
    band_hz: tuple[float, float],
    dt: float,
    rms: float = _I["rms"],
    phases: str = _I["phases"],
    rng: np.random.Generator | None = None,
) -> Multisine:
    """One period of a flat-spectrum multisine.

    Parameters
    ----------
    period_samples : int
        ``P``, samples per period (>= 4).
    band_hz : (float, float)
        Every FFT line of one period in ``[f_lo, f_hi]`` Hz is excited with
        the same amplitude (DC and Nyquist never are).
    dt : float
        Sample time (s).
    rms : float
        Rms of the signal (track), > 0.
    phases : {"schroeder", "random"}
        Schroeder phases (deterministic, low crest factor) or independent
        uniform phases drawn from ``rng``.
    rng : numpy.random.Generator, optional
        Required for ``phases="random"``.

    Returns
    -------
    Multisine
        ``signal`` of shape (P,) with zero mean and the requested rms.

    Raises
    ------
    ValueError
        When ``period_samples < 4``, ``rms`` is not > 0, no FFT line lies in the band,
        ``phases`` is neither choice, or ``phases="random"`` has no ``rng``.
    """
    if int(period_samples) < 4:
        raise ValueError(f"period_samples must be >= 4, got {period_samples}")
    if not rms > 0:
        raise ValueError(f"rms must be > 0, got {rms}")
    P = int(period_samples)
    lines = excited_lines(P, band_hz, dt)
    if lines.size == 0:
        raise ValueError(f"no FFT line of a {P}-sample period lies in {band_hz} Hz")
    if phases == "schroeder":
        phi = schroeder_phases(lines.size)
    elif phases == "random":
        if rng is None:
            raise ValueError("phases='random' needs an rng")
        phi = rng.uniform(0.0, 2 * np.pi, lines.size)
    else:
        raise ValueError(f"phases must be 'schroeder' or 'random', got {phases!r}")
    spectrum = np.zeros(P // 2 + 1, complex)
    spectrum[lines] = np.exp(1j * phi)
    x = np.fft.irfft(spectrum, n=P)
    x *= rms / np.sqrt(np.mean(x**2))
    return Multisine(signal=x, lines=lines, freqs_hz=lines / (P * dt), dt=dt)


def estimate_frf(r_period, y, n_periods: int, n_transient: int, lines, dt: float) -> FRFEstimate:
    """Frequency response from the response to a periodic excitation.

    Parameters
    ----------
    r_period : array_like, shape (P,)
        One period of the excitation (track).
    y : array_like, shape ((n_transient + n_periods) * P,)
        Measured response, starting with the first excitation sample (track).
    n_periods : int
        Steady-state periods averaged, >= 2 (the variance needs two).
    n_transient : int
        Leading periods discarded, >= 0.
    lines : array_like of int, shape (F,)
        Excited FFT lines.
    dt : float
        Sample time (s).

    Returns
    -------
    FRFEstimate
        On the lines ``lines``: ``H`` the mean over the steady-state periods of
        ``Y_p(k)/R(k)``, ``variance`` their sample variance (``ddof=1``) over
        ``n_periods``.

    Raises
    ------
    ValueError
        When ``n_periods < 2``, ``n_transient < 0`` or ``y`` has another shape.
    """
    r_period = np.asarray(r_period, float)
    y = np.asarray(y, float)
    lines = np.asarray(lines, int)
    P = r_period.size
    if n_periods < 2 or n_transient < 0:
        raise ValueError(
            f"need n_periods >= 2 and n_transient >= 0, got {n_periods}, {n_transient}"
        )
    if y.shape != ((n_transient + n_periods) * P,):
        raise ValueError(f"y must have shape ({(n_transient + n_periods) * P},), got {y.shape}")
    R = np.fft.rfft(r_period)[lines]
    Y = np.fft.rfft(y[n_transient * P :].reshape(n_periods, P), axis=1)[:, lines]
    G = Y / R  # per-period estimates, (n_periods, F)
    variance = np.var(G, axis=0, ddof=1) / n_periods
    return FRFEstimate(freqs_hz=lines / (P * dt), H=G.mean(axis=0), variance=variance)


def track_seeds(seed: int, n_tracks: int) -> list[np.random.SeedSequence]:
    """Independent seed sequences, one per track position, spawned from ``seed``."""
    return np.random.SeedSequence(seed).spawn(n_tracks)


def identify_tracks(
    plant: Plant,
    tracks,
    seed: int = 0,
    excitation: Multisine | None = None,
    n_periods: int = _I["n_periods"],
    n_transient: int = _I["n_transient"],
) -> TrackFRFs:
    """Identify the closed-loop frequency response at each track (Fig. 2).

    At every track the plant starts from rest, the multisine is injected for
    ``n_transient + n_periods`` periods (time-domain :meth:`Plant.simulate`,
    with sensor noise and quantisation), and :func:`estimate_frf` is applied.

    Parameters
    ----------
    plant : Plant
        The synthetic STW, simulated as given (not linearised at the injection's
        amplitude: :func:`identify_from_config` does that).
    tracks : array_like, shape (n_tracks,)
        Track of each experiment.
    seed : int
        The noise of the experiment at position ``i`` of ``tracks`` comes
        from the ``i``-th child of ``numpy.random.SeedSequence(seed)``; the
        result is a deterministic function of ``seed``.
    excitation : Multisine, optional
        Default: the schema's multisine (period, band, rms, phases) at the
        plant's sample time.
    n_periods, n_transient : int
        See :func:`estimate_frf`.

    Returns
    -------
    TrackFRFs
        ``H`` and ``variance`` of shape (n_tracks, F).
    """
    tracks = np.asarray(tracks, float)
    if excitation is None:
        dt = plant.sample_time
        excitation = multisine(int(_I["period_samples"]), band_hz(_I, dt), dt)
    ms = excitation
    r = np.tile(ms.signal, n_transient + n_periods)
    H = np.empty((tracks.size, ms.lines.size), complex)
    variance = np.empty((tracks.size, ms.lines.size))
    for i, (track, ss) in enumerate(zip(tracks, track_seeds(seed, tracks.size), strict=True)):
        y = plant.simulate(track, r, np.random.default_rng(ss))
        est = estimate_frf(ms.signal, y, n_periods, n_transient, ms.lines, ms.dt)
        H[i], variance[i] = est.H, est.variance
    return TrackFRFs(tracks=tracks, freqs_hz=ms.freqs_hz, H=H, variance=variance)


def nearest_lines(freqs_hz, at_hz) -> np.ndarray:
    """Index of the line of ``freqs_hz`` nearest to each frequency of ``at_hz``.

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        Frequencies of the lines (Hz).
    at_hz : array_like, shape (K,)
        The frequencies wanted (Hz).

    Returns
    -------
    ndarray of int, shape (K,)
        Index into ``freqs_hz`` (the first of two equally near).
    """
    freqs_hz = np.asarray(freqs_hz, float)
    return np.abs(freqs_hz[None, :] - np.asarray(at_hz, float)[:, None]).argmin(axis=1)


def magnitude_vs_track(freqs_hz, H, at_hz=(100.0, 1000.0, 3000.0)) -> np.ndarray:
    """``|H|`` at the lines nearest ``at_hz`` per track, mean over tracks removed (Fig. 3).

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        Frequencies of the lines of ``H`` (Hz).
    H : array_like of complex, shape (n_tracks, F)
        Frequency response of each track.
    at_hz : sequence of float, length K
        Frequencies (Hz) read at their nearest line (:func:`nearest_lines`); default
        100 Hz, 1 kHz and 3 kHz.

    Returns
    -------
    ndarray, shape (n_tracks, K)
        ``|H(track, f_k)| - mean_track |H(track, f_k)|`` (absolute magnitude, not dB).
    """
    mag = np.abs(np.asarray(H)[:, nearest_lines(freqs_hz, at_hz)])
    return mag - mag.mean(axis=0)


def identify_from_config(plant: Plant, identification: dict, seed: int) -> TrackFRFs:
    """:func:`identify_tracks` as configured by the pipeline's ``identification`` section.

    The plant is linearised at the injection's amplitude (pivot friction,
    :meth:`~adaptive_inverse.stw.plant.Plant.identifying`).

    Parameters
    ----------
    plant : Plant
        The synthetic STW (at its nominal amplitude).
    identification : dict
        The config's ``identification`` section: ``rms`` (track), ``period_samples``,
        the band (:func:`band_hz`), ``phases``, ``first_track`` and ``n_tracks`` (the
        tracks ``first_track, first_track + 1, ...``), ``n_periods``, ``n_transient``.
    seed : int
        Seeds both the random phases (``numpy.random.default_rng(seed)``, used only
        for ``phases="random"``) and the noise of each track (:func:`identify_tracks`).

    Returns
    -------
    TrackFRFs
    """
    cfg = identification
    plant = plant.identifying(float(cfg["rms"]))
    excitation = multisine(
        int(cfg["period_samples"]),
        band_hz(cfg, plant.sample_time),
        dt=plant.sample_time,
        rms=float(cfg["rms"]),
        phases=cfg["phases"],
        rng=np.random.default_rng(seed),
    )
    tracks = int(cfg["first_track"]) + np.arange(int(cfg["n_tracks"]))
    return identify_tracks(
        plant,
        tracks,
        seed=seed,
        excitation=excitation,
        n_periods=int(cfg["n_periods"]),
        n_transient=int(cfg["n_transient"]),
    )
