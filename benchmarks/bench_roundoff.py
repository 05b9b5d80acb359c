"""How far a round-off-level change of the seek arithmetic moves the study's numbers.

Run on demand (not a test)::

    python benchmarks/bench_roundoff.py [--seeks 1000] [--seeds 2 101]

The study's per-seek CSVs are byte-identical from run to run because every sum is done in the
same order (numpy's, and BLAS's on this machine).  A faster engine that sums in another order
(a compiled loop instead of BLAS) would give other bits; this measures what that would cost.
It reruns each paper variant on the main model with one piece of the seek done in another, as
exact, order -- the held inverse's impulse response over its carried tail
(:func:`adaptive_inverse.method.filtering.impulse_responses`) by one power of the companion
matrix at a time instead of repeated doubling, and its sum over the state by ``einsum``
instead of a BLAS product (about 1e-14 relative difference) -- and compares the run with the
study's own: the seek from which the measured positions differ, the seeks whose settling time
differs, the mean settling time, and the largest change of the estimate.  Ends with the line
``roundoff RUNS_CHANGED SEEKS_CHANGED MAX_MEAN_CHANGE``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from record import record

import adaptive_inverse.method.filtering as filtering
from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.io import load_model
from adaptive_inverse.stw.plant import Plant
from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

VARIANTS = tuple(DEFAULTS["seeks"]["variants"])  # the default study's seek runs
MODEL = Path("results/model/seed1/fitted_model.json")


def impulse_responses_one_power_at_a_time(num, den, K: int) -> np.ndarray:
    """:func:`~adaptive_inverse.method.filtering.impulse_responses` in another exact order:
    ``W[j] = W[j-1] Ac^T`` one power at a time (instead of repeated doubling) and the sum over
    the state by ``einsum`` (instead of a BLAS product).

    Parameters
    ----------
    num, den : ndarray, shape (D, L)
        The filters (``den[:, 0] = 1``).
    K : int
        Samples of each impulse response.

    Returns
    -------
    ndarray, shape (D, K)
    """
    h, start = filtering._companion_start(num, den, K)
    if start is None:
        return h
    c, AcT, W = start
    for j in range(1, K - 1):
        W[:, j] = np.matmul(W[:, j - 1 : j], AcT)[:, 0]
    h[:, 1:] = np.einsum("dkq,dq->dk", W, c)
    return h


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=1000)
    ap.add_argument("--seeds", type=int, nargs="+", default=[2, 101])
    ap.add_argument(
        "--model", type=Path, default=MODEL, help="the fitted model (run the study first)"
    )
    ap.add_argument("--record", help="write the figures to this JSON file (benchmarks/record.py)")
    args = ap.parse_args(argv)
    if not args.model.is_file():
        raise SystemExit(f"{args.model}: no fitted model; run the study (snakemake) first")
    model = load_model(args.model)
    plant, settings = Plant(), SeekSettings(n_seeks=args.seeks)
    study = filtering.impulse_responses
    changed_runs = changed_seeks = 0
    worst_mean = worst_theta = 0.0
    try:
        for seed in args.seeds:
            for name in VARIANTS:
                variant = paper_variant(name)
                filtering.impulse_responses = study
                a = run_seeks(plant, variant, settings, seed=seed, model=model)
                filtering.impulse_responses = impulse_responses_one_power_at_a_time
                b = run_seeks(plant, variant, settings, seed=seed, model=model)
                dy = np.abs(a.y - b.y).max(axis=1) > 0
                first = int(np.argmax(dy)) + 1 if dy.any() else None
                seeks = int((a.settling != b.settling).sum())
                mean = abs(float(b.settling.mean() - a.settling.mean()))
                dtheta = float(np.nanmax(np.abs(a.theta - b.theta))) if variant.adaptive else 0.0
                changed_runs += bool(dy.any())
                changed_seeks += seeks
                worst_mean, worst_theta = max(worst_mean, mean), max(worst_theta, dtheta)
                print(
                    f"seed {seed:4d} {name:20s} positions differ from seek "
                    f"{'-' if first is None else first:>4}, {seeks:3d} of {args.seeks} settling "
                    f"times differ, mean {a.settling.mean():.3f} -> {b.settling.mean():.3f}, "
                    f"largest estimate change {dtheta:.1e}"
                )
    finally:
        filtering.impulse_responses = study
    runs = len(args.seeds) * len(VARIANTS)
    print(
        f"{changed_runs} of {runs} runs changed their measured positions; {changed_seeks} "
        f"settling times changed; mean t_s moved by at most {worst_mean:.4f} samples"
    )
    record(
        args.record,
        "bench_roundoff",
        {
            "runs": runs,
            "runs_changed": changed_runs,
            "seeks_changed": changed_seeks,
            "max_mean_change": round(worst_mean, 4),
            "max_theta_change": float(f"{worst_theta:.2e}"),
        },
        argv,
    )
    print(f"roundoff {changed_runs} {changed_seeks} {worst_mean:.4f}")


if __name__ == "__main__":
    main()
