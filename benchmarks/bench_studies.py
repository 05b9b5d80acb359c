"""A study's runs batched (``run_many``) against the same runs one at a time (``run_seeks``).

Run on demand (not a test)::

    python benchmarks/bench_studies.py [--seeks 1000]

On the default config, times in one run on this machine (best of two each):

* POINT: one sweep point as the workflow runs it, ``trajectory.d = 3`` (every variant the key
  concerns, on the three sweep seeds: 15 runs, three of them ``adaptive_safe``, which runs
  alone);
* BATCH9: the point's nine runs the batched loop takes (``adaptive_baseline``,
  ``adaptive_lpf``, ``adaptive_lpf_reset`` on three seeds);
* BATCH45: the same variants over the sweep's five values of ``d`` (45 drives in one batch,
  what a whole sweep would give one job).

For each: the runs one by one with :func:`adaptive_inverse.stw.seeks.run_seeks`, then as
:func:`adaptive_inverse.stw.many.run_many`, and their ratio; the runs are checked equal.
Ends with the line ``study_seconds POINT_SINGLE POINT_MANY BATCH45_SINGLE BATCH45_MANY``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from record import record

from adaptive_inverse.config.defaults import with_defaults
from adaptive_inverse.config.params import seek_params
from adaptive_inverse.studies.sweeps import override, swept_variants
from adaptive_inverse.stw.loop import PACKAGE_DATA, find_loop_file
from adaptive_inverse.stw.many import RunSpec, run_many
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.seeks import run_seeks

KEY = "trajectory.d"
SEEDS = (101, 102, 103)


def specs_for(config: dict, values, variants, seeks: int) -> list[RunSpec]:
    loop = find_loop_file(config["plant"]["model_file"], PACKAGE_DATA.parent)
    out = []
    for value in values:
        merged = override(config, KEY, value)
        merged["seeks"] = {**merged["seeks"], "n_seeks": seeks}
        for name in variants:
            plant, settings, variant = run_setup_from_config(seek_params(merged, name), loop)
            model = plant.nominal_polys
            out += [RunSpec(plant, variant, settings, seed, model) for seed in SEEDS]
    return out


def best(fn, repeat: int = 2):
    t, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        t = min(t, time.perf_counter() - t0)
    return t, out


def compare(label: str, specs) -> tuple[float, float]:
    def one_by_one():
        return [
            run_seeks(x.plant, x.variant, x.settings, seed=x.seed, model=x.model) for x in specs
        ]

    single, alone = best(one_by_one)
    many, batched = best(lambda: run_many(specs))
    for a, b in zip(alone, batched, strict=True):
        if not (np.array_equal(a.settling, b.settling) and np.array_equal(a.r, b.r)):
            raise SystemExit(f"{label}: run_many differs from run_seeks ({a.variant})")
    print(
        f"{label:8s} {len(specs):3d} runs: one by one {single:7.3f} s, batched {many:7.3f} s, "
        f"{single / many:5.2f}x"
    )
    return single, many


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=1000)
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
    args = ap.parse_args(argv)
    config = with_defaults({})
    study = next(s for s in config["sweeps"]["studies"] if s["key"] == KEY)
    variants = list(config["seeks"]["variants"])  # the study's, as the workflow's point runs
    point = specs_for(config, [3], swept_variants(KEY, variants), args.seeks)
    plain = ["adaptive_baseline", "adaptive_lpf", "adaptive_lpf_reset"]
    run_many(specs_for(config, [3], plain, 20))  # warm-up (imports, caches)
    p1, pm = compare("POINT", point)
    n1, nm = compare("BATCH9", specs_for(config, [3], plain, args.seeks))
    b1, bm = compare("BATCH45", specs_for(config, study["values"], plain, args.seeks))
    print(f"study_seconds {p1:.3f} {pm:.3f} {b1:.3f} {bm:.3f}")
    record(
        args.record,
        "bench_studies",
        {
            "point_single_s": round(p1, 3),
            "point_many_s": round(pm, 3),
            "batch9_single_s": round(n1, 3),
            "batch9_many_s": round(nm, 3),
            "batch45_single_s": round(b1, 3),
            "batch45_many_s": round(bm, 3),
        },
        argv,
    )


if __name__ == "__main__":
    main()
