"""The Snakemake pipeline: validation, end-to-end run, reruns, lint.

One end-to-end run of the small test study (``.test/config/config.yaml``)
in a temporary copy of the workflow serves every test here.
"""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from snakemake_runs import ROOT, TEST_CONFIG, chain_targets, install_wheel, snakemake
from snakemake_runs import copy_tree as _copy_tree

pytestmark = pytest.mark.slow


#: the rules that write seek runs (main and fidelity)
SEEK_RULES = {"seek_runs", "seek_run_nonadaptive", "fidelity_runs_nonadaptive"}
# the population's variants (.test keeps the default's)
POP_VARIANTS = [
    "nonadaptive",
    "adaptive_lpf_reset",
    "adaptive_fixed_covariance",
    "adaptive_online_d",
]


def planned_jobs(workdir: Path, *extra_configs) -> list[tuple[str, str]]:
    """(rule, output) for every output of every job a dry run would execute."""
    _, out = snakemake(workdir, "--dry-run", "--configfile", TEST_CONFIG, *extra_configs)
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        m = re.match(r"(?:local)?rule (\w+):", block)
        if m:
            o = re.search(r"^\s+output: (.+)$", block, re.M)
            outputs = [x.strip() for x in o.group(1).split(",")] if o else [""]
            jobs += [(m.group(1), x) for x in outputs]
    return jobs


def seek_runs(jobs):
    return {out for rule, out in jobs if rule in SEEK_RULES}


def test_end_to_end_outputs(study):
    figures = sorted(p.name for p in (study / "results" / "figures").iterdir())
    for n in ("01", "02", "03", "04", "05", "06", "08", "09", "10", "11", "12", "13"):
        assert any(f.startswith(f"fig{n}_") and f.endswith(".pdf") for f in figures), n
        assert any(f.startswith(f"fig{n}_") and f.endswith(".png") for f in figures), n
    summary = pd.read_csv(study / "results" / "tables" / "settling_summary.csv")
    for col in ("variant", "mean", "std", "median", "max", "censored", "paper_mean", "paper_std"):
        assert col in summary.columns
    assert list(summary.variant) == [
        "nonadaptive",
        "adaptive_baseline",
        "adaptive_lpf",
        "adaptive_lpf_reset",
        "adaptive_safe",
    ]
    assert summary.set_index("variant").loc["nonadaptive", "paper_mean"] == 10.1
    assert pd.isna(summary.set_index("variant").loc["adaptive_lpf", "paper_mean"])
    for v in summary.variant:
        seeks = pd.read_csv(study / "results" / "seeks" / f"{v}.csv")
        assert len(seeks) == 60
        assert {"seek", "track", "settling_time", "nmp_zeros"} <= set(seeks.columns)
    fitted = pd.read_csv(study / "results" / "tables" / "fitted_model.csv")
    assert {"quantity", "fitted", "loop_as_written", "loop_used"} <= set(fitted.columns)
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "data:image/png;base64" in html  # figures embedded
    assert "<math" in html  # maths as MathML: renders offline
    assert "Paper versus reproduced" in html
    assert (study / "results" / "paper" / "paper.pdf").read_bytes()[:4] == b"%PDF"
    fidelity = pd.read_csv(study / "results" / "tables" / "fidelity.csv")
    assert {"metric", "paper", "band_low", "band_high", "reproduced_mean", "spread", "pass"} <= set(
        fidelity.columns
    )
    # the paper's example seeks (552, 572) lie beyond the 60 seeks of .test: not measured
    measured = fidelity.set_index("metric")["reproduced_mean"].notna()
    assert not measured["nonadaptive_examples_leave_band"]
    assert measured.drop("nonadaptive_examples_leave_band").all()
    assert (fidelity.n_seeds[fidelity.metric != "nonadaptive_examples_leave_band"] == 2).all()
    # each row says what kind of evidence it is, and the paper counts the passes per kind
    assert set(fidelity.evidence) == {"independent", "calibrated", "by_construction"}
    assert fidelity.evidence_why.str.len().gt(10).all()
    assert "Not every row is the same evidence: " in html
    assert "Table III" in html
    longrun = pd.read_csv(study / "results" / "tables" / "longrun.csv")
    assert set(longrun.variant) == {
        "adaptive_lpf",
        "adaptive_lpf_reset",
        "adaptive_lpf_reset_leak",
        "adaptive_safe",
    }
    assert longrun["structure_changed_percent"].notna().all()
    assert (longrun.groupby("variant").size() == 4).all()  # 400 seeks in blocks of 100
    assert "Long runs" in html and (study / "results" / "figures" / "figS6_longrun.png").exists()


def test_report_holds_the_description_the_paper_every_table_and_figure(study):
    snakemake(study, "--configfile", TEST_CONFIG, "--report", "results/report.html")
    report = (study / "results" / "report.html").read_text()
    assert "Where to look" in report  # the global description (workflow/report/workflow.rst)
    for category in ("1. Paper", "2. Tables", "3. Figures of the paper", "4. Figures beyond"):
        assert category in report, category
    assert '"document": "the paper (HTML' in report and '"document": "the paper (PDF)' in report
    tables = sorted(p.stem for p in (study / "results" / "tables").glob("*.csv"))
    for stem in tables:  # every table, as an HTML page shown in place
        assert f"{stem}.html" in report, stem
    for label in ("Table I", "Table II", "Table III", "Table IV", "Table V", "Table L2"):
        assert f'"table": "{label}"' in report, label
    figures = sorted((study / "results" / "figures").glob("*.png"))
    assert len(figures) == 23  # 13 of the paper, 10 beyond it (S1-S10)
    for png in figures:  # every figure, labelled with its number
        assert png.name in report, png.name
    assert '"figure": "Fig. \\u20074", "shows": "settling time, fixed inverse"' in report
    assert '"figure": "Fig. S\\u20076"' in report and '"figure": "Fig. S\\u20079"' in report
    assert '"table": "Table VIII"' in report
    # Chromium refuses data URLs over 2 MB: the paper must stay below to show in the report
    assert (study / "results" / "paper" / "paper.html").stat().st_size < 1_400_000


