import numpy as np
import pytest
from paper_loop import M, N, Q

from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.method.rls import (
    covariance,
    regressors,
    rls_reference,
    rls_seek_update,
    sqrt_information,
    unity_gain_theta,
)
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.plant import Plant, PlantParams
from adaptive_inverse.stw.seeks import (
    SeekSettings,
    Variant,
    ideal_response,
    paper_variant,
    run_seeks,
)

H = paper_model(normalise_dc=True)
B, A = tf_polys(H)
IDEAL_PLANT = Plant(
    PlantParams(
        encoder_gain_variation=0.0,
        sensor_noise=0.0,
        quantisation=0.0,
        loop_gain_drift=0.0,
        mode_freq_hz=0.0,
        pivot_freq_hz=0.0,
    )
)


def test_nonadaptive_on_exact_model_is_ideal_every_seek():
    run = run_seeks(IDEAL_PLANT, paper_variant("nonadaptive"), SeekSettings(n_seeks=30), model=H)
    y0 = ideal_response(B, A)
    # the carried r tail and plant state make every seek the ideal FIR response
    np.testing.assert_allclose(run.y, np.broadcast_to(y0, run.y.shape), atol=1e-9)
    assert np.all(run.settling == 8) and not run.censored.any()
    assert np.all(run.n_nmp == 2)


def test_r_is_continuous_across_seeks():
    run = run_seeks(IDEAL_PLANT, paper_variant("nonadaptive"), SeekSettings(n_seeks=5), model=H)
    r_abs = run.r + (run.track - 1)[:, None]
    jumps = r_abs[1:, 0] - r_abs[:-1, -1]
    within = np.abs(np.diff(r_abs, axis=1)).max()
    # r at the start of a seek continues the unfinished tail, not a restart from 0
    assert np.all(np.abs(jumps) < 0.01 * within)
    assert abs(run.r[0, -1] - 1) > 1e-3  # the inverse's slow tail is real (~1 % at kf)


def test_same_seed_same_bytes_and_seeds_differ():
    plant = Plant()
    v = paper_variant("adaptive_lpf_reset")
    s = SeekSettings(n_seeks=40)
    a, b = run_seeks(plant, v, s, seed=7), run_seeks(plant, v, s, seed=7)
    c = run_seeks(plant, v, s, seed=8)
    assert a.y.tobytes() == b.y.tobytes() and a.theta.tobytes() == b.theta.tobytes()
    assert a.y.tobytes() != c.y.tobytes()


def _replay(run, variant, form, dtype=np.float64):
    """RLS over a run's recorded seeks (open loop) with one form."""
    theta = unity_gain_theta(N, M).astype(dtype)
    P = variant.p0 * np.eye(Q, dtype=dtype)
    state = sqrt_information(P) if form == "fast" else P
    out = []
    for r, y in zip(run.r, run.y, strict=True):
        Phi, Y = regressors(r.astype(dtype), y.astype(dtype), N, M)
        if form == "fast":
            theta, state = rls_seek_update(theta, state, Phi, Y)
        else:
            theta, state = rls_reference(theta, state, Phi, Y)
        out.append(theta)
    return np.array(out), (covariance(state) if form == "fast" else state)


def test_fast_and_reference_rls_agree_on_real_seek_data():
    variant = paper_variant("adaptive_baseline", regressor="relative", p0=4e6)
    run = run_seeks(Plant(), variant, SeekSettings(n_seeks=60), seed=3)
    th_f, P_f = _replay(run, variant, "fast")
    # the reference in 80-bit extended precision, so that its own round-off
    # (the covariance recursion loses digits on this ill-conditioned data) is
    # not what is measured
    th_r, P_r = _replay(run, variant, "reference", np.longdouble)
    rel = np.max(np.abs(th_f - th_r), axis=1) / np.max(np.abs(th_r), axis=1)
    assert rel.max() < 1e-9
    assert np.max(np.abs(P_f - P_r)) / np.max(np.abs(P_r)) < 1e-9
    # and the float64 reference agrees to its own accuracy
    th_64, _ = _replay(run, variant, "reference")
    assert np.max(np.abs(th_64 - th_r)) / np.max(np.abs(th_r)) < 1e-7
    # and the run's own estimates are these
    assert np.max(np.abs(run.theta - th_f)) / np.max(np.abs(th_f)) < 1e-9


def test_adaptive_runs_fast_and_reference_agree_at_first_seeks():
    variant = paper_variant("adaptive_lpf_reset", regressor="relative", p0=4e6)
    s = SeekSettings(n_seeks=5)
    a = run_seeks(Plant(), variant, s, seed=1, rls="fast")
    b = run_seeks(Plant(), variant, s, seed=1, rls="reference")
    rel = np.max(np.abs(a.theta - b.theta)) / np.max(np.abs(b.theta))
    assert rel < 1e-8


