"""The structure monitor (adaptive_inverse.method.structure) and adaptive_safe's supervisor
(adaptive_inverse.method.acceptance): constructed estimates, the rule's defining properties, and the
always-accept rule against adaptive_lpf_reset."""

from dataclasses import replace

import numpy as np
import pytest
from paper_loop import A as A_TRUE
from paper_loop import B as B_TRUE
from paper_loop import M, N

from adaptive_inverse.method.acceptance import AcceptanceRule, SeekPredictor, Supervisor
from adaptive_inverse.method.inversion import _roots
from adaptive_inverse.method.polynomials import polys_to_theta
from adaptive_inverse.method.structure import Structure, monitor_run, stacked_roots
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks


def _with_zeros(zeros, A=A_TRUE, dc=1.0):
    """A model with denominator ``A`` and these zeros, at DC gain ``dc``."""
    B = np.real(np.poly(zeros))
    return B * dc * np.polyval(A, 1.0) / np.polyval(B, 1.0), A


def test_the_true_loop_has_two_nmp_zeros_and_no_cancelled_pair():
    s = Structure.of(B_TRUE, A_TRUE)
    assert s.n_nmp == 2 and s.cancelled_pairs == 0 and s.max_pole < 1


def test_a_lost_nmp_zero_and_a_cancelled_pair_are_changed_structures():
    ref = Structure.of(B_TRUE, A_TRUE)
    zeros = _roots(B_TRUE)
    # mirror one conjugate NMP pair inside the unit circle: two NMP zeros lost
    nmp = np.abs(zeros) > 1
    lost = np.where(nmp, 1 / np.conj(zeros), zeros)
    s_lost = Structure.of(*_with_zeros(lost))
    assert s_lost.n_nmp == 0 and ref.differs(s_lost.n_nmp, s_lost.cancelled_pairs)
    # move a MP zero onto a pole: a nearly cancelled pair
    pole = _roots(A_TRUE)[np.argmin(np.abs(_roots(A_TRUE).imag))]  # a real pole
    mp_real = np.flatnonzero(~nmp & (np.abs(zeros.imag) < 1e-12))[0]
    cancelled = zeros.copy()
    cancelled[mp_real] = pole.real + 1e-5
    s_pair = Structure.of(*_with_zeros(cancelled))
    assert s_pair.n_nmp == 2 and s_pair.cancelled_pairs == 1
    assert ref.differs(s_pair.n_nmp, s_pair.cancelled_pairs)
    assert not ref.differs(ref.n_nmp, ref.cancelled_pairs)


def test_stacked_roots_are_the_single_polynomial_roots():
    rng = np.random.default_rng(0)
    P = rng.normal(size=(20, 6))
    P[3, 0] = 0.0  # a leading zero: done alone, padded with inf
    got = stacked_roots(P)
    for i, row in enumerate(P):
        want = np.sort_complex(_roots(row[1:] if i == 3 else row))
        have = np.sort_complex(got[i][np.isfinite(got[i])])
        np.testing.assert_allclose(have, want, atol=1e-9)
    assert np.isinf(got[3]).sum() == 1


def test_structure_of_rows_is_structure_of_each_row_exactly():
    """The batch's stacked structure gate gives every row's Structure.of values bit for bit,
    with each row's own cancellation distance; rows with a zero end coefficient (done alone)
    and near-cancelled pairs included."""
    rng = np.random.default_rng(0)
    for trial in range(200):
        D, m, n = rng.integers(1, 12), rng.integers(1, 9), rng.integers(1, 9)
        B = rng.normal(size=(D, m + 1)) * 10.0 ** rng.uniform(-3, 1, size=(D, 1))
        A = np.concatenate((np.ones((D, 1)), 0.5 * rng.normal(size=(D, n))), axis=1)
        if trial % 5 == 0:
            B[0, -1] = 0.0  # a zero at the origin: _roots splits it off
        if trial % 7 == 0:
            B[-1, 0] = 0.0  # a lower degree
        if trial % 3 == 0:  # a pole and a zero nearly cancelled
            A = np.tile(np.poly(np.r_[0.9, 0.5 * rng.uniform(-1, 1, n - 1)]), (D, 1))
            B = np.tile(np.poly(np.r_[0.9 + 1e-4, rng.normal(size=m - 1)]), (D, 1))
        cancellation = rng.uniform(1e-5, 1e-2, size=D)
        rows = Structure.of_rows(B, A, cancellation)
        assert rows == [Structure.of(B[i], A[i], cancellation[i]) for i in range(D)]


