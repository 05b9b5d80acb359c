"""run_many: a study's runs batched, each run's SeekRun equal to run_seeks's bit for bit."""

from dataclasses import fields

import numpy as np
import pytest

from adaptive_inverse.errors import BatchError
from adaptive_inverse.stw.batched import (
    DriveBatch,
    MappedPlantLoop,
    batch_key,
    batch_problem,
    plant_loop,
    run_batched,
)
from adaptive_inverse.stw.many import RunSpec, run_many
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekRun, SeekSettings, paper_variant, run_seeks

S = 90


@pytest.fixture(scope="module")
def plant():
    return Plant()


def _assert_same_run(a: SeekRun, b: SeekRun):
    for f in fields(SeekRun):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype, f.name
            np.testing.assert_array_equal(x, y, err_msg=f.name)
        else:
            assert x == y, f.name


def _specs(plant):
    model = plant.nominal_polys
    base = SeekSettings(n_seeks=S)
    out = []
    for seed in (3, 4):
        for name, over, settings in [
            ("nonadaptive", {}, base),
            ("nonadaptive", {}, SeekSettings(n_seeks=S, d=5, window=0.1)),
            ("adaptive_baseline", {}, base),
            ("adaptive_lpf", {"prefilter_corner_hz": 50.0}, base),
            ("adaptive_lpf_reset", {}, SeekSettings(n_seeks=S, d=4)),
            ("adaptive_lpf_reset", {"forgetting": 0.99, "covariance_reset_seek": 5}, base),
            ("adaptive_lpf_reset", {"regressor": "relative", "p0": 4e6}, base),
            ("adaptive_lpf_reset", {"leak": 0.5, "leak_seeks": 20.0, "leak_start": 30}, base),
            ("adaptive_lpf_reset", {}, SeekSettings(n_seeks=S, window=0.02)),
            ("adaptive_lpf", {}, SeekSettings(n_seeks=S, taylor_order=2)),
            ("adaptive_fixed_covariance", {}, base),
            ("adaptive_lpf_reset", {"rls_form": "covariance"}, base),
            ("adaptive_lpf", {"rls_form": "covariance", "regressor": "relative", "p0": 4e6}, base),
            (
                "adaptive_lpf_reset",
                {
                    "rls_form": "covariance",
                    "forgetting": 0.99,
                    "leak": 0.5,
                    "leak_seeks": 20.0,
                    "leak_start": 30,
                },
                base,
            ),
            ("adaptive_baseline", {"rls_form": "covariance"}, SeekSettings(n_seeks=S, d=5)),
            ("adaptive_online_d", {}, base),
            ("adaptive_safe", {}, base),  # not batched: run alone
        ]:
            out.append(RunSpec(plant, paper_variant(name, **over), settings, seed, model))
    return out


def test_every_run_equals_run_seeks_field_for_field(plant):
    specs = _specs(plant)
    many = run_many(specs)
    assert len(many) == len(specs)
    for sp, run in zip(specs, many, strict=True):
        alone = run_seeks(sp.plant, sp.variant, sp.settings, seed=sp.seed, model=sp.model)
        _assert_same_run(alone, run)


def test_adaptive_safe_drives_run_their_supervisors_as_alone(plant):
    """adaptive_safe batched: each drive's supervisor sees what it sees alone (its settling
    times, its estimates, its history), so every action (revert to the fixed inverse, keep,
    readopt, project) lands on the same seeks; checked on runs where they occur."""
    from adaptive_inverse.method.acceptance import AcceptanceRule

    settings = SeekSettings(n_seeks=400)
    model = plant.nominal_polys
    rule = AcceptanceRule(prediction=False, min_fixed_seeks=2, probe_seeks=3)
    specs = [
        RunSpec(plant, paper_variant("adaptive_safe", **over), settings, seed, model)
        for seed in (2, 7)
        for over in ({}, {"acceptance": rule, "forgetting": 0.99})
    ]
    plain = RunSpec(plant, paper_variant("adaptive_lpf_reset"), settings, 2, model)
    specs.append(plain)  # in the same batch as the supervised drives
    runs = run_many(specs)
    for sp, run in zip(specs, runs, strict=True):
        _assert_same_run(run_seeks(sp.plant, sp.variant, sp.settings, sp.seed, sp.model), run)
    assert any(r.fixed_held[10:].any() for r in runs)  # a revert happened
    assert any(r.estimate_rejected.any() for r in runs)


