import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from paper_loop import M, N, Q
from scipy import signal

from adaptive_inverse.method.polynomials import polys_to_theta, tf_polys
from adaptive_inverse.method.rls import (
    covariance,
    regressors,
    rls_reference,
    rls_seek_update,
    sqrt_information,
    unity_gain_theta,
)
from adaptive_inverse.stw.model import paper_model

TRUE_B, TRUE_A = tf_polys(paper_model(normalise_dc=True))
TRUE_THETA = polys_to_theta(TRUE_B, TRUE_A, N, M)


def rel_err(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_unity_gain_theta_is_a_delay_of_the_relative_degree():
    th = unity_gain_theta(N, M)
    assert th.shape == (Q,) and th[N] == 1 and th.sum() == 1
    r = np.random.default_rng(0).standard_normal(30)
    y = np.concatenate((np.zeros(N - M), r[: -(N - M)]))
    Phi, Y = regressors(r, y, N, M)
    np.testing.assert_allclose(Phi @ th, Y)


def test_regressor_layout():
    n_samples = 12
    r = np.arange(n_samples, dtype=float) + 100
    y = np.arange(n_samples, dtype=float)
    Phi, Y = regressors(r, y, N, M)
    assert Phi.shape == (n_samples - N, Q)
    # row for j = n: -y(n-1..0), r(n-p..0) with p = n - m
    np.testing.assert_array_equal(
        Phi[0], np.r_[-np.arange(N - 1, -1, -1), 100 + np.arange(M, -1, -1)]
    )
    assert Y[0] == N
    with pytest.raises(ValueError):
        regressors(r, y, N, M, start=3)


@given(
    st.integers(0, 10_000),
    st.sampled_from([1.0, 0.999, 0.98, 0.9]),
    st.integers(1, 60),
    st.floats(1e-2, 1e4),
)
@settings(max_examples=40, deadline=None)
def test_fast_form_equals_per_sample_rls_on_random_data(seed, lam, N, p0):
    rng = np.random.default_rng(seed)
    q = 13
    th0 = rng.standard_normal(q)
    G = rng.standard_normal((q, q))
    P0 = p0 * (G @ G.T / q + np.eye(q))
    Phi = rng.standard_normal((N, q))
    Y = rng.standard_normal(N)
    t_ref, P_ref = rls_reference(th0, P0, Phi, Y, lam)
    t_fast, R = rls_seek_update(th0, sqrt_information(P0), Phi, Y, lam)
    assert rel_err(t_fast, t_ref) < 1e-9
    assert rel_err(covariance(R), P_ref) < 1e-9


def test_reference_keeps_P_symmetric():
    rng = np.random.default_rng(2)
    _, P = rls_reference(
        np.zeros(Q), 1e6 * np.eye(Q), rng.standard_normal((200, Q)), rng.standard_normal(200)
    )
    assert np.array_equal(P, P.T)


def _closed_loop_data(rng, n=400, noise=0.0):
    r = rng.standard_normal(n)  # persistently exciting input
    Bp = np.concatenate((np.zeros(N - M), TRUE_B))
    y = signal.lfilter(Bp, TRUE_A, r) + noise * rng.standard_normal(n)
    return r, y


def test_rls_recovers_true_theta_from_noise_free_exciting_data():
    rng = np.random.default_rng(0)
    r, y = _closed_loop_data(rng, 2000)
    Phi, Y = regressors(r, y, N, M)
    # a weak prior: the estimate is then the least-squares solution of the data
    th, P = rls_reference(unity_gain_theta(N, M), 1e12 * np.eye(Q), Phi, Y)
    np.testing.assert_allclose(th, TRUE_THETA, atol=1e-6)
    th2, _ = rls_seek_update(unity_gain_theta(N, M), sqrt_information(1e12 * np.eye(Q)), Phi, Y)
    np.testing.assert_allclose(th2, TRUE_THETA, atol=1e-8)


def test_forgetting_tracks_a_change():
    rng = np.random.default_rng(1)
    r, y = _closed_loop_data(rng, 300)
    Phi, Y = regressors(r, y, N, M)
    th_new = TRUE_THETA.copy()
    th_new[N:] *= 1.1
    th_new[N:] *= (1 + th_new[:N].sum()) / th_new[N:].sum()  # keep unit DC gain
    Y2 = Phi @ th_new
    th, _ = rls_reference(TRUE_THETA, 1e4 * np.eye(Q), Phi, Y2, forgetting=0.95)
    np.testing.assert_allclose(th, th_new, atol=1e-6)


def test_covariance_trace_from_sqrt_information():
    rng = np.random.default_rng(4)
    G = rng.standard_normal((13, 13))
    P = G @ G.T + np.eye(Q)
    from adaptive_inverse.method.rls import covariance_trace

    assert covariance_trace(sqrt_information(P)) == pytest.approx(np.trace(P), rel=1e-10)


@pytest.mark.parametrize("order", range(1, 9))  # every prefilter.order the schema allows
@pytest.mark.parametrize("corner_hz", [25.0, 100.0, 2000.0])
def test_the_prefilter_is_the_butterworth_design_at_every_order(order, corner_hz):
    """The block maps of the prefilter (second-order sections) equal the zpk design's
    response, and every section is stable, at every order the schema allows: as one
    (b, a) polynomial the order-8 filter at 25 Hz has poles outside the unit circle."""
    from scipy import signal

    from adaptive_inverse.method.prefilter import ButterworthPrefilter

    dt, N = 68e-6, 50
    f = ButterworthPrefilter(order, corner_hz, dt, N, rest=0.0)
    # each section's poles (an odd order's first-order section is padded with a zero)
    poles = np.concatenate([np.roots(np.trim_zeros(s[3:], "b")) for s in f.sos])
    assert np.all(np.abs(poles) < 1)
    z, p, k = signal.butter(order, corner_hz, fs=1 / dt, output="zpk")
    assert np.sort_complex(poles) == pytest.approx(np.sort_complex(p), rel=1e-6)
    # the impulse response over 400 seeks, block by block, against the zpk's frequency response
    seeks = 400
    x = np.zeros(seeks * N)
    x[0] = 1.0
    h = np.concatenate(
        [f(x[i * N : (i + 1) * N], x[i * N : (i + 1) * N], 0.0)[0] for i in range(seeks)]
    )
    w = np.linspace(0, 4 * corner_hz, 9)[1:]
    _, want = signal.freqz_zpk(z, p, k, worN=w, fs=1 / dt)
    got = np.exp(-2j * np.pi * np.outer(w * dt, np.arange(h.size))) @ h
    assert np.abs(h[-N:]).max() < 1e-9 * np.abs(h).max()  # it has died out: the DTFT is whole
    assert got == pytest.approx(want, abs=1e-6)


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("q", [1, 4, 13, 20])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("forgetting,scale", [(1.0, 1.0), (0.97, 1.0), (1.0, 1e3), (0.99, 1e3)])
def test_the_ud_block_equals_ud_step_sample_by_sample_bit_for_bit(
    forgetting, scale, dtype, q, compiled
):
    """rls_ud's scalar paths -- the column recursion compiled
    (:func:`~adaptive_inverse.method.rls_compiled.ud_rows_compiled`) and in Python (Python
    floats, or numpy float32 scalars) -- are ud_step's arithmetic on arrays of the same dtype
    (a fused multiply-add in the compiled loop would fail this)."""
    from adaptive_inverse.method.rls import rls_ud, ud_step

    rng = np.random.default_rng(int(scale) + int(forgetting * 100) + q)
    n = 43
    U = (np.triu(rng.standard_normal((q, q)) * 0.1, 1) + np.eye(q)).astype(dtype)
    D = rng.uniform(0.1, 2.0, q).astype(dtype)
    Phi = (rng.standard_normal((n, q)) * scale).astype(dtype)
    Y = rng.standard_normal(n).astype(dtype)
    theta = rng.standard_normal(q).astype(dtype)
    UD = np.column_stack((U, D))
    got_theta, got_UD = rls_ud(theta, UD, Phi, Y, forgetting, compiled=compiled)
    for phi, y in zip(Phi, Y, strict=True):
        U, D, theta = ud_step(U, D, theta, phi, y, forgetting)
    assert got_theta.dtype == got_UD.dtype == dtype
    np.testing.assert_array_equal(got_theta, theta)
    np.testing.assert_array_equal(got_UD, np.column_stack((U, D)))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("stack", [(), (5,)])
def test_the_fixed_gain_block_is_fixed_gain_step_row_by_row_bit_for_bit(stack, dtype):
    """fixed_gain_block computes every row's gain at once (P is held): the same bits as
    fixed_gain_step sample by sample, for one drive and a stack, in float64 and float32."""
    from adaptive_inverse.method.rls import fixed_gain_block, fixed_gain_step

    rng = np.random.default_rng(len(stack) + (dtype == np.float32))
    q, n = 13, 43
    A = rng.standard_normal(stack + (q, q))
    P = (A @ np.swapaxes(A, -1, -2)).astype(dtype)
    theta = rng.standard_normal(stack + (q,)).astype(dtype)
    Phi = (100.0 * rng.standard_normal(stack + (n, q))).astype(dtype)
    Y = rng.standard_normal(stack + (n,)).astype(dtype)
    want = theta.copy()
    for j in range(n):
        want = fixed_gain_step(want, P, Phi[..., j, :], Y[..., j], 0.99)
    got = fixed_gain_block(theta, P, Phi, Y, 0.99)
    assert got.dtype == dtype
    np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("q", [1, 3, 7, 8, 9, 13, 16, 17, 24, 40, 127, 128])
def test_the_compiled_fixed_gain_block_is_numpys_bit_for_bit(q):
    """Defining property of :mod:`~adaptive_inverse.method.rls_compiled`: the same float64
    bits as numpy's fixed_gain_block, one drive and stacks, at every row length numpy's
    pairwise sum treats differently (below 8, the unrolled blocks of 8, the rest after them),
    on values over 40 orders of magnitude with signed zeros; more than 128 parameters are
    declined (numpy runs)."""
    from adaptive_inverse.method.rls import fixed_gain_block
    from adaptive_inverse.method.rls_compiled import fixed_gain_block_compiled

    rng = np.random.default_rng(q)
    for stack in [(), (1,), (6,)]:
        n = int(rng.integers(1, 50))
        A = rng.standard_normal(stack + (q, q)) * np.exp(rng.uniform(-20, 20, stack + (q, q)))
        P = A + np.swapaxes(A, -1, -2)
        theta = rng.standard_normal(stack + (q,))
        Phi = rng.standard_normal(stack + (n, q)) * np.exp(rng.uniform(-20, 20, stack + (n, q)))
        Phi[..., 0, :1] = -0.0
        Y = rng.standard_normal(stack + (n,))
        for lam in (1.0, 0.98):
            with np.errstate(all="ignore"):
                want = fixed_gain_block(theta, P, Phi, Y, lam, compiled=False)
                got = fixed_gain_block_compiled(theta, P, Phi, Y, lam)
            assert got is not None and got.shape == want.shape
            assert got.tobytes() == want.tobytes(), (stack, lam)
    big = np.zeros((129, 129))
    assert fixed_gain_block_compiled(np.zeros(129), big, np.zeros((2, 129)), np.zeros(2)) is None
    assert (
        fixed_gain_block_compiled(*(np.zeros(s, np.float32) for s in [3, (3, 3), (2, 3), 2]))
        is None
    )


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("q", [5, 13])
def test_the_stacked_covariance_rls_is_each_drives_rls_reference_bit_for_bit(q, dtype):
    """rls_reference_rows steps every drive's row with the single drive's products (gemv and
    dot per drive): each row equals rls_reference on that drive alone, with its own forgetting
    factor, at any stack size, in float64 and float32 (a dot done by einsum or a GEMM would
    differ in the last bits, and this test fails)."""
    from adaptive_inverse.method.rls import rls_reference_rows

    rng = np.random.default_rng(q + (dtype == np.float32))
    n = 43
    for D in (1, 3, 8):
        A = rng.standard_normal((D, q, q))
        P = (A @ np.swapaxes(A, -1, -2) + np.eye(q)).astype(dtype)
        theta = rng.standard_normal((D, q)).astype(dtype)
        Phi = (2e3 * rng.standard_normal((D, n, q))).astype(dtype)
        Y = (2e3 * rng.standard_normal((D, n))).astype(dtype)
        lam = rng.choice([1.0, 0.99, 0.95], D)
        got_theta, got_P = rls_reference_rows(theta, P, Phi, Y, lam)
        assert got_theta.dtype == got_P.dtype == dtype
        for d in range(D):
            want_theta, want_P = rls_reference(theta[d], P[d], Phi[d], Y[d], float(lam[d]))
            np.testing.assert_array_equal(got_theta[d], want_theta)
            np.testing.assert_array_equal(got_P[d], want_P)
    # regressors laid out column-major (the batched loop's may be views): the same bits
    strided = np.swapaxes(np.ascontiguousarray(np.swapaxes(Phi, 1, 2)), 1, 2)
    assert not strided.flags.c_contiguous
    got_theta, got_P = rls_reference_rows(theta, P, strided, Y, lam)
    for d in range(len(P)):
        want_theta, want_P = rls_reference(theta[d], P[d], Phi[d], Y[d], float(lam[d]))
        np.testing.assert_array_equal(got_theta[d], want_theta)
        np.testing.assert_array_equal(got_P[d], want_P)
    # the inputs are not changed; a scalar lambda is every drive's
    before = P.copy()
    a = rls_reference_rows(theta, P, Phi, Y, 0.99)
    np.testing.assert_array_equal(P, before)
    b = rls_reference_rows(theta, P, Phi, Y, np.full(len(P), 0.99))
    np.testing.assert_array_equal(a[1], b[1])