def test_the_prediction_gate_with_a_given_inverse_is_the_one_it_computes():
    """The batch hands the gate its own (trailing-zero padded) inverse: the same prediction."""
    from scipy import signal

    from adaptive_inverse.method.nmp_inverses import nmp_inverse
    from adaptive_inverse.method.trajectory import desired_trajectory

    Nk = 50
    r = np.concatenate([desired_trajectory(3, Nk) + k for k in range(4)])
    Bp = np.concatenate((np.zeros(len(A_TRUE) - len(B_TRUE)), B_TRUE))
    y = signal.lfilter(Bp, A_TRUE, r) + 1e-3 * np.random.default_rng(1).normal(size=r.size)
    for method, order in (("taylor", 0), ("taylor", 2), ("zpetc", 0)):
        for B in (B_TRUE, 1.02 * B_TRUE):
            inv = nmp_inverse(B, A_TRUE, method, order)
            L = max(inv.num.size, inv.den.size) + 3
            num, den = np.zeros(L), np.zeros(L)
            num[: inv.num.size], den[: inv.den.size] = inv.num, inv.den
            want = SeekPredictor(Nk, 3, method, order, 0.05)(B, A_TRUE, r, y)
            assert SeekPredictor(Nk, 3, method, order, 0.05)(B, A_TRUE, r, y, (num, den)) == want


def test_monitor_of_a_run_follows_the_held_estimates():
    """Seek 1 holds the initial model, seek k the estimate made after seek k-1 (or an older one
    when the new one was not inverted); the monitor reads the held one's structure."""
    good = polys_to_theta(B_TRUE, A_TRUE, N, M)
    zeros = _roots(B_TRUE)
    lost = np.where(np.abs(zeros) > 1, 1 / np.conj(zeros), zeros)
    bad = polys_to_theta(*_with_zeros(lost), N, M)
    thetas = np.stack([bad, good, bad])
    held = np.array([-1, 0, 1])  # seek 1: initial; seek 2: after seek 1 (bad); seek 3: good
    n_nmp_held = np.array([2, 0, 2])
    mon = monitor_run(n_nmp_held, held, thetas, (B_TRUE, A_TRUE), N, M, (B_TRUE, A_TRUE))
    assert mon.structure_changed.tolist() == [False, True, False]
    assert mon.estimate_nmp.tolist() == [0, 2, 0]
    no_ref = monitor_run(n_nmp_held, held, thetas, (B_TRUE, A_TRUE), N, M, None)
    assert not no_ref.structure_changed.any() and no_ref.reference is None


def _supervisor(**rule):
    return Supervisor(
        AcceptanceRule(**rule),
        Structure.of(B_TRUE, A_TRUE),
        pole_radius=0.995,
        cancellation=1e-3,
        censored_value=50,
    )


def test_the_gate_rejects_a_deliberately_bad_estimate_and_accepts_the_true_loop():
    sup = _supervisor(prediction=False)
    assert sup.passes(B_TRUE, A_TRUE)
    zeros = _roots(B_TRUE)
    assert not sup.passes(*_with_zeros(np.where(np.abs(zeros) > 1, 1 / np.conj(zeros), zeros)))
    unstable = A_TRUE.copy()
    unstable[-1] *= 40  # poles pushed outside the unit circle
    assert Structure.of(B_TRUE, unstable).max_pole > 1 and not sup.passes(B_TRUE, unstable)