def test_rerun_does_nothing(study):
    _, out = snakemake(study, "--dry-run", "--configfile", TEST_CONFIG)
    assert "Nothing to be done" in out


def test_restating_a_default_reruns_nothing(study, tmp_path):
    """The params of a rule do not depend on the order the config files give its keys."""
    extra = tmp_path / "restate.yaml"
    extra.write_text("plant:\n  sensor_noise: 0.0075\nrls:\n  forgetting: 1.0\n")
    _, out = snakemake(study, "--dry-run", "--configfile", TEST_CONFIG, str(extra))
    assert "Nothing to be done" in out, out[-3000:]


def _with_config(study, tmp_path, text):
    extra = tmp_path / "extra.yaml"
    extra.write_text(text)
    return planned_jobs(study, str(extra))


def test_the_figure_captions_follow_the_config(study, tmp_path):
    """A caption that states a config value (Fig. 10's corner, Fig. 3's encoder period) is
    made from the config: changing the value changes that figure's params, which hold nothing
    else that reads it.  (Fig. 4's d is in its params anyway, through the settings.)"""
    for text, stem in [
        ("prefilter:\n  corner_hz: 80.0\n", "fig10_trajectories_adaptive_lpf"),
        ("plant:\n  encoder_period: 50\n", "fig03_magnitude_vs_track"),
    ]:
        extra = tmp_path / "extra.yaml"
        extra.write_text(text)
        _, out = snakemake(
            study, "--list-changes", "params", "--configfile", TEST_CONFIG, str(extra)
        )
        assert f"results/figures/{stem}.pdf" in out, (text, out[-2000:])


def test_lpf_corner_change_reruns_only_the_lpf_runs(study, tmp_path):
    jobs = _with_config(study, tmp_path, "prefilter:\n  corner_hz: 80.0\n")
    runs = seek_runs(jobs)
    # the main runs and the fidelity runs (seeds 101, 102) of the variants with prefilters
    lpf = ("adaptive_lpf", "adaptive_lpf_reset", "adaptive_safe")
    assert runs == (
        {f"results/seeks/{v}/seed2.npz" for v in lpf}
        | {f"results/fidelity/{v}/seed{s}.npz" for v in lpf for s in (101, 102)}
    )
    rules = {rule for rule, _ in jobs}
    assert not rules & {
        "identify",
        "fit_model",
        "figure_frf",
        "figure_magnitude_vs_track",
        "block_diagram",
    }
    outs = " ".join(out for _, out in jobs)
    assert "nonadaptive" not in outs and "adaptive_baseline" not in outs
    assert {"settling_summary", "fidelity", "paper"} <= rules


def test_a_figure_choice_reruns_only_its_figure(study, tmp_path):
    """``figures.example_seeks`` picks what Fig. 5 draws; the fidelity verdict of the
    example seeks is the paper's (552, 572) and does not read it."""
    jobs = _with_config(study, tmp_path, "figures:\n  example_seeks: [10, 30]\n")
    rules = {rule for rule, _ in jobs}
    assert not rules & {"fidelity", "sensitivity", "settling_summary", "seek_run"}, rules
    assert any("fig05" in out for _, out in jobs), jobs


def test_sweep_outputs(study):
    tables = study / "results" / "tables" / "sweeps"
    corner = pd.read_csv(tables / "prefilter_corner.csv")
    # the values of .test/config/config.yaml, each with the three variants that read the corner
    assert list(corner.value) == [50] * 3 + [100] * 3 + [200] * 3
    assert set(corner.variant) == {"adaptive_lpf", "adaptive_lpf_reset", "adaptive_safe"}
    d = pd.read_csv(tables / "trajectory_d.csv")
    assert len(d) == 2 * 5 and (d.n_seeds == 2).all()
    for col in ("startup_mean", "startup_spread", "steady_mean", "steady_spread", "worst"):
        assert d[col].notna().all(), col
    for name in ("prefilter_corner", "trajectory_d"):
        assert (study / "results" / "figures" / "sweeps" / f"{name}.png").exists()
    # a point holds the per-seek records of its variants on the sweep seeds
    point = pd.read_csv(study / "results" / "sweeps" / "prefilter_corner" / "100.csv")
    assert len(point) == 3 * 2 * 60 and set(point.seed) == {101, 102}
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "Table W1" in html and "Table W2" in html and "a wide range of LPFs" in html


