"""The Snakemake pipeline: validation, end-to-end run, reruns, lint.

One end-to-end run of the small test study (``.test/config/config.yaml``)
in a temporary copy of the workflow serves every test here.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
TEST_CONFIG = ".test/config/config.yaml"
COPY = ["Snakefile", "workflow", "config", "src", "data", "paper", ".test"]

pytestmark = pytest.mark.slow


def _copy_tree(dst: Path) -> Path:
    dst.mkdir(parents=True, exist_ok=True)
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dst / name)
    return dst


def snakemake(workdir: Path, *args, check=True):
    env = dict(os.environ, PYTHONPATH=str(workdir / "src"), MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", *args], cwd=workdir,
                          env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{out[-6000:]}")
    return proc.returncode, out


def planned_jobs(workdir: Path, *extra_configs) -> list[tuple[str, str]]:
    """(rule, first output) of every job a dry run would execute."""
    _, out = snakemake(workdir, "--dry-run", "--configfile", TEST_CONFIG, *extra_configs)
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        m = re.match(r"(?:local)?rule (\w+):", block)
        if m:
            o = re.search(r"^\s+output: (\S+?),?$", block, re.M) or re.search(r"^\s+output: (\S+)", block, re.M)
            jobs.append((m.group(1), o.group(1).rstrip(",") if o else ""))
    return jobs


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    work = _copy_tree(tmp_path_factory.mktemp("study"))
    snakemake(work, "--configfile", TEST_CONFIG)
    return work


def test_end_to_end_outputs(study):
    figures = sorted(p.name for p in (study / "results" / "figures").iterdir())
    for n in ("01", "02", "03", "04", "05", "06", "08", "09", "10", "11", "12", "13"):
        assert any(f.startswith(f"fig{n}_") and f.endswith(".pdf") for f in figures), n
        assert any(f.startswith(f"fig{n}_") and f.endswith(".png") for f in figures), n
    summary = pd.read_csv(study / "results" / "tables" / "settling_summary.csv")
    for col in ("variant", "mean", "std", "median", "max", "censored", "paper_mean", "paper_std"):
        assert col in summary.columns
    assert list(summary.variant) == ["nonadaptive", "adaptive_baseline", "adaptive_lpf",
                                     "adaptive_lpf_reset"]
    assert summary.set_index("variant").loc["nonadaptive", "paper_mean"] == 10.1
    assert pd.isna(summary.set_index("variant").loc["adaptive_lpf", "paper_mean"])
    for v in summary.variant:
        seeks = pd.read_csv(study / "results" / "seeks" / f"{v}.csv")
        assert len(seeks) == 60
        assert {"seek", "track", "settling_time", "nmp_zeros"} <= set(seeks.columns)
    fitted = pd.read_csv(study / "results" / "tables" / "fitted_model.csv")
    assert {"quantity", "fitted", "paper_printed"} <= set(fitted.columns)
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "data:image/png;base64" in html          # figures embedded
    assert "<math" in html                          # maths as MathML: renders offline
    assert "Paper versus reproduced" in html
    assert (study / "results" / "paper" / "paper.pdf").read_bytes()[:4] == b"%PDF"
    fidelity = pd.read_csv(study / "results" / "tables" / "fidelity.csv")
    assert {"metric", "paper", "band_low", "band_high", "reproduced_mean", "spread",
            "pass"} <= set(fidelity.columns)
    assert fidelity["reproduced_mean"].notna().all()
    assert (fidelity["n_seeds"] == 2).all()
    assert "Table III" in html


def test_report_builds(study):
    snakemake(study, "--configfile", TEST_CONFIG, "--report", "results/report.html")
    assert (study / "results" / "report.html").stat().st_size > 10_000


def test_rerun_does_nothing(study):
    _, out = snakemake(study, "--dry-run", "--configfile", TEST_CONFIG)
    assert "Nothing to be done" in out


def _with_config(study, tmp_path, text):
    extra = tmp_path / "extra.yaml"
    extra.write_text(text)
    return planned_jobs(study, str(extra))


def test_lpf_corner_change_reruns_only_the_lpf_runs(study, tmp_path):
    jobs = _with_config(study, tmp_path, "prefilter:\n  corner_hz: 80.0\n")
    runs = {out for rule, out in jobs if rule == "seek_run"}
    # the main runs and the fidelity runs (seeds 101, 102) of the two LPF variants
    assert runs == {f"results/seeks/{v}/seed{s}.npz" for v in ("adaptive_lpf", "adaptive_lpf_reset")
                    for s in (2, 101, 102)}
    rules = {rule for rule, _ in jobs}
    assert not rules & {"identify", "fit_model", "figure_frf", "figure_magnitude_vs_track", "block_diagram"}
    outs = " ".join(out for _, out in jobs)
    assert "nonadaptive" not in outs and "adaptive_baseline" not in outs
    assert {"settling_summary", "fidelity", "paper"} <= rules


def test_identification_seed_change_reruns_identification_onward(study, tmp_path):
    jobs = _with_config(study, tmp_path, "identification:\n  seed: 7\n")
    rules = {rule for rule, _ in jobs}
    assert {"identify", "fit_model", "figure_frf", "figure_magnitude_vs_track", "paper"} <= rules
    runs = {out for rule, out in jobs if rule == "seek_run"}
    # the adaptive runs start from the unity-gain estimate: they do not use the fit
    assert runs == {f"results/seeks/nonadaptive/seed{s}.npz" for s in (2, 101, 102)}
    # the fidelity seeds' own identifications are untouched; the new main one runs
    assert {out for rule, out in jobs if rule == "identify"} == {"results/identification/seed7/frf.npz"}


def test_code_change_reruns_exactly_its_users(study, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    rls = work / "src" / "adaptive_inverse" / "rls.py"
    rls.write_text(rls.read_text() + "\n# a change\n")
    jobs = planned_jobs(work)
    rules = {rule for rule, _ in jobs}
    runs = {out for rule, out in jobs if rule == "seek_run"}
    assert len(runs) == 4 * 3        # seeks.py imports rls.py: every seek run (3 seeds) uses it
    assert not rules & {"identify", "fit_model", "figure_frf", "block_diagram"}
    shutil.copytree(study, tmp_path / "copy2", symlinks=True)
    fig = tmp_path / "copy2" / "src" / "adaptive_inverse" / "figures.py"
    fig.write_text(fig.read_text() + "\n# a change\n")
    rules2 = {rule for rule, _ in planned_jobs(tmp_path / "copy2")}
    assert "seek_run" not in rules2 and "identify" not in rules2
    assert {"block_diagram", "figure_frf", "seek_figure", "paper"} <= rules2


@pytest.mark.parametrize("text,key,allowed", [
    ("trajectory:\n  d: 0\n", "trajectory.d", "[1, 24]"),
    ("rls:\n  forgetting: 1.5\n", "rls.forgetting", "(0, 1]"),
    ("rls:\n  forgetting: 0\n", "rls.forgetting", "(0, 1]"),
    ("prefilter:\n  corner_hz: 7400\n", "prefilter.corner_hz", "(0, 7352.9)"),
    ("plant:\n  sensor_noise: -0.01\n", "plant.sensor_noise", "[0, 0.1]"),
    ("plant:\n  no_such_key: 1\n", "plant: unknown key(s) no_such_key", "allowed:"),
    ("no_such_section: 1\n", "unknown key(s) no_such_section", "allowed:"),
    ("seeks:\n  kf: 7\n", "seeks.kf", "[8, 10000]"),
])
def test_bad_config_stops_before_any_job(tmp_path, text, key, allowed):
    work = _copy_tree(tmp_path / "w")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    code, out = snakemake(work, "--configfile", str(bad), check=False)
    assert code != 0
    assert "invalid configuration" in out and key in out and allowed in out
    assert not (work / "results").exists()      # nothing ran, nothing half-written


def test_lint_has_only_the_conda_advisory():
    _, out = snakemake(ROOT, "--lint", check=False)
    bullets = re.findall(r"^\s+\* (.+?):?$", out, re.M)
    assert bullets, out[-2000:]
    assert set(bullets) == {"Specify a conda environment or container for each rule."}, bullets