def test_rls_form_selects_the_estimator_from_the_config():
    """``rls.form: covariance`` runs eq. (14)-(16) (the ``reference`` estimator), exactly as
    ``rls="reference"`` does; ``square_root`` is the default ``fast`` form."""
    from adaptive_inverse.stw.run_config import variant_from_config

    rls = {**DEFAULTS["rls"], "form": "covariance"}
    variant = variant_from_config("adaptive_lpf", rls=rls, prefilter=DEFAULTS["prefilter"])
    assert variant.rls_form == "covariance"
    s = SeekSettings(n_seeks=4)
    by_config = run_seeks(Plant(), variant, s, seed=3)
    explicit = run_seeks(Plant(), variant, s, seed=3, rls="reference")
    np.testing.assert_array_equal(by_config.theta, explicit.theta)
    assert by_config.meta["rls"] == "reference"
    default = run_seeks(Plant(), paper_variant("adaptive_lpf"), s, seed=3)
    assert default.meta["rls"] == "fast"
    with pytest.raises(ValueError, match="rls_form must be one of"):
        paper_variant("adaptive_lpf", rls_form="qr")


@pytest.mark.parametrize("regressor,p0", [("relative", 4e6), ("absolute", 1.0)])
def test_lpf_reset_converges_to_8_samples_on_ideal_plant(regressor, p0):
    plant = Plant(PlantParams(encoder_gain_variation=0.0, sensor_noise=1e-3, quantisation=5e-4))
    run = run_seeks(
        plant,
        paper_variant("adaptive_lpf_reset", regressor=regressor, p0=p0),
        SeekSettings(n_seeks=120),
        seed=0,
    )
    assert run.settling[0] > 15  # poor initial model: slow first seek
    assert np.median(run.settling[20:]) <= 9
    assert np.all(run.n_nmp[30:] >= 2)  # the NMP pair (at least) is identified


def test_covariance_reset_keeps_P_from_shrinking():
    plant = Plant()
    s = SeekSettings(n_seeks=200)
    lpf = run_seeks(plant, paper_variant("adaptive_lpf"), s, seed=0)
    rst = run_seeks(plant, paper_variant("adaptive_lpf_reset"), s, seed=0)
    np.testing.assert_allclose(rst.p_trace[:2], lpf.p_trace[:2])
    # lambda = 1 without reset: P only shrinks, seek after seek
    assert np.all(np.diff(lpf.p_trace) < 0)
    # with reset every seek starts from P(2, kf), so P(i, kf) is one seek's
    # update of it: it stays within a few percent of P(2, kf)
    np.testing.assert_allclose(rst.p_trace[2:], rst.p_trace[1], rtol=0.05)
    assert lpf.p_trace[-1] < 0.7 * rst.p_trace[-1]


def test_variant_validation():
    with pytest.raises(ValueError, match="forgetting"):
        Variant("x", forgetting=1.5)
    with pytest.raises(ValueError, match="regressor"):
        Variant("x", regressor="bogus")
    with pytest.raises(ValueError, match="unknown variant"):
        paper_variant("nope")
    with pytest.raises(ValueError, match="model"):
        run_seeks(Plant(), paper_variant("nonadaptive"), SeekSettings(n_seeks=2))


def test_model_dc_error_offsets_only_the_seek_that_uses_it():
    # a fixed inverse from a model with 5 % too little DC gain: every seek ends
    # ~5 % long, but the error does not accumulate through the carried tail
    Bbad = 0.95 * B
    run = run_seeks(
        IDEAL_PLANT, paper_variant("nonadaptive"), SeekSettings(n_seeks=30), model=(Bbad, A)
    )
    np.testing.assert_allclose(run.y[:, -1], 1 / 0.95, rtol=2e-3)
    assert np.ptp(run.y[5:, -1]) < 1e-6


def test_structural_guard_accepts_the_true_loop_and_names_what_it_rejects():
    from adaptive_inverse.method.guards import structural_problem

    limits = dict(pole_radius=0.995, zero_margin=0.005, cancellation=1e-3)
    assert structural_problem(B, A, **limits) is None
    pair = (np.polymul(B, [1.0, -0.9895]), np.polymul(A, [1.0, -0.9890]))  # a nearly cancelled pair
    assert "not identifiable" in structural_problem(*pair, **limits)
    poles = np.roots(A)
    slow = np.real(np.poly(np.r_[poles[np.abs(poles.imag) > 1e-9], 0.997]))  # real pole -> 0.997
    assert "pole of modulus 0.9970" in structural_problem(B, slow, **limits)
    near = np.polymul(B[:-1], [1.0, 1.002])  # a zero at -1.002
    assert "from the unit circle" in structural_problem(near, A, **limits)