def test_population_outputs(study):
    tables = study / "results" / "tables"
    table = pd.read_csv(tables / "population.csv")
    # .test: 6 drives in chunks of 4, the default variants
    assert list(table.drive) == list(range(6))
    for v in POP_VARIANTS:
        for stat in ("mean", "p90", "worst", "steady_mean", "steady_worst", "inverse_failures"):
            assert table[f"{v}_{stat}"].notna().all(), (v, stat)
        assert sorted(p.name for p in (study / "results" / "population" / v).iterdir()) == [
            "chunk0.npz",
            "chunk1.npz",
        ]
    saved = table.saved_s_per_surface_adaptive_lpf_reset
    gain = table.nonadaptive_mean - table.adaptive_lpf_reset_mean
    pd.testing.assert_series_equal(saved, gain * 500_000 * 68e-6, check_names=False)
    summary = pd.read_csv(tables / "population_summary.csv")
    assert set(summary.variant) == set(POP_VARIANTS)
    assert (summary.drives == 6).all()
    assert (study / "results" / "figures" / "figS9_population.png").exists()
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "A population of drives" in html and "Table VIII" in html


def test_more_drives_rerun_only_the_changed_chunk_and_the_summaries(study, tmp_path):
    jobs = _with_config(study, tmp_path, "population:\n  n_drives: 8\n")
    chunks = {out for rule, out in jobs if rule == "population_chunk"}
    assert chunks == {f"results/population/{v}/chunk1.npz" for v in POP_VARIANTS}
    rules = {rule for rule, _ in jobs}
    assert rules == {
        "population_chunk",
        "population_table",
        "report_table",
        "config_used",
        "paper",
        "all",
    }, rules
    # the surface's track count only changes the table
    jobs = _with_config(study, tmp_path, "population:\n  tracks_per_surface: 250000\n")
    assert "population_chunk" not in {rule for rule, _ in jobs}


def test_inverse_comparison_outputs(study):
    table = pd.read_csv(study / "results" / "tables" / "inverse_comparison.csv")
    assert len(table) == 7
    ran = table.set_index(["method", "taylor_order"])
    # the .test sweeps run every method at m_T = 0 and the Taylor orders 0 and 1
    for key in [("taylor", 0), ("taylor", 1), ("zpetc", 0), ("zmetc", 0), ("npz_ignore", 0)]:
        assert ran.loc[key, ["fixed_steady", "adaptive_steady"]].notna().all(), key
    assert ran.loc[("taylor", 2), ["fixed_steady", "adaptive_steady"]].isna().all()
    # the paper's zero-order Taylor inverse is NPZ-ignore: the same noise-free response
    noise_free = ["ideal_settling", "delay", "peak", "max_magnitude_error"]
    assert ran.loc[("taylor", 0), noise_free].equals(ran.loc[("npz_ignore", 0), noise_free])
    # in the runs, round-off in the two constructions may move a seek by a sample
    runs = ["fixed_steady", "adaptive_startup", "adaptive_steady"]
    diff = ran.loc[("taylor", 0), runs] - ran.loc[("npz_ignore", 0), runs]
    assert (diff.abs() < 0.1).all()
    assert (study / "results" / "figures" / "figS7_inverse_comparison.png").exists()
    tracking = pd.read_csv(study / "results" / "tables" / "nmp_tracking.csv")
    assert list(tracking.variant) == [
        "adaptive_baseline",
        "adaptive_lpf",
        "adaptive_lpf_reset",
        "adaptive_safe",
    ]
    counts = tracking.seeks_with_true_count + tracking.seeks_with_more + tracking.seeks_with_fewer
    assert (counts == tracking.seeks).all() and (tracking.seeks == 60).all()
    assert (study / "results" / "figures" / "figS8_nmp_tracking.png").exists()
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "NMP inverses compared" in html and "Table VI" in html


def test_one_sweep_value_change_reruns_only_its_point_and_summaries(study, tmp_path):
    test = (study / TEST_CONFIG).read_text()
    text = test[test.index("sweeps:") :].replace(
        "values: [50.0, 100.0, 200.0]", "values: [60.0, 100.0, 200.0]"
    )
    assert "60.0" in text
    jobs = _with_config(study, tmp_path, text)
    points = {out for rule, out in jobs if rule == "sweep_point"}
    assert points == {"results/sweeps/prefilter_corner/60.csv"}
    rules = {rule for rule, _ in jobs}
    assert rules == {"sweep_point", "sweep_table", "config_used", "paper", "all"}, rules
    assert {out for rule, out in jobs if rule == "sweep_table"} >= {
        "results/tables/sweeps/prefilter_corner.csv"
    }
    assert not any("trajectory_d" in out for _, out in jobs)


def test_identification_seed_change_reruns_identification_onward(study, tmp_path):
    jobs = _with_config(study, tmp_path, "identification:\n  seed: 7\n")
    rules = {rule for rule, _ in jobs}
    assert {"identify", "fit_model", "figure_frf", "figure_magnitude_vs_track", "paper"} <= rules
    runs = seek_runs(jobs)
    # the nonadaptive run uses the new fit; every adaptive variant's job reads it as the
    # structure monitor's reference (adaptive_safe: its fallback) and writes the main seed's
    # run with the fidelity seeds' (whose own fits did not change); the fidelity seeds'
    # nonadaptive runs use their own fits: not planned
    adaptive = ("adaptive_baseline", "adaptive_lpf", "adaptive_lpf_reset", "adaptive_safe")
    assert runs == (
        {"results/seeks/nonadaptive/id7/seed2.npz"}
        | {f"results/seeks/{v}/seed2.npz" for v in adaptive}
        | {f"results/fidelity/{v}/seed{s}.npz" for v in adaptive for s in (101, 102)}
    )
    # the fidelity seeds' own identifications are untouched; the new main one runs
    assert {out for rule, out in jobs if rule == "identify"} == {
        "results/identification/seed7/frf.npz"
    }


