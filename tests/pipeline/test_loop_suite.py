"""The loop suite (adaptive_inverse.pipeline.loop_suite, data/loop_suite.yaml): the file's checks,
the
built loops against what the file expects of them, one suite run's config, the table and
adaptive_safe's check; and the plant on a fast-sampled loop (the seek maps' Ac^N)."""

import numpy as np
import pandas as pd
import pytest

from adaptive_inverse.pipeline.loop_suite import (
    STW_NAMES,
    SuiteError,
    build_loop,
    load_suite,
    loop_structure,
    safe_against_fixed,
    suite_config,
    suite_table,
)

SUITE = "data/loop_suite.yaml"


@pytest.fixture(scope="module")
def loops(root):
    return load_suite(root / SUITE)


def test_the_suite_spans_the_orders_sample_times_and_structures_it_claims(loops, root):
    from adaptive_inverse.stw.loop import load_closed_loop

    seen = []
    for lp in loops:
        if lp.built:
            num, den, dt = build_loop(lp)
        else:
            c = load_closed_loop(root / lp.model_file)
            num, den, dt = c.num, c.den, c.dt
        got = loop_structure(num, den)
        assert got == lp.expect, lp.name
        assert np.abs(np.roots(den)).max() < 1, f"{lp.name} is unstable"
        assert abs(np.polyval(num, 1) / np.polyval(den, 1) - 1) < 1e-9  # unity DC gain
        seen.append({**got, "dt_us": dt * 1e6, "why": lp.why})
    frame = pd.DataFrame(seen)
    assert len(frame) >= 6  # eq. (10), the HDD-like loop and at least four more
    assert frame.poles.min() <= 4 and frame.poles.max() >= 10
    assert frame.dt_us.min() <= 20 and frame.dt_us.max() >= 100
    assert set(frame.relative_degree) == {1, 2, 3}
    assert set(frame.nmp_zeros) == {1, 2, 3}
    assert all(frame.why.str.len() > 40)  # every entry argues for itself


def test_the_hdd_entry_is_the_readme_s_loop(loops):
    from adaptive_inverse.stw.hdd_loop import hdd_closed_loop

    entry = next(lp for lp in loops if lp.name == "hdd_37us")
    num, den, _ = build_loop(entry)
    want_num, want_den = hdd_closed_loop()
    np.testing.assert_array_equal(num, want_num)
    np.testing.assert_array_equal(den, want_den)


def test_a_bad_suite_file_names_the_entry_and_the_key(tmp_path):
    bad = tmp_path / "suite.yaml"
    bad.write_text(
        "loops:\n"
        "  - name: a\n    dt: 5.0\n    crossover_hz: 100.0\n    modes: []\n"
        "    amplifier_hz: null\n    integrator_ratio: null\n    lead_ratio: 3.0\n"
        "    delay_samples: 1\n    expect: {poles: 1, zeros: 0, relative_degree: 1, nmp_zeros: 0}\n"
        "  - name: b\n    model_file: x.json\n    dt: 1.0e-4\n"
        "    expect: {poles: 1}\n"
        "  - name: a\n    model_file: y.json\n"
        "    expect: {poles: 1, zeros: 0, relative_degree: 1, nmp_zeros: 0}\n"
    )
    with pytest.raises(SuiteError) as err:
        load_suite(bad)
    text = str(err.value)
    assert "loop 'a': dt must be in" in text
    assert "loop 'b': a model_file entry has no build keys" in text
    assert "loop 'b': 'expect' needs exactly" in text
    assert "the name is used twice" in text
    (tmp_path / "path.yaml").write_text(
        "loops:\n  - name: ../../x\n    model_file: y.json\n"
        "    expect: {poles: 1, zeros: 0, relative_degree: 1, nmp_zeros: 0}\n"
    )
    with pytest.raises(SuiteError, match="path segment"):
        load_suite(tmp_path / "path.yaml")
    (tmp_path / "empty.yaml").write_text("loops: []\n")
    with pytest.raises(SuiteError, match="non-empty list"):
        load_suite(tmp_path / "empty.yaml")


