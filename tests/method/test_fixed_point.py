"""Fixed-point arithmetic (``adaptive_inverse.method.fixed_point``) against exact rational
arithmetic:
every stored value must be the word nearest (ties up, then saturated) to the exact value of its
expression in the stored inputs, and the RLS on words must be the same algorithm as the float
one it is scaled from."""

import functools
import math
from fractions import Fraction

import numpy as np
import pytest

from adaptive_inverse.method import fixed_point as fp
from adaptive_inverse.method.estimators import FixedPointRLS, RangeRLS
from adaptive_inverse.method.inversion import taylor_inverse
from adaptive_inverse.method.rls import fixed_gain_block, rls_reference
from adaptive_inverse.studies import dsp

Q31 = fp.WORDS["q31"]
Q15 = fp.WORDS["q15"]


def nearest(x: Fraction, word: fp.WordFormat) -> int:
    """The word nearest to ``x`` (ties up), saturated: the definition."""
    return max(word.lo, min(word.hi, math.floor(x + Fraction(1, 2))))


def exact(q, f):
    return Fraction(int(q)) / Fraction(2) ** f if f >= 0 else Fraction(int(q)) * 2 ** (-f)


def words(rng, size, word=Q31, extremes=True):
    q = rng.integers(word.lo, word.hi + 1, size=size, dtype=np.int64)
    if extremes:
        flat = q.reshape(-1)
        flat[: min(2, flat.size)] = [word.lo, word.hi][: min(2, flat.size)]
    return q


def test_round_shift_is_round_half_up_for_int64_and_python_integers():
    rng = np.random.default_rng(0)
    t = rng.integers(-(2**61), 2**61, size=200, dtype=np.int64)
    t[:4] = [3, -3, 5, -5]  # ties at s = 1
    for s in (-3, 0, 1, 2, 17, 40, 61, 62, 63, 80):
        got = fp.round_shift(t, s)
        want = [math.floor(Fraction(int(v)) / Fraction(2) ** s + Fraction(1, 2)) for v in t]
        assert [int(g) for g in got] == want
        assert [int(g) for g in fp.round_shift(t.astype(object), s)] == want


@pytest.mark.parametrize("s", [0, 5, 15, 16, 17, 31, 45, 62, 70, 100])
def test_a_stored_dot_product_is_the_nearest_word_to_the_exact_sum(s):
    rng = np.random.default_rng(s)
    sat = fp.Saturation(Q31)
    for _ in range(20):
        a, b = words(rng, 13), words(rng, 13)
        want = nearest(Fraction(sum(int(x) * int(y) for x, y in zip(a, b, strict=True)), 2**s), Q31)
        assert int(fp.dot(a, b, s, sat)) == want
    M, v = words(rng, (6, 13)), words(rng, 13)
    got = fp.store(fp.matvec(M, v), s, sat)
    want = [
        nearest(Fraction(sum(int(x) * int(y) for x, y in zip(row, v, strict=True)), 2**s), Q31)
        for row in M
    ]
    assert got.tolist() == want


def test_products_reciprocals_and_quantization_are_exact():
    rng = np.random.default_rng(1)
    sat = fp.Saturation(Q31)
    a, b = words(rng, 50), words(rng, 50)
    for s in (0, 20, 31, 62):
        got = fp.mul(a, b, s, sat)
        assert got.tolist() == [
            nearest(Fraction(int(x) * int(y), 2**s), Q31) for x, y in zip(a, b, strict=True)
        ]
    for d, fd, fr in [(3, 0, 10), (12345, 20, 25), (1, 40, 3), (7, -5, 2), (2**31 - 1, 31, 31)]:
        got = fp.reciprocal(d, fd, fr, sat)
        assert got == nearest(Fraction(2) ** fr / exact(d, fd), Q31)
    assert fp.reciprocal(0, 10, 10, sat) is None and fp.reciprocal(-4, 10, 10, sat) is None
    x = rng.standard_normal(40) * 3.0
    for f in (0, 7, 28, 40):
        got = fp.quantize(x, f, sat)
        assert got.tolist() == [nearest(Fraction(float(v)) * 2**f, Q31) for v in x]


