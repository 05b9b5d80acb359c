"""The population of drives: the batched simulator against run_seeks drive by drive, the
batched inverses against nmp_inverse, the drive draws and the per-drive table."""

import numpy as np
import pandas as pd
import pytest
from scipy import signal

from adaptive_inverse.method.filtering import convolve_rows, impulse_responses, step_contributions
from adaptive_inverse.method.inversion import InversionError
from adaptive_inverse.method.nmp_inverses import METHODS, nmp_inverse
from adaptive_inverse.method.polynomials import theta_to_polys
from adaptive_inverse.studies.population import (
    CLIP_SIGMA,
    PopulationSpread,
    chunk_bounds,
    dominant_pair,
    draw_drives,
    drive_plants,
    drive_statistics,
    move_pole_pair,
    pole_frequency,
    population_summary,
    population_table,
    spread_problems,
)
from adaptive_inverse.stw.batched import (
    BatchError,
    DriveBatch,
    batched_inverse,
    run_batched,
)
from adaptive_inverse.stw.loop import ClosedLoop
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

SPREAD = PopulationSpread(
    n_drives=4,
    seed=11,
    dominant_freq=0.05,
    dominant_damping=0.1,
    mode_freq=0.02,
    ripple_amplitude=0.5,
    random_ripple_phase=True,
    loop_gain=0.05,
)


@pytest.fixture(scope="module")
def base():
    return Plant()


@pytest.fixture(scope="module")
def drives(base):
    table = draw_drives(base, SPREAD)
    return table, drive_plants(base, table)


def _same_as_single(batch_run, plants, seeds, variant, settings, model=None):
    for d, plant in enumerate(plants):
        single = run_seeks(plant, variant, settings, seed=int(seeds[d]), model=model)
        # the settling inputs: identical (quantised to the encoder resolution), hence t_s
        assert np.max(np.abs(single.y - batch_run.y[d])) <= 1e-9, (variant.name, d)
        np.testing.assert_array_equal(single.settling, batch_run.settling[d])
        np.testing.assert_array_equal(single.censored, batch_run.censored[d])
        np.testing.assert_array_equal(single.n_nmp, batch_run.n_nmp[d])
        np.testing.assert_array_equal(single.inverse_failed, batch_run.inverse_failed[d])
        # everything that feeds the estimator is the same arithmetic: the same bits
        np.testing.assert_array_equal(single.r, batch_run.r[d])
        np.testing.assert_array_equal(single.theta, batch_run.theta[d])


@pytest.mark.parametrize(
    "name",
    [
        "nonadaptive",
        "adaptive_baseline",
        "adaptive_lpf_reset",
        "adaptive_fixed_covariance",
        "adaptive_online_d",
    ],
)
def test_batched_drives_equal_run_seeks_on_each_drive_alone(drives, name):
    _, plants = drives
    settings = SeekSettings(n_seeks=150)
    seeds = np.array([21, 22, 23, 24])
    batch = DriveBatch.from_plants(plants, settings, seeds)
    variant = paper_variant(name)
    model = plants[0].nominal_polys if name == "nonadaptive" else None
    run = run_batched(batch, variant, settings, model=model, record=True)
    assert run.settling.shape == (4, 150) and not run.run_failed.any()
    _same_as_single(run, plants, seeds, variant, settings, model)


@pytest.mark.parametrize(
    "overrides",
    [
        {"forgetting": 0.99},
        {"leak": 0.5, "leak_seeks": 20.0, "leak_start": 30},
        {"regressor": "relative", "p0": 4e6},
    ],
)
def test_batched_equals_single_with_forgetting_leakage_and_relative_regressors(drives, overrides):
    _, plants = drives
    settings = SeekSettings(n_seeks=80)
    seeds = np.array([8, 9])
    batch = DriveBatch.from_plants(plants[:2], settings, seeds)
    variant = paper_variant("adaptive_lpf_reset", **overrides)
    run = run_batched(batch, variant, settings, record=True)
    _same_as_single(run, plants[:2], seeds, variant, settings)


