"""Parameter sweeps: config overrides, the variants a key concerns, checks, the summary."""

import numpy as np
import pandas as pd
import pytest

from adaptive_inverse.config.defaults import defaults
from adaptive_inverse.config.variants import VARIANTS
from adaptive_inverse.pipeline.validation import sweep_problems
from adaptive_inverse.studies.sweeps import (
    override,
    point_rows,
    sweep_comparison,
    sweep_summary,
    swept_variants,
    value_label,
)
from adaptive_inverse.stw.loop import PACKAGE_DATA, load_closed_loop
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks


def test_value_labels_are_stable_path_parts():
    assert [value_label(v) for v in (25.0, 25, 0.995, 1.0, True, "relative")] == [
        "25",
        "25",
        "0.995",
        "1",
        "true",
        "relative",
    ]


def test_override_sets_one_key_and_leaves_the_config_alone():
    cfg = defaults()
    out = override(cfg, "prefilter.corner_hz", 50.0)
    assert out["prefilter"]["corner_hz"] == 50.0 and cfg["prefilter"]["corner_hz"] == 100.0
    assert out["prefilter"]["order"] == cfg["prefilter"]["order"]
    assert out["rls"] == cfg["rls"]


def test_a_key_concerns_the_variants_that_read_its_section():
    assert swept_variants("trajectory.d", VARIANTS) == list(VARIANTS)
    extensions = ["adaptive_fixed_covariance", "adaptive_online_d"]
    assert swept_variants("prefilter.corner_hz", VARIANTS) == [
        "adaptive_lpf",
        "adaptive_lpf_reset",
        "adaptive_safe",
        *extensions,
    ]
    assert swept_variants("covariance_reset.seek", VARIANTS) == [
        "adaptive_lpf_reset",
        "adaptive_safe",
        *extensions,
    ]
    assert swept_variants("acceptance.window", VARIANTS) == ["adaptive_safe"]
    assert swept_variants("online_d.d_values", VARIANTS) == ["adaptive_online_d"]
    assert swept_variants("rls.forgetting", VARIANTS) == list(VARIANTS[1:])


def test_the_default_sweeps_are_valid():
    assert sweep_problems(defaults()) == []


@pytest.mark.parametrize(
    "study, words",
    [
        ({"key": "plant.sensor_noise", "values": [0.01]}, ["cannot be swept", "sensitivity"]),
        ({"key": "prefilter.nope", "values": [1]}, ["no such key", "corner_hz"]),
        ({"key": "corner_hz", "values": [1]}, ["section.name"]),
        ({"key": "rls.forgetting", "values": [0.99, 1.5]}, ["value 1.5", "rls.forgetting = 1.5"]),
        ({"key": "prefilter.corner_hz", "values": [8000.0]}, ["value 8000", "Nyquist"]),
        ({"key": "covariance_reset.seek", "values": [2, 2.0]}, ["repeats a value"]),
        ({"key": "covariance_reset.seek", "values": [5000]}, ["value 5000", "seeks.n_seeks"]),
        ({"key": "seeks.n_seeks", "values": [500]}, ["of seeks only kf can be swept"]),
        ({"key": "seeks.kf", "values": [10]}, ["value 10", "seeks.kf = 10: must be >="]),
    ],
)
def test_a_bad_sweep_is_refused_naming_the_study_key_and_value(study, words):
    cfg = defaults()
    cfg["sweeps"]["studies"] = [{"name": "bad", **study}]
    loop = load_closed_loop(PACKAGE_DATA / "paper_model.json")  # its Nyquist bounds the corner
    problems = sweep_problems(cfg, loop)
    assert problems and all(p.startswith("sweeps.studies[0] (bad)") for p in problems)
    text = "\n".join(problems)
    for word in words:
        assert word in text, text


def test_sweep_names_are_unique_and_the_startup_leaves_a_steady_state():
    cfg = defaults()
    study = {"name": "twice", "key": "trajectory.d", "values": [3]}
    cfg["sweeps"]["studies"] = [study, study]
    assert any("used twice" in p for p in sweep_problems(cfg))
    cfg = defaults()
    cfg["sweeps"]["startup_seeks"] = cfg["seeks"]["n_seeks"]
    assert any("sweeps.startup_seeks" in p for p in sweep_problems(cfg))
    cfg = defaults()  # the schema's pattern lets a final line break by; the check does not
    cfg["sweeps"]["studies"] = [{"name": "corner\n", "key": "trajectory.d", "values": [3]}]
    assert any("'corner\\n'" in p and "no line break" in p for p in sweep_problems(cfg))