def test_saturation_clips_to_the_word_and_counts_each_value():
    sat = fp.Saturation(Q15)
    got = sat(np.array([40000, -40000, 5, 32767, -32768], np.int64))
    assert got.tolist() == [32767, -32768, 5, 32767, -32768] and sat.count == 2
    assert sat.scalar(2**20) == Q15.hi and sat.scalar(-(2**20)) == Q15.lo and sat.count == 4
    big = np.array([2**80, -(2**70), 3], dtype=object)
    assert sat(big).tolist() == [Q15.hi, Q15.lo, 3] and sat.count == 6


def test_binary_points_hold_the_range_with_one_bit_of_headroom():
    for x in (0.0, 1e-6, 0.7, 1.0, 2.51, 4e6):
        f = fp.frac_bits(x, Q31)
        assert x * 2 ** (f + 1) < 2**31 and (x == 0 or x * 2 ** (f + 2) >= 2**31)
    with pytest.raises(fp.FixedPointError):
        fp.frac_bits(float("nan"), Q31)
    with pytest.raises(fp.FixedPointError):
        fp.WordFormat("q63", 64)


def exact_sample(theta, P, phi, y, f, word, hold):
    """The fixed-point update of one sample in Fractions, stored value by stored value."""
    p = len(theta)
    F = {k: Fraction(2) ** v for k, v in f.items()}

    def store(x, name):
        return nearest(x * F[name], word)

    th = [exact(t, f["theta"]) for t in theta]
    Pm = [[exact(P[i][j], f["P"]) for j in range(p)] for i in range(p)]
    ph = [exact(v, f["phi"]) for v in phi]
    Pphi = [store(sum(Pm[i][j] * ph[j] for j in range(p)), "Pphi") for i in range(p)]
    Pphi_v = [exact(v, f["Pphi"]) for v in Pphi]
    lam = nearest(Fraction(1) * F["den"], word)
    den = nearest(
        Fraction(lam) + store(sum(a * b for a, b in zip(ph, Pphi_v, strict=True)), "den"), word
    )
    assert den > 0
    rec = store(1 / exact(den, f["den"]), "rec")
    k = [store(v * exact(rec, f["rec"]), "k") for v in Pphi_v]
    e = store(exact(y, f["phi"]) - sum(a * b for a, b in zip(ph, th, strict=True)), "e")
    dth = [store(exact(kk, f["k"]) * exact(e, f["e"]), "theta") for kk in k]
    theta = [nearest(Fraction(int(t) + d), word) for t, d in zip(theta, dth, strict=True)]
    if hold:
        return theta, [list(map(int, row)) for row in P]
    newP = [[0] * p for _ in range(p)]
    for i in range(p):
        for j in range(i, p):
            d = store(exact(k[i], f["k"]) * Pphi_v[j], "P")
            newP[i][j] = newP[j][i] = nearest(Fraction(int(P[i][j]) - d), word)
    return theta, newP


@pytest.mark.parametrize("hold", [False, True])
@pytest.mark.parametrize("word", ["q15", "q31"])
def test_the_rls_on_words_is_eq_14_to_16_rounded_at_every_store(hold, word):
    word = fp.WORDS[word]
    rng = np.random.default_rng(3)
    p = 3
    A = rng.standard_normal((p, p))
    Pf = A @ A.T + p * np.eye(p)
    ranges = {"phi": 1.0, "theta": 2.0, "P": float(np.abs(Pf).max()), "Pphi": 20.0}
    ranges.update(den=60.0, rec=1.0, k=2.0, e=4.0)
    f = fp.scaling(ranges, word)
    kernel = fp.FixedPointKernel(word, f)
    sat = kernel.sat
    theta = fp.quantize(rng.uniform(-1, 1, p), f["theta"], sat)
    P = fp.quantize(Pf, f["P"], sat)
    for _ in range(6):
        phi = fp.quantize(rng.uniform(-0.9, 0.9, p), f["phi"], sat)
        y = int(fp.quantize(rng.uniform(-0.9, 0.9), f["phi"], sat))
        want = exact_sample(theta.tolist(), P.tolist(), phi.tolist(), y, f, word, hold)
        theta, P = kernel.sample(theta, P, phi, y, hold)
        assert theta.tolist() == want[0] and P.tolist() == want[1]


