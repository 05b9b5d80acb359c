"""The on-line choice of d (``adaptive_inverse.method.online_d``, the paper's [14]): its
prediction is
the estimate's response to its own inverse (eq. 9), the choice is the smallest d with the
shortest prediction, one drive and a batch agree, and the variant commands each seek with the
d chosen after the one before."""

import numpy as np
import pytest
from scipy import signal

from adaptive_inverse.method.inversion import taylor_inverse
from adaptive_inverse.method.online_d import choose_d, model_in_delay_form, predicted_settling
from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.method.settling import settling_time
from adaptive_inverse.method.trajectory import desired_trajectory
from adaptive_inverse.studies import dsp
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, ideal_settling_time, paper_variant, run_seeks


@pytest.fixture(scope="module")
def eq10():
    m = paper_model(normalise_dc=True)
    return tf_polys(m) if hasattr(m, "num") else m


def test_the_prediction_is_the_estimates_ideal_response(eq10):
    B, A = eq10
    inv = taylor_inverse(B, A, 0)
    N, w = 50, 0.1
    pred = predicted_settling(B[None], A[None], inv.num, inv.den, [2, 3, 4], N, w)[0]
    for j, d in enumerate([2, 3, 4]):
        yd = desired_trajectory(d, N)
        num, den = model_in_delay_form(B, A)
        y = signal.lfilter(num[0], den[0], signal.lfilter(inv.num, inv.den, yd))
        st = settling_time(y, 1.0, w)
        assert pred[j] == (N if st.censored else st.samples)
        assert pred[j] == ideal_settling_time(B, A, SeekSettings(d=d, window=w))


def test_the_choice_is_the_smallest_d_with_the_shortest_prediction(eq10):
    B, A = eq10
    inv = taylor_inverse(B, A, 0)
    values = [6, 2, 4, 3, 5]
    pred = predicted_settling(B[None], A[None], inv.num, inv.den, sorted(values), 50, 0.1)[0]
    d = choose_d(B[None], A[None], inv.num, inv.den, values, 50, 0.1)[0]
    assert pred[sorted(values).index(d)] == pred.min()
    assert all(p > pred.min() for v, p in zip(sorted(values), pred, strict=True) if v < d)
    # a band no prediction reaches: every d censored, the smallest wins the tie
    assert choose_d(B[None], A[None], inv.num, inv.den, values, 8, 1e-6)[0] == 2


def test_a_drive_alone_and_in_a_padded_batch_gets_the_same_prediction(eq10):
    B, A = eq10
    inv = taylor_inverse(B, A, 0)
    L = inv.num.size + 3  # the batch pads every inverse with trailing zeros
    num = np.zeros((3, L))
    den = np.zeros((3, L))
    num[:, : inv.num.size], den[:, : inv.den.size] = inv.num, inv.den
    B3, A3 = np.tile(B, (3, 1)), np.tile(A, (3, 1))
    alone = predicted_settling(B[None], A[None], inv.num, inv.den, [2, 3, 5], 50, 0.1)
    batch = predicted_settling(B3, A3, num, den, [2, 3, 5], 50, 0.1)
    assert np.array_equal(batch, np.tile(alone, (3, 1)))


def test_the_variant_commands_each_seek_with_the_d_chosen_before_it():
    s = SeekSettings(n_seeks=12)
    variant = paper_variant("adaptive_online_d", online_d=(2, 3, 4), online_d_from=4)
    run = run_seeks(Plant(), variant, s, seed=3)
    assert np.all(run.trajectory_d[:3] == s.d)  # before from_seek: trajectory.d
    assert set(run.trajectory_d) <= {2, 3, 4}
    fixed = run_seeks(Plant(), paper_variant("adaptive_lpf_reset"), s, seed=3)
    np.testing.assert_array_equal(run.settling[:3], fixed.settling[:3])
    assert np.all(fixed.trajectory_d == s.d)
    with pytest.raises(ValueError, match="online_d"):
        paper_variant("adaptive_online_d", online_d=(0, 2))


class Ops:
    mac = 0


def direct_form(num, den, x, ops):
    """A direct-form IIR (den[0] = 1) counting its MAC: len(num) + len(den) - 1 per sample."""
    y = np.zeros_like(x)
    for k in range(x.size):
        acc = 0.0
        for i, b in enumerate(num):
            if k - i >= 0:
                acc += b * x[k - i]
            ops.mac += 1
        for i, a in enumerate(den[1:], 1):
            if k - i >= 0:
                acc -= a * y[k - i]
            ops.mac += 1
        y[k] = acc
    return y


def test_the_online_d_count_is_a_direct_form_cascade_per_candidate(eq10):
    B, A = eq10
    n, m = A.size - 1, B.size - 1
    inv = taylor_inverse(B, A, 0)
    bn, an = model_in_delay_form(B, A)
    num = np.convolve(bn[0, A.size - B.size :], inv.num)  # B * (A alpha), the delay apart
    den = np.convolve(an[0], inv.den)
    N = 50
    ops = Ops()
    for d in (2, 3):
        y = direct_form(
            num, den, np.concatenate((np.zeros(n - m), desired_trajectory(d, N)))[:N], ops
        )
        ops.mac += N  # the band check
        st = settling_time(y, 1.0, 0.1)
        pred = predicted_settling(B[None], A[None], inv.num, inv.den, [d], N, 0.1)[0, 0]
        assert pred == (N if st.censored else st.samples)
    m_n = m + 1 - inv.den.size
    piece = dsp.online_d_cost(n, m, N - 1, 2, m_n, 0)
    cascade = (m + 1) * (n + 1) + (n + 1) * inv.den.size
    assert piece.macs == ops.mac + cascade


def test_every_d_on_one_impulse_response_is_each_d_alone(eq10):
    """predicted_settling computes the filter's impulse response once and every d's response
    on it, stacked: the same numbers, bit for bit, as each d's response computed alone."""
    from adaptive_inverse.method.filtering import (
        command_steps,
        convolve_rows,
        impulse_responses,
        step_contributions,
        step_responses,
    )

    B, A = eq10
    rng = np.random.default_rng(3)
    Bs = B[None] * (1 + 0.05 * rng.standard_normal((4, B.size)))
    As = np.tile(A, (4, 1))
    invs = [taylor_inverse(b, A, 1) for b in Bs]
    num, den = np.array([i.num for i in invs]), np.array([i.den for i in invs])
    N, w, ds = 50, 0.05, [2, 3, 4, 6]
    bn, an = model_in_delay_form(Bs, As)
    cn, cd = convolve_rows(bn, num), convolve_rows(an, den)
    h = impulse_responses(cn, cd, N)
    for d in ds:
        steps = command_steps(d, N)
        assert np.array_equal(step_responses(h, steps), step_contributions(cn, cd, steps, N))
    alone = np.empty((4, len(ds)), int)
    for j, d in enumerate(ds):
        st = settling_time(step_contributions(cn, cd, command_steps(d, N), N), 1.0, w)
        alone[:, j] = np.where(st.censored, N, st.samples)
    assert np.array_equal(predicted_settling(Bs, As, num, den, ds, N, w), alone)
