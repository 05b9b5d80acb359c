"""Parameter sweeps: one config key over a list of values, each with several noise seeds.

The paper shows one operating point.  A sweep (config ``sweeps.studies``)
reruns the seeks of every variant the key concerns at each value, on the
``sweeps.seeds``, and reports the start-up (seeks ``1..startup_seeks``) and
the steady state (the rest) separately.  Each value is one job of the
workflow (``results/sweeps/{sweep}/{value}.csv``), so a changed value reruns
only its own point and the sweep's summary.  The identification and the fit
are the main ones: a swept key may not change them (plant and identification
keys are the sensitivity study's business).  Kept free of heavy imports: the
workflow reads it while building the DAG.
"""

from __future__ import annotations

import copy
import re

from ..config.variants import VARIANT_SECTIONS, VARIANTS

#: Sections every variant's runs read; a key there concerns every variant.
COMMON_SECTIONS = ("trajectory", "inverse", "settling")
#: Sections a sweep may change (the seeks' own; not the plant, identification or fit).
SWEEPABLE_SECTIONS = (*COMMON_SECTIONS, "seeks", "rls", "prefilter", "covariance_reset")
#: The one key of ``seeks`` a sweep may change: the seek's length (the run's length, seeds
#: and variants set the study itself).
SWEEPABLE_SEEKS_KEYS = ("kf",)


def value_label(value) -> str:
    """A swept value as it appears in paths and tables (``25``, ``0.995``)."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return str(value)


def override(config: dict, key: str, value) -> dict:
    """A copy of ``config`` with the dotted ``key`` (``section.name``) set to ``value``."""
    section, name = key.split(".", 1)
    out = copy.deepcopy(config)
    out[section] = {**out[section], name: value}
    return out


def swept_variants(key: str, variants) -> list[str]:
    """The variants whose runs read ``key`` (all of them for a common section)."""
    section = key.split(".", 1)[0]
    if section in COMMON_SECTIONS or section == "seeks":
        return list(variants)
    return [v for v in variants if section in VARIANT_SECTIONS[v]]


def key_problems(config: dict, where: str, key) -> list[str]:
    """Why ``key`` cannot be swept (empty if it can)."""
    from ..config.defaults import schema

    if not isinstance(key, str) or key.count(".") != 1:
        return [f"{where}.key = {key!r}: give one key as section.name, e.g. prefilter.corner_hz"]
    section, name = key.split(".")
    if section not in SWEEPABLE_SECTIONS:
        return [
            f"{where}.key = {key}: the section {section} cannot be swept (allowed: "
            f"{', '.join(SWEEPABLE_SECTIONS)}; plant and identification changes belong in "
            "sensitivity.scenarios)"
        ]
    names = schema()["properties"][section]["properties"]
    if section == "seeks" and name in names and name not in SWEEPABLE_SEEKS_KEYS:
        return [
            f"{where}.key = {key}: of seeks only {', '.join(SWEEPABLE_SEEKS_KEYS)} can be swept "
            "(the run's length, seeds and variants set the study itself)"
        ]
    if name not in names:
        return [f"{where}.key = {key}: no such key (allowed in {section}: {', '.join(names)})"]
    if not swept_variants(key, config["seeks"]["variants"]):
        return [f"{where}.key = {key}: no variant in seeks.variants reads it"]
    return []


#: The longest value label of a sweep (it names a file).
MAX_LABEL = 64
#: A sweep's name, whole (the schema's ``^[a-z][a-z0-9_]*$`` also lets a final newline by).
NAME = re.compile(r"[a-z][a-z0-9_]*")


def point_rows(runs) -> list[dict]:
    """Per-seek rows of a sweep point's runs (``variant``, ``seed``, ``seek``, t_s, ...)."""
    rows = []
    for run in runs:
        seed = int(run.meta["seed"])
        for i, (ts, cens, nmp, changed) in enumerate(
            zip(run.settling, run.censored, run.n_nmp, run.structure_changed, strict=True),
            start=1,
        ):
            rows.append(
                {
                    "variant": run.variant,
                    "seed": seed,
                    "seek": i,
                    "settling_time": int(ts),
                    "censored": bool(cens),
                    "nmp_zeros": int(nmp),
                    "structure_changed": bool(changed),
                }
            )
    return rows


def read_point(path, variants, seeds, n_seeks: int):
    """One sweep point's per-seek CSV, checked whole: every variant on every seed, seeks
    ``1..n_seeks`` each.  A truncated file (its modification time restored, so Snakemake
    trusts it) is refused with its path and the remedy instead of being summarised as if
    it held the study."""
    from ..io import corrupt_file, read_csv_with

    frame = read_csv_with(path, {"variant", "seed", "seek", "settling_time", "censored"})
    expected = len(variants) * len(seeds) * n_seeks
    counts = frame.groupby(["variant", "seed"]).seek.agg(["count", "min", "max"])
    complete = (
        len(frame) == expected
        and set(counts.index) == {(v, int(s)) for v in variants for s in seeds}
        and (counts["count"] == n_seeks).all()
        and (counts["min"] == 1).all()
        and (counts["max"] == n_seeks).all()
    )
    if not complete:
        raise corrupt_file(
            path,
            f"holds {len(frame)} rows of {frame.variant.nunique()} variant(s) and "
            f"{frame.seed.nunique()} seed(s); a sweep point has {len(variants)} variant(s) x "
            f"{len(seeds)} seed(s) x {n_seeks} seeks = {expected} rows",
        )
    return frame


def sweep_summary(points: dict, startup_seeks: int, order=VARIANTS):
    """The sweep's table from its points (``{value label: per-seek DataFrame}``, in order).

    One row per value and variant: the mean t_s over the start-up seeks
    (``1..startup_seeks``), over the steady state (the rest) and over all
    seeks, each the mean over the seeds with its spread (sample std over the
    seeds, 0 for one seed), the worst seek, the percentage of steady-state seeks whose
    held model's structure differs from the fitted model's (:mod:`.structure`; mean over
    the seeds) and the seeds' count.
    """
    import pandas as pd

    rows = []
    for label, frame in points.items():
        for variant in [v for v in order if v in set(frame.variant)]:
            runs = frame[frame.variant == variant]
            per_seed = []
            for _, run in runs.groupby("seed", sort=True):
                start = run.seek <= startup_seeks
                per_seed.append(
                    {
                        "startup": run.settling_time[start].mean(),
                        "steady": run.settling_time[~start].mean(),
                        "all": run.settling_time.mean(),
                        "max": run.settling_time.max(),
                        "changed": 100.0 * run.structure_changed[~start].mean()
                        if "structure_changed" in run
                        else float("nan"),
                    }
                )
            seeds = pd.DataFrame(per_seed)
            spread = seeds.std(ddof=1) if len(seeds) > 1 else seeds.iloc[0] * 0.0
            rows.append(
                {
                    "value": label,
                    "variant": variant,
                    "startup_mean": seeds["startup"].mean(),
                    "startup_spread": spread["startup"],
                    "steady_mean": seeds["steady"].mean(),
                    "steady_spread": spread["steady"],
                    "mean": seeds["all"].mean(),
                    "spread": spread["all"],
                    "worst": int(seeds["max"].max()),
                    "steady_structure_changed_percent": seeds["changed"].mean(),
                    "n_seeds": len(seeds),
                }
            )
    return pd.DataFrame(rows)