def test_the_held_block_is_the_sample_by_sample_update_with_p_held():
    rng = np.random.default_rng(4)
    p, N = 13, 40
    A = rng.standard_normal((p, p))
    Pf = (A @ A.T + np.eye(p)) * 50.0
    Phi = rng.uniform(-0.7, 0.7, (N, p))
    Y = rng.uniform(-0.7, 0.7, N)
    rec = fp.RangeRecordingRLS()
    rec.block(np.zeros(p), Pf, Phi, Y, hold=True)
    for word in fp.WORDS.values():
        f = fp.scaling(rec.ranges, word)
        a, b = fp.FixedPointKernel(word, f), fp.FixedPointKernel(word, f)
        P = fp.quantize(Pf, f["P"], a.sat)
        fp.quantize(Pf, f["P"], b.sat)
        phi_q, y_q = fp.quantize(Phi, f["phi"], a.sat), fp.quantize(Y, f["phi"], a.sat)
        theta0 = np.zeros(p, np.int64)
        got = a.held_block(theta0, P, phi_q, y_q)
        theta = theta0
        for phi, y in zip(phi_q, y_q, strict=True):
            theta, _ = b.sample(theta, P, phi, int(y), hold=True)
        assert got.tolist() == theta.tolist()
        assert (a.sat.count, a.lost) == (b.sat.count, b.lost)


def test_range_recording_is_the_float_rls_bit_for_bit_and_records_its_largest_values():
    rng = np.random.default_rng(5)
    p, N = 5, 60
    Phi = rng.standard_normal((N, p))
    Y = Phi @ rng.standard_normal(p) + 0.01 * rng.standard_normal(N)
    P0 = 100.0 * np.eye(p)
    rec = fp.RangeRecordingRLS()
    th, P = rec.block(np.zeros(p), P0, Phi, Y, forgetting=0.99)
    th_ref, P_ref = rls_reference(np.zeros(p), P0, Phi, Y, forgetting=0.99)
    assert np.array_equal(th, th_ref) and np.array_equal(P, P_ref)
    assert rec.ranges["P"] == 100.0 and rec.ranges["phi"] >= np.abs(Phi).max()
    assert rec.ranges["den"] >= 0.99 and rec.p_diag_min == np.diag(P).min()
    th_h, _ = fp.RangeRecordingRLS().block(np.zeros(p), P_ref, Phi, Y, hold=True)
    assert np.array_equal(th_h, fixed_gain_block(np.zeros(p), P_ref, Phi, Y))


def well_conditioned_block(rng, p=4, N=300):
    Phi = rng.uniform(-0.8, 0.8, (N, p))
    theta = np.array([0.5, -0.3, 0.2, 0.1])[:p]
    return Phi, Phi @ theta + 1e-3 * rng.standard_normal(N), theta


