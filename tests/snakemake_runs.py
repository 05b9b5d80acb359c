"""Helpers of the end-to-end tests: a scratch copy of the workflow and a Snakemake call."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEST_CONFIG = ".test/config/config.yaml"
COPY = ["Snakefile", "workflow", "config", "src", "data", "paper", "notebooks", ".test"]


def copy_tree(dst: Path) -> Path:
    """The workflow's files (not results/ or venvs) copied to ``dst``."""
    dst.mkdir(parents=True, exist_ok=True)
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dst / name)
    return dst


def snakemake(workdir: Path, *args, check=True, python=None, env=None, cores=True):
    """Run ``python -m snakemake`` in ``workdir`` (the jobs import its ``src/``)."""
    env = dict(os.environ, PYTHONPATH=str(workdir / "src"), MPLBACKEND="Agg", **(env or {}))
    cmd = [str(python or sys.executable), "-m", "snakemake", *(["--cores", "2"] if cores else [])]
    proc = subprocess.run([*cmd, *args], cwd=workdir, env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{out[-6000:]}")
    return proc.returncode, out


def install_wheel(src: Path, tmp_path: Path) -> Path:
    """Build a wheel of the project at ``src`` (offline, no isolation), install it into a
    fresh target directory under ``tmp_path``, delete ``src``; the target directory."""
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    wheels, site = tmp_path / "wheels", tmp_path / "site"
    build = subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", str(wheels), str(src)],
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr[-3000:]
    (wheel,) = wheels.glob("adaptive_inverse-*.whl")
    subprocess.run([*pip, "install", "--no-deps", "--target", str(site), str(wheel)], check=True)
    shutil.rmtree(src)  # nothing of a checkout is left to lean on
    return site


def table_targets(results: Path) -> list[str]:
    """The tables and per-seek CSVs of a results folder, as Snakemake targets (relative to
    the working directory): what a second run is compared against, without the figures,
    the paper and the report pages that only cost time."""
    files = [*results.glob("tables/**/*.csv"), *results.glob("seeks/*.csv")]
    return sorted(str(Path("results") / p.relative_to(results)) for p in files)


def chain_targets(results: Path, tables: list[str]) -> list[str]:
    """Some of the tables (paths under ``results/tables``) and every per-seek CSV of a results
    folder, as Snakemake targets: a chain of the study through every kind of rule the
    comparison is about, not the whole study again (the tests that run the study elsewhere
    compare it whole)."""
    missing = [t for t in tables if not (results / "tables" / t).is_file()]
    assert not missing, f"the local run has no {missing}"
    runs = results.glob("seeks/*.csv")
    seeks = sorted(str(Path("results") / p.relative_to(results)) for p in runs)
    return [str(Path("results") / "tables" / t) for t in tables] + seeks
