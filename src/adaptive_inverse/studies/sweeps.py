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

__all__ = [
    "COMMON_SECTIONS",
    "MAX_LABEL",
    "NAME",
    "SWEEPABLE_SECTIONS",
    "SWEEPABLE_SEEKS_KEYS",
    "key_problems",
    "override",
    "point_rows",
    "read_point",
    "sweep_summary",
    "sweep_comparison",
    "swept_variants",
    "value_label",
]

#: Sections every variant's runs read; a key there concerns every variant.
COMMON_SECTIONS = ("trajectory", "inverse", "settling")
#: Sections a sweep may change (the seeks' own; not the plant, identification or fit).
SWEEPABLE_SECTIONS = (*COMMON_SECTIONS, "seeks", "rls", "prefilter", "covariance_reset")
#: The one key of ``seeks`` a sweep may change: the seek's length (the run's length, seeds
#: and variants set the study itself).
SWEEPABLE_SEEKS_KEYS = ("kf",)


def value_label(value) -> str:
    """A swept value as it appears in paths and tables (``25``, ``0.995``).

    Parameters
    ----------
    value : bool, int, float or str
        One value of the sweep (config ``sweeps.studies[].values``).

    Returns
    -------
    str
        ``true``/``false`` for a bool, an integral float below ``1e15`` without its
        ``.0`` (``25.0`` -> ``25``), anything else as ``str(value)``.
    """
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return str(value)


def override(config: dict, key: str, value) -> dict:
    """A copy of ``config`` with the dotted ``key`` (``section.name``) set to ``value``.

    Parameters
    ----------
    config : dict
        The run's config (sections of keys); not modified (deep-copied).
    key : str
        The swept key, ``section.name`` (split at its first dot).
    value : object
        The value it takes.

    Returns
    -------
    dict
        The copy, its ``section`` a new dict with ``name`` set to ``value``.
    """
    section, name = key.split(".", 1)
    out = copy.deepcopy(config)
    out[section] = {**out[section], name: value}
    return out


def swept_variants(key: str, variants) -> list[str]:
    """The variants whose runs read ``key`` (all of them for a common section).

    Parameters
    ----------
    key : str
        The swept key, ``section.name``.
    variants : iterable of str
        The candidate variants (config ``seeks.variants``), in their order.

    Returns
    -------
    list of str
        All of ``variants`` when the section is one of :data:`COMMON_SECTIONS` or ``seeks``,
        else those whose sections (:data:`adaptive_inverse.config.variants.VARIANT_SECTIONS`)
        include it, in the order of ``variants``.
    """
    section = key.split(".", 1)[0]
    if section in COMMON_SECTIONS or section == "seeks":
        return list(variants)
    return [v for v in variants if section in VARIANT_SECTIONS[v]]


