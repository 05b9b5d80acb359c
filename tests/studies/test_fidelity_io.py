import json

import numpy as np
import pandas as pd
import pytest

from adaptive_inverse.io import load_npz, save_npz
from adaptive_inverse.method.polynomials import nmp_zeros, tf_polys
from adaptive_inverse.pipeline.validation import ConfigError, check_consistency
from adaptive_inverse.plots.figures import save_figure
from adaptive_inverse.studies.fidelity import (
    PAPER_EXAMPLE_SEEKS,
    fidelity_table,
    ideal_metrics,
    nmp_zero_distance,
    run_metrics,
    theta_periodic_amplitude,
)
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, ideal_response, paper_variant, run_seeks


def test_theta_periodic_amplitude_recovers_a_56_seek_sinusoid():
    k = np.arange(400)
    theta = np.column_stack(
        [0.3 * np.sin(2 * np.pi * k / 56 + 0.4) + 0.001 * k, 0.1 * np.cos(2 * np.pi * k / 56) - 2.0]
    )
    assert theta_periodic_amplitude(theta, 56.0) == pytest.approx(0.2, rel=0.02)


def test_ideal_metrics_of_eq10_are_the_paper_facts():
    B, A = tf_polys(paper_model(normalise_dc=True))
    m = ideal_metrics(ideal_response(B, A), 0.05)
    assert m == {"ideal_settling": 8, "ideal_exact_after": 9}
    # the paper's stated NMP zeros, -1.1946 +- 0.3838j, are those of its printed coefficients
    z = nmp_zeros(B)
    assert (
        z.size == 2
        and np.max(np.abs(np.sort_complex(z) - np.array([-1.1946 - 0.3838j, -1.1946 + 0.3838j])))
        < 5e-4
    )
    assert nmp_zero_distance(B, B) == 0.0
    assert nmp_zero_distance(np.polymul(B, [1, -1.5]), B) == np.inf  # a spurious NMP zero
    moved = np.poly(np.concatenate((np.roots(B)[np.abs(np.roots(B)) <= 1], z + 0.01)))
    assert nmp_zero_distance(moved, B) == pytest.approx(0.01, rel=1e-6)


def test_run_metrics_and_fidelity_table():
    plant = Plant()
    s = SeekSettings(n_seeks=120)
    runs = {
        v: run_seeks(plant, paper_variant(v), s, seed=0, model=paper_model(normalise_dc=True))
        for v in ("nonadaptive", "adaptive_baseline", "adaptive_lpf", "adaptive_lpf_reset")
    }
    m = run_metrics(runs, 0.05, 56.0)
    assert m["nonadaptive_mean"] == pytest.approx(runs["nonadaptive"].settling.mean())
    assert m["baseline_median"] > 30  # the baseline fails
    assert m["mean_reduction_percent"] == pytest.approx(
        100 * (1 - runs["adaptive_lpf_reset"].settling.mean() / runs["nonadaptive"].settling.mean())
    )
    targets = pd.DataFrame(
        {
            "metric": ["nonadaptive_mean", "baseline_median", "missing"],
            "paper": [10.1, np.nan, 1],
            "band_low": [0.0, 100.0, 0],
            "band_high": [np.nan, np.nan, 1],
            "unit": "-",
            "description": "-",
        }
    )
    per_seed = pd.DataFrame([{"seed": 1, **m}, {"seed": 2, **m}])
    t = fidelity_table(per_seed, targets).set_index("metric")
    assert t.loc["nonadaptive_mean", "pass"] and t.loc["nonadaptive_mean", "spread"] == 0
    assert not t.loc["baseline_median", "pass"]  # below its (made-up) band
    assert not t.loc["missing", "pass"] and t.loc["missing", "n_seeds"] == 0


def test_npz_and_figures_are_byte_reproducible(tmp_path):
    a = {"x": np.arange(5.0), "H": np.array([1 + 2j]), "name": np.array("v")}
    save_npz(tmp_path / "a.npz", **a)
    save_npz(tmp_path / "b.npz", **a)
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    np.testing.assert_array_equal(load_npz(tmp_path / "a.npz")["H"], a["H"])
    assert not list(tmp_path.glob("*.part"))
    from adaptive_inverse.plots.figures import fig1_block_diagram

    for name in ("f1", "f2"):
        save_figure(fig1_block_diagram(), [tmp_path / f"{name}.pdf", tmp_path / f"{name}.png"])
    assert (tmp_path / "f1.pdf").read_bytes() == (tmp_path / "f2.pdf").read_bytes()
    assert (tmp_path / "f1.png").read_bytes() == (tmp_path / "f2.png").read_bytes()


