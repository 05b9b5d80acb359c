import numpy as np
import pytest
from paper_loop import DT
from scipy import signal

from adaptive_inverse.method.polynomials import freqresp, tf_polys
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.plant import Plant, PlantParams, encoder_gain, narrowband_disturbance


def test_closed_loop_formula_without_mode():
    plant = Plant(PlantParams(mode_freq_hz=0.0))
    B, A = tf_polys(paper_model(normalise_dc=True))
    Bp = np.concatenate((np.zeros(2), B))
    for track in [0, 7, 14, 30, 42]:
        k = float(plant.gain(track))
        (num, den), _ = plant.closed_loop_polys(k)
        f = np.linspace(10, 7000, 50)
        np.testing.assert_allclose(
            freqresp(num, den, f, DT), freqresp(k * B, A + (k - 1) * Bp, f, DT), rtol=1e-10
        )
    # at k = 1 the truth is eq. (10) itself
    np.testing.assert_allclose(
        freqresp(*plant.closed_loop_polys(1.0)[0], f, DT), freqresp(B, A, f, DT), rtol=1e-10
    )


@pytest.mark.parametrize("track", [0, 14, 42])
def test_unity_dc_gain_and_stability_at_every_track(track):
    plant = Plant()
    H = plant.closed_loop(track)
    assert float(np.real(H.dcgain())) == pytest.approx(1.0, abs=1e-9)
    assert np.all(np.abs(H.poles()) < 1)


def test_gain_variation_largest_near_bandwidth():
    plant = Plant()
    tracks = np.arange(56)
    spread = {}
    for f in (100.0, 1000.0, 3000.0):
        mags = [
            abs(freqresp(*plant.closed_loop_polys(float(plant.gain(x)))[0], [f], DT)[0])
            for x in tracks
        ]
        spread[f] = np.ptp(20 * np.log10(mags))
    assert spread[1000.0] > spread[100.0]
    assert spread[1000.0] > spread[3000.0]


def test_encoder_gain_period():
    p = PlantParams(encoder_gain_variation=0.05, encoder_phase_deg=0.0)
    x = np.arange(200)
    np.testing.assert_array_equal(encoder_gain(x, p), encoder_gain(x + 56, p))
    assert encoder_gain(14, p) == pytest.approx(1.05)


def test_seek_maps_equal_time_simulation():
    plant = Plant(PlantParams(quantisation=0.0))
    k = 1.07
    N = 50
    maps = plant.seek_maps(k, N)
    rng = np.random.default_rng(3)
    r = rng.standard_normal(N)
    v = 0.01 * rng.standard_normal(N)
    (hn, hd), (sn, sd) = plant.closed_loop_polys(k)
    expected = signal.lfilter(hn, hd, r) + signal.lfilter(sn, sd, v)
    u = np.concatenate((np.zeros(maps.end.shape[0]), r, v))
    np.testing.assert_allclose(maps.out @ u, expected, atol=1e-10)
    # continuing from the end state equals simulating the concatenated record
    r2 = rng.standard_normal(N)
    u2 = np.concatenate((maps.end @ u, r2, np.zeros(N)))
    expected2 = signal.lfilter(hn, hd, np.concatenate((r, r2))) + signal.lfilter(
        sn, sd, np.concatenate((v, np.zeros(N)))
    )
    np.testing.assert_allclose(maps.out @ u2, expected2[N:], atol=1e-10)
    # equilibrium: at rest with r = 1 the output is 1
    ueq = np.concatenate((maps.equilibrium, np.ones(N), np.zeros(N)))
    np.testing.assert_allclose(maps.out @ ueq, 1.0, atol=1e-9)


def test_noise_is_seeded_and_quantised():
    plant = Plant(PlantParams(disturbance_rms=0.003))
    a = plant.simulate(3, np.ones(500), np.random.default_rng(5))
    b = plant.simulate(3, np.ones(500), np.random.default_rng(5))
    assert a.tobytes() == b.tobytes()
    np.testing.assert_allclose(a / 5e-4, np.round(a / 5e-4), atol=1e-9)