def test_batches_of_any_size_give_the_same_runs(plant):
    specs = _specs(plant)[:6]
    whole = run_many(specs)
    for size in (1, 4):
        for a, b in zip(whole, run_many(specs, max_drives=size), strict=True):
            _assert_same_run(a, b)


def test_drives_on_different_loops_keep_their_own_maps(plant):
    other = Plant(plant.params.__class__(**{**vars(plant.params), "loop_gain_drift": 0.03}))
    specs = [
        RunSpec(p, paper_variant("adaptive_lpf_reset"), SeekSettings(n_seeks=S), seed)
        for p, seed in ((plant, 1), (other, 1), (plant, 2))
    ]
    for sp, run in zip(specs, run_many(specs), strict=True):
        _assert_same_run(run_seeks(sp.plant, sp.variant, sp.settings, seed=sp.seed), run)


def test_the_key_names_what_drives_must_share():
    a = batch_key(paper_variant("adaptive_lpf"), SeekSettings())
    assert a == batch_key(
        paper_variant("adaptive_lpf_reset", forgetting=0.99), SeekSettings(d=5, window=0.1)
    )
    assert a != batch_key(paper_variant("adaptive_lpf"), SeekSettings(kf=120))
    assert a != batch_key(paper_variant("adaptive_lpf"), SeekSettings(taylor_order=2))
    assert a != batch_key(paper_variant("nonadaptive"), SeekSettings())
    # the fixed covariance holds one seek's P with one forgetting factor
    fc = paper_variant("adaptive_fixed_covariance")
    assert batch_key(fc, SeekSettings()) != batch_key(
        paper_variant("adaptive_fixed_covariance", covariance_reset_seek=5), SeekSettings()
    )
    assert batch_problem(paper_variant("adaptive_safe"), SeekSettings()) is None
    assert (
        batch_problem(paper_variant("adaptive_lpf", rls_form="covariance"), SeekSettings()) is None
    )
    safe_online = paper_variant("adaptive_safe", online_d=(2, 3))
    assert "on-line d" in batch_problem(safe_online, SeekSettings())
    guarded = paper_variant("adaptive_lpf", guard="structural")
    assert "rls.guard 'structural'" in batch_problem(guarded, SeekSettings())


def test_drives_that_differ_in_a_shared_field_are_refused(plant):
    settings = [SeekSettings(n_seeks=20), SeekSettings(n_seeks=20, taylor_order=2)]
    batch = DriveBatch.from_plants([plant, plant], settings[0], [1, 2])
    with pytest.raises(BatchError, match="they differ in taylor_order"):
        run_batched(batch, paper_variant("adaptive_lpf"), settings)


def test_a_batch_on_few_loops_steps_the_single_drive_maps(plant):
    batch = DriveBatch.from_plants([plant] * 3, SeekSettings(n_seeks=5), [1, 2, 3])
    loop = plant_loop(batch, 70)
    assert isinstance(loop, MappedPlantLoop)
    assert loop.loops[0].maps is loop.loops[2].maps  # one loop's maps, computed once


def test_the_mapped_loop_steps_each_drive_as_its_own_plant_loop_bit_for_bit(plant):
    """Drives on two loops, at gains that differ between them and within one seek: the stacked
    per-map products give each drive's PlantLoop.seek, seek after seek, state carried."""
    from dataclasses import replace

    from adaptive_inverse.stw.seeks import PlantLoop

    other = Plant(params=replace(plant.params, mode_freq_hz=0.9 * plant.params.mode_freq_hz))
    other = other.seeking()
    rigid = Plant(params=replace(plant.params, mode_freq_hz=0.0)).seeking()  # fewer states
    assert rigid.loop_ss[0].shape[0] < other.loop_ss[0].shape[0]
    plants = [plant.seeking(), other, plant.seeking(), rigid, other, plant.seeking()]
    N, rng = 70, np.random.default_rng(5)
    mapped = MappedPlantLoop(plants, N)
    alone = [PlantLoop(p, N) for p in plants]
    gains = plant.gain(np.arange(1, 7))
    for i in range(12):
        k = np.array([gains[(i + d % 2) % gains.size] for d in range(len(plants))])
        r, v = rng.normal(size=(len(plants), N)), 1e-3 * rng.normal(size=(len(plants), N))
        want = np.stack([loop.seek(k[d], r[d], v[d]) for d, loop in enumerate(alone)])
        np.testing.assert_array_equal(mapped.seek(k, r, v), want)
        # and the loop states carried to the next seek (which the quantised y could hide);
        # a smaller loop's state is the first entries of its row, the rest stay zero
        for d, loop in enumerate(alone):
            np.testing.assert_array_equal(mapped._x[d, : loop._x.size], loop._x)
            assert not mapped._x[d, loop._x.size :].any()


