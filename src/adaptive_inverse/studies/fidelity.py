"""How closely the reproduction tells the paper's story: one metric per behaviour.

Each metric is computed per noise seed from the seek runs (and the fit of
that seed's identification); :func:`fidelity_table` averages them over the
seeds and checks each against its acceptance band (``data/fidelity_targets.csv``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..method.polynomials import is_nmp, nmp_zeros
from ..method.settling import periodicity_peak_ratio, settling_time
from ..method.structure import changed_percent, companion_roots
from ..stw.seeks import SeekRun

__all__ = [
    "METRIC_RUNS",
    "PAPER_EXAMPLE_SEEKS",
    "MetricContext",
    "block_summary",
    "context_metrics",
    "convergence_seek",
    "fidelity_table",
    "ideal_metrics",
    "metric_run",
    "nmp_tracking",
    "nmp_tracking_summary",
    "nmp_zero_distance",
    "run_metrics",
    "scenario_fit",
    "scenario_metrics",
    "structure_changed_percent",
    "theta_periodic_amplitude",
]

#: The seeks Fig. 5 shows (1-based; Section III-B: "Both individual seeks show overshoot
#: and undershoot that exceed the settling boundary").  A fact of the paper, not the
#: figure's choice: ``figures.example_seeks`` picks what Fig. 5 draws and never changes
#: the fidelity verdict.
PAPER_EXAMPLE_SEEKS = (552, 572)


@dataclass(frozen=True)
class MetricContext:
    """What the start-up, steady-state and shape metrics need beyond the runs.

    Attributes
    ----------
    ideal : numpy.ndarray, shape (N,)
        The ideal response of the fitted model (Fig. 5's simulation; tracks).
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up (config ``sweeps.startup_seeks``; no
        default here: the schema holds it).
    example_seeks : tuple of int
        The seeks of the example metric (1-based; the paper's,
        :data:`PAPER_EXAMPLE_SEEKS`; a test may pass others).
    B_true : numpy.ndarray or None
        Numerator of the true loop (its NMP zeros); None skips the NMP-tracking metrics.
    """

    ideal: np.ndarray
    startup_seeks: int  # the config's (no default here: the schema holds it)
    example_seeks: tuple[int, ...] = PAPER_EXAMPLE_SEEKS
    B_true: np.ndarray | None = None


def convergence_seek(ts, ideal: int, span: int = 10, slack: int = 1) -> float:
    """The first seek (1-based) from which the median t_s of ``span`` consecutive seeks
    is within ``slack`` samples of ``ideal`` (Fig. 11: "after only twenty seeks ...
    converged"); NaN if it never is.

    Parameters
    ----------
    ts : array_like
        The run's settling times, seek by seek (samples).
    ideal : int
        The ideal settling time (samples).
    span : int
        The number of consecutive seeks whose median is taken (NaN if the run is shorter).
    slack : int
        The median may exceed ``ideal`` by at most this many samples.

    Returns
    -------
    float
        The 1-based seek that starts the first window whose median is at most
        ``ideal + slack``, or NaN.
    """
    ts = np.asarray(ts, float)
    if ts.size < span:
        return float("nan")
    windows = np.lib.stride_tricks.sliding_window_view(ts, span)
    ok = np.flatnonzero(np.median(windows, axis=1) <= ideal + slack)
    return float(ok[0] + 1) if ok.size else float("nan")


def theta_periodic_amplitude(theta, period: float) -> float:
    """Mean over components of the amplitude of the ``period``-seek sinusoid in
    ``theta`` (S, q), after removing each component's mean and linear trend.

    Parameters
    ----------
    theta : array_like, shape (S, q)
        The estimates ``theta_hat`` seek by seek.
    period : float
        The sinusoid's period (seeks; the encoder period in tracks).

    Returns
    -------
    float
        The mean over the ``q`` components of ``hypot(a, b)`` of the least-squares fit
        ``c + t k/S + a cos(2 pi k/period) + b sin(2 pi k/period)``.
    """
    theta = np.asarray(theta, float)
    k = np.arange(theta.shape[0])
    w = 2 * np.pi * k / period
    X = np.column_stack([np.ones_like(w), k / max(k.size, 1), np.cos(w), np.sin(w)])
    coef, *_ = np.linalg.lstsq(X, theta, rcond=None)
    return float(np.mean(np.hypot(coef[2], coef[3])))


def _blocks(n: int):
    """First, second and last fifth of ``n`` seeks."""
    fifth = max(n // 5, 1)
    return slice(0, fifth), slice(fifth, 2 * fifth), slice(n - fifth, n)


def ideal_metrics(ideal_y, window: float) -> dict:
    """Settling of the ideal response and the last sample not exactly on target.

    Parameters
    ----------
    ideal_y : array_like
        The ideal response (tracks from the start track; target 1).
    window : float
        Half-width of the settling band (tracks).

    Returns
    -------
    dict
        ``ideal_settling``: its settling time (samples); ``ideal_exact_after``: the last
        sample where ``|y - 1| > 1e-9`` (-1 if none).
    """
    y = np.asarray(ideal_y, float)
    off = np.flatnonzero(np.abs(y - 1.0) > 1e-9)
    return {
        "ideal_settling": int(settling_time(y, 1.0, window).samples),
        "ideal_exact_after": int(off[-1]) if off.size else -1,
    }


def nmp_zero_distance(B_fit, B_true) -> float:
    """How far the fitted NMP zeros are from the true ones.

    The largest distance between paired zeros (optimal assignment); ``inf``
    when the fit has a different number of NMP zeros than the truth, 0 when
    neither has any.

    Parameters
    ----------
    B_fit : array_like
        Numerator of the fitted model (descending powers of ``z``).
    B_true : array_like
        Numerator of the true loop.

    Returns
    -------
    float
        The distance in the ``z`` plane.
    """
    from ..method.libraries import scipy_module

    linear_sum_assignment = scipy_module("optimize").linear_sum_assignment

    zf, zt = nmp_zeros(B_fit), nmp_zeros(B_true)
    if zf.size != zt.size:
        return float("inf")
    if zt.size == 0:
        return 0.0
    cost = np.abs(zf[:, None] - zt[None, :])
    i, j = linear_sum_assignment(cost)
    return float(cost[i, j].max())


def run_metrics(
    runs: dict[str, SeekRun], window: float, period: float, context: MetricContext | None = None
) -> dict:
    """The seek-run metrics of one noise seed (see ``data/fidelity_targets.csv``).

    With ``context``, also the start-up and steady-state metrics of each variant and the
    shape claims (:func:`context_metrics`).

    Parameters
    ----------
    runs : dict
        ``{variant: SeekRun}`` of the seed; the metrics of a variant that is absent are
        left out.
    window : float
        Half-width of the settling band (tracks); used by :func:`context_metrics` only.
    period : float
        The encoder period in tracks (seeks).
    context : MetricContext, optional
        What the context metrics need; None leaves them out.

    Returns
    -------
    dict
        ``{metric: value}``, the names of ``data/fidelity_targets.csv`` and
        ``{variant}_structure_changed_percent`` for every run.
    """
    m = {}
    for name, run in runs.items():
        m[f"{name}_structure_changed_percent"] = structure_changed_percent(run)
    na = runs.get("nonadaptive")
    if na is not None:
        ts = na.settling
        m["nonadaptive_mean"] = float(ts.mean())
        m["nonadaptive_std"] = float(ts.std(ddof=1))
        m["nonadaptive_periodicity"] = periodicity_peak_ratio(ts, period)
        m["nonadaptive_max"] = float(ts.max())
        m["nonadaptive_average_peak"] = float(na.y.mean(axis=0).max())
    bl = runs.get("adaptive_baseline")
    if bl is not None:
        ts = bl.settling
        m["baseline_median"] = float(np.median(ts))
        m["baseline_fraction_above_40"] = float(np.mean(ts > 40))
        m["baseline_average_late_level"] = float(bl.y.mean(axis=0)[20:].mean())
        early, _, late = _blocks(ts.size)
        m["baseline_theta_56_decay"] = theta_periodic_amplitude(
            bl.theta[late], period
        ) / theta_periodic_amplitude(bl.theta[early], period)
        motion = np.abs(np.diff(bl.theta, axis=0)).mean(axis=1)
        first_tenth = motion[: max(ts.size // 10, 1)]
        m["baseline_theta_late_motion"] = float(motion[ts.size // 2 :].mean() / first_tenth.mean())
        # Fig. 9's net drift: the second half's net motion over the first half's
        th = bl.theta
        half = th.shape[0] // 2
        m["baseline_theta_drift_after_half"] = float(
            np.linalg.norm(th[-1] - th[half]) / np.linalg.norm(th[half] - th[0])
        )
    lpf, rst = runs.get("adaptive_lpf"), runs.get("adaptive_lpf_reset")
    if lpf is not None:
        m["lpf_first5_median"] = float(np.median(lpf.settling[:5]))
        # seek 1: the unity-gain start inverts to r = y_d, so this is the truth's own
        # response to y_d at seek amplitude (eq. (10) alone: 26 samples; the paper's STW: 25)
        m["lpf_seek1"] = float(lpf.settling[0])
        m["lpf_late_median"] = float(np.median(lpf.settling[20:]))
    if rst is not None:
        ts = rst.settling
        m["reset_mean"] = float(ts.mean())
        m["reset_std"] = float(ts.std(ddof=1))
        # seek 1 is the truth's own response to y_d (the unity-gain start), not the method's
        m["reset_std_without_seek1"] = float(ts[1:].std(ddof=1)) if ts.size > 2 else np.nan
        _, second, late = _blocks(ts.size)
        # after the initial convergence (the first fifth holds it)
        m["reset_theta_56_persistence"] = theta_periodic_amplitude(
            rst.theta[late], period
        ) / theta_periodic_amplitude(rst.theta[second], period)
        if lpf is not None:
            # from seek 21 on: the initial convergence is not periodicity
            m["lpf_periodicity_over_reset"] = periodicity_peak_ratio(
                lpf.settling[20:], period
            ) / periodicity_peak_ratio(ts[20:], period)
        if na is not None:
            m["mean_reduction_percent"] = 100 * (1 - ts.mean() / na.settling.mean())
            m["std_reduction_percent"] = 100 * (1 - ts.std(ddof=1) / na.settling.std(ddof=1))
    if context is not None:
        m.update(context_metrics(runs, window, context))
    return m


def context_metrics(runs: dict[str, SeekRun], window: float, c: MetricContext) -> dict:
    """Start-up (seeks ``1..startup_seeks``) and steady state (the rest) of every variant,
    and the shape claims: Fig. 5's example seeks leave the band, Fig. 10's average within
    2 % of the ideal, the start-up's length (Fig. 11, 13), the NMP zeros of the estimates.

    Parameters
    ----------
    runs : dict
        ``{variant: SeekRun}`` of one noise seed.
    window : float
        Half-width of the settling band (tracks): the ideal response's settling time is
        measured with it.
    c : MetricContext
        The ideal response, the start-up's length, the example seeks and the true loop's
        numerator (the NMP metrics only when it is given).

    Returns
    -------
    dict
        ``{metric: value}``; ``nonadaptive_examples_leave_band`` is NaN when the run is too
        short to hold every example seek.
    """
    m = {}
    k = c.startup_seeks
    ideal = ideal_metrics(c.ideal, window)["ideal_settling"]  # 8 for eq. (10), d = 3
    na = runs.get("nonadaptive")
    if na is not None:
        ts = na.settling
        m["nonadaptive_startup_mean"] = float(ts[:k].mean())
        m["nonadaptive_steady_mean"] = float(ts[k:].mean())
        # an example seek leaves the band after the ideal t_s: it settles later than it;
        # not measured (NaN) on a run too short to hold every example seek
        examples = [i for i in c.example_seeks if 1 <= i <= ts.size]
        m["nonadaptive_examples_leave_band"] = (
            float(sum(ts[i - 1] > ideal for i in examples))
            if len(examples) == len(c.example_seeks)
            else float("nan")
        )
    bl = runs.get("adaptive_baseline")
    if bl is not None:
        m["baseline_startup_median"] = float(np.median(bl.settling[:k]))
        m["baseline_steady_median"] = float(np.median(bl.settling[k:]))
    for name, key in (("adaptive_lpf", "lpf"), ("adaptive_lpf_reset", "reset")):
        run = runs.get(name)
        if run is None:
            continue
        ts = run.settling
        m[f"{key}_startup_mean"] = float(ts[:k].mean())
        m[f"{key}_steady_median"] = float(np.median(ts[k:]))
        m[f"{key}_steady_mean"] = float(ts[k:].mean())
        m[f"{key}_steady_std"] = float(ts[k:].std(ddof=1))
        m[f"{key}_convergence_seek"] = convergence_seek(ts, ideal)
        if key == "lpf":
            n = min(run.y.shape[1], c.ideal.size)
            m["lpf_average_error"] = float(np.max(np.abs(run.y.mean(axis=0)[:n] - c.ideal[:n])))
        if c.B_true is not None:
            t = nmp_tracking(run, c.B_true)
            true_count = nmp_zeros(c.B_true).size
            m[f"{key}_steady_nmp_true_count"] = float(np.mean(t["n_nmp"][k:] == true_count))
            m[f"{key}_steady_nmp_distance"] = float(np.median(t["distance"][k:]))
    return m


def structure_changed_percent(run: SeekRun, seeks=slice(None)) -> float:
    """Percentage of a run's seeks (``seeks``) whose held model's structure differs from the
    identified model's (:mod:`~adaptive_inverse.method.structure`); NaN when the run had no
    reference.

    Parameters
    ----------
    run : SeekRun
        The run (its ``structure_changed`` and ``meta["structure_reference"]``).
    seeks : slice or array_like
        The seeks counted (an index of ``run.structure_changed``; default all).

    Returns
    -------
    float
        The percentage (0-100), NaN without a reference or without seeks.
    """
    return changed_percent(run.structure_changed[seeks], run.meta.get("structure_reference"))


#: The run a fidelity metric describes, by its name's prefix (for its structure column).
METRIC_RUNS = (
    ("nonadaptive_", "nonadaptive"),
    ("baseline_", "adaptive_baseline"),
    ("lpf_periodicity_over_reset", "adaptive_lpf"),
    ("lpf_", "adaptive_lpf"),
    ("reset_", "adaptive_lpf_reset"),
    ("mean_reduction_percent", "adaptive_lpf_reset"),
    ("std_reduction_percent", "adaptive_lpf_reset"),
)


def metric_run(metric: str) -> str | None:
    """The variant whose run a fidelity metric measures (None: the fit or the ideal).

    Parameters
    ----------
    metric : str
        The metric's name; the first prefix of :data:`METRIC_RUNS` it starts with decides.

    Returns
    -------
    str or None
        The variant, or None when no prefix matches.
    """
    return next((run for prefix, run in METRIC_RUNS if metric.startswith(prefix)), None)


def fidelity_table(per_seed, targets, not_applicable: str | None = None):
    """Average per-seed metrics and check them against their bands.

    With ``not_applicable`` (a reason: the study's loop is not the paper's) the metrics
    are still measured, but the paper's values, the bands and ``pass`` are left empty
    and ``source`` reads "not applicable: <reason>".

    Parameters
    ----------
    per_seed : pandas.DataFrame
        One row per seed, column ``seed`` plus one column per metric.
    targets : pandas.DataFrame
        ``data/fidelity_targets.csv``: metric, paper, band_low, band_high, ...
    not_applicable : str, optional
        Why the paper's values do not apply (the study's loop is not the paper's); None:
        they do.

    Returns
    -------
    pandas.DataFrame
        metric, paper, band_low, band_high, reproduced_mean, spread (std over
        seeds), n_seeds, pass, structure_changed_percent (of the run the metric
        measures: its seeks whose held model's structure differs from the identified
        model's, mean over the seeds; empty for the fit's and the ideal's metrics),
        unit, description, source (where the band comes from), evidence (``independent``,
        ``calibrated``: the plant was set against it, ``by_construction``: a choice of this
        study makes it hold) and evidence_why.  ``pass`` is False
        where the mean is outside the band or the metric could not be computed.
    """
    import pandas as pd

    rows = []
    for t in targets.itertuples(index=False):
        values = per_seed[t.metric].dropna() if t.metric in per_seed else pd.Series(dtype=float)
        mean = float(values.mean()) if len(values) else np.nan
        spread = float(values.std(ddof=1)) if len(values) > 1 else np.nan
        run = metric_run(t.metric)
        column = f"{run}_structure_changed_percent"
        changed = per_seed[column].mean() if run and column in per_seed else np.nan
        lo = -np.inf if pd.isna(t.band_low) else float(t.band_low)
        hi = np.inf if pd.isna(t.band_high) else float(t.band_high)
        rows.append(
            {
                "metric": t.metric,
                "paper": t.paper,
                "band_low": t.band_low,
                "band_high": t.band_high,
                "reproduced_mean": mean,
                "spread": spread,
                "n_seeds": int(len(values)),
                "pass": bool(np.isfinite(mean) and lo <= mean <= hi),
                "structure_changed_percent": float(changed),
                "unit": t.unit,
                "description": t.description,
                "source": getattr(t, "source", ""),
                "evidence": getattr(t, "evidence", ""),
                "evidence_why": getattr(t, "evidence_why", ""),
            }
        )
        if not_applicable is not None:
            rows[-1].update(
                {
                    "paper": np.nan,
                    "band_low": np.nan,
                    "band_high": np.nan,
                    "pass": pd.NA,
                    "source": f"not applicable: {not_applicable}",
                }
            )
    return pd.DataFrame(rows)


def scenario_fit(truth, identification: dict, fit: dict, id_seed: int, where: str = ""):
    """Identification and fit of one scenario's plant: ``(B, A, nmp_zero_distance)``;
    a failed fit names ``where`` (the scenario) and the keys to change.

    Parameters
    ----------
    truth : Plant
        The scenario's plant.
    identification : dict
        The config's ``identification`` section
        (:func:`adaptive_inverse.stw.identification.identify_from_config`).
    fit : dict
        The config's ``fit`` section (:func:`adaptive_inverse.stw.fitting.fit_from_config`).
    id_seed : int
        The identification's noise seed.
    where : str
        The scenario, named in the message of a failed fit.

    Returns
    -------
    B, A : numpy.ndarray
        The fitted model.
    nmp_zero_distance : float
        :func:`nmp_zero_distance` of the fit from the truth's nominal loop.

    Raises
    ------
    FitError
        If the fit fails (its message names ``where`` and the fit's keys).
    """
    from ..stw.fitting import fit_from_config
    from ..stw.identification import identify_from_config

    frf = identify_from_config(truth, identification, id_seed)
    model = fit_from_config(
        frf.freqs_hz, frf.H, frf.variance, fit, truth.sample_time, loop=truth.nominal, where=where
    )
    return model.B, model.A, nmp_zero_distance(model.B, truth.nominal_polys[0])


def scenario_metrics(
    runs: dict,
    seed: int,
    distance: float,
    window: float,
    period: float,
    context: MetricContext | None = None,
) -> dict:
    """One row of a scenario: the seed, the fit's NMP-zero distance and :func:`run_metrics`.

    Parameters
    ----------
    runs : dict
        ``{variant: SeekRun}`` of the seed.
    seed : int
        The noise seed (the row's ``seed``).
    distance : float
        The fit's NMP-zero distance (:func:`scenario_fit`).
    window : float
        Half-width of the settling band (tracks).
    period : float
        The encoder period in tracks (seeks).
    context : MetricContext, optional
        For the context metrics (:func:`context_metrics`).

    Returns
    -------
    dict
        ``seed``, ``nmp_zero_distance`` and the metrics of :func:`run_metrics`.
    """
    return {
        "seed": int(seed),
        "nmp_zero_distance": distance,
        **run_metrics(runs, window, period, context),
    }


def block_summary(run: SeekRun, block: int, ideal: int, period: float) -> list[dict]:
    """A long run in blocks of ``block`` seeks: settling, NMP count and how far theta moved.

    Per block: mean and std of t_s, seeks slower than ``ideal + 1``, censored
    seeks, the fraction of seeks whose inverse had the most common NMP-zero
    count of the first block, the percentage whose held model's structure differs
    from the identified model's (:mod:`~adaptive_inverse.method.structure`), the distance of the
    block's mean theta
    from the first block's, and the mean amplitude of the ``period``-seek sinusoid in
    theta (tracking of the encoder variation).

    Parameters
    ----------
    run : SeekRun
        The long run.
    block : int
        Seeks per block; the seeks after the last whole block are left out.
    ideal : int
        The ideal settling time (samples).
    period : float
        The encoder period in tracks (seeks).

    Returns
    -------
    list of dict
        One row per block: ``variant`` (``meta["label"]`` if set), ``block``,
        ``first_seek``, ``last_seek``, ``mean``, ``std``, ``slower_than_ideal_plus_1``,
        ``censored``, ``usual_nmp_zeros``, ``fraction_usual_nmp_zeros``,
        ``structure_changed_percent``, ``theta_drift`` and ``theta_amplitude_56``.

    Raises
    ------
    ValueError
        If ``block`` is longer than the run.
    """
    ts = np.asarray(run.settling, float)
    n_blocks = ts.size // block
    if n_blocks < 1:
        raise ValueError(f"a block of {block} seeks is longer than the run ({ts.size} seeks)")
    first = slice(0, block)
    counts = np.bincount(run.n_nmp[first])
    usual = int(np.argmax(counts))
    theta0 = run.theta[first].mean(axis=0)
    rows = []
    for b in range(n_blocks):
        s = slice(b * block, (b + 1) * block)
        rows.append(
            {
                "variant": run.meta.get("label", run.variant),
                "block": b + 1,
                "first_seek": b * block + 1,
                "last_seek": (b + 1) * block,
                "mean": float(ts[s].mean()),
                "std": float(ts[s].std(ddof=1)),
                "slower_than_ideal_plus_1": int(np.sum(ts[s] > ideal + 1)),
                "censored": int(np.sum(run.censored[s])),
                "usual_nmp_zeros": usual,
                "fraction_usual_nmp_zeros": float(np.mean(run.n_nmp[s] == usual)),
                "structure_changed_percent": structure_changed_percent(run, s),
                "theta_drift": float(np.linalg.norm(run.theta[s].mean(axis=0) - theta0)),
                "theta_amplitude_56": theta_periodic_amplitude(run.theta[s], period),
            }
        )
    return rows


def nmp_tracking(run: SeekRun, B_true) -> dict:
    """Seek by seek, the NMP zeros of the adaptive estimate after each seek (the model
    inverted for the next seek) against the true loop's (``B_true``):

    ``n_nmp``: how many zeros the estimate has outside the unit circle;
    ``distance``: the largest distance from a true NMP zero to the nearest zero of the
    estimate (how well the true NMP zeros are tracked); ``spurious_modulus``: the
    modulus of the estimate's NMP zeros beyond the true ones' count that lie nearest
    the unit circle (NaN if none): a zero just outside it adds a sample of delay to
    the Taylor inverse (``k_p = p + m_n``).

    Parameters
    ----------
    run : SeekRun
        The adaptive run (its ``theta`` and ``meta["n"]``, ``meta["m"]``).
    B_true : array_like
        Numerator of the true loop.

    Returns
    -------
    dict
        ``n_nmp``, ``distance`` and ``spurious_modulus``, each a (S,) array.
    """
    n = int(run.meta["n"])
    true = nmp_zeros(B_true)
    zeros = _estimate_zeros(np.asarray(run.theta, float)[:, n:])  # (S, m), NaN: no zero
    found = np.isfinite(zeros)
    nmp = found & is_nmp(np.where(found, zeros, 0.0))
    count = nmp.sum(axis=1)
    if true.size:  # the true zeros' worst distance to the nearest zero of the estimate
        gap = np.abs(zeros[:, :, None] - true[None, None, :])
        distance = np.where(found[:, :, None], gap, np.inf).min(axis=1).max(axis=1)
    else:
        distance = np.zeros(zeros.shape[0])
    # beyond the true count, the estimate's NMP zero nearest the unit circle
    nearest = np.where(nmp, np.abs(zeros), np.inf).min(axis=1, initial=np.inf)
    spurious = np.where(count > true.size, nearest, np.nan)
    return {"n_nmp": count.astype(int), "distance": distance, "spurious_modulus": spurious}


def _estimate_zeros(B: np.ndarray) -> np.ndarray:
    """``np.roots`` of every row of ``B`` (S, m+1) as a row of ``m`` zeros (complex; NaN
    where a row has fewer): the companion matrices ``np.roots`` builds, their eigenvalues in
    one stacked LAPACK call, the same values; a row ``np.roots`` trims first (a zero leading
    or trailing coefficient) or that is not finite is done by it alone."""
    S, m1 = B.shape
    out = np.full((S, m1 - 1), np.nan, complex)
    plain = np.all(np.isfinite(B), axis=1) & (B[:, 0] != 0.0) & (B[:, -1] != 0.0)
    if m1 > 2 and plain.any():
        out[plain] = companion_roots(B[plain])
    for i in np.flatnonzero(~plain if m1 > 2 else np.ones(S, bool)):
        r = np.roots(B[i])
        out[i, : r.size] = r
    return out


def nmp_tracking_summary(tracks: dict, true_count: int) -> list[dict]:
    """Per variant (``{variant: nmp_tracking(...)}``): the seeks whose estimate has the
    true number of NMP zeros, more, fewer; the median and worst distance of the true
    NMP zeros; the median modulus of the spurious ones.

    Parameters
    ----------
    tracks : dict
        ``{variant: nmp_tracking(run, B_true)}``.
    true_count : int
        The true loop's number of NMP zeros.

    Returns
    -------
    list of dict
        One row per variant: ``variant``, ``seeks``, ``true_nmp_zeros``,
        ``seeks_with_true_count``, ``seeks_with_more``, ``seeks_with_fewer``,
        ``median_distance``, ``worst_distance`` and ``median_spurious_modulus`` (NaN
        without spurious zeros).
    """
    rows = []
    for variant, t in tracks.items():
        spurious = t["spurious_modulus"][np.isfinite(t["spurious_modulus"])]
        rows.append(
            {
                "variant": variant,
                "seeks": int(t["n_nmp"].size),
                "true_nmp_zeros": int(true_count),
                "seeks_with_true_count": int(np.sum(t["n_nmp"] == true_count)),
                "seeks_with_more": int(np.sum(t["n_nmp"] > true_count)),
                "seeks_with_fewer": int(np.sum(t["n_nmp"] < true_count)),
                "median_distance": float(np.median(t["distance"])),
                "worst_distance": float(np.max(t["distance"])),
                "median_spurious_modulus": float(np.median(spurious)) if spurious.size else np.nan,
            }
        )
    return rows