@pytest.mark.parametrize("hold", [False, True])
def test_the_fixed_point_estimator_in_32_bit_words_tracks_the_float_one(hold):
    """Defining property and sanity: scaled from the float run, 32-bit words give the float
    estimate to a few LSB of theta's format; 16-bit words lose digits but stay near."""
    rng = np.random.default_rng(6)
    Phi, Y, _ = well_conditioned_block(rng)
    n, m = 2, 1  # p = 4
    kw = dict(p0=10.0, reset_seek=1 if hold else None)
    ref = RangeRLS(n, m, hold=hold, **kw)
    blocks = np.array_split(np.arange(Y.size), 3)
    for rows in blocks:
        ref.update(Phi[rows], Y[rows])
    errors = {}
    for name, word in fp.WORDS.items():
        est = FixedPointRLS(n, m, word=word, frac=fp.scaling(ref.ranges, word), hold=hold, **kw)
        for rows in blocks:
            est.update(Phi[rows], Y[rows])
        errors[name] = np.abs(est.estimate() - ref.estimate()).max()
        assert est.stats()["lost_updates"] == 0
    assert errors["q31"] < 1e-6 < errors["q15"] < 0.05
    assert errors["q31"] <= errors["q23"] <= errors["q15"]


def test_the_fixed_point_estimator_refuses_what_it_cannot_do():
    f = dict.fromkeys(fp.QUANTITIES, 10)
    with pytest.raises(ValueError, match="leakage"):
        FixedPointRLS(2, 1, p0=1.0, word=Q31, frac=f, leak=0.1)
    with pytest.raises(ValueError, match="reset_seek"):
        FixedPointRLS(2, 1, p0=1.0, word=Q31, frac=f, hold=True)
    with pytest.raises(fp.FixedPointError, match="binary point"):
        fp.FixedPointKernel(Q31, {k: v for k, v in f.items() if k != "e"})
    with pytest.raises(fp.FixedPointError, match="theta"):
        fp.FixedPointKernel(Q15, {**f, "theta": -1})


def test_stored_coefficients_are_words_or_float32_and_keep_the_filter_consistent():
    B = np.array([0.05, 0.02, -0.01])
    A = np.poly([0.9, 0.8, 0.5])
    inv = taylor_inverse(B * 10, A, 0)
    assert dsp.stored_coefficients("float64") is None
    for precision in ("float32", *fp.WORDS):
        stored = dsp.stored_coefficients(precision)(inv)
        assert stored.dc_gain == pytest.approx(stored.num.sum() / stored.den.sum(), rel=1e-15)
        assert stored.den[0] == 1.0
        if precision in fp.WORDS:
            word = fp.WORDS[precision]
            for c in (stored.num, stored.den):
                f = fp.frac_bits(float(np.abs(c).max()), word)
                assert np.all(c * 2.0**f == np.round(c * 2.0**f))
            np.testing.assert_allclose(stored.num, inv.num, atol=2.0 ** -(word.word_bits - 8))
        again = dsp.stored_coefficients(precision)(stored)  # storing twice changes nothing
        assert np.array_equal(again.num, stored.num) and np.array_equal(again.den, stored.den)
    with pytest.raises(ValueError, match="precision"):
        dsp.stored_coefficients("q7")


def test_a_factory_runs_as_the_seek_loops_estimator_with_its_words():
    """``run_seeks(rls=factory, coefficients=...)``: the estimator the factory builds runs the
    seeks with the run's prior and resetting; the meta reports its arithmetic; the held
    inverses are the stored ones."""
    from adaptive_inverse.stw.plant import Plant
    from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

    variant = paper_variant("adaptive_lpf_reset", regressor="relative", p0=4e6)
    s = SeekSettings(n_seeks=6)
    built = []

    def recording(n, m, **kw):
        built.append(RangeRLS(n, m, hold=True, **kw))
        return built[-1]

    ref = run_seeks(Plant(), variant, s, seed=0, rls="fixed")
    rec = run_seeks(Plant(), variant, s, seed=0, rls=recording)
    assert np.array_equal(ref.theta, rec.theta) and built[0].reset_seek == 2
    frac = fp.scaling(built[0].ranges, Q31)
    factory = functools.partial(FixedPointRLS, word=Q31, frac=frac, hold=True)
    q31 = dsp.stored_coefficients("q31")
    run = run_seeks(Plant(), variant, s, seed=0, rls=factory, coefficients=q31)
    assert set(run.meta["arithmetic"]) == {"saturations", "lost_updates"}
    assert run.meta["rls"] == "partial"
    # seek 1: the same data and float64 RLS; from seek 2 the inverse's stored words change r
    np.testing.assert_array_equal(run.theta[:1], ref.theta[:1])
    assert 0 < np.abs(run.theta[1:] - ref.theta[1:]).max() < 1e-2


