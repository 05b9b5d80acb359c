import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy import signal

from adaptive_inverse.method.inversion import (
    InversionError,
    split_zeros,
    taylor_coefficients,
    taylor_inverse,
)
from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.method.settling import periodicity_peak_ratio, settling_time
from adaptive_inverse.method.trajectory import desired_trajectory
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.seeks import ideal_response

IDEAL = [0, 0, 0, 0.011194, 0.071518, 0.225334, 0.467873, 0.723263, 0.902781, 0.982381]


def simulate(B, A, inv, yd):
    r = signal.lfilter(inv.num, inv.den, yd)
    Bp = np.concatenate((np.zeros(len(A) - len(B)), B))
    return signal.lfilter(Bp, A, r)


def test_ideal_d3_response_paper_facts():
    B, A = tf_polys(paper_model(normalise_dc=True))
    inv = taylor_inverse(B, A)
    assert inv.n_nmp == 2 and inv.delay == 4 and inv.taylor_order == 0
    y = ideal_response(B, A)
    np.testing.assert_allclose(y[:10], IDEAL, atol=5e-7)
    np.testing.assert_allclose(y[10:], 1.0, atol=1e-12)  # exact from k = 10
    for w in [0.0177, 0.03, 0.05, 0.0971]:
        st_ = settling_time(y, 1.0, w)
        assert st_.samples == 8 and not st_.censored  # "8 samples"
    assert abs(y[9] - 1) < 0.0177  # "perfect after 9"


def test_fir_of_eq9_matches_simulation():
    B, A = tf_polys(paper_model(normalise_dc=True))
    inv = taylor_inverse(B, A)
    yd = desired_trajectory(3, 40)
    y = simulate(B, A, inv, yd)
    np.testing.assert_allclose(y, np.convolve(yd, inv.ideal_response_fir())[:40], atol=1e-9)


@st.composite
def nmp_models(draw):
    """Random stable models with at least one NMP zero, relative degree >= 1."""
    n = draw(st.integers(2, 7))
    m = draw(st.integers(1, n - 1))
    rad = st.floats(0.05, 0.95)
    ang = st.floats(0.1, 3.0)
    poles = []
    while len(poles) < n:
        if n - len(poles) >= 2 and draw(st.booleans()):
            p = draw(rad) * np.exp(1j * draw(ang))
            poles += [p, np.conj(p)]
        else:
            poles.append(draw(st.floats(-0.95, 0.95)))
    zeros = [draw(st.floats(1.1, 3.0)) * draw(st.sampled_from([-1, 1]))]
    while len(zeros) < m:
        if m - len(zeros) >= 2 and draw(st.booleans()):
            z = draw(st.floats(0.05, 2.5)) * np.exp(1j * draw(ang))
            zeros += [z, np.conj(z)]
        else:
            zeros.append(draw(st.floats(-2.5, 0.9)))
    A = np.real(np.poly(poles))
    B = draw(st.floats(0.1, 3.0)) * np.real(np.poly(zeros))
    order = draw(st.integers(0, 3))
    return B, A, order


@given(nmp_models())
@settings(max_examples=60, deadline=None)
def test_random_nmp_model_gives_fir_of_eq9(model):
    B, A, order = model
    zeros = np.roots(B)
    assume(np.all(np.abs(np.abs(zeros) - 1) > 1e-3))
    assume(np.min(np.abs(zeros - 1)) > 0.05)
    inv = taylor_inverse(B, A, order)
    m_n = int(np.sum(np.abs(zeros) > 1))
    p = len(A) - len(B)
    assert inv.n_nmp == m_n
    assert inv.delay == p + m_n + (order if m_n else 0)
    assert len(inv.num) == len(inv.den)  # exactly proper
    assert np.all(np.abs(np.roots(inv.den)) < 1) if len(inv.den) > 1 else True  # stable
    yd = desired_trajectory(3, 60)
    y = simulate(B, A, inv, yd)
    fir = inv.ideal_response_fir()
    np.testing.assert_allclose(y, np.convolve(yd, fir)[:60], atol=1e-7 * max(1, np.abs(y).max()))
    assert np.sum(fir) == pytest.approx(1.0, rel=1e-9)  # unity DC gain y/y_d


def test_taylor_coefficients_are_the_series_of_1_over_Bn():
    Bn = np.real(np.poly([-1.2 + 0.4j, -1.2 - 0.4j]))
    alpha = taylor_coefficients(Bn, 6)
    # (B_n(z) * sum alpha_i z^i) = 1 + O(z^7)
    prod = np.convolve(Bn[::-1], alpha)
    np.testing.assert_allclose(prod[:7], [1, 0, 0, 0, 0, 0, 0], atol=1e-12)


def test_no_nmp_zeros_is_exact_inverse():
    B = 0.5 * np.real(np.poly([0.5, -0.3]))
    A = np.real(np.poly([0.2, 0.6 + 0.2j, 0.6 - 0.2j, -0.4]))
    inv = taylor_inverse(B, A, taylor_order=3)
    assert inv.n_nmp == 0 and inv.taylor_order == 0 and inv.delay == 2
    yd = desired_trajectory(3, 30)
    y = simulate(B, A, inv, yd)
    np.testing.assert_allclose(y[2:], yd[:-2], atol=1e-12)  # y = z^-p y_d


