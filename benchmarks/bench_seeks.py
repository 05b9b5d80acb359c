"""Wall time of one drive's 1000-seek ``adaptive_lpf_reset`` run: fast vs reference RLS.

Run on demand (not a test)::

    python benchmarks/bench_seeks.py [--seeks 1000] [--repeat 5]

Prints the best-of-``repeat`` wall time of the per-seek square-root
least-squares form and of the per-sample eq. (14)-(16) reference, their
ratio, the throughput in seeks/s, for both engines in one run: numpy
(``ADAPTIVE_INVERSE_COMPILED=never``) and the compiled kernels of
:mod:`adaptive_inverse.method.blas_kernels` (``always``: the held inverse and the Taylor
inverse at numpy's bits), each run checked equal to the numpy one.  Then what one 1000-seek
run costs as a job of its own: a fresh process that imports the package and runs it, once
with each engine (the compiled one pays numba's import and cache load there), the best of
``repeat``.  Ends with the line ``seconds_per_1000_seeks FAST REFERENCE`` (the compiled
engine's).  Real time of 1000 seeks of 50 samples at the paper's sample time is 3.4 s.

It also prints the physical floor of one adaptive seek: the floating-point operations of its
arithmetic in the fast form (:func:`seek_flops`: the plant's seek map, the prefilters, the
square-root RLS update, the zeros of the estimate, the inverse's response over its carried
tail), and the time they take at the rate this machine reaches in one large matrix product
(measured in the same run): what no implementation of the same arithmetic can beat.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np
from record import record

from adaptive_inverse.method.compiled import ENV
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

#: One 1000-seek run as a job of its own runs it (a fresh process: imports included).
JOB = (
    "from adaptive_inverse.stw.plant import Plant\n"
    "from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks\n"
    "run_seeks(Plant(), paper_variant({variant!r}), SeekSettings(n_seeks={seeks}), seed=0)\n"
)


def best_time(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def engine(choice: str):
    """``ADAPTIVE_INVERSE_COMPILED`` set to ``choice`` (``never``: numpy, ``always``: the
    compiled kernels) for this process."""
    os.environ[ENV] = choice


def job_seconds(variant: str, seeks: int, choice: str) -> float:
    """Wall time of a fresh process that runs one ``seeks``-seek run with engine ``choice``."""
    env = {**os.environ, ENV: choice}
    code = JOB.format(variant=variant, seeks=seeks)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=env, check=True)
    return time.perf_counter() - t0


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
    times, runs = {}, {}
    for choice in ("never", "always"):  # warm-up (imports, caches, numba's start)
        engine(choice)
        runs[choice] = run_seeks(plant, variant, settings, seed=0)
    a, b = runs["never"], runs["always"]
    if not (np.array_equal(a.y, b.y) and np.array_equal(a.r, b.r)):
        raise SystemExit("the compiled engine's run differs from numpy's")
    repeats = {"fast": args.repeat, "reference": max(1, args.repeat // 2)}
    for i in range(args.repeat):  # interleaved: the machine's speed drifts
        for choice in ("never", "always"):
            engine(choice)
            for form in ("fast", "reference"):
                if i >= repeats[form]:
                    continue
                t0 = time.perf_counter()
                run_seeks(plant, variant, settings, seed=0, rls=form)
                times.setdefault((choice, form), []).append(time.perf_counter() - t0)
    best = {key: min(v) for key, v in times.items()}
    fast, ref = best["always", "fast"], best["always", "reference"]
    np_fast, np_ref = best["never", "fast"], best["never", "reference"]
    jobs = {"never": [], "always": []}
    for _ in range(max(1, args.repeat // 2)):
        for choice in jobs:
            jobs[choice].append(job_seconds(args.variant, args.seeks, choice))
    job_np, job_c = min(jobs["never"]), min(jobs["always"])
    real = args.seeks * (settings.kf + 1) * plant.sample_time
    scale = 1000.0 / args.seeks
    print(
        f"variant {args.variant}, {args.seeks} seeks of {settings.kf + 1} samples "
        f"(real time {real:.2f} s)"
    )
    for label, f, r in (("numpy", np_fast, np_ref), ("compiled", fast, ref)):
        print(
            f"{label:8s} fast form {f:8.4f} s  {args.seeks / f:8.0f} seeks/s  "
            f"{real / f:6.1f}x real time; reference form {r:8.4f} s; ratio {r / f:.2f}"
        )
    print(
        f"one run as a job (fresh process, imports included): numpy {job_np:.3f} s, "
        f"compiled {job_c:.3f} s"
    )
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
            "numpy_fast_s_per_1000": round(np_fast * scale, 4),
            "numpy_reference_s_per_1000": round(np_ref * scale, 4),
            "numpy_ratio": round(np_ref / np_fast, 2),
            "job_numpy_s": round(job_np, 3),
            "job_compiled_s": round(job_c, 3),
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