def test_the_prediction_gate_accepts_a_model_that_explains_the_data():
    """Data from the true loop: the true model's output error is nil, so it predicts its own
    ideal t_s (8 samples for eq. 10, d = 3); a model with a wrong gain explains nothing."""
    from scipy import signal

    from adaptive_inverse.method.trajectory import desired_trajectory

    Nk = 50
    predictor = SeekPredictor(Nk, 3, "taylor", 0, 0.05)
    r = np.concatenate([desired_trajectory(3, Nk) + k for k in range(4)])  # four seeks
    Bp = np.concatenate((np.zeros(len(A_TRUE) - len(B_TRUE)), B_TRUE))
    y = signal.lfilter(Bp, A_TRUE, r)
    assert predictor(B_TRUE, A_TRUE, r, y) == 8
    assert predictor(1.3 * B_TRUE, A_TRUE, r, y) == Nk  # off by 30 %: never settles


def test_the_band_margin_refuses_a_prediction_that_ends_at_the_band_edge():
    """An output error that creeps to 0.8 of the band by the seek's end: inside the band
    (t_s as the true model's own), outside the band narrowed by band_margin 0.3 (censored)."""
    from scipy import signal

    from adaptive_inverse.method.trajectory import desired_trajectory

    Nk, w = 50, 0.05
    r = np.concatenate([desired_trajectory(3, Nk) + k for k in range(4)])
    Bp = np.concatenate((np.zeros(len(A_TRUE) - len(B_TRUE)), B_TRUE))
    creep = np.tile(np.linspace(0.0, 0.8 * w, Nk), 4)
    y = signal.lfilter(Bp, A_TRUE, r) + creep
    plain = SeekPredictor(Nk, 3, "taylor", 0, w)
    narrowed = SeekPredictor(Nk, 3, "taylor", 0, w * (1 - AcceptanceRule().band_margin))
    assert plain(B_TRUE, A_TRUE, r, y) < Nk
    assert narrowed(B_TRUE, A_TRUE, r, y) == Nk
    for bad in (-0.1, 1.0):
        with pytest.raises(ValueError, match="band_margin"):
            AcceptanceRule(band_margin=bad)


def test_revert_on_one_far_worse_seek_and_keep_on_noise():
    sup = _supervisor(prediction=False, min_fixed_seeks=5)
    for t in [10, 9, 11, 10, 10]:  # the fixed inverse's seeks
        action = sup.after_seek(t, False, B_TRUE, A_TRUE)
    assert action == "adapt" and sup.adaptive
    assert sup.after_seek(9, False, B_TRUE, A_TRUE) == "adapt"  # as good: keep adapting
    assert sup.after_seek(11, False, B_TRUE, A_TRUE) == "adapt"  # within the noise
    assert sup.after_seek(30, False, B_TRUE, A_TRUE) == "fixed"  # far worse: revert at once
    assert not sup.adaptive
    # the next try waits probe_seeks (10) seeks, then the wait doubles
    actions = [sup.after_seek(10, False, B_TRUE, A_TRUE) for _ in range(10)]
    assert actions[:9] == ["keep"] * 9 and actions[9] == "adapt"
    assert sup.after_seek(25, True, B_TRUE, A_TRUE) == "fixed"  # a censored seek counts k_f + 1
    waited = 0
    while sup.after_seek(10, False, B_TRUE, A_TRUE) == "keep":
        waited += 1
    assert waited == 19  # 20 seeks: the doubled wait


