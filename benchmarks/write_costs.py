"""The measured block of ``docs/costs.md``, from the benchmarks' records.

Run after the benchmarks have recorded their runs (``--record benchmarks/measured/<name>.json``)::

    python benchmarks/write_costs.py            # rewrite the block in docs/costs.md
    python benchmarks/write_costs.py --check    # exit 1 if the block is not what the files say

The block lies between the lines ``<!-- measured:begin -->`` and ``<!-- measured:end -->``:
one row per benchmark figure, every run recorded (newest last, with its commit), the target of
issue 25 and whether the latest run meets it.  ``tests/workflow/test_costs.py`` runs the check.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MEASURED = ROOT / "benchmarks" / "measured"
DOC = ROOT / "docs" / "costs.md"
BEGIN, END = "<!-- measured:begin -->", "<!-- measured:end -->"

#: (benchmark, figure, how it is shown, target as (comparison, value) or None)
ROWS = [
    ("bench_pipeline", "clean", "default study from clean (s, jobs)", ("<=", 60.0)),
    ("bench_pipeline", "noop", "no-op rerun (s, best of three)", ("<=", 1.5)),
    ("bench_pipeline", "lpf", "rerun after prefilter.corner_hz 100 -> 80 (s, jobs)", ("<=", 15.0)),
    ("bench_pipeline", "compute", "summed in-job compute of the clean run (s)", None),
    ("bench_pipeline", "wall", "wall / compute", ("<=", 1.3)),
    (
        "baseline",
        "clean",
        "clean: this commit / 5e57b22 (one after the other)",
        ("<=", 0.39),
    ),
    ("baseline", "noop", "no-op: this commit / 5e57b22", ("<=", 0.59)),
    ("baseline", "lpf", "LPF rerun: this commit / 5e57b22", ("<=", 0.13)),
    ("baseline", "compute", "summed compute: this commit / 5e57b22 (the study's size)", None),
    (
        "bench_seeks",
        "ratio",
        "one drive, 1000 seeks: reference / fast form (compiled kernels; numpy)",
        (">=", 5.0),
    ),
    ("bench_seeks", "fast", "one drive, 1000 seeks, fast form (s)", None),
    (
        "bench_seeks",
        "job",
        "one 1000-seek run as a job of its own (fresh process): numpy / compiled (s)",
        None,
    ),
    ("bench_seeks", "floor", "one seek: arithmetic (kflop), its floor, the fast form (us)", None),
    ("bench_population", "rate", "batched population (drive-seeks/s)", (">=", 100000.0)),
    ("bench_population", "vs", "batched / single drive", (">=", 15.0)),
    ("bench_studies", "point", "a sweep point's 15 runs: one by one / batched (s)", None),
    ("bench_studies", "batch45", "45 drives of one sweep: one by one / batched (s)", None),
    (
        "bench_startup",
        "startup",
        "one job's start-up in its own process: every job / simulating / drawing (s); the "
        "study's floor; through the warm worker",
        None,
    ),
    (
        "bench_roundoff",
        "roundoff",
        "the held inverse's response summed in another exact order: runs whose positions "
        "change, settling times changed, largest change of a mean t_s (samples), of an estimate",
        None,
    ),
]


def _figure(name: str, v: dict) -> tuple[str, float | None]:
    """The shown text and the number compared with the target."""
    if name == "clean":
        return f"{v['clean_s']:.1f} s, {v['clean_jobs']} jobs", v["clean_s"]
    if name == "noop":
        return f"{v['noop_s']:.2f} s", v["noop_s"]
    if name == "lpf":
        return f"{v['lpf_s']:.1f} s, {v['lpf_jobs']} jobs", v["lpf_s"]
    if name == "compute":
        return f"{v['compute_s']:.1f} s", v["compute_s"]
    if name == "wall":
        return f"{v['wall_over_compute']:.2f}", v["wall_over_compute"]
    if name == "ratio":  # the compiled engine's (since a279519), with numpy's beside it
        if "numpy_ratio" in v:
            return f"{v['ratio']:.2f}x (numpy: {v['numpy_ratio']:.2f}x)", v["ratio"]
        return f"{v['ratio']:.2f}x", v["ratio"]
    if name == "job":
        return f"{v['job_numpy_s']:.2f} / {v['job_compiled_s']:.2f} s", None
    if name == "fast":
        return f"{v['fast_s_per_1000']:.3f} s", v["fast_s_per_1000"]
    if name == "floor":
        return (
            f"{v['seek_kflop']:.1f} kflop, floor {v['floor_us']:.1f} us at "
            f"{v['gemm_gflops']:.0f} Gflop/s, fast form {v['fast_us_per_seek']:.0f} us",
            None,
        )
    if name == "rate":
        return f"{v['batched_per_s']:,} ({v['workers']} processes)", v["batched_per_s"]
    if name == "vs":
        return f"{v['batched_vs_single']:.1f}x", v["batched_vs_single"]
    if name == "point":
        s, m = v["point_single_s"], v["point_many_s"]
        return f"{s:.2f} / {m:.2f} ({s / m:.1f}x)", None
    if name == "batch45":
        s, m = v["batch45_single_s"], v["batch45_many_s"]
        return f"{s:.2f} / {m:.2f} ({s / m:.1f}x)", None
    if name == "startup":
        warm = (
            f"; a drawing job through the warm worker {v['warm_s']:.2f} s: "
            f"{v['warm_floor_s']:.0f} s"
            if "warm_s" in v
            else ""
        )
        return (
            f"{v['job_s']:.2f} / {v['sim_s']:.2f} / {v['fig_s']:.2f} s; {v['jobs']} jobs: "
            f"{v['floor_s']:.0f} s of job time{warm}",
            None,
        )
    if name == "roundoff":
        return (
            f"{v['runs_changed']} of {v['runs']} runs, {v['seeks_changed']} settling times, "
            f"{v['max_mean_change']:.4f}, {v['max_theta_change']:.1e}",
            None,
        )
    raise KeyError(name)


def _baseline_row(records: dict, name: str, label: str, target) -> str:
    """The latest ``bench_pipeline`` run over the latest run of the 5e57b22 baseline
    (``bench_pipeline_5e57b22.json``, recorded from its printed line by ``record.py``)."""
    now, then = records.get("bench_pipeline"), records.get("bench_pipeline_5e57b22")
    if not now or not then:
        return f"| {label} | not measured (`record.py` for the 5e57b22 run) | | |"
    key = f"{name}_s"
    a, b = now[-1]["values"][key], then[-1]["values"][key]
    ratio = a / b
    text = f"{a:g} s / {b:g} s = {ratio:.2f} ({now[-1]['commit']} / {then[-1]['commit']})"
    if target is None:
        return f"| {label} | {text} | | |"
    op, value = target
    met = "yes" if ratio <= value else "no"
    return f"| {label} | {text} | {op} {value:g} | {met} |"


def _shown(name: str, values: dict) -> tuple[str, float | None]:
    """:func:`_figure`, or ``not recorded`` for a run that lacks the figure's values."""
    try:
        return _figure(name, values)
    except KeyError:
        return "not recorded", None