def key_problems(config: dict, where: str, key) -> list[str]:
    """Why ``key`` cannot be swept (empty if it can).

    Parameters
    ----------
    config : dict
        The config (its ``seeks.variants`` decide whether any variant reads ``key``).
    where : str
        Where the key sits in the config, prefixed to every message
        (e.g. ``sweeps.studies[0] (name)``).
    key : object
        The study's ``key``: must be a str ``section.name`` with exactly one dot.

    Returns
    -------
    list of str
        At most one message: the key is not ``section.name``, its section is not one of
        :data:`SWEEPABLE_SECTIONS`, it is a ``seeks`` key other than
        :data:`SWEEPABLE_SEEKS_KEYS`, the schema has no such key, or no variant of
        ``seeks.variants`` reads it; empty if it can be swept.
    """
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
    """Per-seek rows of a sweep point's runs (``variant``, ``seed``, ``seek``, t_s, ...).

    Parameters
    ----------
    runs : iterable of SeekRun
        The point's runs (one per variant and seed), each with ``meta["seed"]``.

    Returns
    -------
    list of dict
        One row per run and seek: ``variant``, ``seed``, ``seek`` (1-based),
        ``settling_time`` (samples), ``censored``, ``nmp_zeros`` and ``structure_changed``.
    """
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
    it held the study.

    Parameters
    ----------
    path : str or path-like
        The point's CSV (``results/sweeps/{sweep}/{value}.csv``, :func:`point_rows`).
    variants : sequence of str
        The variants the point must hold.
    seeds : sequence of int
        The noise seeds each variant must have been run on.
    n_seeks : int
        The seeks per run: each (variant, seed) must hold ``n_seeks`` rows, seeks
        ``1..n_seeks``.

    Returns
    -------
    pandas.DataFrame
        The file as read.

    Raises
    ------
    CorruptFileError
        If the file cannot be read, lacks one of the columns ``variant``, ``seed``, ``seek``,
        ``settling_time``, ``censored``, or does not hold exactly
        ``len(variants) * len(seeds) * n_seeks`` rows of those variants and seeds.
    """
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
    held model's structure differs from the fitted model's
    (:mod:`~adaptive_inverse.method.structure`; mean over
    the seeds) and the seeds' count.

    Parameters
    ----------
    points : dict
        ``{value label: per-seek DataFrame}`` (:func:`value_label`, :func:`read_point`), in
        the sweep's order; the rows keep it.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up (config ``sweeps.startup_seeks``).
    order : sequence of str
        The order of the variants within a value (default: every variant's, those absent
        from a point skipped).

    Returns
    -------
    pandas.DataFrame
        Columns ``value``, ``variant``, ``startup_mean``, ``startup_spread``,
        ``steady_mean``, ``steady_spread``, ``mean``, ``spread`` (samples), ``worst``
        (samples), ``steady_structure_changed_percent`` (NaN without a
        ``structure_changed`` column) and ``n_seeds``.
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


def sweep_comparison(table_path, config: dict, name: str, value: str):
    """One sweep value against the study's own value, from the sweep's table, or None.

    The assumptions table (paper, Table A) asks how the steady state moves when one
    assumption is changed to ``value``.  A sweep that ``config`` does not run is not
    measured even if a table of that name exists: ``results/`` may hold one that an earlier
    build with another config left behind, and its values and variants answer another
    study's question.

    Parameters
    ----------
    table_path : path-like
        The sweep's table (``results/tables/sweeps/{name}.csv``, :func:`sweep_summary`).
    config : dict
        The build's whole config; its ``sweeps.studies`` says which sweeps it runs and the
        swept key's section gives the study's own value.
    name : str
        The sweep (``sweeps.studies[].name``).
    value : str
        The changed value as its label (:func:`value_label`).

    Returns
    -------
    tuple or None
        ``(label, nonadaptive, lpf_reset, changed)``: a label naming the key, the value and
        the sweep, then three ``(own, changed)`` pairs: the nonadaptive steady-state mean,
        the LPF + reset variant's steady-state mean (samples) and its percentage of
        steady-state seeks with a changed structure.  None where the config does not run
        the sweep, the table is missing, or it lacks the own or the changed value's
        nonadaptive row.
    """
    from pathlib import Path

    import pandas as pd

    keys = [st["key"] for st in config["sweeps"]["studies"] if st["name"] == name]
    if not keys or not Path(table_path).exists():
        return None
    key = keys[0]
    section, kname = key.split(".")
    own = value_label(config[section][kname])
    cell = pd.read_csv(table_path, dtype={"value": str}).set_index(["value", "variant"])
    if (own, "nonadaptive") not in cell.index or (value, "nonadaptive") not in cell.index:
        return None
    t, ch = cell["steady_mean"], cell["steady_structure_changed_percent"]
    lr = "adaptive_lpf_reset"
    return (
        f"{key} = {value} (sweep {name})",
        (t[(own, "nonadaptive")], t[(value, "nonadaptive")]),
        (t[(own, lr)], t[(value, lr)]),
        (ch[(own, lr)], ch[(value, lr)]),
    )