def test_loops_of_other_state_dimensions_run_in_one_batch(plant, monkeypatch):
    """Two loops that differ in state dimension (the loop suite's STW settings, a sensitivity
    scenario's added states): one batch, each run run_seeks's bit for bit."""
    from dataclasses import replace

    from adaptive_inverse.stw import many

    rigid = Plant(params=replace(plant.params, mode_freq_hz=0.0))
    assert rigid.seeking().loop_ss[0].shape != plant.seeking().loop_ss[0].shape
    specs = [
        RunSpec(p, paper_variant(name), SeekSettings(n_seeks=S), seed, p.nominal_polys)
        for p in (plant, rigid)
        for name, seed in (("adaptive_lpf_reset", 1), ("adaptive_safe", 2))
    ]
    sizes = []
    real = many._run_batch
    monkeypatch.setattr(many, "_run_batch", lambda sp, *a: sizes.append(len(sp)) or real(sp, *a))
    runs = run_many(specs)
    assert sizes == [4]
    for sp, run in zip(specs, runs, strict=True):
        _assert_same_run(run_seeks(sp.plant, sp.variant, sp.settings, sp.seed, sp.model), run)


def test_runs_with_their_own_estimators_and_stored_coefficients_are_run_seeks_bit_for_bit(plant):
    """The DSP precision table's runs: each brings run_seeks' estimator (any form, float32, a
    fixed-point word) and stores its inverses as run_seeks' ``coefficients`` hook stores them;
    batched, each run is the one run_seeks gives, its arithmetic's counts included."""
    from functools import partial

    from adaptive_inverse.method.estimators import FixedPointRLS
    from adaptive_inverse.method.fixed_point import WORDS, scaling
    from adaptive_inverse.studies.dsp import _Recording, stored_coefficients

    settings = SeekSettings(n_seeks=60)
    model = plant.nominal_polys
    variant = paper_variant("adaptive_lpf_reset")
    ranges = {}
    for hold in (False, True):  # the float64 runs whose ranges scale the words
        recording = _Recording(hold)
        run_seeks(plant, variant, settings, seed=3, model=model, rls=recording)
        ranges[hold] = recording.last.ranges
    own = partial(RunSpec, plant, variant, settings)
    specs = []
    for seed in (3, 4):
        for rls, dtype, precision in [
            ("fast", "f4", "float32"),
            ("reference", "f4", "float32"),
            ("ud", "f8", "float64"),
            ("ud", "f4", "float32"),
            ("fixed", "f4", "float32"),
            ("fast", "f8", "float64"),
        ]:
            specs.append(own(seed, model, rls, np.dtype(dtype), stored_coefficients(precision)))
        for hold in (False, True):
            for name in ("q15", "q31"):
                word = WORDS[name]
                factory = partial(
                    FixedPointRLS, word=word, frac=scaling(ranges[hold], word), hold=hold
                )
                factory.name = f"{hold} in {name}"
                specs.append(own(seed, model, factory, None, stored_coefficients(name)))
    specs.append(  # a fixed inverse stored in float32
        RunSpec(
            plant,
            paper_variant("nonadaptive"),
            settings,
            3,
            model,
            coefficients=stored_coefficients("float32"),
        )
    )
    runs = run_many(specs)
    for sp, run in zip(specs, runs, strict=True):
        _assert_same_run(sp.single(), run)
    words = [r for r in runs if "arithmetic" in r.meta]
    assert len(words) == 8 and any(r.meta["arithmetic"]["saturations"] for r in words)


