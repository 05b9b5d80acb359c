"""Bad input gets a clear error before any work.

Non-finite values, cross-key conflicts, scenarios.
"""

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adaptive_inverse.config.defaults import schema, schema_keys, with_defaults
from adaptive_inverse.pipeline.validation import (
    ConfigError,
    check_consistency,
    cross_problems,
    nonfinite_problems,
    schema_problems,
)
from adaptive_inverse.stw.loop import load_closed_loop
from adaptive_inverse.stw.model import DEFAULT_MODEL_FILE

LOOP = load_closed_loop(DEFAULT_MODEL_FILE)


def problems(overrides):
    cfg = with_defaults(overrides)
    return schema_problems(cfg, schema()) or cross_problems(cfg, LOOP)


def test_the_default_config_has_no_problems():
    assert problems({}) == []


@pytest.mark.parametrize(
    "overrides,expected",
    [
        ({"settling": {"window": 0.01}}, "settling.window = 0.01 track: must be > 2 x"),
        (
            {"settling": {"window": 0.01}, "plant": {"sensor_noise": 0.0, "quantisation": 0.02}},
            "must be > plant.quantisation = 0.02",
        ),
        ({"rls": {"leak": 0.1, "leak_start": 1000}}, "or rls.leak = 0.1 never acts"),
        (
            {"longrun": {"n_seeks": 400, "block_seeks": 100}},
            "rls.leak_start = 500: must be < longrun.n_seeks = 400",
        ),
        ({"prefilter": {"corner_hz": 1e-6}}, "passes 2.24e-16 of a step within one seek"),
        (
            {"rls": {"forgetting": 0.9}},
            "rls.forgetting = 0.9: its memory 1/(1 - lambda) = 10 samples must be >= the 13",
        ),
        ({"rls": {"forgetting": 1e-300}}, "so lambda >= 0.9231"),
        (
            {"identification": {"rms": 1e-300}},
            "identification.rms = 1e-300 track: must exceed plant.quantisation",
        ),
        (
            {"identification": {"rms": 0.002}, "plant": {"quantisation": 0.0}},
            "(0.0075/sqrt(8) = 0.00265 track)",
        ),
        ({"plant": {"mode_freq_hz": 1e-300}}, "plant.mode_freq_hz = 1e-300: a structural mode"),
        ({"plant": {"mode_zero_freq_hz": 0.5}}, "must be at least 1 Hz"),
    ],
    ids=[
        "band_vs_noise",
        "band_vs_quantisation",
        "leak_never_acts",
        "remedy_never_acts",
        "corner_passes_nothing",
        "forgetting_shorter_than_the_parameters",
        "forgetting_tiny",
        "identification_below_one_step",
        "identification_below_the_averaged_noise",
        "mode_at_dc",
        "mode_zero_at_dc",
    ],
)
def test_keys_that_are_valid_alone_but_meaningless_together_are_refused(overrides, expected):
    lines = problems(overrides)
    assert any(expected in line for line in lines), lines


def test_the_forgetting_sweep_and_an_unmodelled_mode_off_are_fine():
    assert problems({"rls": {"forgetting": 0.98}}) == []
    assert problems({"plant": {"mode_freq_hz": 0.0, "mode_zero_freq_hz": 1e-300}}) == []


def test_an_auto_corner_that_passes_nothing_is_refused_by_its_fraction():
    from adaptive_inverse.pipeline.scope import resolve

    cfg = with_defaults({"prefilter": {"corner_hz": "auto", "auto_fraction": 1e-300}})
    with pytest.raises(ConfigError, match=r"prefilter.auto_fraction = 1e-300: the corner it"):
        resolve(cfg, LOOP)


def test_the_long_run_check_reads_only_the_remedy_s_run():
    assert (
        problems({"longrun": {"n_seeks": 400, "block_seeks": 100, "variants": ["adaptive_lpf"]}})
        == []
    )


@pytest.mark.parametrize(
    "key,section",
    [
        ("counts_per_track", "rls"),
        ("encoder_offset_tracks", "rls"),
        ("corner_hz", "prefilter"),
        ("window", "settling"),
        ("sensor_noise", "plant"),
        ("loop_gain_drift", "plant"),
        ("forgetting", "rls"),
        ("tolerance", "fit"),
    ],
)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_values_are_refused_by_key(key, section, value):
    lines = problems({section: {key: value}})
    assert lines == [f"{section}.{key} = {value!r}: must be a finite number"]


def test_non_finite_inside_lists_is_found():
    assert nonfinite_problems({"a": [1.0, {"b": math.nan}]}) == [
        "a.1.b = nan: must be a finite number"
    ]


