"""What a benchmark measured, kept for the docs: ``--record`` writes it as JSON.

Each benchmark script takes ``--record FILE`` (normally ``benchmarks/measured/<name>.json``)
and appends to it one run: its figures, the commit and the machine they were measured on.
``benchmarks/write_costs.py`` turns the files into the measured block of ``docs/costs.md``; a
test checks that the block is what the files say, so no number there is typed by hand.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


#: Where the records are: a change there (a run's record appended) does not make the tree dirty.
RECORDS = "benchmarks/measured"


def commit(root: Path = ROOT) -> str:
    """The working tree's commit (``+dirty`` with uncommitted changes to tracked files other
    than the records under :data:`RECORDS`, which a run before this one may have appended to),
    or ``unknown``."""
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            [
                "git",
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                ".",
                f":(exclude){RECORDS}",
            ],
            cwd=root,
            capture_output=True,
            text=True,
        ).stdout.strip()
    except OSError:
        return "unknown"
    return (rev or "unknown") + ("+dirty" if dirty else "")


#: The commit when the benchmark started (the working tree may change while it runs).
STARTED_AT = commit()


def record(path, benchmark: str, values: dict, argv=None) -> None:
    """Append one run's ``values`` (name -> number) of ``benchmark`` to ``path`` (JSON: the
    benchmark's name and its runs, newest last).

    Parameters
    ----------
    path : str or Path or None
        The file; None writes nothing.
    benchmark : str
        The benchmark's name (its script's stem).
    values : dict
        Its figures, named as ``benchmarks/write_costs.py`` reads them.
    argv : list of str, optional
        The arguments it ran with (default ``sys.argv[1:]``).

    Raises
    ------
    SystemExit
        If ``path`` holds another benchmark's runs.
    """
    if path is None:
        return
    path = Path(path)
    runs = []
    if path.exists():
        held = json.loads(path.read_text())
        if held.get("benchmark") != benchmark:
            raise SystemExit(f"{path}: holds {held.get('benchmark')!r}, not {benchmark!r}")
        runs = held["runs"]
    runs.append(
        {
            "commit": STARTED_AT,
            "date": datetime.date.today().isoformat(),
            "cpus": os.cpu_count(),
            "machine": platform.machine(),
            "python": platform.python_version(),
            "argv": list(sys.argv[1:] if argv is None else argv),
            "values": values,
        }
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"benchmark": benchmark, "runs": runs}, indent=2) + "\n")


#: The last line a benchmark prints, and the names of its numbers (for :func:`main`).
LINES = {
    "pipeline_seconds": ("bench_pipeline", ("clean_s", "noop_s", "lpf_s", "compute_s")),
}


def main(argv=None) -> None:
    """Record a run of an older commit's benchmark from the last line it printed (its
    script has no ``--record``): ``record.py FILE --commit C --line "pipeline_seconds ..."``."""
    import argparse

    ap = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    ap.add_argument("path")
    ap.add_argument("--commit", required=True, help="the commit the benchmark ran at")
    ap.add_argument("--line", required=True, help="its last line, e.g. 'pipeline_seconds ...'")
    args = ap.parse_args(argv)
    head, *numbers = args.line.split()
    if head not in LINES:
        raise SystemExit(f"--line: starts with {head!r}; known: {', '.join(LINES)}")
    benchmark, names = LINES[head]
    if len(numbers) != len(names):
        raise SystemExit(f"--line: {len(numbers)} numbers, {head} has {len(names)}")
    global STARTED_AT
    STARTED_AT = args.commit
    record(args.path, benchmark, dict(zip(names, map(float, numbers), strict=True)), argv)


if __name__ == "__main__":
    main()
