"""What a question costs: the whole study from clean, a no-op rerun, one parameter change.

Run on demand (not a test), from the repository root with the project's venv::

    .venv/bin/python benchmarks/bench_pipeline.py [--cores 2] [--configfile C]

In a scratch copy of the working tree (so ``results/`` here is untouched) it
times, as whole ``snakemake`` processes, set-up excluded:

* ``CLEAN``: the default study from an empty ``results/``;
* ``NOOP``: the rerun with nothing to do (best of three);
* ``LPF``: the rerun after ``prefilter.corner_hz`` 100 -> 80 Hz;
* ``COMPUTE``: the summed compute of the clean run's jobs, from the in-job
  timers (the ``compute ... s`` line each step's log ends with: the work
  inside the step, without interpreter start-up and imports).

It also prints the jobs of each run and wall / compute.  The last line is
``pipeline_seconds CLEAN NOOP LPF COMPUTE``.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from record import record

ROOT = Path(__file__).resolve().parents[1]
COPY = ["Snakefile", "workflow", "config", "src", "data", "paper", ".test"]


def copy_tree(dst: Path) -> Path:
    dst.mkdir(parents=True, exist_ok=True)
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(
                src, dst / name, symlinks=True, ignore=shutil.ignore_patterns("__pycache__")
            )
        else:
            shutil.copy2(src, dst / name)
    return dst


def snakemake(work: Path, cores: int, *args) -> tuple[float, int]:
    """Wall time of one snakemake process and the number of jobs it ran."""
    env = dict(os.environ, PYTHONPATH=str(work / "src"))
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", str(cores), *args],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(
            f"snakemake {' '.join(args)} failed:\n{(proc.stdout + proc.stderr)[-3000:]}"
        )
    done = re.findall(r"(\d+) of (\d+) steps \(100%\) done", proc.stdout + proc.stderr)
    return wall, int(done[-1][1]) if done else 0


def csv_digests(results: Path) -> str:
    """``sha256  path`` of every table and per-seek CSV of ``results`` (the benchmarks' timings
    and the paper's build excluded), sorted by path: to compare two clean runs byte for byte."""
    lines = []
    for path in sorted(results.rglob("*.csv")):
        rel = path.relative_to(results.parent)
        if rel.parts[1] in ("benchmarks", "paper"):
            continue
        lines.append(f"{hashlib.sha256(path.read_bytes()).hexdigest()}  {rel}")
    return "\n".join(lines) + "\n"


def stage_times(results: Path) -> dict:
    """Job time (s) and job count per stage, summed over the ``benchmark:`` files of a run
    (``results/benchmarks/<stage>/...``; a stage's single job: its file's stem)."""
    stages: dict[str, list] = {}
    for path in sorted((results / "benchmarks").rglob("*.tsv")):
        rows = path.read_text().splitlines()
        if len(rows) < 2 or not rows[1].strip():
            continue
        rel = path.relative_to(results / "benchmarks")
        stage = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        entry = stages.setdefault(stage, [0.0, 0])
        entry[0] += float(rows[1].split("\t")[0])
        entry[1] += 1
    return {k: [round(v[0], 1), v[1]] for k, v in sorted(stages.items())}


def summed_compute(results: Path) -> float:
    total = 0.0
    for log in results.glob("logs/**/*.log"):
        hits = re.findall(r"compute ([0-9.]+) s", log.read_text(errors="replace"))
        if hits:
            total += float(hits[-1])
    return total


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--configfile", help="an extra config (e.g. .test/config/config.yaml)")
    ap.add_argument("--keep", help="run in this new directory and keep it (its results/)")
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
    args = ap.parse_args(argv)
    extra = ["--configfile", args.configfile] if args.configfile else []
    if args.keep and Path(args.keep).exists():
        raise SystemExit(f"--keep {args.keep}: exists; name a new directory")
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        work = copy_tree(Path(args.keep) if args.keep else Path(tmp))
        clean, n_clean = snakemake(work, args.cores, *extra)
        compute = summed_compute(work / "results")
        stages = stage_times(work / "results")
        if args.keep:  # the clean run's tables, before the LPF rerun rewrites some
            (work / "clean_csv.sha256").write_text(csv_digests(work / "results"))
        noops = [snakemake(work, args.cores, *extra)[0] for _ in range(3)]
        lpf_cfg = work / "lpf80.yaml"
        lpf_cfg.write_text("prefilter:\n  corner_hz: 80.0\n")
        configs = ["--configfile", *(extra[1:] if extra else []), str(lpf_cfg)]
        lpf, n_lpf = snakemake(work, args.cores, *configs)
    noop = min(noops)
    print(f"clean run      {clean:7.1f} s  {n_clean} jobs")
    print(f"no-op rerun    {noop:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in noops)})")
    print(f"LPF 100->80 Hz {lpf:7.1f} s  {n_lpf} jobs")
    print(f"summed compute {compute:7.1f} s  (in-job timers of the clean run)")
    print(f"wall / compute {clean / compute:7.2f}   ({args.cores} cores)")
    print(f"pipeline_seconds {clean:.1f} {noop:.2f} {lpf:.1f} {compute:.1f}")
    record(
        args.record,
        "bench_pipeline",
        {
            "clean_s": round(clean, 1),
            "clean_jobs": n_clean,
            "noop_s": round(noop, 2),
            "noop_runs_s": [round(t, 2) for t in noops],
            "lpf_s": round(lpf, 1),
            "lpf_jobs": n_lpf,
            "compute_s": round(compute, 1),
            "wall_over_compute": round(clean / compute, 2),
            "cores": args.cores,
            "stages": stages,
        },
        argv,
    )


if __name__ == "__main__":
    main()