def test_code_change_reruns_exactly_its_users(study, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    rls = work / "src" / "adaptive_inverse" / "method" / "rls.py"
    rls.write_text(rls.read_text() + "\n# a change\n")
    jobs = planned_jobs(work)
    rules = {rule for rule, _ in jobs}
    runs = seek_runs(jobs)
    assert len(runs) == 5 * 3  # seeks.py imports rls.py: every seek run (3 seeds) uses it
    assert not rules & {"identify", "fit_model", "figure_frf", "block_diagram"}
    shutil.copytree(study, tmp_path / "copy2", symlinks=True)
    fig = tmp_path / "copy2" / "src" / "adaptive_inverse" / "plots" / "figures.py"
    fig.write_text(fig.read_text() + "\n# a change\n")
    rules2 = {rule for rule, _ in planned_jobs(tmp_path / "copy2")}
    assert not rules2 & SEEK_RULES and "identify" not in rules2
    assert {"block_diagram", "figure_frf", "seek_figure", "paper"} <= rules2


@pytest.mark.parametrize(
    "text,key,allowed",
    [
        ("trajectory:\n  d: 0\n", "trajectory.d", "[1, 24]"),
        ("rls:\n  forgetting: 1.5\n", "rls.forgetting", "(0, 1]"),
        ("rls:\n  forgetting: 0\n", "rls.forgetting", "(0, 1]"),
        (
            "prefilter:\n  corner_hz: 7400\n",
            "prefilter.corner_hz = 7400",
            "Nyquist frequency 7352.9 Hz",
        ),
        ("identification:\n  band_high_hz: 7400\n", "identification.band_high_hz", "Nyquist"),
        ("fit:\n  n_poles: 5\n  n_zeros: 5\n", "fit.n_zeros = 5", "< fit.n_poles = 5"),
        ("plant:\n  model_file: nowhere.json\n", "plant.model_file nowhere.json", "no such file"),
        ("rls:\n  counts_per_track: .inf\n", "rls.counts_per_track = inf", "finite number"),
        (
            "covariance_reset:\n  seek: 5000\n",
            "covariance_reset.seek = 5000",
            "< seeks.n_seeks = 1000",
        ),
        (
            "sensitivity:\n  scenarios:\n    - name: ripple\n"
            "      plant: {encoder_gain_variation: 0.9}\n",
            "sensitivity.scenarios[0] (ripple): plant.encoder_gain_variation = 0.9",
            "[0, 0.5]",
        ),
        ("plant:\n  sensor_noise: -0.01\n", "plant.sensor_noise", "[0, 0.1]"),
        ("plant:\n  no_such_key: 1\n", "plant: unknown key(s) no_such_key", "allowed:"),
        ("no_such_section: 1\n", "unknown key(s) no_such_section", "allowed:"),
        ("seeks:\n  kf: 7\n", "seeks.kf", "[8, 10000]"),
    ],
)
def test_bad_config_stops_before_any_job(tmp_path, text, key, allowed):
    work = _copy_tree(tmp_path / "w")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    code, out = snakemake(work, "--configfile", str(bad), check=False)
    assert code != 0
    assert "invalid configuration" in out and key in out and allowed in out
    assert not (work / "results").exists()  # nothing ran, nothing half-written


def test_lint_has_only_the_conda_advisory():
    _, out = snakemake(ROOT, "--lint", check=False)
    bullets = re.findall(r"^\s+\* (.+?):?$", out, re.M)
    assert bullets, out[-2000:]
    assert set(bullets) == {"Specify a conda environment or container for each rule."}, bullets


BAD_LOOPS = {
    "unstable": ({"num": [0.5], "den": [1.0, -1.5], "dt": 1e-4}, "not stable"),
    "improper": ({"num": [1.0, 0.5, 0.1], "den": [1.0, -0.5], "dt": 1e-4}, "not strictly proper"),
    "nonfinite": ('{"num": [NaN], "den": [1.0, -0.5], "dt": 1e-4}', "non-finite"),
    "missing_key": ({"num": [1.0], "den": [1.0, -0.5]}, "missing keys"),
    "not_json": ("num = [1.0]", "not valid JSON"),
    "dc_gain": ({"num": [0.45], "den": [1.0, -0.5], "dt": 1e-4}, "plant.normalise_dc: true"),
}


@pytest.mark.parametrize("case", sorted(BAD_LOOPS))
def test_bad_model_file_stops_before_any_job(tmp_path, case):
    work = _copy_tree(tmp_path / "w")
    data, problem = BAD_LOOPS[case]
    loop = work / "loop.json"
    loop.write_text(data if isinstance(data, str) else json.dumps(data))
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("plant:\n  model_file: loop.json\nfit:\n  n_poles: 1\n  n_zeros: 0\n")
    code, out = snakemake(work, "--configfile", TEST_CONFIG, str(cfg), check=False)
    assert code != 0
    assert (
        "invalid configuration" in out and "plant.model_file loop.json" in out and problem in out
    ), out[-3000:]
    assert not (work / "results").exists()


# (the whole study on loops that are not eq. (10): tests/workflow/test_own_loop.py)


# --- the paper a reader sees


def _paper_markdown(study):
    """The executed notebook's Markdown outputs, as the renderers get them."""
    nb = json.loads((study / "results" / "paper" / "paper.ipynb").read_text())
    parts = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            parts.append("".join(cell["source"]))
        for out in cell.get("outputs", []):
            parts.append("".join(out.get("data", {}).get("text/markdown", "")))
    return "\n".join(parts)


def test_paper_has_no_nan_tabs_or_broken_symbols(study):
    import html as html_lib

    md = _paper_markdown(study)
    assert "\t" not in md
    text = re.sub(r"<[^>]+>", " ", (study / "results" / "paper" / "paper.html").read_text())
    text = html_lib.unescape(re.sub(r"data:[^\s\"]+", "", text))
    assert not re.search(r"\bnan\b", text, re.I), re.findall(r".{40}\bnan\b.{20}", text, re.I)[:3]
    assert "\t" not in text and "ĥeta" not in text


def test_every_table_row_has_its_columns(study):
    md = _paper_markdown(study)
    tables = re.findall(r"((?:^\|.*\|[ \t]*\n)+)", md + "\n", re.M)
    assert len(tables) >= 4  # Tables I-IV
    for tbl in tables:
        rows = [r for r in tbl.strip().splitlines()]
        widths = {len(re.findall(r"(?<!\\)\|", r)) for r in rows}
        assert len(widths) == 1, rows[:3]


def test_every_figure_the_text_names_is_drawn(study):
    md = _paper_markdown(study)
    named = {int(n) for n in re.findall(r"Fig\. (\d+)", md)}
    assert set(range(1, 14)) <= named  # the paper's Figs. 1-13, Fig. 7 included
    drawn = {int(m) for m in re.findall(r"!\[Fig\. (\d+)\.", md)}
    assert named <= drawn, sorted(named - drawn)
    figures = {p.name for p in (study / "results" / "figures").glob("fig*.png")}
    for n in named:
        assert any(f.startswith(f"fig{n:02d}_") for f in figures), n


def test_paper_builds_without_system_pandoc_or_tex(study, tmp_path):
    fake = tmp_path / "bin"
    fake.mkdir()
    for tool in ("pandoc", "xelatex", "pdflatex", "typst"):
        (fake / tool).write_text('#!/bin/sh\necho "$0 must not be used" >&2\nexit 97\n')
        (fake / tool).chmod(0o755)
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}", PYTHONPATH=str(study / "src"))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            "2",
            "--configfile",
            TEST_CONFIG,
            "--forcerun",
            "paper",
            "results/paper/paper.pdf",
        ],
        cwd=study,
        env=env,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    pdf = (study / "results" / "paper" / "paper.pdf").read_bytes()
    assert pdf[:4] == b"%PDF" and b"typst" in pdf.lower()


