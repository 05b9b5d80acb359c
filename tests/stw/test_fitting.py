"""Sanathanan-Koerner weighted least-squares fit of the 7/5 closed-loop model."""

import control
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.method.polynomials import dc_gain, freqresp, tf_polys
from adaptive_inverse.method.settling import settling_time
from adaptive_inverse.stw.fitting import (
    FitError,
    average_frf,
    compile_tracks,
    factored_form,
    fit_frf,
    fit_report,
)
from adaptive_inverse.stw.identification import band_hz, identify_tracks, multisine
from adaptive_inverse.stw.model import load_paper_model_data, paper_model
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import ideal_response

TRACKS = np.arange(1, 101)
PAPER_NMP = -1.1946 + 0.3838j
from paper_loop import DT  # noqa: E402

FREQS = multisine(
    DEFAULTS["identification"]["period_samples"], band_hz(DEFAULTS["identification"], DT), DT
).freqs_hz


def upper_nmp_zero(B):
    z = np.roots(B)
    z = z[(np.abs(z) > 1) & (z.imag > 0)]
    assert z.size == 1, f"expected one NMP pair, zeros {np.roots(B)}"
    return z[0]


def true_frfs(plant, freqs_hz):
    return np.array(
        [freqresp(*plant.closed_loop_polys(float(plant.gain(t)))[0], freqs_hz, DT) for t in TRACKS]
    )


@pytest.fixture(scope="module")
def default_data():
    return identify_tracks(Plant(), TRACKS, seed=0)


@pytest.fixture(scope="module")
def default_fit(default_data):
    d = default_data
    return fit_frf(d.freqs_hz, *compile_tracks(d.H, d.variance), dt=DT)