def test_narrowband_disturbance_rms_and_frequency():
    rng = np.random.default_rng(0)
    d = narrowband_disturbance(rng, 200000, 0.01, 3000.0, 0.05, DT)
    assert np.std(d) == pytest.approx(0.01, rel=0.05)
    f, p = signal.welch(d, fs=1 / DT, nperseg=4096)
    assert abs(f[np.argmax(p)] - 3000) < 100


def test_invalid_params_are_named():
    with pytest.raises(ValueError, match="sensor_noise"):
        PlantParams(sensor_noise=-1)
    with pytest.raises(ValueError, match="mode_freq_hz"):
        PlantParams(mode_freq_hz=-1.0)
    with pytest.raises(ValueError, match="Nyquist frequency 7352.9 Hz: mode_freq_hz=8000"):
        Plant(PlantParams(mode_freq_hz=8000))  # above eq. (10)'s Nyquist frequency


def test_loop_gain_drift_acts_on_seeks_only():
    base = Plant()
    drift = base.with_params(loop_gain_drift=-0.05)
    x = np.arange(60)
    np.testing.assert_array_equal(drift.gain(x), base.gain(x))  # identification
    np.testing.assert_allclose(drift.seek_gain(x), 0.95 * base.gain(x))  # seek runs
    r = np.ones(200)
    np.testing.assert_array_equal(drift.simulate(5, r), base.simulate(5, r))


def test_structural_mode_is_python_controls_prewarped_tustin_bit_for_bit():
    import control

    from adaptive_inverse.stw.plant import structural_mode

    p = PlantParams()
    wp, wz, z = 2 * np.pi * p.mode_freq_hz, 2 * np.pi * p.mode_zero_freq_hz, p.mode_damping
    Mc = control.tf([1 / wz**2, 2 * z / wz, 1], [1 / wp**2, 2 * z / wp, 1])
    for dt in (DT, 37.9e-6):
        ref = tf_polys(control.sample_system(Mc, dt, method="tustin", prewarp_frequency=wp))
        got = structural_mode(p, dt)
        assert got[0].tobytes() == ref[0].tobytes() and got[1].tobytes() == ref[1].tobytes()
    assert [c.tolist() for c in structural_mode(PlantParams(mode_freq_hz=0.0), DT)] == [
        [1.0],
        [1.0],
    ]


def _dahl_fundamental(a, n_cycles=4, n=20000):
    """Dahl's ODE dF/dx = 1 - F sgn(dx) (units x_b, F_c) under x = a sin(theta),
    integrated step by step (midpoint rule); fundamental of the last cycle."""
    th = np.linspace(0, 2 * np.pi * n_cycles, n_cycles * n + 1)
    x = a * np.sin(th)
    F = np.zeros_like(x)
    for i in range(1, x.size):
        dx = x[i] - x[i - 1]
        s = np.sign(dx)
        half = F[i - 1] + 0.5 * dx * (1 - F[i - 1] * s)
        F[i] = F[i - 1] + dx * (1 - half * s)
    t, f = th[-n - 1 : -1], F[-n - 1 : -1]
    in_phase = 2 * np.mean(f * np.sin(t)) / a
    quadrature = 2 * np.mean(f * np.cos(t)) / a
    return in_phase, quadrature / in_phase