@pytest.mark.parametrize(
    "overrides,expected",
    [
        (
            {"covariance_reset": {"seek": 5000}},
            "covariance_reset.seek = 5000: must be < seeks.n_seeks = 1000",
        ),
        (
            {"trajectory": {"d": 24}, "seeks": {"kf": 49}},
            "seeks.kf = 49: must be >= 2 trajectory.d",
        ),
        (
            {"online_d": {"d_values": [2, 20]}},
            "online_d.d_values = [2, 20]: the largest needs seeks.kf >= 54",
        ),
        ({"figures": {"example_seeks": [400, 4000]}}, "seek(s) [4000] beyond seeks.n_seeks = 1000"),
        (
            {"plant": {"encoder_gain_offset": 0.4, "encoder_gain_variation": 0.45}},
            "plant.encoder_gain_variation = 0.45: must be < plant.encoder_gain_offset = 0.4",
        ),
        ({"identification": {"band_low_hz": 7000.0, "band_high_hz": 7001.0}}, "no FFT line"),
        ({"seeks": {"kf": 10000}}, "GiB"),
        (
            {"prefilter": {"corner_hz": 7400.0}},
            "prefilter.corner_hz = 7400.0: must be below the Nyquist",
        ),
    ],
)
def test_cross_key_conflicts_are_refused(overrides, expected):
    lines = problems(overrides)
    assert any(expected in line for line in lines), lines


def test_a_variance_weighted_fit_without_noise_is_refused_before_it_runs():
    """No noise and no disturbance: the identification's periods repeat exactly and the
    measured variance is zero, so the pooled fit (and the measurement-weighted averaged fit)
    would divide by it (found with plant.sensor_noise: 0, which the fit job then failed on
    after the identifications had run)."""
    quiet = {"sensor_noise": 0.0, "disturbance_rms": 0.0}
    for fit, key in (
        ({"method": "pooled"}, "fit.method = pooled"),
        ({"weighting": "measurement"}, "fit.weighting = measurement"),
    ):
        lines = problems({"plant": quiet, "fit": fit})
        assert any(key in line and "plant.sensor_noise" in line for line in lines), lines
        assert problems({"plant": {**quiet, "disturbance_rms": 0.01}, "fit": fit}) == []
        assert problems({"plant": {"sensor_noise": 1e-4}, "fit": fit}) == []
    assert problems({"plant": quiet}) == []  # track_scatter: the tracks' scatter about the mean


def test_reset_check_only_when_the_reset_variant_runs():
    assert (
        problems(
            {
                "covariance_reset": {"seek": 5000},
                "seeks": {"variants": ["nonadaptive", "adaptive_lpf"]},
            }
        )
        == []
    )


def test_every_sensitivity_scenario_is_checked_before_anything_runs():
    cfg = with_defaults(
        {
            "sensitivity": {
                "scenarios": [
                    {"name": "fine", "plant": {"sensor_noise": 0.01}},
                    {"name": "too much ripple", "plant": {"encoder_gain_variation": 1.5}},
                    {"name": "corner", "rls": {"p0": math.nan}},
                ]
            }
        }
    )
    with pytest.raises(ConfigError) as err:
        check_consistency(cfg, LOOP)
    msg = str(err.value)
    assert "sensitivity.scenarios[1] (too much ripple): plant.encoder_gain_variation = 1.5" in msg
    assert "sensitivity.scenarios[2] (corner): rls.p0 = nan: must be a finite number" in msg
    assert "scenarios[0]" not in msg


NUMERIC = [
    (p, n)
    for p, n in schema_keys()
    if n.get("type") in ("number", "integer") or n.get("type") == ["number", "null"]
]


def _bad_values(node):
    """Values the schema (or the finite check) must refuse for this key."""
    out = [math.nan, math.inf, -math.inf, "12", True, [1]]
    lo = node.get("minimum", node.get("exclusiveMinimum"))
    hi = node.get("maximum", node.get("exclusiveMaximum"))
    if lo is not None:
        out.append(lo - 1 if "minimum" in node else lo)
    if hi is not None:
        out.append(hi + 1 if "maximum" in node else hi)
    if node.get("type") == "integer":
        out.append(2.5)
    return out


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_fuzz_every_numeric_key_refuses_bad_values_by_name(data):
    path, node = data.draw(st.sampled_from(NUMERIC), label="key")
    value = data.draw(st.sampled_from(_bad_values(node)), label="value")
    cfg = with_defaults({})
    section = cfg
    for key in path[:-1]:
        section = section[key]
    section[path[-1]] = value
    lines = schema_problems(cfg, schema()) or cross_problems(cfg, LOOP)
    key = ".".join(path)
    assert any(line.startswith(key) for line in lines), (key, value, lines)


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 20),
    m=st.integers(0, 19),
    kf=st.integers(8, 400),
    d=st.integers(1, 24),
    n_seeks=st.integers(1, 3000),
    reset=st.integers(1, 5000),
)
def test_fuzz_cross_keys_either_refused_by_name_or_consistent(n, m, kf, d, n_seeks, reset):
    cfg = with_defaults(
        {
            "fit": {"n_poles": n, "n_zeros": m},
            "seeks": {"kf": kf, "n_seeks": n_seeks},
            "trajectory": {"d": d},
            "covariance_reset": {"seek": reset},
            "figures": {"example_seeks": []},
        }
    )
    lines = schema_problems(cfg, schema()) or cross_problems(cfg, LOOP)
    d_max = max(cfg["online_d"]["d_values"])  # adaptive_online_d's longest trajectory
    consistent = m < n and kf >= 2 * max(d, d_max) + 2 * n and reset < n_seeks and kf > n
    if consistent:
        assert not [line for line in lines if "GiB" not in line], lines
    else:
        named = ("fit.n_zeros", "seeks.kf", "covariance_reset.seek", "online_d.d_values")
        assert any(line.startswith(named) for line in lines), lines