@pytest.mark.parametrize("unity_dc", [True, False])
def test_recovers_exact_model(unity_dc):
    B0, A0 = tf_polys(paper_model(normalise_dc=True))
    H = freqresp(B0, A0, FREQS, DT)
    fit = fit_frf(FREQS, H, unity_dc=unity_dc, dt=DT)
    np.testing.assert_allclose(fit.A, A0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(fit.B, B0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(freqresp(fit.B, fit.A, FREQS, DT), H, rtol=1e-8)
    assert fit.iterations <= 3


def test_recovers_exact_model_from_several_sets_pooled_or_averaged():
    B0, A0 = tf_polys(paper_model(normalise_dc=True))
    H = np.tile(freqresp(B0, A0, FREQS, DT), (3, 1))
    for pool in (False, True):
        fit = fit_frf(FREQS, H, np.ones(H.shape), pool=pool, dt=DT)
        np.testing.assert_allclose(freqresp(fit.B, fit.A, FREQS, DT), H[0], rtol=1e-8)


@settings(max_examples=20, deadline=None)
@given(
    p1=st.floats(0.0, 0.9),
    p2=st.floats(0.0, 0.9),
    angle=st.floats(0.1, 3.0),
    zero=st.floats(-3.0, 0.9),
)
def test_recovers_random_low_order_models(p1, p2, angle, zero):
    poles = [p1, p2 * np.exp(1j * angle), p2 * np.exp(-1j * angle)]
    assume(np.min(np.abs(np.array(poles) - zero)) > 0.05)  # no pole-zero cancellation
    A0 = np.real(np.poly(poles))
    B0 = np.array([1.0, -zero])
    B0 = B0 * np.polyval(A0, 1.0) / np.polyval(B0, 1.0)
    H = freqresp(B0, A0, FREQS, DT)
    fit = fit_frf(FREQS, H, n=3, m=1, dt=DT)
    np.testing.assert_allclose(freqresp(fit.B, fit.A, FREQS, DT), H, rtol=1e-8)


def test_unity_dc_constraint_is_exact(default_data):
    d = default_data
    constrained = fit_frf(d.freqs_hz, d.H, 1.0 / d.variance, unity_dc=True, dt=DT)
    free = fit_frf(d.freqs_hz, d.H, 1.0 / d.variance, unity_dc=False, dt=DT)
    assert abs(dc_gain(constrained.B, constrained.A) - 1.0) < 1e-12
    assert abs(dc_gain(free.B, free.A) - 1.0) > 1e-6
    assert abs(dc_gain(free.B, free.A) - 1.0) < 0.01


def test_default_plant_fit(default_data, default_fit):
    d, fit = default_data, default_fit
    rep = fit_report(fit, d.freqs_hz, d.H, paper_model(normalise_dc=True))
    # identification error: compared with the same fit of the exact per-track truth
    best = fit_frf(d.freqs_hz, *compile_tracks(true_frfs(Plant(), d.freqs_hz), d.variance), dt=DT)
    nmp = upper_nmp_zero(fit.B)
    assert abs(nmp - upper_nmp_zero(best.B)) < 0.01
    # the paper's NMP zeros despite the unmodelled 6.8 kHz mode and the
    # position-dependent dynamics (Section III-A, eq. 10)
    assert abs(nmp - PAPER_NMP) < 0.02
    assert rep["nmp_zeros"].size == 2
    assert np.allclose(np.sort_complex(rep["nmp_zeros"]), np.sort_complex([nmp, np.conj(nmp)]))
    assert abs(rep["dc_gain"] - 1.0) < 0.01
    assert rep["max_pole_radius"] < 1.0
    assert fit.iterations <= 20
    assert np.all(np.diff(fit.cost) <= 1e-9 * fit.cost[0])
    st_ = settling_time(ideal_response(fit.B, fit.A), 1.0, 0.05)
    assert st_.samples == 8 and not st_.censored


def test_fit_recovers_paper_zeros_when_the_truth_is_eq10():
    plant = Plant().with_params(mode_freq_hz=0.0, encoder_gain_variation=0.0)
    d = identify_tracks(plant, TRACKS, seed=0)
    fit = fit_frf(d.freqs_hz, d.H, 1.0 / d.variance, dt=DT)
    assert abs(upper_nmp_zero(fit.B) - PAPER_NMP) < 0.02
    rep = fit_report(fit, d.freqs_hz, d.H, paper_model(normalise_dc=True))
    assert rep["max_rel_error_reference"] < 0.05


def test_impossible_fit_reports_its_error(default_data, default_fit):
    d = default_data
    crude = fit_frf(d.freqs_hz, d.H, 1.0 / d.variance, n=2, m=0, dt=DT)
    bad = fit_report(crude, d.freqs_hz, d.H, paper_model(normalise_dc=True))
    good = fit_report(default_fit, d.freqs_hz, d.H, paper_model(normalise_dc=True))
    assert bad["max_rel_error_reference"] > 1.0
    assert good["max_rel_error_reference"] < 0.5
    assert bad["median_rel_error_tracks"] > 3 * good["median_rel_error_tracks"]
    assert crude.cost[-1] > 10 * default_fit.cost[-1]


@pytest.mark.parametrize("weighted", [True, False])
def test_pooled_fit_divergence_is_detected(weighted):
    # +-10 % encoder-gain ripple: the tracks disagree enough near 1 kHz for the
    # pooled SK iteration to run away (a pole to the unit circle, or the cost up)
    d = identify_tracks(Plant().with_params(encoder_gain_variation=0.1), TRACKS, seed=0)
    with pytest.raises(FitError, match="diverged"):
        fit_frf(d.freqs_hz, d.H, 1.0 / d.variance if weighted else None, pool=True, dt=DT)


def test_unstable_system_is_reported():
    H = freqresp([0.5], [1.0, -1.2], FREQS, DT)  # pole at z = 1.2
    with pytest.raises(FitError, match="pole of modulus"):
        fit_frf(FREQS, H, n=1, m=0, unity_dc=False, dt=DT)


def test_non_convergence_is_reported(default_data):
    d = default_data
    with pytest.raises(FitError, match="did not converge"):
        fit_frf(d.freqs_hz, d.H, 1.0 / d.variance, max_iter=2, dt=DT)


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="shape"):
        fit_frf(FREQS, np.ones(FREQS.size + 1), dt=DT)
    with pytest.raises(ValueError, match="weights"):
        fit_frf(FREQS, np.ones(FREQS.size), -np.ones(FREQS.size), dt=DT)
    with pytest.raises(ValueError, match="Nyquist"):
        fit_frf(np.r_[FREQS, 8000.0], np.ones(FREQS.size + 1), dt=DT)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_fit_is_invariant_to_the_order_of_data_sets(default_data, default_fit, seed):
    d = default_data
    perm = np.random.default_rng(seed).permutation(TRACKS.size)
    fit = fit_frf(d.freqs_hz, *compile_tracks(d.H[perm], d.variance[perm]), dt=DT)
    np.testing.assert_allclose(fit.A, default_fit.A, rtol=0, atol=1e-10)
    np.testing.assert_allclose(fit.B, default_fit.B, rtol=0, atol=1e-10)


def test_same_seed_gives_identical_bytes(default_fit):
    d = identify_tracks(Plant(), TRACKS, seed=0)
    fit = fit_frf(d.freqs_hz, *compile_tracks(d.H, d.variance), dt=DT)
    assert fit.B.tobytes() == default_fit.B.tobytes()
    assert fit.A.tobytes() == default_fit.A.tobytes()
    assert fit.cost.tobytes() == default_fit.cost.tobytes()


def test_compile_tracks_weightings(default_data):
    d = default_data
    H, w = compile_tracks(d.H, d.variance, "track_scatter")
    np.testing.assert_allclose(H, d.H.mean(axis=0))
    # the scatter over tracks exceeds the measurement variance of the mean
    # (it also holds the 56-track dynamics), most near the 1 kHz bandwidth
    _, w_meas = compile_tracks(d.H, d.variance, "measurement")
    assert np.median(w / w_meas) < 1.5
    k = np.argmin(np.abs(d.freqs_hz - 1000))
    assert w[k] < 0.25 * w_meas[k]
    with pytest.raises(ValueError, match="weighting"):
        compile_tracks(d.H, d.variance, "nope")


@settings(max_examples=20, deadline=None)
@given(n_sets=st.integers(1, 5), F=st.integers(1, 6), seed=st.integers(0, 2**16))
def test_average_frf_is_the_inverse_variance_mean(n_sets, F, seed):
    rng = np.random.default_rng(seed)
    H = rng.standard_normal((n_sets, F)) + 1j * rng.standard_normal((n_sets, F))
    var = rng.uniform(0.1, 10.0, (n_sets, F))
    H_avg, w_avg = average_frf(H, 1.0 / var)
    for k in range(F):
        w = 1.0 / var[:, k]
        assert H_avg[k] == pytest.approx(np.sum(w * H[:, k]) / np.sum(w), rel=1e-12)
        assert w_avg[k] == pytest.approx(np.sum(w), rel=1e-12)


def test_factored_form_reproduces_eq10():
    data = load_paper_model_data()
    B, A = tf_polys(paper_model(normalise_dc=False))
    ff = factored_form(B, A)
    assert ff["gain"] == pytest.approx(data["gain"], rel=1e-12)
    for key in ("numerator_factors", "denominator_factors"):
        assert len(ff[key]) == len(data[key])
        for got, want in zip(ff[key], data[key], strict=True):
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)


def test_report_of_eq10_against_itself():
    sys = paper_model(normalise_dc=True)
    B, A = tf_polys(sys)
    H = freqresp(B, A, FREQS, DT)
    fit = fit_frf(FREQS, H, dt=DT)
    rep = fit_report(fit, FREQS, H, reference=sys)
    assert rep["max_rel_error_reference"] < 1e-8 and rep["max_rel_error_tracks"] < 1e-8
    assert rep["rel_error_tracks"].shape == (1,)
    np.testing.assert_allclose(
        np.sort_complex(rep["nmp_zeros"]),
        np.sort_complex(np.roots(B)[np.abs(np.roots(B)) > 1]),
        atol=1e-8,
    )
    assert rep["zero_is_nmp"].sum() == 2
    assert rep["bandwidth_hz"] == pytest.approx(1723.4, abs=1.0)
    tf = fit.tf()
    assert isinstance(tf, control.TransferFunction) and tf.dt == DT
