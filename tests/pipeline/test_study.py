"""The Python API and CLI (adaptive_inverse.pipeline.study, python -m adaptive_inverse), the
report's table pages, and how a loop file and a results folder are found."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

from adaptive_inverse.pipeline.cli import main as cli_main
from adaptive_inverse.pipeline.paper import CONFIG_USED, results_dir
from adaptive_inverse.pipeline.report import table_html
from adaptive_inverse.pipeline.study import load_config, run_study
from adaptive_inverse.pipeline.validation import ConfigError
from adaptive_inverse.stw.loop import PACKAGE_DATA, find_loop_file

SMALL = {
    "identification": {"n_tracks": 4, "period_samples": 1024, "n_periods": 3},
    "seeks": {"n_seeks": 60},
    "figures": {"example_seeks": [20, 40]},
    "sweeps": {"startup_seeks": 20},
}


def test_load_config_fills_the_defaults_and_merges_files_in_order(tmp_path):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("seeks:\n  n_seeks: 3000\n  seed: 7\n")
    b.write_text("seeks:\n  n_seeks: 4000\n")
    cfg = load_config([a, b])
    assert cfg["seeks"]["n_seeks"] == 4000 and cfg["seeks"]["seed"] == 7  # merged key by key
    assert cfg["prefilter"]["corner_hz"] == 100.0  # a schema default


@pytest.mark.parametrize(
    "config, words",
    [
        ({"prefilter": {"corner_hz": -5}}, ["prefilter.corner_hz"]),
        ({"plant": {"no_such_key": 1}}, ["plant", "no_such_key"]),
        ({"fit": {"n_poles": 5, "n_zeros": 5}}, ["fit.n_zeros = 5", "fit.n_poles = 5"]),
        ({"plant": {"model_file": "nowhere.json"}}, ["plant.model_file nowhere.json", "no such"]),
        ("missing.yaml", ["missing.yaml: no such config file"]),
    ],
)
def test_load_config_refuses_bad_input_naming_the_key_or_file(config, words):
    with pytest.raises(ConfigError) as err:
        load_config(config)
    for word in words:
        assert word in str(err.value)


def test_run_study_refuses_an_unknown_variant_before_any_work():
    with pytest.raises(ConfigError, match="unknown variant.*allowed: nonadaptive"):
        run_study(SMALL, variants=["adaptive_magic"])


def test_run_study_records_and_tables(tmp_path):
    study = run_study(SMALL, variants=["nonadaptive", "adaptive_lpf_reset"])
    assert list(study.runs) == ["nonadaptive", "adaptive_lpf_reset"]
    assert study.frf.tracks.size == 4 and study.runs["nonadaptive"].settling.size == 60
    summary = study.summary()
    assert list(summary.variant) == ["nonadaptive", "adaptive_lpf_reset"]
    assert summary.loc[0, "mean"] == pytest.approx(study.runs["nonadaptive"].settling.mean())
    assert summary.loc[0, "mean_reduction_percent"] == 0.0
    written = study.write_tables(tmp_path)
    assert {p.relative_to(tmp_path).as_posix() for p in written} == {
        "tables/settling_summary.csv",
        "tables/nmp_zeros.csv",
        "seeks/nonadaptive.csv",
        "seeks/adaptive_lpf_reset.csv",
    }
    again = run_study(SMALL, variants=["nonadaptive"])  # the same config: the same numbers
    np.testing.assert_array_equal(again.runs["nonadaptive"].y, study.runs["nonadaptive"].y)
    np.testing.assert_array_equal(again.fit.B, study.fit.B)


def test_cli_bad_config_is_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("rls:\n  forgetting: 1.5\n")
    assert cli_main(["run", "--configfile", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "rls.forgetting" in err and "Traceback" not in err


def test_cli_prints_the_summary(tmp_path, capsys):
    cfg = tmp_path / "small.yaml"
    cfg.write_text(json.dumps(SMALL))  # JSON is YAML
    assert cli_main(["run", "--configfile", str(cfg), "--variant", "nonadaptive", "--quiet"]) == 0
    header, row = capsys.readouterr().out.splitlines()
    assert header.split()[:3] == ["variant", "n_seeks", "mean"]
    assert row.split()[:2] == ["nonadaptive", "60"]


def test_a_relative_loop_file_is_found_in_the_working_directory_first(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # not here: the workflow's (or package's) copy, by absolute path
    found = find_loop_file("data/paper_model.json", PACKAGE_DATA.parent)
    assert Path(found).is_absolute() and Path(found).read_text().startswith("{")
    # here: this one, as given
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "paper_model.json").write_text("{}")
    assert find_loop_file("data/paper_model.json", PACKAGE_DATA.parent) == "data/paper_model.json"
    assert find_loop_file("nowhere.json", PACKAGE_DATA.parent) == "nowhere.json"


def test_results_dir_is_found_from_the_root_or_a_subfolder(tmp_path, monkeypatch):
    monkeypatch.delenv("PAPER_RESULTS", raising=False)
    (tmp_path / "results").mkdir()
    (tmp_path / "notebooks").mkdir()
    with pytest.raises(FileNotFoundError, match="run the pipeline first"):
        results_dir(tmp_path)
    (tmp_path / "results" / CONFIG_USED).write_text(json.dumps({}))
    assert results_dir(tmp_path) == tmp_path / "results"
    assert results_dir(tmp_path / "notebooks") == tmp_path / "results"
    monkeypatch.setenv("PAPER_RESULTS", str(tmp_path / "elsewhere"))
    assert results_dir(tmp_path) == tmp_path / "elsewhere"


def test_table_page_escapes_text_and_aligns_numbers(tmp_path):
    csv = tmp_path / "t.csv"
    csv.write_text('name,value\n"<b>a|b</b>",1.5e-3\nplain,\n')
    page = table_html(csv, "Table X", "A caption & more.")
    assert "&lt;b&gt;a|b&lt;/b&gt;" in page and "<b>" not in page
    assert (
        '<td class="num" title="1.5e-3">0.0015</td>' in page
    )  # tests/pipeline/test_presentation.py
    assert "A caption &amp; more." in page and "2 rows" in page
    empty = tmp_path / "e.csv"
    empty.write_text("")
    with pytest.raises(ValueError, match="empty table"):
        table_html(empty, "T", "c")


def test_package_data_are_the_repositorys_data(root):
    for name in ("paper_model.json", "paper_reported.csv", "fidelity_targets.csv"):
        assert (PACKAGE_DATA / name).read_bytes() == (root / "data" / name).read_bytes()
    assert os.path.samefile(PACKAGE_DATA / "paper_model.json", root / "data" / "paper_model.json")


def test_the_variants_asked_for_are_checked_before_any_work():
    """The covariance reset is checked against the variants a run is asked for, not only
    against seeks.variants; no variant, or a config that is not one, is refused."""
    from adaptive_inverse.pipeline.study import run_study
    from adaptive_inverse.pipeline.validation import ConfigError

    cfg = {
        "seeks": {"variants": ["nonadaptive"]},
        "covariance_reset": {"seek": 5000},
        "sweeps": {"studies": []},
    }
    with pytest.raises(ConfigError, match=r"covariance_reset.seek = 5000: must be < seeks"):
        run_study(cfg, variants=["adaptive_lpf_reset"])
    with pytest.raises(ConfigError, match="none asked for"):
        run_study({}, variants=[])
    with pytest.raises(ConfigError, match="0 is a int"):
        run_study(0)  # would read the process's standard input


def test_cli_tables_naming_a_file_is_refused_before_the_study(tmp_path, capsys):
    target = tmp_path / "out"
    target.write_text("a file")
    assert cli_main(["run", "--variant", "nonadaptive", "--tables", str(target), "--quiet"]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err


def _fields(run):
    return {k: v for k, v in vars(run).items() if isinstance(v, np.ndarray)}


def test_configs_that_differ_where_a_step_does_not_read_share_its_work():
    """run_resolved_many: two configs that differ in the prefilter corner only (the loop
    suite's corners) are identified and fitted once, and their nonadaptive runs (which do not
    read the corner) run once; every study's numbers are those of its config run alone."""
    from adaptive_inverse.pipeline.study import run_resolved, run_resolved_many
    from adaptive_inverse.stw.loop import PACKAGE_DATA

    loop = PACKAGE_DATA / "paper_model.json"
    a = load_config(SMALL)
    b = load_config({**SMALL, "prefilter": {"corner_hz": 80.0}})
    variants = ["nonadaptive", "adaptive_lpf"]
    said = []
    both = run_resolved_many([a, b], loop, variants, progress=said.append)
    assert sum(line.startswith("identified") for line in said) == 1
    assert both[0].fit is both[1].fit
    assert both[0].runs["nonadaptive"] is both[1].runs["nonadaptive"]
    assert both[0].runs["adaptive_lpf"] is not both[1].runs["adaptive_lpf"]
    for cfg, study in zip([a, b], both, strict=True):
        alone = run_resolved(cfg, loop, variants)
        assert np.array_equal(alone.fit.B, study.fit.B)
        for name in variants:
            got, want = _fields(study.runs[name]), _fields(alone.runs[name])
            assert got.keys() == want.keys()
            for k in want:
                assert np.array_equal(got[k], want[k], equal_nan=True), (name, k)
    # a corner the adaptive run reads: its numbers differ between the two
    assert not np.array_equal(both[0].runs["adaptive_lpf"].y, both[1].runs["adaptive_lpf"].y)