def test_a_suite_run_is_the_study_on_that_loop(loops, root, tmp_path):
    from adaptive_inverse.config.defaults import defaults
    from adaptive_inverse.stw.loop import load_closed_loop, write_closed_loop

    entry = next(lp for lp in loops if lp.name == "rigid_100us")  # Nyquist 5 kHz
    num, den, dt = build_loop(entry)
    path = tmp_path / "rigid.json"
    write_closed_loop(path, num, den, dt)
    loop = load_closed_loop(path)
    base = defaults()
    off = suite_config(base, path, loop, False, 7)
    on = suite_config(base, path, loop, True, 7, {"max_iterations": 500})
    assert off["plant"]["calibration"] == "generic" and off["plant"]["pivot_freq_hz"] == 0
    assert on["plant"]["calibration"] == "paper" and on["plant"]["pivot_freq_hz"] > 0
    # the 6.8 kHz structural mode cannot sit below this sampler's 5 kHz Nyquist frequency
    assert on["plant"]["mode_freq_hz"] == 0.0
    assert (off["fit"]["n_poles"], off["fit"]["n_zeros"]) == (5, 3)
    assert on["fit"]["max_iterations"] == 500 and off["fit"]["max_iterations"] == 200
    assert off["identification"]["seed"] == off["seeks"]["seed"] == 7
    assert base["plant"]["model_file"] == "data/paper_model.json"  # not changed in place


def test_the_auto_corner_is_a_fraction_of_each_loop_s_bandwidth(loops, root, tmp_path):
    """prefilter.corner_hz auto: auto_fraction of the loop's -3 dB bandwidth, resolved with
    a scope note; the study's corner kept otherwise; a sweep value auto refused; a loop
    without a -3 dB crossing a ConfigError naming the key."""
    from adaptive_inverse.config.defaults import defaults
    from adaptive_inverse.method.polynomials import bandwidth_hz
    from adaptive_inverse.pipeline.scope import resolve
    from adaptive_inverse.pipeline.validation import ConfigError, cross_problems
    from adaptive_inverse.stw.loop import load_closed_loop, write_closed_loop

    base = defaults()
    eq10 = load_closed_loop(root / "data" / "paper_model.json")
    entry = next(lp for lp in loops if lp.name == "rigid_100us")
    num, den, dt = build_loop(entry)
    path = tmp_path / "rigid.json"
    write_closed_loop(path, num, den, dt)
    rigid = load_closed_loop(path)
    for loop, file in ((eq10, root / "data" / "paper_model.json"), (rigid, path)):
        cfg = suite_config(base, file, loop, False, 2, corner="auto")
        want = 0.05 * bandwidth_hz(loop.num, loop.den, loop.dt)
        assert cfg["prefilter"]["corner_hz"] == pytest.approx(want, abs=0.05)
        assert suite_config(base, file, loop, False, 2)["prefilter"]["corner_hz"] == 100.0
        assert (
            suite_config(base, file, loop, False, 2, corner=250.0)["prefilter"]["corner_hz"]
            == 250.0
        )
    assert (
        80
        < suite_config(base, root / "data" / "paper_model.json", eq10, False, 2, corner="auto")[
            "prefilter"
        ]["corner_hz"]
        < 90
    )  # eq. (10): 0.05 of 1.72 kHz, near the paper's 100 Hz
    auto = {**base, "prefilter": {**base["prefilter"], "corner_hz": "auto"}}
    cfg, scope = resolve(auto, eq10)
    assert any(n["study"] == "prefilter corner" for n in scope.notes)
    assert any("auto" in line for line in cross_problems(auto, eq10))  # unresolved: refused
    flat = tmp_path / "flat.json"
    write_closed_loop(flat, [1.0], [1.0, 0.0], 1e-4)  # a pure delay: |H| = 1 at every frequency
    with pytest.raises(ConfigError, match="prefilter.corner_hz"):
        resolve(auto, load_closed_loop(flat))


def _rows():
    rows = []
    for loop, fixed, safe, cens in (("a", 8.0, 8.1, 0), ("b", 8.0, 8.3, 0), ("c", 9.0, 7.0, 2)):
        for seed in (1, 2):
            for variant, mean, c in (("nonadaptive", fixed, 0), ("adaptive_safe", safe, cens)):
                rows.append(
                    {
                        "loop": loop,
                        "stw_effects": STW_NAMES[False],
                        "seed": seed,
                        "structural_mode": "off",
                        "variant": variant,
                        "startup_mean": mean + 1,
                        "steady_mean": mean + (seed - 1.5) * 0.2,
                        "steady_p99": mean + 2,
                        "censored": c,
                        "structure_changed_percent": 0.0,
                        "fixed_held_percent": 50.0 if variant == "adaptive_safe" else np.nan,
                        "ideal": 8,
                    }
                )
    return rows