@pytest.mark.parametrize("method,order", [("zmetc", 0), ("zpetc", 0), ("taylor", 2)])
def test_batched_equals_single_for_every_inverse_method(drives, method, order):
    _, plants = drives
    settings = SeekSettings(n_seeks=60, inverse_method=method, taylor_order=order)
    seeds = np.array([5, 6])
    batch = DriveBatch.from_plants(plants[:2], settings, seeds)
    variant = paper_variant("adaptive_lpf")
    run = run_batched(batch, variant, settings, record=True)
    _same_as_single(run, plants[:2], seeds, variant, settings)


def test_a_drive_gives_the_same_bits_alone_and_in_a_batch(drives):
    _, plants = drives
    settings = SeekSettings(n_seeks=80)
    variant = paper_variant("adaptive_lpf_reset")
    batch = DriveBatch.from_plants(plants, settings, [1, 2, 3, 4])
    together = run_batched(batch, variant, settings, record=True)
    alone = run_batched(
        DriveBatch.from_plants(plants[2:3], settings, [3]), variant, settings, record=True
    )
    for name in ("y", "r", "theta", "settling", "n_nmp"):
        np.testing.assert_array_equal(getattr(together, name)[2], getattr(alone, name)[0])


def _random_estimates(rng, count, n=7, m=5):
    """Estimates with 0..3 NMP zeros: B from chosen zeros, A from stable poles."""
    thetas = []
    for _ in range(count):
        zeros = []
        for _ in range(m // 2):
            r, ang = rng.uniform(0.3, 1.6), rng.uniform(0.1, 3.0)
            zeros += [r * np.exp(1j * ang), r * np.exp(-1j * ang)]
        zeros += list(rng.uniform(-1.8, 0.95, m - len(zeros)))
        B = rng.uniform(0.02, 0.2) * np.real(np.poly(zeros))
        poles = list(rng.uniform(-0.9, 0.9, n))
        A = np.real(np.poly(poles))
        thetas.append(np.concatenate((A[1:], B)))
    return np.array(thetas)


@pytest.mark.parametrize("n,m,count", [(7, 5, 3000), (9, 8, 800), (4, 3, 800)])
@pytest.mark.parametrize("method,order", [("taylor", 1), ("taylor", 3)] + [(m, 0) for m in METHODS])
def test_batched_inverse_equals_nmp_inverse_bit_for_bit(method, order, n, m, count):
    """Every order of model: enough estimates for the rare last-bit cases (C pow's B_u(1)^2
    against bu1 * bu1), and orders whose zero-padded rows pass numpy's 8-element unrolled
    summation where the single drive's unpadded sums do not (m = 8)."""
    rng = np.random.default_rng(3)
    theta = _random_estimates(rng, count, n, m)
    inv = batched_inverse(theta, n, m, method, order)
    counts = set()
    for d in range(theta.shape[0]):
        B, A = theta_to_polys(theta[d], n, m)
        try:
            ref = nmp_inverse(B, A, method, order)
        except InversionError:
            assert not inv.ok[d]
            continue
        assert inv.ok[d]
        L = ref.num.size
        np.testing.assert_array_equal(inv.num[d, :L], ref.num)
        np.testing.assert_array_equal(inv.den[d, :L], ref.den)
        assert np.all(inv.num[d, L:] == 0) and np.all(inv.den[d, L:] == 0)
        assert inv.n_nmp[d] == ref.n_nmp and inv.dc_gain[d] == ref.dc_gain
        counts.add(ref.n_nmp)
    assert len(counts) >= 4  # estimates with several numbers of NMP zeros


def test_batched_inverse_marks_what_cannot_be_inverted():
    theta = np.tile(np.concatenate((np.zeros(7), [1.0], np.zeros(5))), (3, 1))
    theta[1, 0] = np.nan
    theta[2, 7] = 0.0  # b_0 = 0
    inv = batched_inverse(theta, 7, 5)
    assert inv.ok.tolist() == [True, False, False]


def test_the_command_filtering_equals_lfilter_and_convolve():
    from adaptive_inverse.method.filtering import trajectory_steps
    from adaptive_inverse.method.trajectory import desired_trajectory

    rng = np.random.default_rng(1)
    num = rng.standard_normal((3, 8))
    den = np.concatenate((np.ones((3, 1)), 0.15 * rng.standard_normal((3, 7))), axis=1)
    yd = desired_trajectory(3, 400)
    got = step_contributions(num, den, trajectory_steps(yd), 400)
    for d in range(3):
        np.testing.assert_allclose(got[d], signal.lfilter(num[d], den[d], yd), atol=1e-12)
        np.testing.assert_allclose(
            convolve_rows(num[d], den[d]), np.convolve(num[d], den[d]), atol=1e-14
        )


def test_impulse_responses_equal_lfilter():
    rng = np.random.default_rng(0)
    num = rng.standard_normal((4, 8))
    den = np.concatenate((np.ones((4, 1)), 0.15 * rng.standard_normal((4, 7))), axis=1)
    h = impulse_responses(num, den, 400)
    impulse = np.zeros(400)
    impulse[0] = 1.0
    for d in range(4):
        np.testing.assert_allclose(h[d], signal.lfilter(num[d], den[d], impulse), atol=1e-13)


def test_drives_of_other_structure_share_a_batch_only_on_the_mapped_loop(base, monkeypatch):
    """Loops of different state dimensions: padded in the batch's arrays, stepped by their own
    maps (MappedPlantLoop); the stacked plant loop, which needs one dimension, refuses them."""
    from adaptive_inverse.stw import batched
    from adaptive_inverse.stw.batched import MappedPlantLoop, plant_loop

    other = Plant(params=base.params.__class__(mode_freq_hz=0.0), nominal=base.nominal)
    nx, nx_other = (p.seeking().loop_ss[0].shape[0] for p in (base, other))
    assert nx_other < nx
    batch = DriveBatch.from_plants([base, other], SeekSettings(n_seeks=5), [1, 2])
    assert batch.F.shape == (2, nx, nx)
    assert not batch.F[1, nx_other:].any() and not batch.F[1, :, nx_other:].any()
    assert isinstance(plant_loop(batch, 70), MappedPlantLoop)
    monkeypatch.setattr(batched, "MAPPED_LOOPS", 1)
    with pytest.raises(BatchError, match="different state dimensions"):
        plant_loop(batch, 70)
    with pytest.raises(BatchError, match="one noise seed per drive"):
        DriveBatch.from_plants([base], SeekSettings(n_seeks=5), [1, 2])


def test_the_structural_guard_is_refused_by_the_batched_loop(base):
    settings = SeekSettings(n_seeks=5)
    batch = DriveBatch.from_plants([base], settings, [1])
    with pytest.raises(BatchError, match="rls.guard 'structural'"):
        run_batched(batch, paper_variant("adaptive_lpf", guard="structural"), settings)


def test_the_acceptance_supervisor_needs_its_fixed_model_in_the_batched_loop(base):
    """adaptive_safe starts from and falls back to the identified model: without it the
    batched loop refuses the run, naming the variant."""
    settings = SeekSettings(n_seeks=5)
    batch = DriveBatch.from_plants([base], settings, [1])
    with pytest.raises(ValueError, match="adaptive_safe needs the identified model"):
        run_batched(batch, paper_variant("adaptive_safe"), settings)


# --- the drives ---------------------------------------------------------------------


def test_drive_zero_is_the_nominal_drive_and_drives_do_not_depend_on_the_count(base, drives):
    table, plants = drives
    assert plants[0] is base
    more = draw_drives(base, PopulationSpread(**{**SPREAD.__dict__, "n_drives": 9}))
    pd.testing.assert_frame_equal(more.iloc[:4], table)
    row0 = table.iloc[0]
    fn, zeta = pole_frequency(
        dominant_pair(*base.nominal_polys, base.sample_time), base.sample_time
    )
    assert row0.dominant_freq_hz == fn and row0.dominant_damping == zeta
    assert row0.loop_gain == 1.0 and row0.encoder_phase_deg == base.params.encoder_phase_deg
    assert row0.encoder_gain_variation == base.params.encoder_gain_variation


def test_draws_are_seeded_clipped_and_in_range(base):
    spread = PopulationSpread(**{**SPREAD.__dict__, "n_drives": 400})
    a, b = draw_drives(base, spread), draw_drives(base, spread)
    pd.testing.assert_frame_equal(a, b)
    other = draw_drives(base, PopulationSpread(**{**spread.__dict__, "seed": 12}))
    assert not a.iloc[1:].equals(other.iloc[1:])
    fn = a.dominant_freq_hz.iloc[0]
    rel = a.dominant_freq_hz / fn - 1
    assert rel.abs().max() <= CLIP_SIGMA * spread.dominant_freq + 1e-12
    assert 0.03 < rel.std() < 0.07  # a 5 % spread
    assert a.encoder_phase_deg.between(0, 360).all() and a.encoder_phase_deg.nunique() > 300
    delta = base.params.encoder_gain_variation
    assert a.encoder_gain_variation.between(delta * 0.5, delta * 1.5).all()
    ratio = a.mode_zero_freq_hz / a.mode_freq_hz
    np.testing.assert_allclose(ratio, base.params.mode_zero_freq_hz / base.params.mode_freq_hz)


def test_move_pole_pair_moves_only_that_pair_and_keeps_the_dc_gain(base):
    B, A = base.nominal_polys
    dt = base.sample_time
    pair = dominant_pair(B, A, dt)
    fn, zeta = pole_frequency(pair, dt)
    assert fn == pytest.approx(1285.6, abs=0.1) and zeta == pytest.approx(0.745, abs=1e-3)
    B2, A2 = move_pole_pair(B, A, dt, pair, 1.1, 0.9)
    poles = np.roots(A2)
    moved = poles[np.argmin(np.abs(poles - np.exp(np.log(pair) * 1.1)))]
    f2, z2 = pole_frequency(moved if moved.imag > 0 else np.conj(moved), dt)
    assert f2 == pytest.approx(1.1 * fn, rel=1e-9) and z2 == pytest.approx(0.9 * zeta, rel=1e-9)
    kept = [p for p in np.roots(A) if abs(p - pair) > 1e-9 and abs(p - np.conj(pair)) > 1e-9]
    for p in kept:
        assert np.min(np.abs(poles - p)) < 1e-9
    np.testing.assert_allclose(np.roots(B2), np.roots(B), atol=1e-9)
    assert np.polyval(B2, 1) / np.polyval(A2, 1) == pytest.approx(
        np.polyval(B, 1) / np.polyval(A, 1), rel=1e-12
    )


def test_a_perturbed_drive_loop_is_stable_with_unity_dc_gain(drives):
    _, plants = drives
    for p in plants:
        (hn, hd), _ = p.closed_loop_polys(1.0)
        assert np.max(np.abs(np.roots(hd))) < 1
        assert np.sum(hn) / np.sum(hd) == pytest.approx(1.0, abs=1e-9)


def _loop(base):
    B, A = base.nominal_polys
    return ClosedLoop(num=B, den=A, dt=base.sample_time)


def _plant_config(base):
    return dict(base.params.__dict__)


@pytest.mark.parametrize(
    "change,key",
    [
        ({"mode_freq": 0.05}, "population.spread.mode_freq = 0.05"),
        ({"dominant_damping": 0.15}, "population.spread.dominant_damping = 0.15"),
        ({"loop_gain": 0.34}, "population.spread.loop_gain = 0.34"),
        ({"dominant_freq": 0.34}, "population.spread.dominant_freq = 0.34"),
    ],
)
def test_spreads_that_make_impossible_drives_are_refused(base, change, key):
    spread = PopulationSpread(**{**SPREAD.__dict__, **change})
    problems = spread_problems(_loop(base), _plant_config(base), spread)
    assert len(problems) == 1 and problems[0].startswith(key), problems


def test_a_chunk_too_large_for_memory_is_refused():
    from adaptive_inverse.config.defaults import with_defaults
    from adaptive_inverse.pipeline.validation import population_problems

    config = with_defaults({"population": {"chunk_drives": 20000}})
    problems = population_problems(config)
    assert len(problems) == 1 and problems[0].startswith("population.chunk_drives = 20000")
    assert population_problems(with_defaults({})) == []


def test_the_default_spread_is_accepted(base):
    assert spread_problems(_loop(base), _plant_config(base), SPREAD) == []


# --- the table -----------------------------------------------------------------------


def test_drive_statistics_and_time_saved():
    settling = np.array([[10, 12, 8, 8], [20, 8, 8, 8]])
    st = drive_statistics(settling, settling > 15, startup_seeks=1)
    assert st["mean"].tolist() == [9.5, 11.0]
    assert st["worst"].tolist() == [12, 20]
    assert st["steady_mean"].tolist() == [pytest.approx(28 / 3), 8.0]
    assert st["censored"].tolist() == [0, 1]
    drives = pd.DataFrame(
        {
            "drive": [0, 1],
            "dominant_freq_hz": [1.0, 1.1],
            "dominant_damping": [0.7, 0.7],
            "mode_freq_hz": [1.0, 1.0],
            "encoder_gain_variation": [0.05, 0.05],
            "encoder_phase_deg": [0.0, 90.0],
            "loop_gain": [1.0, 1.0],
        }
    )
    fixed = drive_statistics(np.array([[12, 12, 12, 12], [14, 14, 14, 14]]), np.zeros((2, 4)), 1)
    table = population_table(
        drives,
        {"nonadaptive": fixed, "adaptive_lpf_reset": st},
        {"nonadaptive": [0, 0], "adaptive_lpf_reset": [0, 1]},
        sample_time=68e-6,
        tracks_per_surface=500_000,
    )
    saved = table["saved_s_per_surface_adaptive_lpf_reset"].to_numpy()
    np.testing.assert_allclose(saved, [2.5 * 500_000 * 68e-6, 3.0 * 500_000 * 68e-6])
    np.testing.assert_allclose(
        table["saved_s_per_1000_seeks_adaptive_lpf_reset"], [2.5 * 0.068, 3.0 * 0.068]
    )
    summary = population_summary(table, ["nonadaptive", "adaptive_lpf_reset"], 500_000)
    row = summary.set_index(["quantity", "variant"]).loc[("mean t_s (samples)", "nonadaptive")]
    assert row["mean"] == 13.0 and row["worst_drive"] == 14.0 and row["nominal_drive"] == 12.0
    worst_saving = summary[summary.quantity.str.startswith("time saved per surface")]
    assert worst_saving.worst_drive.iloc[0] == pytest.approx(2.5 * 500_000 * 68e-6)


def test_chunks_cover_every_drive_once():
    assert chunk_bounds(7, 3) == [(0, 3), (3, 6), (6, 7)]
    assert chunk_bounds(6, 6) == [(0, 6)]


def test_the_stacked_plant_loop_of_many_loops_equals_the_single_drive_loop(drives, monkeypatch):
    """More distinct loops than MAPPED_LOOPS: the stacked per-seek products (not the single
    drive's maps) give the same quantised positions, hence the same runs."""
    import adaptive_inverse.stw.batched as batched

    _, plants = drives
    settings = SeekSettings(n_seeks=60)
    seeds = np.array([31, 32, 33, 34])
    batch = DriveBatch.from_plants(plants, settings, seeds)
    monkeypatch.setattr(batched, "MAPPED_LOOPS", 0)
    loop = batched.plant_loop(batch, settings.kf + 1)
    assert isinstance(loop, batched.BatchedPlantLoop)
    variant = paper_variant("adaptive_lpf_reset")
    run = run_batched(batch, variant, settings, record=True)
    _same_as_single(run, plants, seeds, variant, settings)