def block(measured: Path = MEASURED) -> str:
    """The markdown block from the records in ``measured`` (without the marker lines)."""
    records = {}
    for path in sorted(measured.glob("*.json")):
        held = json.loads(path.read_text())
        key = path.stem if path.stem.endswith("_5e57b22") else held["benchmark"]
        records[key] = held["runs"]
    lines = [
        "<!-- generated by benchmarks/write_costs.py from benchmarks/measured/*.json: "
        "do not edit by hand -->",
        "",
        "| figure | runs (oldest first; commit, cores) | target | latest meets it |",
        "|---|---|---|---|",
    ]
    for bench, name, label, target in ROWS:
        if bench == "baseline":
            lines.append(_baseline_row(records, name, label, target))
            continue
        runs = records.get(bench)
        if not runs:
            lines.append(f"| {label} | not measured (`{bench}.py --record`) | | |")
            continue
        shown = []
        for run in runs:
            text, _ = _shown(name, run["values"])
            shown.append(f"{text} ({run['commit']}, {run['cpus']} cores)")
        _, latest = _shown(name, runs[-1]["values"])
        if target is None or latest is None:
            goal, met = "", ""
        else:
            op, value = target
            goal = f"{op} {value:,g}"
            met = "yes" if (latest <= value if op == "<=" else latest >= value) else "no"
        lines.append(f"| {label} | {'; '.join(shown)} | {goal} | {met} |")
    lines += stages_table(records)
    return "\n".join(lines) + "\n"


def stages_table(records: dict) -> list[str]:
    """Where the latest recorded clean run's job time went, per stage (its ``benchmark:``
    files), largest first."""
    runs = records.get("bench_pipeline") or []
    latest = next((r for r in reversed(runs) if "stages" in r["values"]), None)
    if latest is None:
        return []
    stages = latest["values"]["stages"]
    total = sum(t for t, _ in stages.values())
    lines = [
        "",
        f"Where the clean run's job time went ({latest['commit']}: {total:.0f} s of job time in "
        f"{sum(n for _, n in stages.values())} jobs, the `benchmark:` files summed per stage):",
        "",
        "| stage | job time | jobs | share |",
        "|---|---|---|---|",
    ]
    for name, (t, n) in sorted(stages.items(), key=lambda kv: -kv[1][0]):
        lines.append(f"| {name} | {t:.1f} s | {n} | {100 * t / total:.0f} % |")
    return lines


def rewrite(text: str, new_block: str) -> str:
    """``text`` with the part between the markers replaced by ``new_block``."""
    try:
        head, rest = text.split(BEGIN + "\n", 1)
        _, tail = rest.split(END, 1)
    except ValueError as exc:
        raise SystemExit(f"{DOC}: the markers {BEGIN} and {END} are missing") from exc
    return head + BEGIN + "\n" + new_block + END + tail


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the block is stale")
    args = ap.parse_args(argv)
    text = DOC.read_text()
    new = rewrite(text, block())
    if args.check:
        if new != text:
            print(f"{DOC}: the measured block is stale (run this script)", file=sys.stderr)
            return 1
        return 0
    DOC.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
