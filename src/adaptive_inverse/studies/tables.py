"""The study's summary tables, from the runs: one definition for the workflow and the API."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..method.settling import summarise
from ..method.structure import changed_percent
from ..stw.seeks import SeekRun, SeekSettings, ideal_settling_time

__all__ = ["reported_value", "settling_summary"]


def reported_value(paper: pd.DataFrame | None, quantity: str, variant: str) -> float:
    """A number the paper reports (``data/paper_reported.csv``), NaN if it reports none
    (or ``paper`` is None: the study's loop is not the paper's).

    Parameters
    ----------
    paper : pandas.DataFrame or None
        The paper's reported numbers, with columns ``quantity``, ``variant`` and ``value``;
        None when the study's loop is not the paper's.
    quantity : str
        The reported quantity, e.g. ``settling_mean``, ``settling_std``, ``settling_max``.
    variant : str
        The variant it is reported for, e.g. ``nonadaptive``, ``adaptive_lpf_reset``.

    Returns
    -------
    float
        The first matching row's ``value`` (samples for the settling times), NaN if no row
        matches or ``paper`` is None.
    """
    if paper is None:
        return np.nan
    hit = paper[(paper.quantity == quantity) & (paper.variant == variant)]
    return float(hit.value.iloc[0]) if len(hit) else np.nan


def settling_summary(
    runs: list[SeekRun], B, A, settings: SeekSettings, paper: pd.DataFrame | None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``(summary, nmp_zeros)``: ``results/tables/settling_summary.csv`` and ``nmp_zeros.csv``.

    One summary row per run (t_s mean, sample std, median, max, censored; the percentage
    of seeks whose held model's structure differs from the fitted model's,
    :mod:`~adaptive_inverse.method.structure`;
    the ideal simulated t_s of the fitted model ``B/A``; the paper's numbers, empty
    when ``paper`` is None)
    and, with a nonadaptive run, each variant's reductions of the mean and
    std against it (the paper's Section V-C percentages).

    Parameters
    ----------
    runs : list of SeekRun
        The seek runs, one per variant (:class:`adaptive_inverse.stw.seeks.SeekRun`).
    B, A : array_like
        Numerator and denominator of the fitted closed-loop model (descending powers of
        ``z``): its ideal settling time is the ``ideal_simulated`` column.
    settings : SeekSettings
        The runs' seek settings (:func:`adaptive_inverse.stw.run_config.settings_from_params`).
    paper : pandas.DataFrame or None
        The paper's reported numbers (``data/paper_reported.csv``, see
        :func:`reported_value`); None when the study's loop is not the paper's, which
        leaves the ``paper_*`` columns NaN.

    Returns
    -------
    summary : pandas.DataFrame
        One row per run: ``variant``, the :func:`adaptive_inverse.method.settling.summarise`
        statistics of its settling times (samples), ``structure_changed_percent``,
        ``ideal_simulated`` (samples), ``paper_mean``, ``paper_std``, ``paper_max`` and, if a
        run is ``nonadaptive``, ``mean_reduction_percent`` and ``std_reduction_percent``
        (``100 (1 - x / x_nonadaptive)``).
    nmp_zeros : pandas.DataFrame
        Per run and NMP-zero count of its held inverses: ``variant``, ``nmp_zeros`` and the
        number of ``seeks`` with that count.
    """
    ideal_ts = ideal_settling_time(B, A, settings)
    rows, nmp_rows = [], []
    for run in runs:
        rows.append(
            {
                "variant": run.variant,
                **summarise(run.settling, run.censored),
                "structure_changed_percent": changed_percent(
                    run.structure_changed, run.meta.get("structure_reference")
                ),
                "ideal_simulated": ideal_ts,
                "paper_mean": reported_value(paper, "settling_mean", run.variant),
                "paper_std": reported_value(paper, "settling_std", run.variant),
                "paper_max": reported_value(paper, "settling_max", run.variant),
            }
        )
        counts = pd.Series(run.n_nmp).value_counts().sort_index()
        nmp_rows += [
            {"variant": run.variant, "nmp_zeros": int(k), "seeks": int(v)}
            for k, v in counts.items()
        ]
    table = pd.DataFrame(rows)
    base = table.set_index("variant")
    if "nonadaptive" in base.index:
        table["mean_reduction_percent"] = 100 * (
            1 - table["mean"] / base.loc["nonadaptive", "mean"]
        )
        table["std_reduction_percent"] = 100 * (1 - table["std"] / base.loc["nonadaptive", "std"])
    return table, pd.DataFrame(nmp_rows)
