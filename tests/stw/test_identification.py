"""Pseudo-random sinusoidal injection: multisine, FRF estimate, Fig. 3."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from paper_loop import DT
from scipy import signal

from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.method.polynomials import freqresp
from adaptive_inverse.method.settling import periodic_amplitude, periodicity_peak_ratio
from adaptive_inverse.stw.identification import (
    band_hz,
    estimate_frf,
    excited_lines,
    identify_tracks,
    magnitude_vs_track,
    multisine,
    nearest_lines,
)
from adaptive_inverse.stw.plant import Plant

ID = DEFAULTS["identification"]


def default_multisine(**kw):
    """The pipeline's multisine at eq. (10)'s sample time."""
    return multisine(ID["period_samples"], band_hz(ID, DT), DT, **kw)


TRACKS = np.arange(1, 101)


@pytest.fixture(scope="module")
def default_frfs():
    return identify_tracks(Plant(), TRACKS, seed=0)


def true_frf(plant, track, freqs_hz):
    (num, den), _ = plant.closed_loop_polys(float(plant.gain(track)))
    return freqresp(num, den, freqs_hz, plant.sample_time)


@settings(max_examples=20, deadline=None)
@given(
    P=st.integers(16, 2048),
    lo=st.floats(0.0, 3000.0),
    width=st.floats(500.0, 7400.0),
    rms=st.floats(1e-3, 1.0),
    random=st.booleans(),
    seed=st.integers(0, 2**16),
)
def test_multisine_flat_spectrum_on_band(P, lo, width, rms, random, seed):
    band = (lo, lo + width)
    assume(excited_lines(P, band, DT).size > 0)
    ms = multisine(
        P,
        band,
        DT,
        rms=rms,
        phases="random" if random else "schroeder",
        rng=np.random.default_rng(seed),
    )
    X = np.abs(np.fft.rfft(ms.signal))
    assert ms.period == P and ms.signal.shape == (P,)
    assert np.sqrt(np.mean(ms.signal**2)) == pytest.approx(rms, rel=1e-12)
    np.testing.assert_allclose(X[ms.lines], X[ms.lines][0], rtol=1e-9)
    others = np.setdiff1d(np.arange(X.size), ms.lines)
    assert np.all(X[others] <= 1e-9 * X[ms.lines][0])
    np.testing.assert_allclose(ms.freqs_hz, ms.lines / (P * DT))
    assert np.all((ms.freqs_hz >= band[0]) & (ms.freqs_hz <= band[1]))
    assert np.all((ms.lines > 0) & (2 * ms.lines < P))


def test_default_multisine_is_sensible():
    ms = default_multisine()
    assert ms.period == ID["period_samples"]
    assert ms.freqs_hz[0] >= ID["band_low_hz"] and ms.freqs_hz[-1] < 0.5 / DT
    # the default band (99.3 % of Nyquist) excites the lines up to 7300 Hz at T = 68 us
    np.testing.assert_array_equal(ms.lines, excited_lines(ms.period, (50.0, 7300.0), DT))
    crest = np.max(np.abs(ms.signal)) / np.sqrt(np.mean(ms.signal**2))
    assert crest < 2.5  # Schroeder phases: low crest factor


def test_multisine_rejects_bad_input():
    with pytest.raises(ValueError, match="no FFT line"):
        multisine(16, (7000.0, 7100.0), DT)
    with pytest.raises(ValueError, match="rng"):
        default_multisine(phases="random")
    with pytest.raises(ValueError, match="phases"):
        default_multisine(phases="chirp")


def test_frf_of_noise_free_plant_is_exact():
    plant = Plant().with_params(quantisation=0.0)
    ms = default_multisine()
    n_transient, n_periods = 4, 2  # slowest closed-loop pole 0.989: 1e-20 after 4 periods
    for track in (0, 14, 41):
        y = plant.simulate(track, np.tile(ms.signal, n_transient + n_periods), rng=None)
        est = estimate_frf(ms.signal, y, n_periods, n_transient, ms.lines, DT)
        H = np.squeeze(
            plant.closed_loop(track).frequency_response(2 * np.pi * est.freqs_hz).complex
        )
        np.testing.assert_allclose(est.H, H, rtol=1e-9, atol=1e-9 * np.abs(H).max())
        assert np.all(est.variance < 1e-20)


@settings(max_examples=20, deadline=None)
@given(
    radius=st.floats(0.0, 0.8),
    angle=st.floats(0.0, np.pi),
    zero=st.floats(-3.0, 3.0),
    P=st.sampled_from([128, 256, 512]),
)
def test_frf_of_known_filter_is_exact(radius, angle, zero, P):
    pole = radius * np.exp(1j * angle)
    a = np.real(np.poly([pole, np.conj(pole)]))
    b = np.array([0.0, 1.0, -zero])  # z^-1 (1 - zero z^-1): (z - zero) / z^2 over a
    ms = multisine(P, (0.0, 1e5), DT)
    y = signal.lfilter(b, a, np.tile(ms.signal, 4))
    est = estimate_frf(ms.signal, y, 2, 2, ms.lines, DT)
    z = np.exp(2j * np.pi * est.freqs_hz * DT)
    H = (z - zero) / np.polyval(a, z)
    np.testing.assert_allclose(est.H, H, rtol=1e-9, atol=1e-12)


def test_variance_matches_actual_error(default_frfs):
    plant = Plant()
    H = np.array([true_frf(plant, t, default_frfs.freqs_hz) for t in TRACKS])
    ratio = np.abs(default_frfs.H - H) ** 2 / default_frfs.variance
    # |error|^2 / estimated variance ~ F(2, 2(P-1)): mean 14/12 for the default P = 8 periods
    assert 0.9 < ratio.mean() < 1.3


def test_estimate_frf_rejects_bad_shapes():
    ms = multisine(64, (0.0, 1e5), DT)
    with pytest.raises(ValueError, match="shape"):
        estimate_frf(ms.signal, np.zeros(64 * 3 + 1), 2, 1, ms.lines, DT)
    with pytest.raises(ValueError, match="n_periods"):
        estimate_frf(ms.signal, np.zeros(64 * 2), 1, 1, ms.lines, DT)


def test_identify_tracks_shapes_and_determinism(default_frfs):
    d = default_frfs
    F = default_multisine().lines.size
    assert d.H.shape == (TRACKS.size, F) and d.variance.shape == (TRACKS.size, F)
    assert d.freqs_hz.shape == (F,)
    again = identify_tracks(Plant(), TRACKS, seed=0)
    assert again.H.tobytes() == d.H.tobytes()
    assert again.variance.tobytes() == d.variance.tobytes()
    other = identify_tracks(Plant(), TRACKS[:3], seed=1)
    assert not np.array_equal(other.H, d.H[:3])


def test_magnitude_vs_track_removes_mean():
    f = np.array([90.0, 110.0, 990.0, 1020.0, 2900.0, 3100.0])
    H = np.arange(12.0).reshape(2, 6) * (1 + 1j)
    np.testing.assert_array_equal(nearest_lines(f, (100.0, 1000.0, 3000.0)), [0, 2, 4])
    M = magnitude_vs_track(f, H)
    assert M.shape == (2, 3)
    np.testing.assert_allclose(M.mean(axis=0), 0.0, atol=1e-12)
    np.testing.assert_allclose(M[1] - M[0], 6 * np.sqrt(2))


def test_fig3_periodicity_of_56_tracks(default_frfs):
    M = magnitude_vs_track(default_frfs.freqs_hz, default_frfs.H)
    amp = periodic_amplitude(M.T, 56.0)  # (3,): 100, 1000, 3000 Hz
    assert amp[1] > amp[0] and amp[1] > amp[2]
    for column in M.T:
        assert periodicity_peak_ratio(column, 56.0) > 20.0
