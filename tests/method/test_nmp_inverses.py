"""The NMP inverses compared with the paper's Taylor inverse, each against its defining property."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adaptive_inverse.method.inversion import InversionError, split_zeros, taylor_inverse
from adaptive_inverse.method.nmp_inverses import (
    METHODS,
    comparison_table,
    lagless_response,
    nmp_inverse,
    noise_free_metrics,
    npz_ignore_inverse,
    response,
    zmetc_inverse,
    zpetc_inverse,
)
from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.seeks import SeekSettings, ideal_response

B10, A10 = tf_polys(paper_model(normalise_dc=True))
OMEGA = np.linspace(1e-3, np.pi, 400)


def lagless(inv, B, A):
    """T(e^jw) with the inverse's delay removed."""
    return lagless_response(inv, B, A, OMEGA)


def model(zeros, poles, gain=1.0):
    B = gain * np.real(np.poly(zeros))
    A = np.real(np.poly(poles))
    return B * np.polyval(A, 1.0) / np.polyval(B, 1.0), A  # unity DC gain


#: a real NMP zero, a complex NMP pair with an MP zero, and eq. (10)'s loop
MODELS = [
    model([1.6, 0.5], [0.9, 0.5, 0.2]),
    model([-1.2 + 0.6j, -1.2 - 0.6j, 0.3], [0.8, 0.6 + 0.2j, 0.6 - 0.2j, 0.1]),
    (B10, A10),
]


@pytest.mark.parametrize("B, A", MODELS)
def test_zpetc_has_zero_phase_error_and_unity_dc_gain(B, A):
    T = lagless(zpetc_inverse(B, A), B, A)
    np.testing.assert_allclose(T.imag, 0.0, atol=1e-9)
    assert T.real.min() >= -1e-12  # |B_u|^2 / B_u(1)^2
    _, Bu, _, _ = split_zeros(B)
    np.testing.assert_allclose(
        T.real, np.abs(np.polyval(Bu, np.exp(1j * OMEGA))) ** 2 / np.polyval(Bu, 1.0) ** 2
    )
    assert response(zpetc_inverse(B, A), B, A, [0.0])[0] == pytest.approx(1.0)


@pytest.mark.parametrize("B, A", MODELS)
def test_zmetc_has_zero_magnitude_error_and_a_stable_inverse(B, A):
    inv = zmetc_inverse(B, A)
    np.testing.assert_allclose(np.abs(lagless(inv, B, A)), 1.0, atol=1e-9)
    assert response(inv, B, A, [0.0])[0] == pytest.approx(1.0)
    assert np.abs(np.roots(inv.den)).max() < 1.0  # the NMP zeros mirrored inside


@pytest.mark.parametrize("B, A", MODELS)
def test_npz_ignore_keeps_the_nmp_factor_over_its_dc_gain(B, A):
    inv = npz_ignore_inverse(B, A)
    _, Bu, _, _ = split_zeros(B)
    z = np.exp(1j * OMEGA)  # T = B_u(z) / (z^(d+s) B_u(1))
    np.testing.assert_allclose(lagless(inv, B, A), np.polyval(Bu, z) / np.polyval(Bu, 1.0))