def test_a_guard_that_rejects_everything_holds_the_first_inverse():
    from adaptive_inverse.method.polynomials import theta_to_polys
    from adaptive_inverse.method.rls import unity_gain_theta

    plant = Plant()
    s = SeekSettings(n_seeks=25)
    never = paper_variant("adaptive_lpf_reset", guard="structural", guard_pole_radius=1e-9)
    run = run_seeks(plant, never, s, seed=4)
    assert run.estimate_rejected[1:].all() and not run.estimate_rejected[0]
    fixed = run_seeks(
        plant,
        paper_variant("nonadaptive"),
        s,
        seed=4,
        model=theta_to_polys(unity_gain_theta(N, M), N, M),
    )
    np.testing.assert_array_equal(run.y, fixed.y)  # the unity-gain inverse throughout
    # RLS itself still ran on every seek
    plain = run_seeks(plant, paper_variant("adaptive_lpf_reset"), SeekSettings(n_seeks=1), seed=4)
    np.testing.assert_array_equal(run.theta[0], plain.theta[0])
    assert np.isfinite(run.theta).all()


def test_guard_off_is_the_paper_algorithm():
    plant = Plant()
    s = SeekSettings(n_seeks=40)
    a = run_seeks(plant, paper_variant("adaptive_lpf_reset"), s, seed=2)
    b = run_seeks(plant, paper_variant("adaptive_lpf_reset", guard="none"), s, seed=2)
    assert a.y.tobytes() == b.y.tobytes() and not a.estimate_rejected.any()


def test_run_records_round_trip_with_every_field(tmp_path):
    from dataclasses import fields

    from adaptive_inverse.stw.run_files import load_run, save_run
    from adaptive_inverse.stw.seeks import SeekRun

    run = run_seeks(
        Plant(), paper_variant("adaptive_lpf", guard="structural"), SeekSettings(n_seeks=5), seed=1
    )
    save_run(tmp_path / "r.npz", run)
    back = load_run(tmp_path / "r.npz")
    for f in fields(SeekRun):
        a, b = getattr(run, f.name), getattr(back, f.name)
        if isinstance(a, np.ndarray):
            assert a.tobytes() == b.tobytes() and a.dtype == b.dtype, f.name
        else:
            assert a == b, f.name
    assert back.meta["guard"] == "structural" and back.meta["n"] == N


def test_leakage_off_is_the_paper_algorithm_and_on_pulls_theta_to_its_average():
    from adaptive_inverse.method.estimators import FastRLS

    plant, s = Plant(), SeekSettings(n_seeks=30)
    a = run_seeks(plant, paper_variant("adaptive_lpf_reset"), s, seed=5)
    b = run_seeks(plant, paper_variant("adaptive_lpf_reset", leak=0.0, leak_start=3), s, seed=5)
    assert a.theta.tobytes() == b.theta.tobytes()
    # the defining step: theta <- theta + leak (theta_bar - theta), theta_bar an exponential average
    rng = np.random.default_rng(0)
    est = FastRLS(N, M, p0=1.0, leak=0.25, leak_seeks=4.0, leak_start=2)
    bar = None
    for k in range(1, 6):
        Phi, Y = rng.standard_normal((20, Q)), rng.standard_normal(20)
        before, R_before = est.theta.copy(), est.state.copy()
        est.update(Phi, Y)
        th, _ = rls_seek_update(before, R_before, Phi, Y)  # the RLS step alone
        if k >= 2:
            bar = th.copy() if bar is None else bar + (th - bar) / 4.0
            np.testing.assert_allclose(est.theta, th + 0.25 * (bar - th), rtol=1e-12, atol=1e-12)
        else:
            np.testing.assert_allclose(est.theta, th, rtol=1e-12, atol=1e-12)


def test_block_summary_of_a_run():
    from adaptive_inverse.studies.fidelity import block_summary

    run = run_seeks(Plant(), paper_variant("adaptive_lpf"), SeekSettings(n_seeks=40), seed=1)
    rows = block_summary(run, 10, 8, 56.0)
    assert [r["block"] for r in rows] == [1, 2, 3, 4] and rows[0]["theta_drift"] == 0.0
    assert rows[1]["mean"] == pytest.approx(run.settling[10:20].mean())
    assert rows[2]["slower_than_ideal_plus_1"] == int(np.sum(run.settling[20:30] > 9))
    with pytest.raises(ValueError, match="longer than the run"):
        block_summary(run, 50, 8, 56.0)
