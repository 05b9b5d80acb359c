"""Wall time of one drive's 1000-seek ``adaptive_lpf_reset`` run: fast vs reference RLS.

Run on demand (not a test)::

    python benchmarks/bench_seeks.py [--seeks 1000] [--repeat 5]

Prints the best-of-``repeat`` wall time of the per-seek square-root
least-squares form and of the per-sample eq. (14)-(16) reference, their
ratio, the throughput in seeks/s, and ends with the line
``seconds_per_1000_seeks FAST REFERENCE``.  Real time of 1000 seeks of 50
samples at the paper's sample time is 3.4 s.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks


def best_time(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--variant", default="adaptive_lpf_reset")
    args = ap.parse_args(argv)
    plant = Plant()
    variant = paper_variant(args.variant)
    settings = SeekSettings(n_seeks=args.seeks)
    run_seeks(plant, variant, settings, seed=0)  # warm-up (imports, caches)
    fast = best_time(lambda: run_seeks(plant, variant, settings, seed=0, rls="fast"), args.repeat)
    ref = best_time(
        lambda: run_seeks(plant, variant, settings, seed=0, rls="reference"),
        max(1, args.repeat // 2),
    )
    real = args.seeks * (settings.kf + 1) * plant.sample_time
    scale = 1000.0 / args.seeks
    print(
        f"variant {args.variant}, {args.seeks} seeks of {settings.kf + 1} samples "
        f"(real time {real:.2f} s)"
    )
    print(
        f"fast form      {fast:8.4f} s  {args.seeks / fast:10.0f} seeks/s  "
        f"{real / fast:7.1f}x real time"
    )
    print(
        f"reference form {ref:8.4f} s  {args.seeks / ref:10.0f} seeks/s  "
        f"{real / ref:7.1f}x real time"
    )
    print(f"ratio reference/fast {ref / fast:.2f}")
    print(f"seconds_per_1000_seeks {fast * scale:.4f} {ref * scale:.4f}")


if __name__ == "__main__":
    main()