def test_dahl_describing_function_matches_the_ode_and_its_limits():
    from adaptive_inverse.stw.plant import dahl_describing_function

    a = np.array([0.05, 0.3, 1.0, 3.0])
    g, eta = dahl_describing_function(a)
    for k, ak in enumerate(a):
        g_ode, eta_ode = _dahl_fundamental(ak)
        assert g[k] == pytest.approx(g_ode, rel=1e-3)
        assert eta[k] == pytest.approx(eta_ode, rel=1e-3)
    assert np.all(np.diff(g) < 0) and np.all(np.diff(eta) > 0)  # softer, lossier with motion
    g0, eta0 = dahl_describing_function(1e-4)
    assert g0[0] == pytest.approx(1.0, abs=1e-6) and eta0[0] < 1e-3  # a spring
    big = 500.0
    gb, etab = dahl_describing_function(big)
    assert gb[0] * etab[0] == pytest.approx(4 / (np.pi * big), rel=0.01)  # Coulomb friction
    # the small-motion series joins the quadrature, and holds where the quadrature cancels
    from adaptive_inverse.stw.plant import SMALL_AMPLITUDE

    g2, eta2 = dahl_describing_function([SMALL_AMPLITUDE * 0.999, SMALL_AMPLITUDE])
    assert g2[0] == pytest.approx(g2[1], abs=1e-9) and eta2[0] == pytest.approx(eta2[1], rel=2e-3)
    tiny_g, tiny_eta = dahl_describing_function([1e-300, 1e-12])
    assert np.all(tiny_g == 1.0) and np.all(np.isfinite(tiny_eta))
    assert tiny_eta[1] == pytest.approx(4e-12 / (3 * np.pi))


def test_pivot_friction_leaves_the_reference_loop_and_softens_the_seeks():
    from adaptive_inverse.stw.plant import (
        SEEK_AMPLITUDE,
        identification_amplitude,
        pivot_factor,
        pivot_resonance,
    )

    plant = Plant()
    p = plant.params
    ref = identification_amplitude(p.pivot_reference_rms)
    at_ref = plant.at_amplitude(ref)
    for a, b in zip(at_ref.loop_polys, plant.loop_polys, strict=True):
        np.testing.assert_array_equal(a, b)  # the nominal loop is the identified one
    assert pivot_factor(p, DT, None)[0].size == 1
    num, den = pivot_factor(p, DT, SEEK_AMPLITUDE)
    f_ref, _ = pivot_resonance(p, ref)
    f_seek, _ = pivot_resonance(p, SEEK_AMPLITUDE)
    assert f_seek < f_ref  # the larger motion breaks the bearing loose
    assert np.sum(num) / np.sum(den) == pytest.approx((f_ref / f_seek) ** 2, rel=1e-9)
    seek = plant.seeking()
    assert seek.loop_polys[1].size == plant.loop_polys[1].size + 2
    # well above the pivot resonance the loop is the nominal one again
    (hn, hd), _ = seek.closed_loop_polys(1.0)
    (n0, d0), _ = plant.closed_loop_polys(1.0)
    assert abs(freqresp(hn, hd, [5000.0], DT)[0] / freqresp(n0, d0, [5000.0], DT)[0]) == (
        pytest.approx(1.0, abs=0.01)
    )
    assert seek.seeking() == seek
    no_friction = Plant(PlantParams(pivot_freq_hz=0.0))
    for a, b in zip(no_friction.seeking().loop_polys, no_friction.loop_polys, strict=True):
        np.testing.assert_array_equal(a, b)


def test_identifying_at_the_seek_amplitude_removes_the_misidentification():
    """The mechanism: the fixed inverse degrades because the low-level identification
    sees a stiffer pivot than the seeks.  Identified at the seeks' motion, it does not."""
    from adaptive_inverse.pipeline.study import run_study
    from adaptive_inverse.stw.plant import SEEK_AMPLITUDE

    small = {"seeks": {"n_seeks": 300}, "figures": {"example_seeks": [1, 2]}}
    paper = run_study(small, variants=["nonadaptive"]).runs["nonadaptive"].settling
    at_seek = {**small, "identification": {"rms": SEEK_AMPLITUDE / np.sqrt(2)}}
    matched = run_study(at_seek, variants=["nonadaptive"]).runs["nonadaptive"].settling
    assert paper.mean() > 9.5
    assert matched.mean() < 8.6 and matched.mean() < paper.mean() - 1