def test_always_accept_is_adaptive_lpf_reset_bit_for_bit():
    settings = SeekSettings(n_seeks=40)
    reset = run_seeks(Plant(), paper_variant("adaptive_lpf_reset"), settings, seed=5)
    always = paper_variant("adaptive_safe")
    always = replace(always, acceptance=replace(always.acceptance, rule="always"))
    safe = run_seeks(Plant(), always, settings, seed=5, model=(B_TRUE, A_TRUE))
    for field in ("y", "r", "settling", "theta", "n_nmp", "k_p", "p_trace"):
        np.testing.assert_array_equal(getattr(safe, field), getattr(reset, field), err_msg=field)
    assert not safe.fixed_held.any()


def test_safe_starts_on_the_fixed_inverse_and_needs_the_model():
    settings = SeekSettings(n_seeks=30)
    variant = paper_variant("adaptive_safe")
    with pytest.raises(ValueError, match="identified model"):
        run_seeks(Plant(), variant, settings, seed=5)
    model = (B_TRUE, A_TRUE)
    run = run_seeks(Plant(), variant, settings, seed=5, model=model)
    fixed = run_seeks(Plant(), paper_variant("nonadaptive"), settings, seed=5, model=model)
    k = AcceptanceRule().min_fixed_seeks
    assert run.fixed_held[:k].all()
    np.testing.assert_array_equal(run.y[:k], fixed.y[:k])  # the fixed inverse's seeks
    assert not run.structure_changed.any()  # it held only models of the loop's structure


def test_safe_never_loses_to_the_fixed_inverse_on_a_loop_where_adaptation_fails():
    """The HDD-like loop (9 poles, 8 zeros, one NMP zero) without the paper's pivot friction:
    the prefiltered estimates gain NMP zeros and LPF + reset settles several times slower;
    the supervisor keeps the fixed inverse."""
    from adaptive_inverse.stw.hdd_loop import hdd_closed_loop
    from adaptive_inverse.stw.loop import ClosedLoop
    from adaptive_inverse.stw.plant import PlantParams

    num, den = hdd_closed_loop()
    loop = ClosedLoop(num=num, den=den, dt=37.9e-6, name="HDD-like", dc_gain_file=1.0)
    plant = Plant(PlantParams(pivot_freq_hz=0.0, mode_freq_hz=0.0), nominal=loop)
    settings = SeekSettings(n_seeks=200, n=9, m=8)
    model = (num, den)  # the identified model stands in: the loop itself
    fixed = run_seeks(plant, paper_variant("nonadaptive"), settings, seed=3, model=model)
    reset = run_seeks(plant, paper_variant("adaptive_lpf_reset"), settings, seed=3, model=model)
    safe = run_seeks(plant, paper_variant("adaptive_safe"), settings, seed=3, model=model)
    assert reset.settling[50:].mean() > 2 * fixed.settling[50:].mean()
    assert reset.structure_changed[50:].mean() > 0.5
    assert safe.settling[50:].mean() <= fixed.settling[50:].mean() + 0.2
    assert safe.censored.sum() <= fixed.censored.sum()


def test_on_the_fixed_branch_the_last_accepted_estimate_is_probed_again():
    sup = _supervisor(prediction=False, min_fixed_seeks=2, probe_seeks=3)
    for t in [10, 10]:
        action = sup.after_seek(t, False, B_TRUE, A_TRUE)
    assert action == "adapt"
    sup.accept(B_TRUE, A_TRUE)
    assert sup.after_seek(40, False, B_TRUE, A_TRUE) == "fixed"  # far worse: revert
    zeros = _roots(B_TRUE)
    lost = _with_zeros(np.where(np.abs(zeros) > 1, 1 / np.conj(zeros), zeros))
    actions = [sup.after_seek(10, False, *lost) for _ in range(3)]
    # the new estimates fail the structure gate; after the wait the accepted one is probed
    assert actions == ["keep", "keep", "readopt"] and sup.adaptive
    assert not sup.structure_ok  # what the seek loop projects on


