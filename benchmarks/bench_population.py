"""Adaptive drive-seeks per second: the batched population simulator against one drive alone.

Run on demand (not a test)::

    python benchmarks/bench_population.py [--drives 300] [--seeks 1000] [--workers 2]

Draws the default population (``population.spread`` of the schema), then times, in one
run on this machine:

* SINGLE: :func:`adaptive_inverse.stw.seeks.run_seeks` on one drive (``adaptive_lpf_reset``,
  best of 3), in seeks per second;
* BATCHED, one process: :func:`adaptive_inverse.stw.batched.run_batched` on all drives at once;
* BATCHED, ``--workers`` processes: the drives split into that many chunks run side by
  side, as the workflow's ``population_chunk`` jobs run them (the machine's cores).

Every figure counts simulated seeks over wall time of the simulation (drive set-up and
noise generation excluded, as for the single drive).  Ends with the line
``drive_seeks_per_second BATCHED SINGLE`` (BATCHED: the ``--workers`` processes).
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from record import record

from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.studies.population import PopulationSpread, draw_drives, drive_plants
from adaptive_inverse.stw.batched import DriveBatch, run_batched
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

VARIANT = "adaptive_lpf_reset"


def _plants(n_drives: int):
    base = Plant()
    spread = PopulationSpread.from_config({**DEFAULTS["population"], "n_drives": n_drives})
    return drive_plants(base, draw_drives(base, spread))


def _chunk(args) -> tuple[float, int]:
    """Simulate drives ``first..stop-1``: (seconds, drive-seeks)."""
    first, stop, n_drives, seeks = args
    settings = SeekSettings(n_seeks=seeks)
    plants = _plants(n_drives)[first:stop]
    batch = DriveBatch.from_plants(plants, settings, 1000 + np.arange(first, stop))
    t0 = time.perf_counter()
    run = run_batched(batch, paper_variant(VARIANT), settings)
    return time.perf_counter() - t0, run.settling.size


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drives", type=int, default=300)
    ap.add_argument("--seeks", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
    args = ap.parse_args(argv)
    settings = SeekSettings(n_seeks=args.seeks)
    plants = _plants(args.drives)
    variant = paper_variant(VARIANT)

    run_seeks(plants[1], variant, SeekSettings(n_seeks=20), seed=0)  # warm-up
    single = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        run_seeks(plants[1], variant, settings, seed=1001)
        single = min(single, time.perf_counter() - t0)
    single_rate = args.seeks / single

    seconds, count = _chunk((0, args.drives, args.drives, args.seeks))
    one_process = count / seconds

    bounds = np.linspace(0, args.drives, args.workers + 1).astype(int)
    jobs = [
        (int(a), int(b), args.drives, args.seeks)
        for a, b in zip(bounds[:-1], bounds[1:], strict=True)
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(_chunk, jobs))
    wall = time.perf_counter() - t0
    # the workers' own simulation time: the slowest one sets the wall time of the batch
    sim_wall = max(s for s, _ in results)
    workers_rate = sum(n for _, n in results) / sim_wall

    print(f"{VARIANT}, {args.drives} drives x {args.seeks} seeks of {settings.kf + 1} samples")
    print(f"single drive (run_seeks)      {single:8.3f} s  {single_rate:10.0f} seeks/s")
    print(
        f"batched, one process          {seconds:8.3f} s  {one_process:10.0f} drive-seeks/s  "
        f"{one_process / single_rate:6.1f}x single"
    )
    print(
        f"batched, {args.workers} processes           {sim_wall:8.3f} s  {workers_rate:10.0f} "
        f"drive-seeks/s  {workers_rate / single_rate:6.1f}x single  (pool wall {wall:.2f} s "
        "with set-up)"
    )
    print(f"drive_seeks_per_second {workers_rate:.0f} {single_rate:.0f}")
    record(
        args.record,
        "bench_population",
        {
            "batched_per_s": round(workers_rate),
            "one_process_per_s": round(one_process),
            "single_per_s": round(single_rate),
            "batched_vs_single": round(workers_rate / single_rate, 1),
            "workers": args.workers,
            "drives": args.drives,
        },
        argv,
    )


if __name__ == "__main__":
    main()
