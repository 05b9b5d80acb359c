"""Why the fixed inverse degrades: the pivot friction's two loops and their seeks.

The identification sees the loop at its injection's amplitude, the seeks at a
single track's (:mod:`~adaptive_inverse.stw.plant`, pivot friction).  This module measures the
difference and what it does to a noise-free seek of the fixed inverse:

* :func:`pivot_summary`: the pre-sliding resonance at both amplitudes and the
  seek loop over the identified loop, ``L_seek/L_id``, at a few frequencies;
* :func:`loop_ratio`: that ratio over frequency;
* :func:`noise_free_period`: one encoder period of noise-free seeks with the
  fixed inverse, and :func:`error_table`, per seek: its settling time and the
  extremes of its error after the ideal settling time (the low-frequency
  overshoot and the undershoot after it, Fig. 5);
* :func:`first_seek_table`: seek 1 of the adaptive inverse from the paper's unity-gain
  start, which inverts to ``r = y_d``: the truth's own response to the trajectory, the
  start-up of Fig. 11 and 13.  Noise-free and over noise seeds, on the calibrated truth,
  without its pivot friction, with the loop file taken at the seeks' amplitude, and on the
  loop file alone: whether the start-up tells the pivot apart.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..config.catalogue import FIG3_AT_HZ
from ..method.polynomials import freqresp
from ..stw.plant import SEEK_AMPLITUDE, Plant, identification_amplitude, pivot_resonance
from ..stw.seeks import SeekRun, SeekSettings, paper_variant, run_seeks

__all__ = [
    "SEEK_RMS",
    "error_table",
    "first_seek",
    "first_seek_table",
    "loop_ratio",
    "noise_free_period",
    "pivot_summary",
]


def loop_ratio(plant: Plant, identification_rms: float, freqs_hz) -> np.ndarray:
    """``L_seek(f)/L_id(f)``: the loop during the seeks over the identified one.

    Parameters
    ----------
    plant : Plant
        The synthetic STW (:class:`adaptive_inverse.stw.plant.Plant`): its loop at the seeks'
        amplitude (:data:`adaptive_inverse.stw.plant.SEEK_AMPLITUDE`) and at the
        identification's.
    identification_rms : float
        The rms of the identification's multisine (tracks).
    freqs_hz : array_like
        The frequencies (Hz).

    Returns
    -------
    numpy.ndarray
        The complex ratio of the two loops' frequency responses at ``freqs_hz``; 1 without
        pivot friction.
    """
    ident, seek = plant.identifying(identification_rms), plant.seeking()
    dt = plant.sample_time
    return freqresp(*seek.loop_polys, freqs_hz, dt) / freqresp(*ident.loop_polys, freqs_hz, dt)


def pivot_summary(plant: Plant, identification_rms: float, at_hz=FIG3_AT_HZ):
    """Rows ``(quantity, identification, seeks, unit)``: motion amplitude, pivot
    resonance and its damping at each, and ``|L_seek/L_id|`` at ``at_hz``.

    Parameters
    ----------
    plant : Plant
        The synthetic STW (:class:`adaptive_inverse.stw.plant.Plant`).
    identification_rms : float
        The rms of the identification's multisine (tracks); its equivalent sinusoidal
        amplitude is ``sqrt(2)`` times it.
    at_hz : sequence of float
        The frequencies (Hz) of the ``|L_seek/L_id|`` rows (the identification's column
        is 1 there); default the catalogue's :data:`~adaptive_inverse.config.catalogue.FIG3_AT_HZ`.

    Returns
    -------
    list of tuple
        ``(quantity, identification, seeks, unit)``: the motion amplitude (tracks), the
        pivot resonance (Hz) and its damping ratio (only with pivot friction,
        ``pivot_freq_hz > 0``), and one row per frequency of ``at_hz``.
    """
    p = plant.params
    a_id = identification_amplitude(identification_rms)
    rows = [("motion amplitude", a_id, SEEK_AMPLITUDE, "track")]
    if p.pivot_freq_hz > 0:
        (f_i, z_i), (f_s, z_s) = pivot_resonance(p, a_id), pivot_resonance(p, SEEK_AMPLITUDE)
        rows += [
            ("pivot resonance", f_i, f_s, "Hz"),
            ("pivot damping ratio", z_i, z_s, "-"),
        ]
    ratio = loop_ratio(plant, identification_rms, np.asarray(at_hz, float))
    rows += [
        (f"|L| at {f:g} Hz over the identified", 1.0, abs(r), "-")
        for f, r in zip(at_hz, ratio, strict=True)
    ]
    return rows


def noise_free_period(plant: Plant, model, settings: SeekSettings, period: float) -> SeekRun:
    """One encoder period of consecutive seeks (from ``settings.first_track``) with the
    fixed inverse of ``model``, without noise, disturbance or quantisation.

    Parameters
    ----------
    plant : Plant
        The synthetic STW; its sensor noise, quantisation and disturbance are set to 0.
    model : tuple or control.TransferFunction
        The fitted model ``(B, A)`` whose fixed inverse the seeks use (the nonadaptive
        variant).
    settings : SeekSettings
        The seek settings; their ``n_seeks`` is replaced.
    period : float
        The encoder period (tracks, i.e. single-track seeks): ``ceil(period)`` seeks are
        run, at least one.

    Returns
    -------
    SeekRun
        The nonadaptive run.
    """
    quiet = plant.with_params(sensor_noise=0.0, quantisation=0.0, disturbance_rms=0.0)
    n = max(int(np.ceil(period)), 1)
    return run_seeks(quiet, paper_variant("nonadaptive"), replace(settings, n_seeks=n), model=model)


def error_table(run: SeekRun, ideal_settling: int) -> list[dict]:
    """Per seek: track, encoder gain, settling time, and the largest and smallest error
    ``y - 1`` after the ideal settling time with the samples where they occur.

    Parameters
    ----------
    run : SeekRun
        The seeks (e.g. :func:`noise_free_period`); ``y`` is relative to each seek's start
        track, so ``y - 1`` is the error from the target (tracks).
    ideal_settling : int
        The ideal settling time (samples): the errors are taken from sample
        ``ideal_settling + 1`` on.

    Returns
    -------
    list of dict
        One row per seek: ``seek`` (1-based), ``track``, ``encoder_gain``,
        ``settling_time`` (samples), ``overshoot`` and ``undershoot`` (tracks) and
        ``overshoot_sample`` and ``undershoot_sample`` (the sample indices where they occur).
    """
    rows = []
    after = slice(ideal_settling + 1, None)
    for i in range(run.y.shape[0]):
        e = run.y[i, after] - 1.0
        k_hi, k_lo = int(np.argmax(e)), int(np.argmin(e))
        rows.append(
            {
                "seek": i + 1,
                "track": int(run.track[i]),
                "encoder_gain": float(run.encoder_gain[i]),
                "settling_time": int(run.settling[i]),
                "overshoot": float(e[k_hi]),
                "overshoot_sample": ideal_settling + 1 + k_hi,
                "undershoot": float(e[k_lo]),
                "undershoot_sample": ideal_settling + 1 + k_lo,
            }
        )
    return rows


#: the identification rms whose equivalent amplitude is a one-track seek's
SEEK_RMS = SEEK_AMPLITUDE / np.sqrt(2.0)


def first_seek(plant: Plant, settings: SeekSettings, seed: int = 0):
    """Seek 1 of RLS + LPF from the unity-gain start (Section V-B: ``r = y_d``): its
    settling time and output, on ``plant`` as it is (noise and all) with ``seed``.

    Parameters
    ----------
    plant : Plant
        The truth, as it is (noise and all).
    settings : SeekSettings
        The seek settings; one seek is run.
    seed : int
        The noise seed.

    Returns
    -------
    settling : int
        The seek's settling time (samples).
    y : numpy.ndarray
        Its output (tracks from the start track), ``kf + 1`` samples.
    """
    one = replace(settings, n_seeks=1)
    run = run_seeks(plant, paper_variant("adaptive_lpf"), one, seed=seed)
    return int(run.settling[0]), run.y[0]


def first_seek_table(plant: Plant, settings: SeekSettings, seeds) -> list[dict]:
    """Per truth, seek 1 noise-free and over ``seeds``, and how close the noise-free tail
    comes to the band's edge after it settles (``band_margin``: the band's half-width less
    the largest error after the settling time; a margin of a noise standard deviation or two
    lets noise push the tail out again, which makes seek 1 late).

    The truths: the plant as configured, without its pivot friction, with the loop file
    taken as the loop at the seeks' amplitude (``pivot_reference_rms`` at a one-track seek's
    equivalent rms, so that the seeks see the loop file and the identification a stiffer
    loop), and the loop file alone (no pivot, no structural mode).  The middle two only
    with pivot friction (``pivot_freq_hz > 0``).

    Parameters
    ----------
    plant : Plant
        The plant as configured.
    settings : SeekSettings
        The seek settings (their ``window``, tracks, is the band's half-width).
    seeds : iterable of int
        The noise seeds of the noisy seek 1.

    Returns
    -------
    list of dict
        One row per truth: ``truth``, ``noise_free`` (settling time, samples),
        ``band_margin`` (tracks; NaN if nothing follows the settling time),
        ``sensor_noise`` (the configured plant's), ``noisy_median``, ``noisy_min``,
        ``noisy_max`` (samples, over ``seeds``) and ``seeds`` (their count).
    """
    p = plant.params
    truths = {"as configured": plant}
    if p.pivot_freq_hz > 0:
        truths["without the pivot friction"] = plant.with_params(pivot_freq_hz=0.0)
        truths["loop file at the seeks' amplitude"] = plant.with_params(
            pivot_reference_rms=float(SEEK_RMS)
        )
    truths["loop file alone"] = plant.with_params(pivot_freq_hz=0.0, mode_freq_hz=0.0)
    rows = []
    for name, truth in truths.items():
        quiet = truth.with_params(sensor_noise=0.0, quantisation=0.0, disturbance_rms=0.0)
        t0, y0 = first_seek(quiet, settings)
        tail = np.abs(y0[t0 + 1 :] - 1.0).max() if t0 + 1 < y0.size else np.nan
        noisy = np.array([first_seek(truth, settings, int(s))[0] for s in seeds])
        rows.append(
            {
                "truth": name,
                "noise_free": t0,
                "band_margin": float(settings.window - tail),
                "sensor_noise": float(p.sensor_noise),
                "noisy_median": float(np.median(noisy)),
                "noisy_min": int(noisy.min()),
                "noisy_max": int(noisy.max()),
                "seeds": len(noisy),
            }
        )
    return rows