def test_cross_key_checks_name_both_keys():
    from adaptive_inverse.config.defaults import with_defaults

    cfg = with_defaults(
        {
            "fit": {"n_poles": 7, "n_zeros": 7},
            "seeks": {"kf": 7},
            "identification": {"band_low_hz": 500.0, "band_high_hz": 100.0},
        }
    )
    with pytest.raises(ConfigError) as err:
        check_consistency(cfg)
    msg = str(err.value)
    assert "fit.n_zeros = 7: must be < fit.n_poles = 7" in msg
    assert "seeks.kf = 7" in msg and "identification.band_low_hz" in msg


def test_atomic_writes_leave_nothing_behind_on_failure(tmp_path):
    from adaptive_inverse.io import atomic_write, save_json

    target = tmp_path / "out.json"
    with pytest.raises(RuntimeError):
        with atomic_write(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert not target.exists() and list(tmp_path.iterdir()) == []
    save_json(target, {"a": 1})
    save_json(target, {"a": 2})
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_loaders_name_the_file_and_the_remedy(tmp_path):
    from adaptive_inverse.io import CorruptFileError, load_json, load_model, load_npz
    from adaptive_inverse.stw.run_files import load_run, save_run

    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(CorruptFileError, match=r"bad\.npz: not a readable \.npz.*delete it"):
        load_npz(bad)
    save_npz(tmp_path / "empty.npz")
    with pytest.raises(CorruptFileError, match="an empty .npz"):
        load_npz(tmp_path / "empty.npz")
    (tmp_path / "g.json").write_text('{"B": [1,')
    with pytest.raises(CorruptFileError, match=r"g\.json: not valid JSON \(line 1"):
        load_json(tmp_path / "g.json")
    (tmp_path / "m.json").write_text('{"B": [NaN], "A": [1.0, 0.5]}')
    with pytest.raises(CorruptFileError, match="not finite"):
        load_model(tmp_path / "m.json")
    (tmp_path / "m.json").write_text("{}")  # an emptied model
    with pytest.raises(CorruptFileError, match=r"m\.json: not a fitted model.*delete it"):
        load_model(tmp_path / "m.json")
    # the sensitivity scenarios' fits: emptied, short, or a record without its model
    from adaptive_inverse.io import load_scenario_fits

    fits = tmp_path / "fits.json"
    good = {"B": [0.1, 0.2], "A": [1.0, -0.5], "nmp_zero_distance": 0.01}
    for text, match in (
        ("{}", "holds dict, not the 2 scenarios' fits"),
        ("[]", "holds 0 records, not the 2"),
        (json.dumps([good]), "holds 1 records, not the 2"),
        (json.dumps([good, {"B": [0.1]}]), "scenario 1: not a fitted model"),
        (json.dumps([good, {**good, "nmp_zero_distance": None}]), "scenario 1: no nmp_zero"),
    ):
        fits.write_text(text)
        with pytest.raises(CorruptFileError, match=match):
            load_scenario_fits(fits, 2)
    fits.write_text(json.dumps([good, good]))
    read = load_scenario_fits(fits, 2)
    assert read[1]["A"].tolist() == [1.0, -0.5] and read[0]["nmp_zero_distance"] == 0.01
    # a per-seek table, whole or refused
    from adaptive_inverse.io import read_seek_table

    table = tmp_path / "seeks.csv"
    pd.DataFrame({"seek": [1, 2, 3], "settling_time": [9, 8, 8]}).to_csv(table, index=False)
    assert len(read_seek_table(table, 3)) == 3
    with pytest.raises(CorruptFileError, match=r"seeks\.csv: holds 3 rows; the run has seeks 1"):
        read_seek_table(table, 4)
    table.write_text("a,b\n1,2\n")
    with pytest.raises(CorruptFileError, match="not a per-seek table"):
        read_seek_table(table, 1)
    # a run copied under another variant's path
    run = run_seeks(Plant(), paper_variant("adaptive_lpf"), SeekSettings(n_seeks=3), seed=0)
    wrong = tmp_path / "adaptive_baseline" / "seed0.npz"
    save_run(wrong, run)
    with pytest.raises(
        CorruptFileError, match="holds a run of 'adaptive_lpf'.*names 'adaptive_baseline'"
    ):
        load_run(wrong)


def test_expected_failures_leave_one_line_not_a_traceback(tmp_path):
    from adaptive_inverse.io import CorruptFileError, log_to

    log = tmp_path / "step.log"
    with pytest.raises(SystemExit) as exc:
        with log_to(log):
            raise CorruptFileError("results/x.npz: missing -- delete it and run snakemake again")
    assert (
        str(exc.value)
        == "CorruptFileError: results/x.npz: missing -- delete it and run snakemake again"
    )
    text = log.read_text()
    assert "ERROR CorruptFileError: results/x.npz: missing" in text and "Traceback" not in text
    with pytest.raises(KeyError):  # an unexpected one keeps its traceback
        with log_to(log):
            raise KeyError("bug")
    assert "Traceback" in log.read_text()


def test_fidelity_bands_change_only_with_their_source(root):
    """Each band was fixed from the paper before anyone measured (its ``source``).
    ``tests/fidelity_bands_frozen.csv`` records every band under a hash of its
    source: a band that changes while its source text stays the same fails; a
    new source needs its own frozen record."""
    import hashlib

    targets = pd.read_csv(root / "data" / "fidelity_targets.csv")
    frozen = pd.read_csv(root / "tests" / "fidelity_bands_frozen.csv")
    frozen = {(r.metric, r.source_sha1): (r.band_low, r.band_high) for r in frozen.itertuples()}
    assert targets["metric"].is_unique
    for t in targets.itertuples():
        assert isinstance(t.source, str) and len(t.source) > 20, f"{t.metric}: no source"
        key = (t.metric, hashlib.sha1(t.source.encode()).hexdigest()[:12])
        assert key in frozen, f"{t.metric}: its source is not frozen (a new band needs a record)"
        band = np.array([t.band_low, t.band_high], float)
        np.testing.assert_array_equal(
            band, np.array(frozen[key], float), err_msg=f"{t.metric}: band changed, source did not"
        )


def test_start_up_and_shape_metrics():
    from adaptive_inverse.studies.fidelity import MetricContext, convergence_seek

    assert convergence_seek([25, 20, 15] + [8] * 30, 8) == 1  # a median of 10 seeks
    assert convergence_seek([25] * 12 + [8] * 30, 8) == 9  # 6 of seeks 9-18 at 8
    assert np.isnan(convergence_seek([12] * 30, 8))

    plant = Plant()
    s = SeekSettings(n_seeks=120)
    B, A = tf_polys(paper_model(normalise_dc=True))
    runs = {
        v: run_seeks(plant, paper_variant(v), s, seed=0, model=(B, A))
        for v in ("nonadaptive", "adaptive_baseline", "adaptive_lpf_reset")
    }
    ctx = MetricContext(
        ideal=ideal_response(B, A, s), example_seeks=(5, 6), startup_seeks=50, B_true=B
    )
    m = run_metrics(runs, 0.05, 56.0, ctx)
    ts = runs["nonadaptive"].settling
    assert m["nonadaptive_startup_mean"] == pytest.approx(ts[:50].mean())
    assert m["nonadaptive_steady_mean"] == pytest.approx(ts[50:].mean())
    assert m["nonadaptive_examples_leave_band"] == float(np.sum(ts[[4, 5]] > 8))
    # an example seek beyond the run: not measured, rather than a count of the others
    short = MetricContext(ideal=ctx.ideal, example_seeks=(5, 500), startup_seeks=50, B_true=B)
    assert np.isnan(run_metrics(runs, 0.05, 56.0, short)["nonadaptive_examples_leave_band"])
    # the metric's seeks are the paper's, whatever Fig. 5 is asked to draw
    assert (
        MetricContext(ideal=ctx.ideal, startup_seeks=50).example_seeks
        == PAPER_EXAMPLE_SEEKS
        == (552, 572)
    )
    rst = runs["adaptive_lpf_reset"].settling
    assert m["reset_steady_std"] == pytest.approx(rst[50:].std(ddof=1))
    assert m["reset_std_without_seek1"] == pytest.approx(rst[1:].std(ddof=1))
    th = runs["adaptive_baseline"].theta
    drift = np.linalg.norm(th[-1] - th[60]) / np.linalg.norm(th[60] - th[0])
    assert m["baseline_theta_drift_after_half"] == pytest.approx(drift)
    assert 0 <= m["reset_steady_nmp_true_count"] <= 1 and m["reset_steady_nmp_distance"] >= 0
    assert "lpf_average_error" not in m  # no RLS + LPF run


def test_damaged_results_name_a_table_replaced_by_a_directory_and_emptied_json(tmp_path):
    from adaptive_inverse.io import damaged_results

    (tmp_path / "tables" / "settling_summary.csv").mkdir(parents=True)
    (tmp_path / "model").mkdir()
    (tmp_path / "model" / "fitted_model.json").write_text("")
    (tmp_path / "tables" / "fine.csv").write_text("a\n1\n")
    lines = damaged_results(tmp_path)
    assert len(lines) == 2
    assert any("settling_summary.csv: not a file" in x and "delete it" in x for x in lines)
    assert any("fitted_model.json: damaged" in x for x in lines)
