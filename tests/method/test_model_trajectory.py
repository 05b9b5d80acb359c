import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from adaptive_inverse.method.polynomials import (
    bandwidth_hz,
    dc_gain,
    polys_to_theta,
    tf_polys,
    theta_to_polys,
    trim_leading_zeros,
)
from adaptive_inverse.method.trajectory import desired_trajectory
from adaptive_inverse.stw.model import paper_model


def test_printed_model_dc_gain_is_not_unity():
    H = paper_model()
    assert isinstance(H, control.TransferFunction)
    assert H.dt == pytest.approx(68e-6)
    assert float(np.real(H.dcgain())) == pytest.approx(0.98379, abs=5e-6)


def test_normalised_model_structure():
    H = paper_model(normalise_dc=True)
    assert float(np.real(H.dcgain())) == pytest.approx(1.0, abs=1e-12)
    B, A = tf_polys(H)
    assert A.size - 1 == 7 and B.size - 1 == 5  # relative degree 2
    z = control.zeros(H)
    nmp = z[np.abs(z) > 1]
    assert nmp.size == 2
    np.testing.assert_allclose(
        sorted(nmp, key=np.imag), [-1.1946 - 0.3838j, -1.1946 + 0.3838j], atol=5e-4
    )
    assert np.all(np.abs(control.poles(H)) < 1)
    # "closed-loop bandwidth near 1 kHz"
    assert 800 < bandwidth_hz(B, A, paper_model().dt) < 2000


def test_theta_round_trip():
    B, A = tf_polys(paper_model(normalise_dc=True))
    n, m = A.size - 1, B.size - 1
    th = polys_to_theta(B, A, n, m)
    B2, A2 = theta_to_polys(th, n, m)
    np.testing.assert_allclose(B2, B)
    np.testing.assert_allclose(A2, A)
    assert dc_gain(B2, A2) == pytest.approx(1.0)


def test_trim_leading_zeros():
    np.testing.assert_array_equal(trim_leading_zeros([0, 0, 1.0, 2.0]), [1.0, 2.0])
    with pytest.raises(ValueError):
        trim_leading_zeros([0.0, 0.0])


def test_trajectory_d3_paper_values():
    yd = desired_trajectory(3, 10)
    np.testing.assert_allclose(18 * yd[:7], [0, 1, 4, 9, 14, 17, 18], atol=1e-12)
    assert np.all(yd[6:] == 1.0)


@given(st.integers(1, 12))
@settings(max_examples=12, deadline=None)
def test_trajectory_equals_eq1_impulse_response(d):
    # eq. (1) as a rational function of z^-1: (1/2d^2) z^-1 (1+z^-1) (sum z^-i)^2 / (1 - z^-1)
    num = np.convolve([0, 1, 1], np.convolve(np.ones(d), np.ones(d))) / (2 * d * d)
    L = 4 * d + 3
    impulse = np.zeros(L)
    impulse[0] = 1
    expected = signal.lfilter(num, [1, -1], impulse)
    yd = desired_trajectory(d, L)
    np.testing.assert_allclose(yd, expected, atol=1e-12)
    assert yd[0] == 0 and np.all(np.diff(yd) >= 0) and np.all(yd[2 * d :] == 1)
    # symmetric: a bang-bang acceleration gives y_d(k) + y_d(2d - k) = 1
    k = np.arange(2 * d + 1)
    np.testing.assert_allclose(yd[k] + yd[2 * d - k], 1.0, atol=1e-12)


def test_trajectory_rejects_bad_d():
    with pytest.raises(ValueError, match="d must be"):
        desired_trajectory(0)


def test_sample_time_and_orders_are_the_papers():
    H = paper_model()
    assert H.dt == 68e-6  # Section III-A: T = 68 us
    assert len(H.poles()) == 7 and len(H.zeros()) == 5


def test_one_nmp_zero_test_with_its_margin():
    """``is_nmp``: the one definition of a nonminimum-phase zero, ``|z| > 1 + margin``; the
    inverse counts a zero on the unit circle (margin < 0), the fit's report does not."""
    from adaptive_inverse.method.polynomials import UNIT_CIRCLE_TOL, is_nmp, nmp_zeros

    z = np.array([0.5, 1.0, 1.0 + 1e-12, -1.5, 2.0j])
    assert is_nmp(z).tolist() == [False, False, True, True, True]
    assert is_nmp(z, -UNIT_CIRCLE_TOL).tolist() == [False, True, True, True, True]
    assert is_nmp(z, 0.6).tolist() == [False, False, False, False, True]
    assert is_nmp(z.reshape(1, -1)).shape == (1, 5)
    B = np.poly([0.5, -1.5, 3.0])
    assert sorted(nmp_zeros(B).real) == pytest.approx([-1.5, 3.0])