def test_dsp_tables(study):
    """Tables D1-D4: every piece within its budget on eq. (10); sixteen floating-point
    combinations of form, precision and regressor and twelve fixed-point ones (the forms with P
    updated and held, three words), float64 square-root the reference of its regressor; the
    final scheme and its two extensions on the loop."""
    cost = pd.read_csv(study / "results" / "tables" / "dsp_cost.csv")
    assert {"piece", "part", "macs", "cycles", "budget_percent"} <= set(cost.columns)
    assert (cost.budget_percent < 100).all() and (cost.macs >= 0).all()
    assert "on-line choice of d (adaptive_online_d)" in set(cost.piece)
    prec = pd.read_csv(study / "results" / "tables" / "dsp_precision.csv")
    assert len(prec) == 28 and {"form", "precision", "regressor", "steady_mean"} <= set(
        prec.columns
    )
    assert set(prec.form) == {"square_root", "covariance", "ud", "fixed_covariance"}
    ref = prec[(prec.form == "square_root") & (prec.precision == "float64")]
    assert (ref.steady_vs_float64_square_root == 0).all()
    assert set(prec.precision) == {"float64", "float32", "q15", "q23", "q31"}
    fixed = prec[prec.precision.str.startswith("q")]
    assert set(fixed.form) == {"covariance", "fixed_covariance"} and len(fixed) == 12
    assert fixed.binary_points.str.contains("phi:").all() and (fixed.saturations >= 0).all()
    ext = pd.read_csv(study / "results" / "tables" / "dsp_extensions.csv")
    assert list(ext.variant) == [
        "adaptive_lpf_reset",
        "adaptive_fixed_covariance",
        "adaptive_online_d",
    ]
    assert ext.steady_vs_first.iloc[0] == 0 and (ext.cycles_per_seek > 0).all()
    od = ext.set_index("variant").loc["adaptive_online_d"]
    used = {int(pair.split(":")[0]) for pair in od.d_counts.split()}
    assert used <= {2, 3, 4, 5, 6} and od.modal_d in used


def test_the_paper_writes_its_ledger_of_claims(study):
    """results/paper/claims.csv: every claim of the paper once, asserted ones all held (the
    build stopped otherwise), both kinds present, each with the numbers it rests on."""
    table = pd.read_csv(study / "results" / "paper" / "claims.csv")
    assert table.claim.is_unique and len(table) >= 10
    assert set(table.kind) == {"asserted", "generated"}
    assert table[table.kind == "asserted"].holds.all()
    assert table.evidence.str.contains("=").all()
    md = _paper_markdown(study)
    asserted = table[table.kind == "asserted"]
    for printed in asserted.printed:
        assert " ".join(printed.split())[:40] in " ".join(md.split()), printed