def _random_kernel_case(rng, word, p):
    """Binary points drawn so that every shift of the kernel takes each of its paths (right
    by more than 62 bits, by 17..62, by exactly 16, by 1..15, none, left), with rows that
    saturate and covariances that stop being positive definite (lost updates)."""
    hi = word.word_bits - 1
    f = {k: int(rng.integers(-4, hi + 8)) for k in fp.QUANTITIES}
    f["theta"] = int(rng.integers(0, hi + 1))
    f["rec"] = int(rng.integers(-20, 30))
    f["den"] = int(rng.integers(-8, 30))
    scale = 2 ** int(rng.integers(2, hi))
    theta = rng.integers(-scale, scale, p)
    A = rng.integers(-scale, scale, (p, p))
    P = np.clip((A + A.T) // 2, word.lo, word.hi) if rng.random() < 0.3 else np.eye(p, dtype=int)
    P = P * (1 if P.max() > 1 else int(rng.integers(1, scale)))
    N = int(rng.integers(1, 30))
    Phi = words(rng, (N, p), word, extremes=rng.random() < 0.5) // 2 ** int(rng.integers(0, hi))
    Y = words(rng, N, word, extremes=False) // 2 ** int(rng.integers(0, hi))
    return f, theta.astype(np.int64), P.astype(np.int64), Phi.astype(np.int64), Y.astype(np.int64)


@pytest.mark.parametrize("word", ["q15", "q23", "q31"])
@pytest.mark.parametrize("forgetting", [1.0, 0.98])
def test_the_compiled_block_is_the_numpy_kernel_word_for_word_and_count_for_count(word, forgetting):
    """Defining property of :mod:`~adaptive_inverse.method.fixed_point_compiled`: the same
    words, saturations and lost updates as :meth:`FixedPointKernel.sample` row by row (P
    updated) and as the numpy held block (P held), on binary points that drive every shift
    path, saturating rows and non-positive denominators."""
    from adaptive_inverse.method.fixed_point_compiled import available

    assert available()
    word = fp.WORDS[word]
    rng = np.random.default_rng(17 + word.word_bits)
    seen = {"saturations": 0, "lost": 0, "compiled": 0}
    for case in range(60):
        p = int(rng.integers(1, 14))
        f, theta, P, Phi, Y = _random_kernel_case(rng, word, p)
        for hold in (False, True):
            fast = fp.FixedPointKernel(word, f, forgetting)
            slow = fp.FixedPointKernel(word, f, forgetting, compiled=False)
            if hold:
                got = fast.held_block(theta, P, Phi, Y)
                want = slow.held_block(theta, P, Phi, Y)
                assert got.tolist() == want.tolist(), case
            else:
                got = fast.block(theta, P, Phi, Y)
                want = slow.block(theta, P, Phi, Y)
                assert got[0].tolist() == want[0].tolist(), case
                assert got[1].tolist() == want[1].tolist(), case
            assert (fast.sat.count, fast.lost) == (slow.sat.count, slow.lost), case
            seen["saturations"] += slow.sat.count > 0
            seen["lost"] += slow.lost > 0
            seen["compiled"] += fast._compiled(theta, P, Phi[:0], Y[:0], not hold) is not None
    # the cases did exercise what they are for
    assert seen["saturations"] > 20 and seen["lost"] > 5 and seen["compiled"] > 60, seen
