"""The DSP cost counts (``adaptive_inverse.studies.dsp``) against instrumented implementations: each
counts its own multiply-accumulates, divisions and square roots while computing the same numbers
as the library code it stands for."""

import numpy as np
import pytest
from scipy import signal

from adaptive_inverse.method.rls import rls_reference
from adaptive_inverse.studies import dsp


class Ops:
    """A DSP's operation counter."""

    def __init__(self):
        self.mac = self.div = self.sqrt = 0


def biquad_df2t(sos_row, x, ops):
    """One direct-form-II-transposed biquad, a0 = 1: 5 MAC per sample."""
    b0, b1, b2, _, a1, a2 = sos_row
    s1 = s2 = 0.0
    out = []
    for v in x:
        y = b0 * v + s1
        s1 = b1 * v - a1 * y + s2
        s2 = b2 * v - a2 * y
        ops.mac += 5
        out.append(y)
    return np.array(out)


@pytest.mark.parametrize("order", [1, 2, 4, 6])
def test_prefilter_count_is_a_df2t_biquad_cascade(order):
    sos = signal.butter(order, 0.05, output="sos")
    x = np.random.default_rng(0).standard_normal(40)
    ops = Ops()
    y = x
    for row in sos:
        y = biquad_df2t(row, y, ops)
    np.testing.assert_allclose(y, signal.sosfilt(sos, x), rtol=1e-12, atol=1e-12)
    # both signals (r and y) per sample
    assert dsp.prefilter_cost(order).macs == 2 * ops.mac // x.size


def gain_parts(theta, P, phi, y, ops):
    """``P phi``, ``1 / (1 + phi^T P phi)`` and the error ``y - phi^T theta``, counted: what
    eq. (14)-(15) share with and without eq. (16)."""
    p = theta.size
    Pphi = np.zeros(p)
    for i in range(p):
        for j in range(p):
            Pphi[i] += P[i, j] * phi[j]
            ops.mac += 1
    den = 1.0
    for i in range(p):
        den += phi[i] * Pphi[i]
        ops.mac += 1
    err = y
    for i in range(p):
        err -= phi[i] * theta[i]
        ops.mac += 1
    ops.div += 1
    return Pphi, 1.0 / den, err


def covariance_step(theta, P, phi, y, ops):
    """Eq. (14)-(16), P's upper triangle updated and mirrored, every operation counted."""
    p = theta.size
    Pphi, inv, err = gain_parts(theta, P, phi, y, ops)
    K = np.zeros(p)
    for i in range(p):
        K[i] = Pphi[i] * inv
        ops.mac += 1
    theta = theta.copy()
    for i in range(p):
        theta[i] += K[i] * err
        ops.mac += 1
    P = P.copy()
    for i in range(p):
        for j in range(i, p):
            P[i, j] -= K[i] * Pphi[j]
            P[j, i] = P[i, j]
            ops.mac += 1
    return theta, P