def test_missing_or_malformed_configfiles_get_one_line_each(tmp_path, capsys):
    from adaptive_inverse.pipeline.validation import configfile_problems, main

    bad = tmp_path / "bad.yaml"
    bad.write_text("plant:\n  sensor_noise: [0.1\n")
    lst = tmp_path / "list.yaml"
    lst.write_text("- 1\n- 2\n")
    good = tmp_path / "good.yaml"
    good.write_text("plant:\n  sensor_noise: 0.01\n")
    lines = configfile_problems([tmp_path / "nope.yaml", bad, lst, good])
    assert lines == [
        f"{tmp_path / 'nope.yaml'}: no such config file",
        f"{bad}: not valid YAML at line 3, column 1: expected ',' or ']', but got '<stream end>'",
        f"{lst}: must hold a mapping of config sections, found a list",
    ]
    assert main(["--cores", "2", "--configfile", str(bad), str(good), "-n"]) == 2
    assert "invalid configuration: " + str(bad) in capsys.readouterr().err
    assert main(["--configfile", str(good)]) == 0


def test_a_key_given_twice_is_refused_with_both_lines(tmp_path):
    """YAML keeps the last of two equal keys silently (n_seeks 500 became 1000); the
    config files are refused instead, a section given twice too."""
    from adaptive_inverse.pipeline.validation import (
        ConfigError,
        check_configfiles,
        configfile_problems,
    )

    twice = tmp_path / "twice.yaml"
    twice.write_text("seeks:\n  n_seeks: 500\n  n_seeks: 1000\n")
    sections = tmp_path / "sections.yaml"
    sections.write_text("seeks:\n  n_seeks: 500\nplant: {}\nseeks:\n  kf: 60\n")
    lines = configfile_problems([twice, sections])
    assert lines == [
        f"{twice}: not valid YAML at line 3, column 3: the key 'n_seeks' is given twice "
        "(first at line 2)",
        f"{sections}: not valid YAML at line 4, column 1: the key 'seeks' is given twice "
        "(first at line 1)",
    ]
    with pytest.raises(ConfigError, match="given twice"):
        check_configfiles([twice])


@pytest.mark.parametrize("path,node", NUMERIC, ids=[".".join(p) for p, _ in NUMERIC])
def test_every_numeric_key_refuses_nan_and_inf(path, node):
    for value in (math.nan, math.inf):
        cfg = with_defaults({})
        section = cfg
        for key in path[:-1]:
            section = section[key]
        section[path[-1]] = value
        assert schema_problems(cfg, schema()) == [
            f"{'.'.join(path)} = {value!r}: must be a finite number"
        ]


def test_an_unstable_truth_is_refused_naming_its_keys():
    from adaptive_inverse.pipeline.study import load_config

    with pytest.raises(ConfigError) as err:
        load_config(
            {"plant": {"pivot_freq_hz": 1000.0, "pivot_breakaway": 0.2, "pivot_damping": 0.05}}
        )
    msg = str(err.value)
    assert "plant.pivot_freq_hz = 1000.0, plant.pivot_breakaway = 0.2" in msg
    assert "unstable during the seeks" in msg


def test_two_scenarios_with_one_name_are_refused():
    cfg = with_defaults(
        {
            "sensitivity": {
                "scenarios": [
                    {"name": "noisy", "plant": {"sensor_noise": 0.01}},
                    {"name": "noisy", "plant": {"sensor_noise": 0.02}},
                    {"name": "as configured", "plant": {"sensor_noise": 0.005}},
                ]
            }
        }
    )
    from adaptive_inverse.pipeline.validation import scenario_problems

    lines = [p for p in scenario_problems(cfg, LOOP) if "used twice" in p]
    assert [p.split(":")[0] for p in lines] == [
        "sensitivity.scenarios[1].name = 'noisy'",
        "sensitivity.scenarios[2].name = 'as configured'",
    ]


