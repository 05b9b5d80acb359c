"""One source of defaults: the schema; the library and config/config.yaml agree with it."""

import inspect
from dataclasses import fields

import yaml

from adaptive_inverse.config.defaults import DEFAULTS, with_defaults
from adaptive_inverse.stw.fitting import fit_frf
from adaptive_inverse.stw.identification import identify_tracks, multisine
from adaptive_inverse.stw.plant import LOOP_KEYS, PlantParams
from adaptive_inverse.stw.seeks import SeekSettings, Variant, paper_variant


def test_config_file_states_the_defaults(root):
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    assert set(config) == set(DEFAULTS)
    for section, values in config.items():
        for key, value in values.items():
            if (section, key) == ("sensitivity", "scenarios"):
                continue  # the scenarios are the study's, the schema's default is none
            assert DEFAULTS[section][key] == value, f"{section}.{key}"
        assert set(values) == set(DEFAULTS[section]), section  # every key stated
    assert (
        with_defaults({"plant": {"sensor_noise": 0.01}})["plant"]["quantisation"]
        == DEFAULTS["plant"]["quantisation"]
    )


def test_library_defaults_are_the_schemas():
    p = PlantParams()
    for key, value in DEFAULTS["plant"].items():
        if key not in LOOP_KEYS:
            assert getattr(p, key) == value, key
    s = SeekSettings()
    assert (s.n_seeks, s.kf, s.tail_seeks) == tuple(
        DEFAULTS["seeks"][k] for k in ("n_seeks", "kf", "tail_seeks")
    )
    assert (s.d, s.taylor_order, s.window) == (
        DEFAULTS["trajectory"]["d"],
        DEFAULTS["inverse"]["taylor_order"],
        DEFAULTS["settling"]["window"],
    )
    assert (s.n, s.m) == (DEFAULTS["fit"]["n_poles"], DEFAULTS["fit"]["n_zeros"])
    v = paper_variant("adaptive_lpf_reset")
    for f in fields(Variant):
        if f.name in DEFAULTS["rls"]:
            assert getattr(v, f.name) == DEFAULTS["rls"][f.name], f.name
    assert v.prefilter_order == DEFAULTS["prefilter"]["order"]
    assert v.prefilter_corner_hz == DEFAULTS["prefilter"]["corner_hz"]
    assert v.covariance_reset_seek == DEFAULTS["covariance_reset"]["seek"]
    fit = inspect.signature(fit_frf).parameters
    assert (
        fit["n"].default == DEFAULTS["fit"]["n_poles"]
        and fit["m"].default == DEFAULTS["fit"]["n_zeros"]
    )
    assert fit["max_iter"].default == DEFAULTS["fit"]["max_iterations"]
    assert fit["tol"].default == DEFAULTS["fit"]["tolerance"]
    assert fit["unity_dc"].default == DEFAULTS["fit"]["dc_constraint"]
    ms = inspect.signature(multisine).parameters
    assert ms["rms"].default == DEFAULTS["identification"]["rms"]
    assert ms["phases"].default == DEFAULTS["identification"]["phases"]
    it = inspect.signature(identify_tracks).parameters
    assert it["n_periods"].default == DEFAULTS["identification"]["n_periods"]
    assert it["n_transient"].default == DEFAULTS["identification"]["n_transient"]


def test_every_section_and_key_of_the_schema_is_described():
    from adaptive_inverse.config.defaults import schema, schema_keys

    bare = [".".join(p) for p, node in schema_keys() if not node.get("description")]
    bare += [s for s, node in schema()["properties"].items() if not node.get("description")]
    assert not bare, f"schema entries without a description: {bare}"


def test_config_readme_is_generated_from_the_current_schema(root):
    from adaptive_inverse.config.config_docs import render
    from adaptive_inverse.config.defaults import schema_keys

    text = (root / "config" / "README.md").read_text()
    assert text == render(), "run: python -m adaptive_inverse.config.config_docs config/README.md"
    for path, _ in schema_keys():  # every key has its row
        assert f"| `{'.'.join(path)}` |" in text


def test_config_readme_check_fails_on_a_stale_file(tmp_path):
    from adaptive_inverse.config.config_docs import main

    stale = tmp_path / "README.md"
    stale.write_text("# Configuration\n")
    assert main(["--check", str(stale)]) == 1
    assert main([str(stale)]) == 0 and main(["--check", str(stale)]) == 0


def _pins(path):
    import re

    return dict(re.findall(r"^([A-Za-z0-9_.\-]+)==([^ \\\n]+)", path.read_text(), re.M))


def test_the_cluster_lock_has_the_pipelines_pins_plus_the_slurm_executor(root):
    pipeline = _pins(root / "environment.lock")
    cluster = _pins(root / "environment-cluster.lock")
    assert {k: cluster.get(k) for k in pipeline} == pipeline
    assert set(cluster) - set(pipeline) == {
        "snakemake-executor-plugin-slurm",
        "snakemake-executor-plugin-slurm-jobstep",
    }
    # kept out of the pipeline's venv: Snakemake imports every installed plugin at every start


def test_the_notebook_lock_has_the_pipelines_pins_plus_jupyterlab(root):
    pipeline = _pins(root / "environment.lock")
    notebook = _pins(root / "environment-notebook.lock")
    assert {k: notebook.get(k) for k in pipeline} == pipeline
    assert "jupyterlab" in notebook and "jupyterlab" not in pipeline
    # kept out of the pipeline's venv: its import costs every snakemake start about 1.2 s
    assert "rfc3987-syntax" not in pipeline
    for lock in ("environment.lock", "environment-notebook.lock", "environment-cluster.lock"):
        text = (root / lock).read_text()
        assert "--index-url" not in text and "--find-links" not in text


def test_canonical_order_is_the_schema_s_whatever_order_the_files_give():
    from adaptive_inverse.config.defaults import DEFAULTS, canonical_order, merge, with_defaults

    restated = merge(with_defaults({}), {"plant": {"sensor_noise": 0.0075}})
    moved = {"plant": {"sensor_noise": 0.0075}, **with_defaults({})}
    moved["plant"] = {"sensor_noise": 0.0075, **moved["plant"]}
    assert list(moved["plant"])[0] == "sensor_noise"  # the order a merge can give
    for cfg in (restated, moved):
        out = canonical_order(cfg)
        assert out == cfg and list(out) == list(DEFAULTS)
        assert all(list(out[s]) == list(DEFAULTS[s]) for s in DEFAULTS if isinstance(out[s], dict))
    extra = canonical_order({"plant": {"zzz": 1, "sensor_noise": 0.01}, "mine": {"b": 1, "a": 2}})
    assert list(extra["plant"]) == ["sensor_noise", "zzz"] and list(extra["mine"]) == ["b", "a"]