def test_the_paper_prints_no_python_reprs(study):
    """No cell's return value or print leaks into the paper (a PosixPath, a DataFrame's repr):
    every output of the executed notebook is a Markdown display."""
    nb = json.loads((study / "results" / "paper" / "paper.ipynb").read_text())
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            assert out["output_type"] == "display_data", (out["output_type"], str(out)[:200])
            assert set(out["data"]) <= {"text/markdown", "text/plain"}, list(out["data"])


def test_a_result_that_falsifies_a_claim_fails_the_paper_naming_it(study, tmp_path):
    """The flip test: the sensitivity row "identified at half the amplitude" made faster than the
    calibration falsifies the paper's "identified at 0.1 track rms it grows"; the build stops
    with the claim named, and writes no paper."""
    from adaptive_inverse.pipeline.paper import PaperBuildError, build_paper

    results = tmp_path / "results"
    shutil.copytree(study / "results", results, symlinks=True)
    sens = results / "tables" / "sensitivity.csv"
    table = pd.read_csv(sens)
    half = table.scenario.str.startswith("identified at half the amplitude")
    assert half.sum() == 1, "the small study runs the scenario the claim reads"
    table.loc[half, "nonadaptive_mean"] = table.loc[0, "nonadaptive_mean"] - 1.0
    table.to_csv(sens, index=False)
    out = tmp_path / "out"
    with pytest.raises(PaperBuildError) as err:
        build_paper(
            study / "paper" / "paper.md",
            results,
            out / "paper.html",
            out / "paper.pdf",
            out / "paper.ipynb",
            claims_out=out / "claims.csv",
        )
    assert "identified_at_half_amplitude_misidentification_grows" in str(err.value)
    assert not out.exists() or not any(out.iterdir())


# --- corrupt intermediates and the code the jobs run


@pytest.mark.parametrize(
    "target,garble,consumer,problem",
    [
        (
            "results/identification/seed1/frf.npz",
            b"PK\x03\x04 truncated",
            "results/model/seed1/fitted_model.json",
            "not a readable .npz",
        ),
        (
            "results/model/seed1/fitted_model.json",
            b'{"B": [0.1, ',
            "results/seeks/nonadaptive/id1/seed2.npz",
            "not valid JSON",
        ),
    ],
)
def test_corrupt_intermediate_fails_with_its_path_and_the_remedy(
    study, tmp_path, target, garble, consumer, problem
):
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    (work / target).write_bytes(garble)  # corrupted, and newer than its dependents
    code, out = snakemake(work, consumer, "--configfile", TEST_CONFIG, check=False)
    assert code != 0
    # refused before any job (the DAG-time check of the intermediates) ...
    assert f"{target}: damaged" in out and "delete it and run snakemake again" in out, out[-2000:]
    # ... and, were a job to read it, its loader names it too
    from adaptive_inverse.io import CorruptFileError, load_json, load_npz

    with pytest.raises(CorruptFileError, match=problem):
        (load_npz if target.endswith(".npz") else load_json)(work / target)