@pytest.mark.parametrize("B, A", MODELS)
def test_the_papers_zero_order_taylor_inverse_is_npz_ignore(B, A):
    t, n = taylor_inverse(B, A, 0), npz_ignore_inverse(B, A)
    np.testing.assert_allclose(t.num, n.num, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(t.den, n.den, rtol=1e-12, atol=1e-14)
    assert t.delay == n.delay and t.dc_gain == pytest.approx(n.dc_gain)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("B, A", MODELS)
def test_every_inverse_is_causal_stable_and_unity_gain(method, B, A):
    inv = nmp_inverse(B, A, method)
    assert inv.den[0] == 1.0 and len(inv.num) == len(inv.den)
    assert np.abs(np.roots(inv.den)).max() < 1.0
    assert inv.dc_gain == pytest.approx(np.polyval(A, 1.0) / np.polyval(B, 1.0))
    y = ideal_response(B, A, SeekSettings(inverse_method=method))
    assert y[-1] == pytest.approx(1.0, abs=1e-6)


@settings(max_examples=40, deadline=None)
@given(
    st.floats(1.05, 3.0),
    st.sampled_from([1, -1]),
    st.floats(-0.8, 0.8),
    st.floats(0.1, 0.9),
)
def test_defining_properties_hold_for_any_real_nmp_zero(r, sign, mp_zero, pole):
    B, A = model([sign * r, mp_zero], [pole, 0.5 * pole, -0.3])
    np.testing.assert_allclose(lagless(zpetc_inverse(B, A), B, A).imag, 0.0, atol=1e-8)
    np.testing.assert_allclose(np.abs(lagless(zmetc_inverse(B, A), B, A)), 1.0, atol=1e-8)


def test_a_minimum_phase_model_is_inverted_exactly_by_every_method():
    B, A = model([0.5, -0.3], [0.9, 0.4, 0.1])
    for method in METHODS:
        inv = nmp_inverse(B, A, method)
        assert inv.n_nmp == 0 and inv.delay == 1
        np.testing.assert_allclose(lagless(inv, B, A), 1.0, atol=1e-9)


def test_bad_requests_are_refused():
    with pytest.raises(InversionError, match="unknown inverse method 'magic'"):
        nmp_inverse(B10, A10, "magic")
    B = np.poly([1.0, 0.2])  # an NMP zero at z = 1
    for method in ("zpetc", "npz_ignore"):
        with pytest.raises(InversionError, match="z = 1"):
            nmp_inverse(B, np.poly([0.5, 0.4, 0.3]), method)
    with pytest.raises(ValueError, match="inverse_method"):
        SeekSettings(inverse_method="magic")


def test_noise_free_comparison_on_eq_10():
    rows = {
        (r["method"], r["taylor_order"]): r
        for r in noise_free_metrics(B10, A10, SeekSettings(window=0.05))
    }
    assert rows[("taylor", 0)]["ideal_settling"] == 8  # the paper's ideal 8 samples
    assert rows[("zpetc", 0)]["max_phase_error_rad"] < 1e-9
    assert rows[("zmetc", 0)]["max_magnitude_error"] < 1e-9
    assert rows[("npz_ignore", 0)]["ideal_settling"] == rows[("taylor", 0)]["ideal_settling"]
    table = comparison_table(list(rows.values()))
    assert table["adaptive_steady"].isna().all() and len(table) == 7


def test_nmp_tracking_counts_and_distances_seek_by_seek():
    from types import SimpleNamespace

    from adaptive_inverse.method.polynomials import polys_to_theta
    from adaptive_inverse.studies.fidelity import nmp_tracking, nmp_tracking_summary

    A = np.real(np.poly([0.9, 0.5, 0.2]))
    B_true = 0.3 * np.real(np.poly([1.6, 0.5]))  # one NMP zero
    B_spur = 0.3 * np.real(np.poly([1.6, 1.05]))  # the MP zero pushed just outside
    B_off = 0.3 * np.real(np.poly([1.7, 0.5]))  # the NMP zero misplaced by 0.1
    run = SimpleNamespace(
        meta={"n": 3, "m": 2},
        theta=np.array([polys_to_theta(B, A, 3, 2) for B in (B_true, B_spur, B_off)]),
    )
    t = nmp_tracking(run, B_true)
    assert list(t["n_nmp"]) == [1, 2, 1]
    np.testing.assert_allclose(t["distance"], [0.0, 0.0, 0.1], atol=1e-9)
    assert np.isnan(t["spurious_modulus"][0]) and t["spurious_modulus"][1] == pytest.approx(1.05)
    (row,) = nmp_tracking_summary({"adaptive_lpf_reset": t}, 1)
    assert (row["seeks_with_true_count"], row["seeks_with_more"], row["seeks_with_fewer"]) == (
        2,
        1,
        0,
    )
    assert row["worst_distance"] == pytest.approx(0.1)
    assert row["median_spurious_modulus"] == pytest.approx(1.05)


def test_nmp_tracking_of_stacked_zeros_is_np_roots_seek_by_seek_bit_for_bit():
    """nmp_tracking takes every seek's zeros in one stacked call: the same values as np.roots
    of each estimate, rows np.roots trims (a zero first or last coefficient) included."""
    from types import SimpleNamespace

    from paper_loop import B as B_paper

    from adaptive_inverse.method.polynomials import is_nmp, nmp_zeros
    from adaptive_inverse.studies.fidelity import nmp_tracking

    rng = np.random.default_rng(3)
    n, m = 7, 5
    theta = rng.normal(size=(400, n + m + 1))
    theta[:, n:] = B_paper * (1 + 0.3 * rng.normal(size=(400, m + 1)))
    theta[3, n], theta[5, -1], theta[7, n : n + 2] = 0.0, 0.0, 0.0
    run = SimpleNamespace(meta={"n": n, "m": m}, theta=theta)
    for B_true in (B_paper, np.array([1.0, -0.5])):  # two NMP zeros; none
        true = nmp_zeros(B_true)
        want = {"n_nmp": [], "distance": [], "spurious_modulus": []}
        for row in theta:
            zeros = np.roots(row[n:])
            est = zeros[is_nmp(zeros)]
            want["n_nmp"].append(est.size)
            want["distance"].append(
                max(np.abs(zeros - z).min() for z in true) if true.size else 0.0
            )
            extra = np.sort(np.abs(est))[: max(est.size - true.size, 0)]
            want["spurious_modulus"].append(extra.min() if extra.size else np.nan)
        got = nmp_tracking(run, B_true)
        for key, values in want.items():
            np.testing.assert_array_equal(got[key], np.asarray(values, float), err_msg=key)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("B, A", MODELS)
def test_every_inverse_is_the_models_whatever_scale_its_polynomials_are_given_in(method, B, A):
    """c B / (c A) is the same model: every method normalises A to monic together with B (ZPETC,
    ZMETC and NPZ-ignore divided A alone, so a non-monic A scaled their inverse by 1/a_0)."""
    ref = nmp_inverse(B, A, method, 1)
    for c in (2.5, -0.4):
        inv = nmp_inverse(c * B, c * A, method, 1)
        np.testing.assert_allclose(inv.num, ref.num, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(inv.den, ref.den, rtol=1e-12, atol=1e-14)
        assert inv.delay == ref.delay and inv.n_nmp == ref.n_nmp
        assert inv.dc_gain == pytest.approx(ref.dc_gain, rel=1e-12)