def test_zero_on_unit_circle_is_treated_as_nmp():
    B = np.real(np.poly([-1.0, 0.3]))  # zero exactly at z = -1
    A = np.real(np.poly([0.5, 0.2, -0.1]))
    inv = taylor_inverse(B, A)
    assert inv.n_nmp == 1
    assert np.all(np.abs(np.roots(inv.den)) < 1)  # the inverse stays stable
    B2 = np.real(np.poly([-(1 - 1e-10), 0.3]))  # within 1e-9 of the circle
    assert taylor_inverse(B2, A).n_nmp == 1
    B3 = np.real(np.poly([-(1 - 1e-6), 0.3]))  # clearly inside: MP
    assert taylor_inverse(B3, A).n_nmp == 0


def test_zero_near_one_raises():
    A = np.real(np.poly([0.5, 0.2, -0.1]))
    with pytest.raises(InversionError, match="z = 1"):
        taylor_inverse(np.real(np.poly([1.0, 0.3])), A)
    with pytest.raises(InversionError, match="z = 1"):
        taylor_inverse(np.real(np.poly([1.0 + 1e-12, 0.3])), A)


def test_leading_zero_coefficients_and_degenerate_input():
    B, A = tf_polys(paper_model(normalise_dc=True))
    inv1 = taylor_inverse(B, A)
    inv2 = taylor_inverse(np.concatenate(([0.0, 0.0], B)), np.concatenate(([0.0], 2 * A)) / 2)
    np.testing.assert_allclose(inv1.num, inv2.num)
    np.testing.assert_allclose(inv1.den, inv2.den)
    with pytest.raises(InversionError, match="identically zero"):
        taylor_inverse(np.zeros(6), A)
    with pytest.raises(InversionError, match="improper"):
        taylor_inverse(np.ones(4), np.ones(2))
    with pytest.raises(InversionError):
        taylor_inverse(B, A, taylor_order=-1)


def test_split_zeros_product():
    B, _ = tf_polys(paper_model(normalise_dc=True))
    Bm, Bn, zm, zn = split_zeros(B)
    np.testing.assert_allclose(np.convolve(Bm, Bn), B, atol=1e-12)
    assert zm.size == 3 and zn.size == 2 and Bn[0] == 1


# --- settling time on constructed sequences


def test_settling_time_constructed():
    y = np.array([0, 0.5, 0.9, 1.06, 0.97, 1.0, 1.0])
    s = settling_time(y, 1.0, 0.05)
    assert s.samples == 3 and not s.censored
    s = settling_time(np.array([0, 0.5, 0.9, 1.2]), 1.0, 0.05)
    assert s.samples == 3 and s.censored
    s = settling_time(np.ones(5), 1.0, 0.05)
    assert s.samples == -1 and not s.censored
    # boundary: exactly w away counts as inside
    assert settling_time(np.array([0.0, 0.75, 1.0]), 1.0, 0.25).samples == 0


@given(st.lists(st.floats(-3, 3), min_size=1, max_size=40), st.floats(0.01, 1.0))
@settings(max_examples=100, deadline=None)
def test_settling_time_property(vals, w):
    y = np.array(vals)
    s = settling_time(y, 1.0, w)
    k = int(s.samples)
    assert np.all(np.abs(y[k + 1 :] - 1) <= w)
    if k >= 0:
        assert abs(y[k] - 1) > w
    assert bool(s.censored) == (abs(y[-1] - 1) > w)


def test_settling_time_vectorised_and_validation():
    Y = np.array([[0, 1, 1, 1], [0, 0.5, 1.2, 1.0]])
    s = settling_time(Y, 1.0, 0.05)
    np.testing.assert_array_equal(s.samples, [0, 2])
    with pytest.raises(ValueError):
        settling_time(Y, 1.0, 0.0)


def test_periodicity_peak_ratio_detects_56():
    rng = np.random.default_rng(1)
    k = np.arange(1000)
    x = np.sin(2 * np.pi * k / 56) + 0.3 * rng.standard_normal(1000)
    assert periodicity_peak_ratio(x, 56) > 50
    assert periodicity_peak_ratio(rng.standard_normal(1000), 56) < 20


def test_nan_is_outside_the_band_and_empty_input_is_refused():
    from adaptive_inverse.method.settling import summarise

    st = settling_time(np.full((1, 10), np.nan), 1.0, 0.05)
    assert st.samples[0] == 9 and st.censored[0]  # all NaN: never settled
    y = np.r_[np.zeros(3), np.ones(5), np.nan, np.nan]  # settled, then went NaN
    st = settling_time(y, 1.0, 0.05)
    assert st.samples == 9 and st.censored
    with pytest.raises(ValueError, match="at least one sample"):
        settling_time(np.zeros((3, 0)), 1.0, 0.05)
    with pytest.raises(ValueError, match="at least one"):
        summarise([], [])


def test_non_finite_models_are_refused():
    from adaptive_inverse.method.inversion import InversionError, taylor_inverse

    with pytest.raises(InversionError, match="non-finite"):
        taylor_inverse([1.0, np.nan], [1.0, -0.5, 0.1])