def test_an_estimate_with_b0_rounded_to_zero_is_inverted_as_the_single_drive_inverts_it():
    """A fixed-point word can round b_0 to exactly zero: the single drive's nmp_inverse then
    inverts the lower-degree B (one more sample of relative degree); the batched inverse's row is
    that inverse, with its delay, in every method."""
    from adaptive_inverse.method.nmp_inverses import nmp_inverse
    from adaptive_inverse.method.polynomials import theta_to_polys
    from adaptive_inverse.stw.batched import BATCHED_METHODS, batched_inverse

    s = SeekSettings()
    n, m = s.n, s.m
    rng = np.random.default_rng(5)
    B, A = Plant().nominal_polys
    theta = np.tile(np.concatenate((A[1:], B)), (4, 1))
    theta[:, n + 1 :] += 1e-3 * rng.standard_normal((4, m))
    theta[1:3, n] = 0.0  # b_0 exactly zero on two rows
    for method in BATCHED_METHODS:
        inv = batched_inverse(theta, n, m, method, 1)
        assert inv.ok.all()
        for d in range(4):
            one = nmp_inverse(*theta_to_polys(theta[d], n, m), method, 1)
            np.testing.assert_array_equal(inv.num[d, : one.num.size], one.num)
            np.testing.assert_array_equal(inv.den[d, : one.den.size], one.den)
            assert inv.dc_gain[d] == one.dc_gain and inv.n_nmp[d] == one.n_nmp
            assert inv.delay[d] == one.delay


def test_what_the_batch_cannot_store_or_supervise_with_its_own_estimator_runs_alone(plant):
    from adaptive_inverse.studies.dsp import stored_coefficients

    settings = SeekSettings(n_seeks=20)
    safe = paper_variant("adaptive_safe")
    store = stored_coefficients("float32")
    assert "supervisor" in batch_problem(safe, settings, own_estimator=True)
    assert "supervisor" in batch_problem(safe, settings, coefficients=store)
    zpetc = SeekSettings(n_seeks=20, inverse_method="zpetc")
    assert "Taylor" in batch_problem(paper_variant("adaptive_lpf"), zpetc, coefficients=store)
    assert batch_problem(paper_variant("adaptive_lpf"), settings, True, store) is None
    model = plant.nominal_polys
    specs = [
        RunSpec(plant, safe, settings, 3, model, "fast", np.dtype("f4")),
        RunSpec(plant, paper_variant("adaptive_lpf"), zpetc, 3, model, coefficients=store),
    ]
    for sp, run in zip(specs, run_many(specs), strict=True):
        _assert_same_run(sp.single(), run)


class _LostAt:
    """An estimator factory whose estimate becomes NaN after seek ``k`` (a float32 or fixed-point
    run that overflows)."""

    def __init__(self, k: int):
        self.k, self.name = k, f"lost at {k}"

    def __call__(self, n, m, **kw):
        from adaptive_inverse.method.estimators import FastRLS

        k = self.k

        class Lost(FastRLS):
            def _update(self, Phi, Y):
                super()._update(Phi, Y)
                if self._seek >= k:
                    self.theta = self.theta * np.nan

        return Lost(n, m, **kw)


class _DivergesAt:
    """A ``coefficients`` hook whose ``k``-th stored inverse is NaN (the loop diverges)."""

    def __init__(self, k: int):
        self.k, self.calls = k, 0

    def __call__(self, inverse):
        from dataclasses import replace

        self.calls += 1
        return replace(inverse, num=inverse.num * (np.nan if self.calls == self.k else 1.0))


def test_a_run_that_stops_leaves_the_batch_with_its_message_and_the_others_run_on(plant):
    from adaptive_inverse.errors import RunError

    settings = SeekSettings(n_seeks=40)
    model = plant.nominal_polys
    variant = paper_variant("adaptive_lpf_reset")

    def specs():  # fresh hooks: each counts its own calls
        return [
            RunSpec(plant, variant, settings, 3, model, "fast"),
            RunSpec(plant, variant, settings, 4, model, _LostAt(12)),
            RunSpec(plant, variant, settings, 5, model, "ud", coefficients=_DivergesAt(9)),
            RunSpec(plant, variant, settings, 6, model, "reference"),
            RunSpec(plant, paper_variant("adaptive_lpf"), settings, 7, model),  # not its own
            RunSpec(plant, paper_variant("adaptive_lpf"), settings, 8, model, _LostAt(30)),
        ]

    expected = []
    for sp in specs():
        try:
            expected.append(sp.single())
        except RunError as exc:
            expected.append(str(exc))
    assert [isinstance(e, str) for e in expected] == [False, True, True, False, False, True]
    assert "seek 12: the RLS estimate is not finite" in expected[1]
    assert "seek 9: the measured position is not finite" in expected[2]
    runs = run_many(specs(), stopped=True)
    for e, run in zip(expected, runs, strict=True):
        if isinstance(e, str):
            assert run == e
        else:
            _assert_same_run(e, run)
    with pytest.raises(RunError, match="not finite"):
        run_many(specs())
