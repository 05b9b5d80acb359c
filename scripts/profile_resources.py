"""Per-rule cluster resources from the rules' ``benchmark:`` files.

    .venv/bin/python scripts/profile_resources.py [results/benchmarks]

Reads every rule's ``benchmark:`` pattern from ``workflow/rules/*.smk``, matches the
files under ``results/benchmarks`` to their rule, and prints, per rule, the worst wall
time and peak memory measured and the ``set-resources`` the SLURM profile
(``workflow/profiles/slurm/config.yaml``) gives it: ``runtime`` (minutes) three times
the worst wall time, at least 5; ``mem_mb`` twice the worst peak, at least 1000, rounded
up to 500 MB.  Rules whose worst wall time is under ``--small`` seconds (default 5) are
listed as the ones to group (the profile's ``groups:``): on a cluster their scheduling
would cost more than their work.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def benchmark_patterns(rules_dir: Path) -> dict[str, re.Pattern]:
    """rule name -> (regex of its benchmark path, number of wildcards in it)."""
    out = {}
    for smk in sorted(rules_dir.glob("*.smk")):
        text = smk.read_text()
        for m in re.finditer(r"^ *rule (\w+):\n(.*?)(?=^ *rule |\Z)", text, re.M | re.S):
            b = re.search(r"^\s+benchmark:\n\s+\"([^\"]+)\"", m.group(2), re.M)
            if b:
                parts = re.split(r"(\{[^}]+\})", b.group(1))
                rx = "".join("[^/]+" if p.startswith("{") else re.escape(p) for p in parts)
                out[m.group(1)] = (re.compile(rx + "$"), len(parts) // 2)
    return out


def measured(bench_dir: Path, patterns: dict) -> dict[str, tuple[float, float, int]]:
    """rule -> (worst seconds, worst max_rss MB, files)."""
    out = {}
    for tsv in sorted(bench_dir.rglob("*.tsv")):
        rel = str(Path("results/benchmarks") / tsv.relative_to(bench_dir))
        hits = [(n, r) for r, (rx, n) in patterns.items() if rx.match(rel)]
        if not hits:
            continue
        fewest = min(n for n, _ in hits)  # the most specific pattern(s); a tie counts for all
        with open(tsv, newline="") as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        s = max(float(r["s"]) for r in rows)
        rss = max(float(r["max_rss"]) if r["max_rss"] not in ("", "NA", "-") else 0 for r in rows)
        for n, rule in hits:
            if n == fewest:
                old = out.get(rule, (0.0, 0.0, 0))
                out[rule] = (max(old[0], s), max(old[1], rss), old[2] + 1)
    return out


def resources(seconds: float, rss_mb: float) -> dict:
    return {
        "runtime": max(5, math.ceil(3 * seconds / 60)),
        "mem_mb": max(1000, int(math.ceil(2 * rss_mb / 500) * 500)),
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bench_dir", nargs="?", default="results/benchmarks")
    ap.add_argument("--small", type=float, default=5.0)
    args = ap.parse_args(argv)
    got = measured(Path(args.bench_dir), benchmark_patterns(ROOT / "workflow" / "rules"))
    print(f"# from {args.bench_dir}: rule, worst s, worst max_rss MB, files")
    for rule, (s, rss, n) in sorted(got.items()):
        print(f"#   {rule:28s} {s:8.2f} s {rss:8.0f} MB  ({n} files)")
    print("set-resources:")
    for rule, (s, rss, _) in sorted(got.items()):
        r = resources(s, rss)
        print(f"  {rule}:\n    runtime: {r['runtime']}\n    mem_mb: {r['mem_mb']}")
    small = sorted(rule for rule, (s, _, _) in got.items() if s < args.small)
    print(f"# under {args.small:g} s (group them): {', '.join(small)}")


if __name__ == "__main__":
    main()
