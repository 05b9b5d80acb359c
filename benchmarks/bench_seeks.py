"""Wall time of one drive's 1000-seek ``adaptive_lpf_reset`` run: fast vs reference RLS.

Run on demand (not a test)::

    python benchmarks/bench_seeks.py [--seeks 1000] [--repeat 5]

Prints the best-of-``repeat`` wall time of the per-seek square-root
least-squares form and of the per-sample eq. (14)-(16) reference, their
ratio, the throughput in seeks/s, and ends with the line
``seconds_per_1000_seeks FAST REFERENCE``.  Real time of 1000 seeks of 50
samples at the paper's sample time is 3.4 s.

It also prints the physical floor of one adaptive seek: the floating-point operations of its
arithmetic in the fast form (:func:`seek_flops`: the plant's seek map, the prefilters, the
square-root RLS update, the zeros of the estimate, the inverse's response over its carried
tail), and the time they take at the rate this machine reaches in one large matrix product
(measured in the same run): what no implementation of the same arithmetic can beat.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from record import record

from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks


def best_time(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def seek_flops(plant: Plant, settings: SeekSettings, prefilter_order: int = 2) -> dict:
    """Floating-point operations (multiplies and adds) of one adaptive seek, per step.

    Parameters
    ----------
    plant : Plant
        The drive (its loop's state dimension).
    settings : SeekSettings
        Seek length, RLS orders, inverse and the carried tail.
    prefilter_order : int
        The Butterworth prefilters' order (two states per second-order section).

    Returns
    -------
    dict
        ``step -> flops``.
    """
    nx = plant.seeking().loop_ss[0].shape[0]
    N, n, m = settings.kf + 1, settings.n, settings.m
    q = n + m + 1
    M = nx + 2 * N  # the seek map's input [x0, r, v]
    nz = 2 * ((prefilter_order + 1) // 2)
    rows, cols = q + (N - n), q + 1  # the stacked least-squares problem
    L = n + settings.taylor_order  # the inverse's state dimension
    K = N * settings.tail_seeks
    return {
        "plant (seek map)": 2 * (N + nx) * M,
        "prefilters (y and r)": 2 * 2 * (nz + N) * (N + nz),
        "RLS (Householder QR, back substitution)": 2 * rows * cols**2 - 2 * cols**3 // 3 + q * q,
        "zeros of B (companion eigenvalues)": 10 * m**3,
        "inverse's response over the tail": 2 * K * L * L + 2 * K * L + 8 * K,
        "settling time": 2 * N,
    }


def gemm_rate(size: int = 1000, repeat: int = 3) -> float:
    """Floating-point operations per second of one ``size`` x ``size`` matrix product (the
    best of ``repeat``): the rate this machine's BLAS reaches on large operands."""
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((size, size)), rng.standard_normal((size, size))
    return 2.0 * size**3 / best_time(lambda: a @ b, repeat)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--variant", default="adaptive_lpf_reset")
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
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
    flops = seek_flops(plant, settings, variant.prefilter_order)
    total = sum(flops.values())
    rate = gemm_rate()
    for step, count in flops.items():
        print(f"  {step:42s} {count:8d} flop")
    floor = total / rate
    print(
        f"one seek's arithmetic {total / 1e3:.1f} kflop: {floor * 1e6:.1f} us at the "
        f"{rate / 1e9:.1f} Gflop/s of a large matrix product here; the fast form takes "
        f"{fast / args.seeks * 1e6:.0f} us per seek, {fast / args.seeks / floor:.0f}x the floor"
    )
    record(
        args.record,
        "bench_seeks",
        {
            "fast_s_per_1000": round(fast * scale, 4),
            "reference_s_per_1000": round(ref * scale, 4),
            "ratio": round(ref / fast, 2),
            "seek_kflop": round(total / 1e3, 1),
            "gemm_gflops": round(rate / 1e9, 1),
            "floor_us": round(floor * 1e6, 1),
            "fast_us_per_seek": round(fast / args.seeks * 1e6, 1),
        },
        argv,
    )
    print(f"seconds_per_1000_seeks {fast * scale:.4f} {ref * scale:.4f}")


if __name__ == "__main__":
    main()