def test_the_table_averages_the_seeds_and_the_check_applies_the_slack():
    from adaptive_inverse.pipeline.loop_suite import SuiteLoop

    loops = [SuiteLoop(name=n, description=n.upper(), why="", expect={}) for n in "abc"]
    structures = {
        n: {"poles": 4, "zeros": 3, "relative_degree": 1, "nmp_zeros": 1, "dt_us": 40.0}
        for n in "abc"
    }
    table = suite_table(_rows(), loops, structures)
    assert list(table.loop.unique()) == ["a", "b", "c"] and len(table) == 6
    row = table[(table.loop == "c") & (table.variant == "adaptive_safe")].iloc[0]
    assert row.steady_mean == pytest.approx(7.0) and row.censored == 4 and row.n_seeds == 2
    assert row.steady_spread == pytest.approx(np.std([6.9, 7.1], ddof=1))
    check = safe_against_fixed(table, slack=0.2).set_index("loop")
    assert check.loc["a", "holds"]  # 0.1 above: within the slack
    assert not check.loc["b", "holds"]  # 0.3 above
    assert not check.loc["c", "holds"]  # faster, but 4 censored seeks against none
    assert check.loc["c", "excess"] == pytest.approx(-2.0)


def test_seek_maps_on_a_fast_loop_equal_the_state_recursion(loops):
    """A 20 us loop with the paper's pivot friction: the seek maps (Ac^N by products) give
    the sample-by-sample recursion's response (squaring Ac gave a divergent Ac^N)."""
    from adaptive_inverse.stw.loop import ClosedLoop
    from adaptive_inverse.stw.plant import Plant

    entry = next(lp for lp in loops if lp.name == "mode_20us")
    num, den, dt = build_loop(entry)
    plant = Plant(nominal=ClosedLoop(num=num, den=den, dt=dt)).seeking()
    F, g, h = plant.loop_ss
    N = 50
    maps = plant.seek_maps(1.0, N)
    Ac = F - np.outer(g, h)
    AcN = np.eye(F.shape[0])
    for _ in range(N):
        AcN = Ac @ AcN
    assert np.abs(np.linalg.eigvals(maps.end[:, : F.shape[0]])).max() < 1
    np.testing.assert_allclose(
        maps.end[:, : F.shape[0]], AcN, rtol=0, atol=1e-9 * np.abs(AcN).max()
    )
    # 20 consecutive single-track seeks: the maps (r relative to each seek's start, the
    # state carried as its deviation from the rest state at the new track, as PlantLoop
    # does) against the recursion on the absolute signals
    x, xs = np.zeros(F.shape[0]), np.zeros(F.shape[0])
    r = np.ones(N)
    for s in range(20):
        u = np.concatenate((x, r, np.zeros(N)))
        y_maps = maps.out @ u + s  # absolute: the seek starts at track s
        x = maps.end @ u - maps.equilibrium
        y_rec = []
        for j in range(N):
            y_rec.append(h @ xs)
            xs = Ac @ xs + g * (s + r[j])
        np.testing.assert_allclose(y_maps, y_rec, atol=1e-8)


def test_a_suite_run_file_is_read_whole_or_refused_with_its_path(tmp_path):
    from adaptive_inverse.io import CorruptFileError
    from adaptive_inverse.pipeline.loop_suite import read_suite_run

    rows = pd.DataFrame([{**r, "corner": "study"} for r in _rows() if r["loop"] == "a"])
    path = tmp_path / "study.csv"
    rows.to_csv(path, index=False)
    args = ("a", STW_NAMES[False], "study", [1, 2], ["nonadaptive", "adaptive_safe"])
    assert len(read_suite_run(path, *args)) == 4
    for frame, why in (
        (rows.iloc[:3], "truncated"),
        (rows.assign(loop="b"), "another loop's runs"),
        (rows.assign(corner="auto"), "another corner's"),
        (rows.drop(columns="steady_mean"), "a column lost"),
    ):
        frame.to_csv(path, index=False)
        with pytest.raises(CorruptFileError, match=r"study\.csv: .*delete it") as err:
            read_suite_run(path, *args)
        assert why and str(path) in str(err.value)