def test_each_distinct_plant_is_checked_once(monkeypatch):
    """The scenarios and sweep values that keep the study's plant reuse its stability verdict
    (a high-order loop once cost 15 s per check, repeated for every scenario and value)."""
    import json
    from pathlib import Path

    import yaml

    from adaptive_inverse.pipeline import validation

    text = (Path(__file__).parents[2] / "config" / "config.yaml").read_text()
    cfg = with_defaults(yaml.safe_load(text))
    calls = []
    real = validation._truth_problems
    monkeypatch.setattr(validation, "_TRUTH_VERDICTS", {})
    monkeypatch.setattr(
        validation, "_truth_problems", lambda c, loop: calls.append(c) or real(c, loop)
    )
    check_consistency(cfg, LOOP)
    keys = [(json.dumps(c["plant"], sort_keys=True), c["identification"]["rms"]) for c in calls]
    assert len(keys) == len(set(keys)) and 1 < len(keys) < 30, len(keys)
    check_consistency(cfg, LOOP)  # the same study again: nothing new to check
    assert len(calls) == len(keys)


def test_the_population_takes_the_covariance_form_it_now_batches():
    """``BatchedCovarianceRLS``: the covariance form is batched, so no check refuses it."""
    cfg = with_defaults({"rls": {"form": "covariance"}})
    check_consistency(cfg, LOOP)
    # the sensitivity scenarios measure the covariance form instead (the default config does)
    scenario = {"name": "c", "rls": {"form": "covariance"}}
    assert problems({"sensitivity": {"scenarios": [scenario]}}) == []


def test_the_checks_verdicts_persist_between_processes(monkeypatch, tmp_path):
    """What the DAG build remembers in .snakemake/: a second check of the same study neither
    simulates a truth loop nor designs a prefilter; a damaged file is a cold start; another
    source of the package is another key."""
    from adaptive_inverse.pipeline import validation

    cfg = with_defaults({"sensitivity": {"scenarios": []}, "sweeps": {"studies": []}})
    store = tmp_path / "verdicts.json"
    monkeypatch.setattr(validation, "_TRUTH_VERDICTS", {})
    monkeypatch.setattr(validation, "_TRUTH_NEW", set())
    monkeypatch.setattr(validation, "_TRUTH_FILE", None)
    validation.remember_truth_verdicts(store)  # no file yet: a cold start
    check_consistency(cfg, LOOP)
    assert store.is_file() and len(json.loads(store.read_text())) >= 2  # truth and seek_step
    # a new process: only the file
    monkeypatch.setattr(validation, "_TRUTH_VERDICTS", {})

    def boom(*a, **k):
        raise AssertionError("recomputed")

    monkeypatch.setattr(validation, "_truth_problems", boom)
    monkeypatch.setattr("adaptive_inverse.method.prefilter.seek_step", boom)
    validation.remember_truth_verdicts(store)
    check_consistency(cfg, LOOP)
    # another package source: nothing is reused
    monkeypatch.setattr(validation, "_SOURCE_DIGEST", b"other code")
    with pytest.raises(AssertionError, match="recomputed"):
        check_consistency(cfg, LOOP)
    store.write_text("{not json")
    monkeypatch.setattr(validation, "_TRUTH_VERDICTS", {})
    validation.remember_truth_verdicts(store)  # damaged: ignored
    assert validation._TRUTH_VERDICTS == {}


@pytest.mark.parametrize(
    "overrides",
    [
        {"plant": {"sensor_noise": 5.0, "sensor_nosie": 1}},
        {"plant": 5},
        {"nonsense": {}, "rls": {"form": "qr"}},
        {"sweeps": {"studies": [{"name": "x", "key": "rls.p0"}]}},
        {"seeks": {"kf": "twelve", "n_seeks": -1}},
    ],
)
def test_section_by_section_validation_gives_the_whole_validation_s_errors(overrides):
    """schema_problems validates each section once per distinct content (the scenarios share
    most of the study's); its errors are those of one validation of the whole config."""
    import jsonschema

    from adaptive_inverse.pipeline.validation import _schema_errors

    cfg = with_defaults({})
    for k, v in overrides.items():
        cfg[k] = {**cfg[k], **v} if isinstance(v, dict) and isinstance(cfg.get(k), dict) else v
    whole = jsonschema.Draft202012Validator(schema()).iter_errors(cfg)
    want = sorted((tuple(map(str, e.path)), e.validator, e.message) for e in whole)
    got = sorted(
        (tuple(map(str, e.path)), e.validator, e.message) for e in _schema_errors(cfg, schema())
    )
    assert got == want and want