def test_jobs_run_the_workflows_own_code_not_an_installed_copy(study, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    run_files = work / "src" / "adaptive_inverse" / "stw" / "run_files.py"
    run_files.write_text(
        run_files.read_text().replace(
            '"seek": np.arange(1, run.track.size + 1),',
            '"seek": np.arange(1, run.track.size + 1),\n        "this_copy": 1,',
        )
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # as a user would run it
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "results/seeks/adaptive_lpf.csv",
            "--cores",
            "2",
            "--configfile",
            TEST_CONFIG,
        ],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    assert (
        "this_copy" in (work / "results" / "seeks" / "adaptive_lpf.csv").read_text().splitlines()[0]
    )


def test_truncated_intermediate_with_its_mtime_restored_is_reported(study, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    target = work / "results" / "identification" / "seed1" / "frf.npz"
    stat = target.stat()
    target.write_bytes(target.read_bytes()[: stat.st_size // 2])  # truncated ...
    os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # ... behind Snakemake's back
    code, out = snakemake(work, "--dry-run", "--configfile", TEST_CONFIG, check=False)
    assert code != 0 and "damaged results" in out
    assert "results/identification/seed1/frf.npz: damaged" in out and "delete it" in out


def test_a_truncated_sweep_point_is_refused_by_its_table(study, tmp_path):
    """A sweep point cut at a line boundary is well-formed CSV; its table refuses it (it
    was summarised from one variant and one seed, exit 0)."""
    work = tmp_path / "copy"
    shutil.copytree(study, work, symlinks=True)
    target = work / "results" / "sweeps" / "trajectory_d" / "3.csv"
    stat = target.stat()
    lines = target.read_text().splitlines(keepends=True)
    target.write_text("".join(lines[:21]))  # the header and 20 seeks of one run
    os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    out_table = work / "results" / "tables" / "sweeps" / "trajectory_d.csv"
    out_table.unlink()
    target_arg = str(out_table.relative_to(work))  # before --configfile, which takes a list
    code, out = snakemake(work, target_arg, "--configfile", TEST_CONFIG, check=False)
    assert code != 0 and "results/sweeps/trajectory_d/3.csv: holds 20 rows" in out, out[-3000:]
    assert "delete it" in out and not out_table.exists()


def _same_bytes(a: Path, b: Path, pattern: str):
    """Every file matching ``pattern`` under ``a`` equals its namesake under ``b``."""
    names = sorted(p.relative_to(a) for p in a.glob(pattern))
    assert names, f"no {pattern} under {a}"
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    return names


def test_the_study_s_jobs_ran_in_the_warm_worker(study):
    # so the comparisons with the API (below) and with a deployed module hold for warm jobs
    log = (study / ".snakemake" / "adaptive_inverse" / "warm_worker.log").read_text()
    log = log.split("; taking jobs\n")[1]  # the study's own run (later tests' runs follow)
    ran = re.findall(r"ran tmp\w+\.(\w+)\.py \(pid \d+\) in [\d.]+ s: exit (\d+)", log)
    scripts = {name for name, _ in ran}
    assert len(ran) > 50 and {rc for _, rc in ran} == {"0"}, log[-3000:]
    assert {"identify", "fit_model", "seek_run", "seek_table", "paper"} <= scripts
    assert "declined" not in log and "is gone" not in log  # stopped by the run's onsuccess


def test_api_reproduces_the_pipeline_tables_to_the_last_digit(study, tmp_path, monkeypatch):
    from adaptive_inverse.pipeline.study import run_study

    monkeypatch.chdir(study)
    result = run_study(TEST_CONFIG)
    result.write_tables(tmp_path)
    assert _same_bytes(study / "results", tmp_path, "tables/settling_summary.csv")
    _same_bytes(study / "results", tmp_path, "tables/nmp_zeros.csv")
    assert len(_same_bytes(tmp_path, study / "results", "seeks/*.csv")) == 5


def test_cli_prints_and_writes_the_pipeline_summary(study, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(study / "src"))
    cmd = [sys.executable, "-m", "adaptive_inverse", "run", "--configfile", TEST_CONFIG]
    variants = ["nonadaptive", "adaptive_lpf_reset"]
    proc = subprocess.run(
        [*cmd, *(a for v in variants for a in ("--variant", v)), "--tables", str(tmp_path)],
        cwd=study,
        env=env,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    pipeline = (study / "results" / "tables" / "settling_summary.csv").read_text().splitlines()
    written = (tmp_path / "tables" / "settling_summary.csv").read_text().splitlines()
    # the same header and, for the variants run, the same rows to the last digit
    assert written == [pipeline[0], *(r for r in pipeline[1:] if r.split(",")[0] in variants)]
    table = pd.read_csv(study / "results" / "tables" / "settling_summary.csv")
    for variant in variants:
        mean = table.set_index("variant").loc[variant, "mean"]
        assert any(
            line.split()[:1] == [variant] and f"{mean:.10g}" in line.split()
            for line in proc.stdout.splitlines()
        ), proc.stdout
    bad = subprocess.run(
        [*cmd[:4], "--configfile", "nowhere.yaml"],
        cwd=study,
        env=env,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "nowhere.yaml: no such config file" in bad.stderr
    assert "Traceback" not in bad.stderr


DEPLOYED_SNAKEFILE = """\
configfile: "config/config.yaml"


# as snakedeploy writes it, with a local path for github("...", path="workflow/Snakefile",
# tag=...) (tests/workflow/test_deploy.py runs snakedeploy itself)
module adaptive_inverse:
    snakefile:
        "{snakefile}"
    config:
        config


use rule * from adaptive_inverse
"""


#: The tables the module test builds: each reads one of the workflow's data files.
MODULE_TABLES = ["settling_summary.csv", "fidelity.csv", "loop_suite_check.csv"]


def test_workflow_runs_as_a_module_from_another_directory(study, tmp_path):
    deployed = tmp_path / "deployed"
    (deployed / "workflow").mkdir(parents=True)
    (deployed / "config").mkdir()
    # snakedeploy copies config/; the user then makes it theirs (here: the small study)
    import yaml

    from adaptive_inverse.config.defaults import merge

    configs = [yaml.safe_load((study / p).read_text()) for p in ("config/config.yaml", TEST_CONFIG)]
    (deployed / "config" / "config.yaml").write_text(
        yaml.safe_dump(merge(*configs), sort_keys=False)
    )
    (deployed / "workflow" / "Snakefile").write_text(
        DEPLOYED_SNAKEFILE.format(snakefile=study / "workflow" / "Snakefile")
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # as a user would run it
    # the tables that read each of the workflow's data files (paper_reported.csv,
    # fidelity_targets.csv, loop_suite.yaml; paper_model.json through the plant) and the
    # per-seek CSVs: what a module must find beside its Snakefile, not the whole study again
    # (tests/workflow/test_deploy.py runs a figure job in a deployed module)
    targets = chain_targets(study / "results", MODULE_TABLES)
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "2", *targets],
        cwd=deployed,
        env=env,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    # the deployed run's results are the workflow's own, byte for byte
    built = _same_bytes(deployed / "results", study / "results", "tables/*.csv")
    assert {f"tables/{t}" for t in MODULE_TABLES} <= set(map(str, built)), built
    assert len(_same_bytes(deployed / "results", study / "results", "seeks/*.csv")) == 5
    assert not (deployed / "data").exists() and not (deployed / "src").exists()


def _execute_notebook(path: Path, kernel_cwd: Path, env: dict):
    """Execute a jupytext notebook with its kernel in ``kernel_cwd`` (in a subprocess)."""
    code = (
        "import sys, jupytext; from nbclient import NotebookClient; "
        "nb = jupytext.read(sys.argv[1]); "
        "NotebookClient(nb, timeout=600, kernel_name='python3', "
        "resources={'metadata': {'path': sys.argv[2]}}).execute()"
    )
    return subprocess.run(
        [sys.executable, "-c", code, str(path), str(kernel_cwd)],
        env=env,
        capture_output=True,
        text=True,
    )


def test_notebooks_open_from_the_repository_root_against_results(study):
    env = {k: v for k, v in os.environ.items() if k != "PAPER_RESULTS"}
    env["PYTHONPATH"] = str(study / "src")
    # JupyterLab started at the root runs a notebook's kernel in the notebook's folder
    proc = _execute_notebook(study / "notebooks" / "explore.md", study / "notebooks", env)
    assert proc.returncode == 0, proc.stderr[-4000:]
    proc = _execute_notebook(study / "paper" / "paper.md", study, env)
    assert proc.returncode == 0, proc.stderr[-4000:]


def test_the_package_installs_as_a_wheel_and_runs_from_anywhere(tmp_path):
    src = tmp_path / "checkout"
    _copy_tree(src)
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, src / name)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    target = install_wheel(src, tmp_path)  # nothing of a checkout is left to lean on
    env = dict(os.environ, PYTHONPATH=str(target))
    proc = subprocess.run(
        [sys.executable, "-m", "adaptive_inverse", "run", "--quiet", "--variant", "nonadaptive"],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        input="",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    header, row = proc.stdout.splitlines()[:2]
    assert header.split()[:3] == ["variant", "n_seeks", "mean"]
    assert row.split()[:2] == ["nonadaptive", "1000"]


def test_a_module_without_its_src_on_disk_is_refused_with_the_remedy(tmp_path):
    # as a remote module would be: the Snakefile without the workflow's directory around it
    (tmp_path / "remote").mkdir()
    shutil.copy(ROOT / "Snakefile", tmp_path / "remote" / "Snakefile")
    (tmp_path / "user").mkdir()
    (tmp_path / "user" / "Snakefile").write_text(
        DEPLOYED_SNAKEFILE.format(snakefile=tmp_path / "remote" / "Snakefile").replace(
            'configfile: "config/config.yaml"\n', "config = {}\n"
        )
    )
    code, out = snakemake(tmp_path / "user", "--dry-run", check=False)
    assert code != 0
    assert "src/ is not on disk" in out and "local clone" in out
    assert "ModuleNotFoundError" not in out


def test_loop_suite_outputs(study):
    """.test: a loop file (eq. 10) and a built loop of the suite, without the STW effects."""
    tables = study / "results" / "tables"
    suite_all = pd.read_csv(tables / "loop_suite.csv", dtype={"corner": str})
    # the corners: the study's (the main setting) and one taken from each loop's bandwidth
    assert list(dict.fromkeys(suite_all.corner)) == ["study", "auto"]
    assert (suite_all[suite_all.corner == "study"].corner_hz == 100.0).all()
    auto = suite_all[suite_all.corner == "auto"].groupby("loop").corner_hz.first()
    assert auto["paper_eq10"] == pytest.approx(0.05 * 1723, abs=1.0)  # eq. (10): 1.72 kHz
    assert auto["noncollocated_50us"] != auto["paper_eq10"]
    suite = suite_all[suite_all.corner == "study"]
    assert list(dict.fromkeys(suite.loop)) == ["paper_eq10", "noncollocated_50us"]
    assert set(suite.stw_effects) == {"stw_off"}
    assert set(suite.variant) == {
        "nonadaptive",
        "adaptive_lpf",
        "adaptive_lpf_reset",
        "adaptive_safe",
    }
    assert (suite.n_seeds == 1).all() and suite.steady_mean.notna().all()
    # the fixed inverse holds the fitted model: its structure never changes
    assert (suite[suite.variant == "nonadaptive"].structure_changed_percent == 0).all()
    check = pd.read_csv(tables / "loop_suite_check.csv", dtype={"corner": str})
    assert len(check) == 4 and check.holds.dtype == bool  # 2 loops x 2 corners
    # a built loop is written for the user to reuse; eq. (10) is read from its own file
    loops = study / "results" / "loop_suite" / "loops"
    assert sorted(p.name for p in loops.iterdir()) == ["noncollocated_50us.json"]
    # the README's direction ("Which adaptive inverse to trust on your loop"): on a loop it
    # was not tuned for LPF + reset settles slower than the fixed inverse, with another
    # structure, and adaptive_safe does not
    nc = suite[suite.loop == "noncollocated_50us"].set_index("variant")
    assert nc.loc["adaptive_lpf_reset", "steady_mean"] > nc.loc["nonadaptive", "steady_mean"] + 1
    assert nc.loc["adaptive_lpf_reset", "structure_changed_percent"] > 50
    assert nc.loc["adaptive_safe", "steady_mean"] <= nc.loc["nonadaptive", "steady_mean"] + 0.2
    html = (study / "results" / "paper" / "paper.html").read_text()
    assert "The loop suite" in html and "Table L2" in html and "Table L4" in html


def test_a_bad_compiled_kernels_setting_is_refused_before_any_job(tmp_path):
    """ADAPTIVE_INVERSE_COMPILED, which the jobs read, is checked at the DAG build: a value
    other than auto / always / never fails the dry run, naming the variable."""
    from snakemake_runs import copy_tree

    work = copy_tree(tmp_path / "wf")
    code, out = snakemake(
        work,
        "--dry-run",
        "--configfile",
        str(TEST_CONFIG),
        check=False,
        env={"ADAPTIVE_INVERSE_COMPILED": "fast"},
    )
    assert code != 0
    assert "invalid environment: ADAPTIVE_INVERSE_COMPILED='fast'" in out
    assert "auto, always, never" in out and "Traceback" not in out
