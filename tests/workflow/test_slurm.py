"""The workflow through Snakemake's SLURM executor on a real single-node SLURM.

``scripts/slurm_local.py`` installs Debian's slurm-wlm and munge when missing, writes a
one-node ``slurm.conf`` and starts munged, slurmctld and slurmd (stopped by PID at the
end).  A chain of the small ``.test`` study (the session's local run, ``study``) then
runs again from a clean copy of the workflow with ``--workflow-profile
workflow/profiles/slurm`` (the SLURM executor from ``environment-cluster.lock``):
identification and fit, the seek runs, their tables, the settling summary and one sweep --
grouped and ungrouped jobs; those tables and every per-seek CSV must be byte-identical to
the local run's.

Skipped, with the reason, where SLURM cannot be started (not root, no apt-get, ...).
"""

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from slurm_local import LocalSlurm, SlurmUnavailable  # noqa: E402
from snakemake_runs import TEST_CONFIG, chain_targets, copy_tree, snakemake  # noqa: E402

pytestmark = [pytest.mark.slurm, pytest.mark.slow]

CLUSTER_PYTHON = ROOT / ".venv-cluster" / "bin" / "python"
#: The tables the cluster run builds and compares (with every per-seek CSV).
SLURM_TABLES = ["settling_summary.csv", "fitted_model.csv", "sweeps/trajectory_d.csv"]


def _cluster_venv() -> Path:
    """The venv with the SLURM executor, from environment-cluster.lock (built when missing
    or stale; instant otherwise)."""
    proc = subprocess.run(
        ["bash", str(ROOT / "scripts" / "setup_env.sh"), "--cluster"],
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        pytest.skip(f"could not build .venv-cluster: {proc.stderr[-500:]}")
    return CLUSTER_PYTHON


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    if sys.platform != "linux":
        pytest.skip("the single-node SLURM needs Linux")
    cluster = LocalSlurm(tmp_path_factory.mktemp("slurm"))
    try:
        cluster.start()
    except SlurmUnavailable as exc:
        pytest.skip(f"SLURM cannot be started here: {exc}")
    yield cluster
    cluster.stop()
    assert not cluster.pids


def _outputs(work: Path) -> dict[str, bytes]:
    res = work / "results"
    files = [*(res / "tables" / t for t in SLURM_TABLES), *res.glob("seeks/*.csv")]
    return {str(p.relative_to(res)): p.read_bytes() for p in sorted(files) if p.is_file()}


def test_the_study_through_slurm_equals_the_local_run(slurm, study, tmp_path, capsys):
    python = _cluster_venv()
    work = copy_tree(tmp_path / "slurm")
    t0 = time.perf_counter()
    _, out = snakemake(
        work,
        "--configfile",
        TEST_CONFIG,
        "--workflow-profile",
        "workflow/profiles/slurm",
        "--jobs",
        "4",
        "--slurm-no-account",
        "--slurm-status-command",
        "squeue",
        "--slurm-init-seconds-before-status-checks",
        "1",
        "--seconds-between-status-checks",
        "2",
        "--latency-wait",
        "10",
        # a chain of the study through each kind of rule: grouped (identification and fit,
        # the small table steps, the sweep points) and alone (the seek runs, a sweep table);
        # not the whole study, which the local run and the module test compare whole
        *chain_targets(study / "results", SLURM_TABLES),
        python=python,
        env=slurm.env,
        cores=False,
    )
    slurm_s = time.perf_counter() - t0
    ids = sorted({int(i) for i in re.findall(r"SLURM jobid (\d+)", out)})
    assert len(ids) >= 8, out[-4000:]  # the study's cluster jobs went through SLURM
    # each job is known to SLURM (MinJobAge keeps it) and completed
    env = {**os.environ, **slurm.env}
    states = {}
    for i in ids:
        shown = subprocess.run(
            ["scontrol", "show", "job", str(i)], env=env, capture_output=True, text=True
        ).stdout
        m = re.search(r"JobState=(\w+)", shown)
        states[i] = m.group(1) if m else None
    assert set(states.values()) == {"COMPLETED"}, states
    local, cluster = _outputs(study), _outputs(work)
    assert len(local) == len(SLURM_TABLES) + 5 and local.keys() == cluster.keys()
    differ = [name for name in local if local[name] != cluster[name]]
    assert not differ, f"not byte-identical through SLURM: {differ}"
    with capsys.disabled():
        print(
            f"\nSLURM: {len(ids)} jobs (SLURM job ids {ids[0]}-{ids[-1]}), all COMPLETED; "
            f"{len(local)} tables and per-seek CSVs byte-identical to the local run; the chain "
            f"took {slurm_s:.0f} s through SLURM (the whole small study locally: "
            f"{_local_seconds(study):.0f} s); packages installed in {slurm.install_seconds:.0f} s"
        )


def _local_seconds(study: Path) -> float:
    """Wall time of the local run, from its Snakemake log (start to end)."""
    log = sorted((study / ".snakemake" / "log").glob("*.snakemake.log"))[0]
    m = re.search(r"Elapsed time: (\d+):(\d+):([\d.]+)", log.read_text())
    return int(m.group(1)) * 3600 + int(m.group(2)) * 60 + float(m.group(3)) if m else float("nan")