def test_covariance_count_is_eq_14_to_16_instrumented():
    rng = np.random.default_rng(1)
    p, rows = 6, 9
    theta, P = np.zeros(p), np.eye(p)
    Phi, Y = rng.standard_normal((rows, p)), rng.standard_normal(rows)
    ops = Ops()
    th, PP = theta, P
    for k in range(rows):
        th, PP = covariance_step(th, PP, Phi[k], Y[k], ops)
    ref_theta, ref_P = rls_reference(theta, P, Phi, Y)
    np.testing.assert_allclose(th, ref_theta, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(PP, ref_P, rtol=1e-10, atol=1e-12)
    piece = dsp.covariance_rls_cost(p, rows)
    assert (piece.macs, piece.divisions, piece.square_roots) == (ops.mac, ops.div, 0)


def householder_r(M, ops):
    """R of a Householder QR, every operation counted (the count of ``dsp.householder_cost``)."""
    A = np.array(M, float)
    a, b = A.shape
    for k in range(min(a - 1, b)):
        x = A[k:, k]
        norm2 = 0.0
        for v in x:
            norm2 += v * v
            ops.mac += 1
        alpha = -np.copysign(np.sqrt(norm2), x[0])
        ops.sqrt += 1
        v = x.copy()
        v[0] -= alpha
        scale = 1.0 / (norm2 - x[0] * alpha)  # 2 / (v^T v) = 1 / (|x|^2 - x0 alpha)
        ops.div += 1
        ops.mac += x.size  # v scaled by the reflector's factor (folded into the update)
        for j in range(k + 1, b):
            dot = 0.0
            for i in range(v.size):
                dot += v[i] * A[k + i, j]
                ops.mac += 1
            f = dot * scale
            for i in range(v.size):
                A[k + i, j] -= f * v[i]
                ops.mac += 1
        A[k, k] = alpha
        A[k + 1 :, k] = 0.0
    return np.triu(A[:b])


def test_square_root_count_is_a_householder_qr_instrumented():
    rng = np.random.default_rng(2)
    M = rng.standard_normal((12, 5))
    ops = Ops()
    R = householder_r(M, ops)
    R_ref = np.linalg.qr(M, mode="r")
    np.testing.assert_allclose(np.abs(R), np.abs(R_ref), rtol=1e-10, atol=1e-12)
    assert dsp.householder_cost(12, 5) == (ops.mac, ops.div, ops.sqrt)


def test_the_eq10_seek_fits_its_budgets_and_the_real_time_part_is_small():
    """On eq. (10)'s orders (7 poles, 5 zeros, 2 NMP), k_f = 49, 68 us: the per-sample work fits
    in a sample period and the per-seek work in a seek, on the reference DSP."""
    rows = dsp.budget(dsp.cost_table(7, 5, 49, 2, 2), 68e-6, 49)
    assert all(r["budget_percent"] < 100 for r in rows)
    real_time = sum(r["macs"] for r in rows if r["part"] == dsp.PARTS[0])
    assert real_time == 2 * 5 + (8 + 3)  # two biquads, 8 + 3 inverse taps


def test_counts_grow_with_the_orders_as_their_formulas_say():
    small, big = dsp.covariance_rls_cost(6, 40), dsp.covariance_rls_cost(12, 40)
    assert big.macs > 3 * small.macs  # ~p^2
    qr_small, qr_big = dsp.square_root_rls_cost(6, 40), dsp.square_root_rls_cost(12, 40)
    assert qr_big.macs > 3 * qr_small.macs


def test_square_root_rls_in_float32_is_float32_and_close_on_a_well_conditioned_block():
    from adaptive_inverse.method.rls import rls_seek_update

    rng = np.random.default_rng(3)
    q, N = 5, 30
    theta, R = np.zeros(q), np.eye(q)
    Phi, Y = rng.standard_normal((N, q)), rng.standard_normal(N)
    t64, R64 = rls_seek_update(theta, R, Phi, Y)
    t32, R32 = rls_seek_update(theta, R, Phi, Y, dtype=np.float32)
    assert t32.dtype == np.float32 and R32.dtype == np.float32
    np.testing.assert_allclose(t32, t64, rtol=1e-4, atol=1e-5)
    with pytest.raises(ValueError, match="float64 or float32"):
        rls_seek_update(theta, R, Phi, Y, dtype=np.float16)


def test_regressor_units_carry_the_same_prior():
    rls = {"p0": 1.0, "counts_per_track": 2000.0, "regressor": "absolute"}
    rel = dsp.regressor_rls(rls, "relative")
    assert rel["p0"] == 4e6 and rel["regressor"] == "relative"
    assert dsp.regressor_rls(rel, "absolute")["p0"] == 1.0
    assert dsp.regressor_rls(rls, "absolute") == rls


def fixed_gain_step(theta, P, phi, y, ops):
    """Eq. (14)-(15) with P held, counted: the covariance step without eq. (16)."""
    p = theta.size
    Pphi, inv, err = gain_parts(theta, P, phi, y, ops)
    theta = theta.copy()
    for i in range(p):
        k = Pphi[i] * inv
        ops.mac += 1
        theta[i] += k * err
        ops.mac += 1
    return theta


def test_fixed_covariance_count_and_arithmetic():
    from adaptive_inverse.method.rls import fixed_gain_block

    rng = np.random.default_rng(4)
    p, rows = 5, 8
    A = rng.standard_normal((p, p))
    P = A @ A.T + np.eye(p)
    theta = rng.standard_normal(p)
    Phi, Y = rng.standard_normal((rows, p)), rng.standard_normal(rows)
    ops = Ops()
    th = theta
    for k in range(rows):
        th = fixed_gain_step(th, P, Phi[k], Y[k], ops)
    np.testing.assert_allclose(fixed_gain_block(theta, P, Phi, Y), th, rtol=1e-12)
    piece = dsp.fixed_covariance_cost(p, rows)
    assert (piece.macs, piece.divisions) == (ops.mac, ops.div)


def test_fixed_covariance_estimator_is_the_covariance_form_until_the_reset_then_holds_p():
    from adaptive_inverse.method.estimators import FixedCovarianceRLS, ReferenceRLS

    rng = np.random.default_rng(5)
    n, m = 2, 1
    fixed = FixedCovarianceRLS(n, m, p0=10.0, reset_seek=2)
    ref = ReferenceRLS(n, m, p0=10.0, reset_seek=2)
    blocks = [(rng.standard_normal((6, 4)), rng.standard_normal(6)) for _ in range(4)]
    for Phi, Y in blocks[:2]:
        fixed.update(Phi, Y)
        ref.update(Phi, Y)
    np.testing.assert_array_equal(fixed.theta, ref.theta)
    held = fixed.state.copy()
    for Phi, Y in blocks[2:]:
        fixed.update(Phi, Y)
    np.testing.assert_array_equal(fixed.state, held)
    with pytest.raises(ValueError, match="reset_seek"):
        FixedCovarianceRLS(n, m, p0=1.0)


def test_the_covariance_form_keeps_its_dtype():
    """rls_reference in float32 (and long double) computes in it, not in float64."""
    rng = np.random.default_rng(6)
    P = np.eye(3, dtype=np.float32)
    theta, Pn = rls_reference(np.zeros(3), P, rng.standard_normal((4, 3)), rng.standard_normal(4))
    assert theta.dtype == np.float32 and Pn.dtype == np.float32
    _, Pl = rls_reference(np.zeros(3), P.astype(np.longdouble), np.ones((2, 3)), np.ones(2))
    assert Pl.dtype == np.longdouble


def ud_step_counted(U, D, theta, phi, y, ops):
    """Bierman's UD update (forgetting 1), every operation counted."""
    p = theta.size
    U, D = U.copy(), D.copy()
    f = np.zeros(p)
    for j in range(p):
        f[j] = phi[j]
        for i in range(j):
            f[j] += U[i, j] * phi[i]
            ops.mac += 1
    v = np.zeros(p)
    for j in range(p):
        v[j] = D[j] * f[j]
        ops.mac += 1
    alpha = 1.0 + v[0] * f[0]
    ops.mac += 1
    D[0] *= 1.0 / alpha
    ops.div += 1
    ops.mac += 1
    b = np.zeros(p)
    b[0] = v[0]
    for j in range(1, p):
        beta = alpha
        alpha = alpha + v[j] * f[j]
        ops.mac += 1
        lam = -f[j] / beta
        ops.div += 1
        D[j] *= beta / alpha
        ops.div += 1
        ops.mac += 1
        for i in range(j):
            u = U[i, j]
            U[i, j] = u + b[i] * lam
            b[i] = b[i] + v[j] * u
            ops.mac += 2
        b[j] = v[j]
    err = y
    for i in range(p):
        err -= phi[i] * theta[i]
        ops.mac += 1
    e = err / alpha
    ops.div += 1
    theta = theta.copy()
    for i in range(p):
        theta[i] += b[i] * e
        ops.mac += 1
    return U, D, theta


def test_ud_count_and_arithmetic_match_eq_14_to_16():
    from adaptive_inverse.method.rls import rls_step, ud_step

    rng = np.random.default_rng(7)
    p, rows = 5, 7
    U, D, theta = np.eye(p), np.full(p, 3.0), np.zeros(p)
    P, th_ref = 3.0 * np.eye(p), np.zeros(p)
    Phi, Y = rng.standard_normal((rows, p)), rng.standard_normal(rows)
    ops = Ops()
    Uc, Dc, thc = U, D, theta
    for k in range(rows):
        U, D, theta = ud_step(U, D, theta, Phi[k], Y[k])
        Uc, Dc, thc = ud_step_counted(Uc, Dc, thc, Phi[k], Y[k], ops)
        th_ref, P = rls_step(th_ref, P, Phi[k], Y[k])
    np.testing.assert_allclose(theta, th_ref, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(U @ np.diag(D) @ U.T, P, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(thc, theta, rtol=1e-12)
    assert np.allclose(np.tril(U, -1), 0) and np.allclose(np.diag(U), 1)
    piece = dsp.ud_rls_cost(p, rows)
    assert (piece.macs, piece.divisions, piece.square_roots) == (ops.mac, ops.div, 0)


def test_ud_with_forgetting_is_eq_14_to_16_with_forgetting():
    from adaptive_inverse.method.rls import rls_reference, rls_ud

    rng = np.random.default_rng(8)
    p = 4
    Phi, Y = rng.standard_normal((12, p)), rng.standard_normal(12)
    UD = np.column_stack((np.eye(p), np.full(p, 2.0)))
    theta, UD = rls_ud(np.zeros(p), UD, Phi, Y, forgetting=0.97)
    ref_theta, ref_P = rls_reference(np.zeros(p), 2.0 * np.eye(p), Phi, Y, forgetting=0.97)
    U, D = UD[:, :p], UD[:, p]
    np.testing.assert_allclose(theta, ref_theta, rtol=1e-10)
    np.testing.assert_allclose(U @ np.diag(D) @ U.T, ref_P, rtol=1e-10, atol=1e-12)


def test_the_precision_tables_runs_in_one_batch_are_each_run_seeks_as_the_table_calls_it():
    """``precision_table`` makes its runs in two ``run_many`` calls (the floats, then the
    words scaled by the floats' recorded ranges): each run its own estimator and stored
    coefficients in the batch, each the ``run_seeks`` call the table describes, bit for bit in
    every field its row reads (the fixed-point counts included)."""
    from functools import partial

    from adaptive_inverse.method.estimators import FixedPointRLS
    from adaptive_inverse.method.fixed_point import WORDS, scaling
    from adaptive_inverse.stw.plant import Plant
    from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

    plant, settings = Plant(), SeekSettings(n_seeks=40)
    variant, seeds = paper_variant("adaptive_lpf_reset", covariance_reset_seek=5), [2, 7]
    model = plant.nominal_polys
    spec = partial(dsp._spec, plant, variant, settings, model)
    recording = dsp._Recording(hold=True)
    floats = {
        (form, precision): [spec(seed, rls, precision, precision) for seed in seeds]
        for form, rls in dsp.DSP_FORMS.items()
        for precision in dsp.FLOATS
    }
    floats["fixed_covariance", "float64"][0] = spec(seeds[0], recording, "float64", "float64")
    done = dsp._runs_or_stops(floats)
    factory = partial(
        FixedPointRLS,
        word=WORDS["q15"],
        frac=scaling(recording.last.ranges, WORDS["q15"]),
        hold=True,
    )
    words = {("fixed_covariance", "q15"): [spec(seed, factory, "q15") for seed in seeds]}
    done.update(dsp._runs_or_stops(words))
    assert sorted(done) == sorted([*floats, *words])
    for key, specs in {**floats, **words}.items():
        for sp, run in zip(specs, done[key], strict=True):
            alone = run_seeks(
                plant,
                variant,
                settings,
                seed=sp.seed,
                model=model,
                rls=sp.rls,
                rls_dtype=sp.rls_dtype,
                coefficients=sp.coefficients,
            )
            for field in ("settling", "censored", "theta", "inverse_failed", "y"):
                np.testing.assert_array_equal(getattr(run, field), getattr(alone, field), field)
            assert dsp.run_summary(run, 10) == dsp.run_summary(alone, 10)
    assert not np.isnan(dsp.run_summary(done["fixed_covariance", "q15"][0], 10)["saturations"])
