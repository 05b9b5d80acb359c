"""What one job pays before its own work: a fresh Python process and the imports of its kind.

Run on demand (not a test)::

    python benchmarks/bench_startup.py [--repeat 5]

Each Snakemake ``script:`` job is a new Python process that unpickles its ``snakemake`` object
and imports what its script and the package functions it calls import.  This times, in fresh
processes (best of ``--repeat``), one after the other on this machine:

* BARE: ``python -c pass``;
* JOB: the script preamble (``snakemake.script``) and the package's I/O (pandas): every job;
* SIM: JOB and ``scipy.signal`` (``lfilter``, ``sosfilt``, ``butter``, ``cont2discrete``) as the
  package imports it (:mod:`adaptive_inverse.method.libraries`, without SciPy's docstring
  rewriting): every job that identifies, fits or runs seeks; and, for comparison, with
  SciPy's own import;
* FIG: SIM and ``matplotlib.pyplot``: a figure job;
* WARM: a FIG job run through the warm worker of a local run
  (:mod:`adaptive_inverse.pipeline.warm`, started here as the Snakefile starts it): its
  process's preamble, the hand-over, the fork, the imports already done.

Then the default study's jobs (``snakemake -n``) are counted by the most each pays
(:data:`FIGURE_RULES` FIG, :data:`LIGHT_RULES` JOB, the others SIM) and the start-up floor of the
clean run is their sum: job time that no engine change removes, only fewer jobs; with the
warm worker every job pays WARM instead.
Ends with the line ``startup_seconds BARE JOB SIM FIG FLOOR JOBS WARM WARM_FLOOR``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from record import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
from adaptive_inverse.pipeline import warm  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

_JOB = "import snakemake.script, adaptive_inverse.io"
#: scipy.signal as the package imports it (adaptive_inverse.method.libraries)
_SIGNAL = "from adaptive_inverse.method.libraries import scipy_signal; scipy_signal()"
KINDS = {
    "bare": "pass",
    "job": _JOB,
    "sim": f"{_JOB}; {_SIGNAL}",
    "fig": f"{_JOB}; {_SIGNAL}; import matplotlib.pyplot",
}
#: SIM with SciPy's own import (its docstring rewriting included): what the helper saves
SIM_PLAIN = f"{_JOB}, scipy.signal"


def best(code: str, repeat: int, env=None) -> float:
    """The shortest wall time of ``python -c code`` in a fresh process, over ``repeat`` runs
    (``code`` in a script file where ``env`` is given: the warm worker runs files)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), **(env or {})}
    t = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "job.py"
        script.write_text(code.replace("; ", "\n") + "\n")
        args = ["-c", code] if env.get(warm.ENV_ADDRESS) is None else [str(script)]
        for _ in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, *args], check=True, env=env, cwd=ROOT)
            t = min(t, time.perf_counter() - t0)
    return t


#: A figure job as its script starts: the preamble, the hand-over to the worker, its imports.
WARM_JOB = (
    "import snakemake.script; from adaptive_inverse.pipeline.warm import delegate; delegate(); "
    + KINDS["fig"].replace("import snakemake.script, ", "import ")
)


def warm_job(repeat: int) -> float:
    """The shortest wall time of :data:`WARM_JOB` through a warm worker started here."""
    os.environ["PYTHONPATH"] = str(ROOT / "src")  # as the Snakefile has it for its jobs
    with tempfile.TemporaryDirectory() as tmp:
        handle = warm.start(ROOT / "workflow" / "scripts", Path(tmp) / "worker.log")
        if handle is None:
            return float("nan")
        try:
            env = {**warm.JOB_THREADS, warm.ENV_ADDRESS: handle.address}
            best(WARM_JOB, 1, env)  # waits for the worker's imports
            t = best(WARM_JOB, repeat, env)
            assert " ran job.py " in (Path(tmp) / "worker.log").read_text()
            return t
        finally:
            warm.stop(handle)


#: Rules that draw (a PNG among their outputs: pay FIG, and ``figure_*``); rules that neither
#: simulate nor draw (pay JOB).  Any other rule
#: is counted as SIM: it identifies, fits, runs seeks or reads what they wrote with the
#: package's simulation modules (an upper bound for the few that do not import scipy.signal).
FIGURE_RULES = {
    "block_diagram",
    "inverse_comparison",
    "longrun_table",
    "loop_suite",
    "mechanism",
    "nmp_tracking",
    "population_table",
    "seek_figure",
    "sweep_table",
}
LIGHT_RULES = {
    "config_used",
    "dsp",
    "fitted_model_table",
    "paper",
    "report_table",
    "seek_table",
    "settling_summary",
    "study_scope",
}


def job_kinds() -> Counter:
    """The default study's planned jobs (``snakemake -n -F``) by what they import at most."""
    snakemake = Path(sys.executable).with_name("snakemake")
    out = subprocess.run(
        [str(snakemake), "-n", "-F", "--nolock", "--cores", "1", "--quiet", "rules"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    stats = out.split("Job stats:", 2)[1]  # the first table (Snakemake prints it twice)
    counts = Counter()
    for rule, n in re.findall(r"^(\w+)\s+(\d+)$", stats, flags=re.M):
        if rule in ("total", "all"):
            continue
        kind = (
            "fig"
            if rule in FIGURE_RULES or rule.startswith("figure")
            else "job"
            if rule in LIGHT_RULES
            else "sim"
        )
        counts[kind] += int(n)
    return counts


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
    args = ap.parse_args(argv)
    times = {kind: best(code, args.repeat) for kind, code in KINDS.items()}
    sim_plain = best(SIM_PLAIN, args.repeat)
    warm_s = warm_job(args.repeat)
    kinds = job_kinds()
    floor = sum(times[k] * n for k, n in kinds.items())
    jobs = sum(kinds.values())
    warm_floor = warm_s * jobs
    for kind, code in KINDS.items():
        print(f"{kind:5s} {times[kind]:6.3f} s  ({code})")
    print(
        f"sim with SciPy's own import {sim_plain:6.3f} s: the helper saves "
        f"{sim_plain - times['sim']:.3f} s per simulating job"
    )
    print(
        f"default study: {jobs} jobs ({', '.join(f'{n} {k}' for k, n in sorted(kinds.items()))}): "
        f"start-up floor {floor:.0f} s of job time"
    )
    print(
        f"warm  {warm_s:6.3f} s  (a figure job through the warm worker): start-up floor "
        f"{warm_floor:.0f} s of job time"
    )
    print(
        "startup_seconds "
        + " ".join(f"{times[k]:.3f}" for k in KINDS)
        + f" {floor:.1f} {jobs} {warm_s:.3f} {warm_floor:.1f}"
    )
    record(
        args.record,
        "bench_startup",
        {
            **{f"{k}_s": round(times[k], 3) for k in KINDS},
            **{f"{k}_jobs": int(n) for k, n in kinds.items()},
            "sim_plain_s": round(sim_plain, 3),
            "floor_s": round(floor, 1),
            "jobs": jobs,
            "warm_s": round(warm_s, 3),
            "warm_floor_s": round(warm_floor, 1),
        },
        argv,
    )


if __name__ == "__main__":
    main()