def test_sweep_summary_splits_start_up_and_steady_state_and_averages_the_seeds():
    def run(seed, ts):
        return pd.DataFrame(
            {
                "variant": "adaptive_lpf",
                "seed": seed,
                "seek": np.arange(1, 7),
                "settling_time": ts,
                "structure_changed": [True, False, False, False, True, False][: len(ts)],
            }
        )

    frame = pd.concat([run(1, [20, 10, 8, 8, 8, 8]), run(2, [30, 12, 9, 9, 9, 9])])
    table = sweep_summary({"50": frame}, startup_seeks=2)
    row = table.iloc[0]
    assert row["startup_mean"] == pytest.approx((15 + 21) / 2)
    assert row["steady_mean"] == pytest.approx((8 + 9) / 2)
    assert row["steady_spread"] == pytest.approx(np.std([8, 9], ddof=1))
    assert row["worst"] == 30 and row["n_seeds"] == 2 and row["value"] == "50"
    assert row["steady_structure_changed_percent"] == pytest.approx(25.0)  # 1 of 4 steady seeks
    one = sweep_summary({"50": run(1, [20, 10, 8, 8, 8, 8])}, startup_seeks=2).iloc[0]
    assert one["steady_spread"] == 0.0 and one["startup_spread"] == 0.0


def test_point_rows_are_the_runs_per_seek_records():
    settings = SeekSettings(n_seeks=5)
    runs = [run_seeks(Plant(), paper_variant("adaptive_lpf"), settings, seed=s) for s in (1, 2)]
    rows = pd.DataFrame(point_rows(runs))
    assert len(rows) == 10 and set(rows.seed) == {1, 2}
    first = rows[rows.seed == 1]
    np.testing.assert_array_equal(first.settling_time, runs[0].settling)
    np.testing.assert_array_equal(first.seek, np.arange(1, 6))


def test_a_sweep_point_is_read_whole_or_refused(tmp_path):
    from adaptive_inverse.io import CorruptFileError
    from adaptive_inverse.studies.sweeps import read_point

    rows = [
        {"variant": v, "seed": s, "seek": k, "settling_time": 8, "censored": False}
        for v in ("nonadaptive", "adaptive_lpf")
        for s in (1, 2)
        for k in range(1, 4)
    ]
    path = tmp_path / "3.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    assert len(read_point(path, ["nonadaptive", "adaptive_lpf"], [1, 2], 3)) == 12
    pd.DataFrame(rows[:3]).to_csv(path, index=False)  # cut at a line: one variant, one seed
    with pytest.raises(CorruptFileError, match=r"3.csv: holds 3 rows of 1 variant\(s\) and 1"):
        read_point(path, ["nonadaptive", "adaptive_lpf"], [1, 2], 3)
    pd.DataFrame(rows[:11]).to_csv(path, index=False)  # the last seek of the last run lost
    with pytest.raises(CorruptFileError, match="= 12 rows"):
        read_point(path, ["nonadaptive", "adaptive_lpf"], [1, 2], 3)


def test_a_huge_sweep_value_keeps_a_short_label_and_long_labels_are_refused():
    from adaptive_inverse.studies.sweeps import value_label

    assert value_label(1e300) == "1e+300" and value_label(25.0) == "25"
    cfg = defaults()
    study = {"name": "long", "key": "inverse.method", "values": ["x" * 65]}
    cfg["sweeps"]["studies"] = [study]
    assert any("65 characters" in p for p in sweep_problems(cfg))


def _sweep_table(path, values, own_steady=10.0):
    rows = []
    for v in values:
        for variant, t in (("nonadaptive", own_steady), ("adaptive_lpf_reset", own_steady - 1)):
            rows.append(
                {
                    "value": v,
                    "variant": variant,
                    "steady_mean": t + float(v) / 100,
                    "steady_structure_changed_percent": 5.0,
                }
            )
    pd.DataFrame(rows).to_csv(path, index=False)


def test_a_sweep_comparison_pairs_the_study_s_own_value_with_the_changed_one(tmp_path):
    cfg = defaults()
    cfg["sweeps"]["studies"] = [{"name": "corner", "key": "prefilter.corner_hz", "values": [50]}]
    path = tmp_path / "corner.csv"
    _sweep_table(path, ["100", "50"])
    label, fixed, reset, changed = sweep_comparison(path, cfg, "corner", "50")
    assert label == "prefilter.corner_hz = 50 (sweep corner)"
    assert fixed == (11.0, 10.5) and reset == (10.0, 9.5) and changed == (5.0, 5.0)
    assert sweep_comparison(path, cfg, "corner", "70") is None  # a value it did not run


def test_a_sweep_table_left_by_another_config_is_not_measured(tmp_path):
    # an earlier build with the default study left its table; this config runs no such sweep
    cfg = defaults()
    cfg["sweeps"]["studies"] = [{"name": "other", "key": "prefilter.corner_hz", "values": [50]}]
    path = tmp_path / "corner.csv"
    _sweep_table(path, ["100", "50"])
    assert sweep_comparison(path, cfg, "corner", "50") is None
    assert sweep_comparison(tmp_path / "missing.csv", cfg, "other", "50") is None