@pytest.mark.slow
def test_projection_keeps_the_adaptive_inverse_where_rls_drifts_off_the_structure():
    """Eq. (10), the calibrated STW, 4000 seeks: from about seek 2000 the LPF + reset estimates
    have lost the loop's NMP zeros; without projection the supervisor holds the fixed inverse
    whenever the last accepted estimate's inverse is not re-probed, with it the adaptive
    inverse stays."""
    from adaptive_inverse.pipeline.study import run_study

    on = run_study({"seeks": {"n_seeks": 4000}}, variants=["nonadaptive", "adaptive_safe"])
    off = run_study(
        {"seeks": {"n_seeks": 4000}, "acceptance": {"projection": False}},
        variants=["adaptive_safe"],
    )
    late = slice(2500, 4000)
    fixed = on.runs["nonadaptive"].settling[late].mean()
    safe_on, safe_off = on.runs["adaptive_safe"], off.runs["adaptive_safe"]
    assert safe_off.fixed_held[late].mean() > 0.1  # 0.13 measured (0.44 without band_margin)
    assert safe_on.fixed_held[late].mean() < 0.06  # 0.027 measured
    assert safe_on.settling[late].mean() < safe_off.settling[late].mean() - 0.3  # 7.96, 8.52
    assert safe_on.settling[late].mean() < fixed - 1.5
    assert not safe_on.structure_changed.any() and not safe_off.structure_changed.any()


def test_structures_from_zeros_already_computed_are_the_ones_computed_again():
    """of_rows(zeros=) takes the batched inverse's zeros for the rows it does at once: the
    same LAPACK call on the same matrix, so the same zeros bit for bit whatever rows are stacked
    with them, and the same structures (a row it does alone may hold anything)."""
    from adaptive_inverse.method.structure import Structure, companion_roots

    rng = np.random.default_rng(11)
    D = 40
    B = rng.standard_normal((D, 6))
    A = np.concatenate((np.ones((D, 1)), 0.3 * rng.standard_normal((D, 7))), axis=1)
    B[3, -1] = 0.0  # done alone by Structure.of
    zeros = companion_roots(np.where(B[:, :1] != 0, B, 1.0))
    for rows in (np.arange(D), np.arange(0, D, 3), np.array([5])):
        np.testing.assert_array_equal(companion_roots(B[rows]), zeros[rows])
    assert Structure.of_rows(B, A, 1e-3, zeros) == Structure.of_rows(B, A, 1e-3)
    zeros[3] = np.nan  # the row done alone: not read
    assert Structure.of_rows(B, A, 1e-3, zeros) == Structure.of_rows(B, A, 1e-3)


def test_the_revert_test_is_its_numpy_formula_seek_for_seek():
    """Supervisor._worse (step 5) sums the adaptive branch's last k seeks in Python floats: the
    same verdict as the formula in numpy (cumsum over the reversed window, the margin with
    np.sqrt) on every window, near the boundary included."""
    import math

    rng = np.random.default_rng(8)
    rule = AcceptanceRule(window=50, confidence=2.0)
    reference = Structure(n_nmp=1, cancelled_pairs=0, max_pole=0.9)
    verdicts = []
    for _ in range(3000):
        sup = Supervisor(rule, reference, 0.995, 1e-3, 50)
        fixed = rng.integers(5, 30, rng.integers(2, 50))
        sup._fixed.extend(int(t) for t in fixed)
        shift = fixed.mean() + rng.uniform(-5.0, 15.0)
        adapt = np.clip(np.round(shift + rng.normal(0, 4, rng.integers(1, 51))), 0, 50)
        sup._adapt.extend(int(t) for t in adapt)
        f_mean, spread, f_size = sup._fixed_stats()
        a = np.asarray(sup._adapt, float)[::-1]
        k = np.arange(1, a.size + 1)
        margin = rule.confidence * spread * np.sqrt(1.0 / k + 1.0 / f_size)
        expected = bool(np.any(np.cumsum(a) / k > f_mean + margin))
        assert sup._worse() == expected
        verdicts.append(expected)
    assert 0.1 < np.mean(verdicts) < 0.9 and math.isfinite(f_mean)
