"""Your own loop, end to end: the small study, the paper and the report on loops that are not
eq. (10), each set up with nothing but ``plant.model_file`` and the fit orders (the README's
own-loop recipe, run as written).

Three loops that differ from eq. (10) and from each other in order, sample time, relative
degree and NMP zeros:

* the README's HDD-like loop (9 poles, 8 zeros, relative degree 1, one NMP sampling zero,
  T = 37.9 us), made by ``python -m adaptive_inverse.stw.hdd_loop`` exactly as the README does;
* a 4th-order loop (poles at 800 Hz / zeta 0.7 and 2.5 kHz / zeta 0.4, zeros -1.6 and 0.3,
  relative degree 2, one NMP zero, T = 50 us);
* a 6th-order loop (poles at 1, 3 and 6 kHz, zeros -1.3 +- 0.4j and 0.5, relative degree 3,
  two NMP zeros, T = 40 us).
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from snakemake_runs import ROOT, TEST_CONFIG, copy_tree, snakemake

pytestmark = [pytest.mark.slow, pytest.mark.loops]

README = (ROOT / "README.md").read_text()


def readme_block(marker: str) -> str:
    """The fenced ``bash`` block of the README that follows the comment ``<!-- marker -->``."""
    m = re.search(rf"<!-- {marker} -->\s*```bash\n(.*?)```", README, re.S)
    assert m, f"the README has no bash block after <!-- {marker} -->"
    return m.group(1)


def run_as_written(block: str, work: Path) -> str:
    """Run a README block in ``work``, with this test's interpreter for ``.venv/bin/``."""
    bindir = str(Path(sys.executable).parent) + "/"
    script = "set -euo pipefail\n" + block.replace(".venv/bin/", bindir)
    env = {"PYTHONPATH": str(work / "src"), "MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"}
    proc = subprocess.run(["bash", "-c", script], cwd=work, env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"README block failed:\n{script}\n{out[-6000:]}"
    return out


def _pair(fn, zeta, dt):
    w = 2 * np.pi * fn
    p = np.exp(dt * w * (-zeta + 1j * np.sqrt(1 - zeta**2)))
    return [p, np.conj(p)]


def _write_loop(path, name, poles, zeros, dt):
    den = np.real(np.poly(poles))
    num = np.real(np.poly(zeros))
    num *= np.polyval(den, 1) / np.polyval(num, 1)  # unity DC gain
    path.write_text(json.dumps({"name": name, "num": num.tolist(), "den": den.tolist(), "dt": dt}))
    return num, den


#: A loop name that would be markup: a script, a local file as an image (pandoc's
#: --embed-resources would inline it), emphasis, math, a heading mark.
HOSTILE_NAME = (
    '4th-order <script>alert(document.domain)</script><img src="secret.txt"> '
    "![s](secret.txt) *x* $y$ # z"
)
SECRET = "TOPSECRET-4711"

LOOPS = {
    "hdd": None,  # the README's own recipe makes it
    "fourth": (  # and a hostile name (test_a_hostile_loop_name_stays_text)
        HOSTILE_NAME,
        lambda dt: _pair(800, 0.7, dt) + _pair(2500, 0.4, dt),
        [-1.6, 0.3],
        50e-6,
    ),
    "sixth": (
        "6th-order loop, two NMP zeros",
        lambda dt: _pair(1000, 0.6, dt) + _pair(3000, 0.3, dt) + _pair(6000, 0.5, dt),
        [-1.3 + 0.4j, -1.3 - 0.4j, 0.5],
        40e-6,
    ),
}


@pytest.fixture(scope="module", params=list(LOOPS))
def own_loop(request, tmp_path_factory):
    """The small study, the paper and the report on one loop: ``(work, num, den, dt)``."""
    key = request.param
    work = copy_tree(tmp_path_factory.mktemp(f"own_{key}"))
    if key == "hdd":
        # the README's recipe, as written: the loop file, the config, the study, the report
        run_as_written(readme_block("own-loop-recipe"), work)
        loop = json.loads((work / "hdd_loop.json").read_text())
        return work, np.array(loop["num"]), np.array(loop["den"]), loop["dt"]
    name, poles, zeros, dt = LOOPS[key]
    num, den = _write_loop(work / "mine.json", name, poles(dt), zeros, dt)
    (work / "secret.txt").write_text(SECRET)
    (work / "mine.yaml").write_text(
        f"plant:\n  model_file: mine.json\nfit:\n  n_poles: {den.size - 1}\n"
        f"  n_zeros: {num.size - 1}\n"
    )
    args = ("--configfile", TEST_CONFIG, "mine.yaml")
    snakemake(work, *args)
    snakemake(work, "--report", "results/report.html", *args)
    return work, num, den, dt


def _paper_text(work):
    nb = json.loads((work / "results" / "paper" / "paper.ipynb").read_text())
    parts = []
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            parts.append("".join(out.get("data", {}).get("text/markdown", "")))
    return "\n".join(parts)


def test_the_study_the_paper_and_the_report_finish(own_loop):
    work, num, den, dt = own_loop
    res = work / "results"
    assert (res / "paper" / "paper.pdf").read_bytes()[:4] == b"%PDF"
    report = (res / "report.html").read_text()
    assert "This loop is not the paper" in report and "Built with adaptive-inverse" in report
    fit = json.loads((res / "model" / "seed1" / "fitted_model.json").read_text())
    assert len(fit["A"]) == den.size and len(fit["B"]) == num.size and fit["dt"] == dt
    # the fit finds the loop's NMP zeros: their count, and each within 20 % (the small study
    # identifies 12 tracks over 3 periods; the relative-degree-3 loop's complex pair, where
    # its gain is -40 dB near Nyquist, comes out 0.2 off)
    true_nmp = sorted((z for z in np.roots(num) if abs(z) > 1), key=lambda z: z.imag)
    fit_nmp = sorted((z for z in np.roots(fit["B"]) if abs(z) > 1), key=lambda z: z.imag)
    assert len(fit_nmp) == len(true_nmp) >= 1
    for a, b in zip(true_nmp, fit_nmp, strict=True):
        assert abs(a - b) < 0.2 * abs(a)
    summary = pd.read_csv(res / "tables" / "settling_summary.csv")
    assert summary["mean"].notna().all() and summary["paper_mean"].isna().all()


def test_the_study_uses_the_loop_s_orders_and_its_ideal_response(own_loop):
    from adaptive_inverse.method.settling import settling_time
    from adaptive_inverse.method.trajectory import desired_trajectory

    work, num, den, dt = own_loop
    res = work / "results"
    n, m = den.size - 1, num.size - 1
    # theta has n + m + 1 columns, named by the orders
    seeks = pd.read_csv(res / "seeks" / "adaptive_lpf_reset.csv")
    assert [c for c in seeks.columns if c.startswith("theta_")] == (
        [f"theta_a{i}" for i in range(1, n + 1)] + [f"theta_b{i}" for i in range(m + 1)]
    )
    # the ideal settling time of its inverse, independently: eq. (9) is the FIR
    # B_n(z) / (z^kp B_n(1)), kp = p + m_n, with B_n the fit's NMP factor
    fit = json.loads((res / "model" / "seed1" / "fitted_model.json").read_text())
    zeros = np.roots(np.array(fit["B"]))
    Bn = np.real(np.poly(zeros[np.abs(zeros) > 1]))
    N = 50
    y = np.convolve(desired_trajectory(3, N), Bn / Bn.sum())[:N]
    y = np.concatenate((np.zeros(n - m), y))[:N]
    ideal = int(settling_time(y, 1.0, 0.05).samples)
    summary = pd.read_csv(res / "tables" / "settling_summary.csv").set_index("variant")
    assert (summary["ideal_simulated"] == ideal).all()
    assert summary.loc["nonadaptive", "n_seeks"] == 60
    log = (res / "logs" / "identify" / "seed1.log").read_text()
    assert f"{n} poles, {m} zeros, T = {dt:.3g} s" in log, log[:500]


def test_the_paper_says_what_stepped_aside_and_why(own_loop):
    work = own_loop[0]
    res = work / "results"
    scope = json.loads((res / "study_scope.json").read_text())
    assert scope["paper_loop"] is False and scope["calibration"] == "generic"
    aside = {n["study"] for n in scope["notes"] if n["status"] == "stepped aside"}
    assert {"fidelity", "mechanism", "pivot friction", "structural mode"} <= aside
    text = _paper_text(work)
    assert "not the paper's loop" in text
    for study in ("Fidelity", "Mechanism", "Pivot friction", "Structural mode"):
        assert f"**{study}** steps aside" in text, study
    assert "steps aside on this build" in text  # at the fidelity and the mechanism sections
    # no paper value is set beside this loop's
    assert "(paper:" not in text and "paper: 10.1" not in text
    fidelity = pd.read_csv(res / "tables" / "fidelity.csv")
    assert fidelity["pass"].isna().all()
    assert fidelity["source"].str.startswith("not applicable:").all()
    # the STW the study ran: no pivot friction and no structural mode
    used = json.loads((res / "config_used.json").read_text())
    assert used["plant"]["pivot_freq_hz"] == 0 and used["plant"]["mode_freq_hz"] == 0


def test_the_hdd_example_of_the_whole_study_is_accepted(tmp_path):
    """The README's full-study command on its HDD example is planned, not refused (it
    used to be refused before any job for its population spread)."""
    work = copy_tree(tmp_path / "w")
    run_as_written(readme_block("own-loop-recipe").split("\n.venv/bin/snakemake")[0], work)
    block = readme_block("own-loop-full")
    assert "--configfile" in block and ".test" not in block
    run_as_written(block.replace("--cores all", "-n --cores all"), work)


def test_a_hostile_loop_name_stays_text(own_loop):
    """A loop name that is markup reaches the paper's HTML and the report as text: no tag,
    no embedded local file; the PDF builds with it (the first test)."""
    import base64
    import html

    work = own_loop[0]
    loop_file = work / "mine.json"
    if not loop_file.exists() or json.loads(loop_file.read_text())["name"] != HOSTILE_NAME:
        pytest.skip("this loop has a plain name")
    res = work / "results"
    page = (res / "paper" / "paper.html").read_text()
    assert "<script>alert" not in page and '<img src="secret.txt"' not in page
    assert SECRET not in page and base64.b64encode(SECRET.encode()).decode() not in page
    assert html.escape("<script>alert(document.domain)</script>", quote=False) in page
    assert "*x* $y$ # z" in html.unescape(page)  # the characters themselves, not markup
    report = (res / "report.html").read_text()
    assert "<script>alert(document.domain)" not in report
    assert base64.b64encode(SECRET.encode()).decode() not in report
