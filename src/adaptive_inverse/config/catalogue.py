"""One catalogue of every figure and table: stem, number, title, caption, kind, variant.

The rules (output paths, the report's labels and captions), the scripts (what a seek
figure draws), the report's table pages and the paper read each item here; nothing of it
is restated elsewhere.  A caption is a template filled from the config
(:meth:`Figure.caption_for`: ``{trajectory[d]}`` is the config's ``trajectory.d``), so that
no caption states a value the config sets.  Standard library only: the DAG imports it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "FIG3_AT_HZ",
    "FIGURE",
    "FIGURES",
    "OTHER_FIGURES",
    "PAPER_FIGURES",
    "SEEK_KINDS",
    "TABLE",
    "TABLES",
    "Figure",
    "Table",
    "figure_number",
    "seek_figures",
    "sweep_caption",
]

#: the report's categories of figures
PAPER_FIGURES = "3. Figures of the paper"
OTHER_FIGURES = "4. Figures beyond the paper"

#: The frequencies (Hz) at which Fig. 3 draws the magnitude against the track and Table I (b)
#: gives the seek loop over the identified loop
FIG3_AT_HZ = (100.0, 1000.0, 3000.0)

#: what draws a seek figure (rule ``seek_figure``)
SEEK_KINDS = ("settling", "trajectories", "theta")


def figure_number(stem: str, pad: bool = False) -> str:
    """The figure's number from its stem: ``fig04_...`` -> ``Fig. 4``, ``figS2_...`` -> ``Fig. S2``.

    Parameters
    ----------
    stem : str
        The figure's file stem, ``fig<number>_<what>``.
    pad : bool
        Pad one-digit numbers with a figure space (U+2007), so that the report, which
        sorts labels as text, lists Fig. 1 to 9 before Fig. 10 (and S1-S9 before S10).

    Returns
    -------
    str
        ``Fig. <number>``.
    """
    number = stem.split("_")[0].removeprefix("fig")
    width = 2 if pad else 0
    if number.isdigit():
        number = number.lstrip("0").rjust(width, "\u2007")
    elif number.startswith("S") and number[1:].isdigit():
        number = "S" + number[1:].rjust(width, "\u2007")
    return f"Fig. {number}"


@dataclass(frozen=True)
class Figure:
    """A figure of the study.

    Parameters
    ----------
    stem : str
        The file stem under ``results/figures/`` (its number is in it: ``fig04_...``).
    title : str
        What it shows, in a few words (the report's label next to its number).
    caption : str
        The report's caption, a ``str.format`` template over the config's sections.
    kind : str
        What draws it: ``diagram``, a seek figure's ``settling``, ``trajectories`` or
        ``theta``, or ``study`` (a rule of its own).
    variant : str or None
        The seek variant a seek figure draws.
    """

    stem: str
    title: str
    caption: str = ""
    kind: str = "study"
    variant: str | None = None

    @property
    def number(self) -> str:
        """``Fig. 4``, ``Fig. S2``."""
        return figure_number(self.stem)

    @property
    def category(self) -> str:
        """The report's category: a figure of the paper or one beyond it (``figS*``)."""
        return OTHER_FIGURES if self.stem.startswith("figS") else PAPER_FIGURES

    def caption_for(self, config: dict) -> str:
        """The caption with the config's values filled in.

        Parameters
        ----------
        config : dict
            The study's config (its sections by name).
        """
        return self.caption.format_map(config)


@dataclass(frozen=True)
class Table:
    """A table of ``results/tables/`` that the report shows.

    Parameters
    ----------
    stem : str
        The file stem under ``results/tables/``.
    label : str
        Its name in the paper (``paper/paper.md``); a companion table is named after the
        table it belongs to (the report lists the labels sorted as text).
    caption : str
        The report's caption.
    """

    stem: str
    label: str
    caption: str


_NOT_IN_PAPER = " (not in the paper). "

FIGURES = (
    Figure(
        "fig01_block_diagram",
        "NMP dynamic inversion (block diagram)",
        "Fig. 1. NMP dynamic inversion for settling time reduction.",
        "diagram",
    ),
    Figure(
        "fig02_frf",
        "identified frequency responses and the fitted model",
        "Fig. 2. Identified frequency responses of the synthetic STW closed loop at every "
        "track (grey), the weighted least-squares model fit, and the true loop it is built on "
        "(plant.model_file; by default the paper's eq. 10).",
    ),
    Figure(
        "fig03_magnitude_vs_track",
        "closed-loop magnitude versus track",
        "Fig. 3. Closed-loop frequency magnitude, mean removed, at "
        + ", ".join(f"{f:g}" for f in FIG3_AT_HZ[:-1])
        + f" and {FIG3_AT_HZ[-1]:g} Hz "
        "over the identified tracks: the encoder's {plant[encoder_period]:g}-track period.",
    ),
    Figure(
        "fig04_settling_nonadaptive",
        "settling time, fixed inverse",
        "Fig. 4. Settling time over the single-track seeks with the fixed inverse of the fitted "
        "model (d = {trajectory[d]}): synthetic STW and ideal simulation.",
        "settling",
        "nonadaptive",
    ),
    Figure(
        "fig05_trajectories_nonadaptive",
        "output trajectories, fixed inverse",
        "Fig. 5. Simulated and synthetic-STW output trajectories with the fixed inverse: ideal "
        "response, average over all seeks and the individual seeks named in the config.",
        "trajectories",
        "nonadaptive",
    ),
    Figure(
        "fig06_block_diagram",
        "indirect adaptive dynamic inversion (block diagram)",
        "Fig. 6. Indirect adaptive dynamic inversion.",
        "diagram",
    ),
    Figure(
        "fig07_timing_diagram",
        "timing of measurement, estimation and inversion",
        "Fig. 7. Timing diagram: when phi(i, j) is measured (cached during "
        "the seek), when theta-hat(i, j) is computed (samples n..kf, after the seek) and when "
        "theta-hat_inv is updated (once, held over the next seek).",
        "diagram",
    ),
    Figure(
        "fig08_trajectories_adaptive_baseline",
        "output trajectories, baseline adaptive",
        "Fig. 8. Output trajectories of all seeks with the baseline adaptive inverse (no "
        "prefilter).",
        "trajectories",
        "adaptive_baseline",
    ),
    Figure(
        "fig09_theta_adaptive_baseline",
        "parameter estimates, baseline adaptive",
        "Fig. 9. Parameter estimates at the end of each seek, baseline adaptive inversion.",
        "theta",
        "adaptive_baseline",
    ),
    Figure(
        "fig10_trajectories_adaptive_lpf",
        "output trajectories, adaptive with prefilters",
        "Fig. 10. Output trajectories with the adaptive inverse and low-pass prefilters "
        "({prefilter[corner_hz]:g} Hz).",
        "trajectories",
        "adaptive_lpf",
    ),
    Figure(
        "fig11_settling_adaptive_lpf",
        "settling time, adaptive with prefilters",
        "Fig. 11. Settling time over the seeks, adaptive inversion with low-frequency weighting.",
        "settling",
        "adaptive_lpf",
    ),
    Figure(
        "fig12_theta_adaptive_lpf_reset",
        "parameter estimates, prefilters and covariance resetting",
        "Fig. 12. Parameter estimates, adaptive inversion with prefilters and covariance "
        "resetting.",
        "theta",
        "adaptive_lpf_reset",
    ),
    Figure(
        "fig13_settling_adaptive_lpf_reset",
        "settling time, prefilters and covariance resetting",
        "Fig. 13. Settling time over the seeks, adaptive inversion with prefilters and covariance "
        "resetting.",
        "settling",
        "adaptive_lpf_reset",
    ),
    Figure(
        "figS1_mechanism",
        "the mechanism: pivot friction in the identification and the seeks",
        "Fig. S1" + _NOT_IN_PAPER + "The seek loop over the identified loop, and one "
        "encoder period of noise-free seeks with the fixed inverse.",
    ),
    Figure(
        "figS2_settling_adaptive_baseline",
        "settling time, baseline adaptive",
        "Fig. S2" + _NOT_IN_PAPER + "Settling time over the seeks, baseline adaptive inversion.",
        "settling",
        "adaptive_baseline",
    ),
    Figure(
        "figS3_theta_adaptive_lpf",
        "parameter estimates, adaptive with prefilters",
        "Fig. S3" + _NOT_IN_PAPER + "Parameter estimates, adaptive inversion with prefilters, "
        "no reset.",
        "theta",
        "adaptive_lpf",
    ),
    Figure(
        "figS4_trajectories_adaptive_lpf_reset",
        "output trajectories, prefilters and resetting",
        "Fig. S4" + _NOT_IN_PAPER + "Output trajectories with prefilters and covariance resetting.",
        "trajectories",
        "adaptive_lpf_reset",
    ),
    Figure(
        "figS5_identified_vs_true",
        "final RLS models against the true loop",
        "Fig. S5 (diagnostic, not in the paper). Frequency response of each adaptive "
        "variant's final RLS model against the true closed loop at the last seek's track.",
    ),
    Figure(
        "figS6_longrun",
        "long runs in blocks, with and without leakage",
        "Fig. S6" + _NOT_IN_PAPER + "Long runs in blocks: mean settling time and the "
        "seeks slower than the ideal + 1 sample per block, with and without leakage.",
    ),
    Figure(
        "figS7_inverse_comparison",
        "NMP inverses compared on the noise-free model",
        "Fig. S7" + _NOT_IN_PAPER + "Each NMP inverse on the fitted model, noise-free: "
        "ideal response, and the magnitude and phase of T = H H_inv with its delay removed.",
    ),
    Figure(
        "figS8_nmp_tracking",
        "NMP zeros of the adaptive estimates, seek by seek",
        "Fig. S8" + _NOT_IN_PAPER + "NMP zeros of each adaptive estimate after every "
        "seek, and the distance from the true NMP zeros to the estimate's nearest zeros.",
    ),
    Figure(
        "figS9_population",
        "a population of drives: settling time and time saved",
        "Fig. S9" + _NOT_IN_PAPER + "{population[n_drives]} drives: the distribution "
        "over the drives of the mean settling time (dashed: the steady state, after the first "
        "{sweeps[startup_seeks]} seeks) and of the worst steady-state seek (ECDFs), and of the "
        "settling time saved per surface of {population[tracks_per_surface]:,} single-track seeks.",
    ),
    Figure(
        "figS10_loop_suite",
        "the loop suite: settling time of each variant on each loop",
        "Fig. S10" + _NOT_IN_PAPER + "The loop suite: steady-state mean settling time of "
        "each variant on each loop, without and with the paper drive's STW effects (bars: spread "
        "over the seeds; black: the ideal of the loop's fit).",
    ),
)

TABLES = (
    Table(
        "fitted_model",
        "Table I",
        "The fitted model (weighted least squares, Section III-A) next to the true closed loop: "
        "poles and zeros paired root by root, DC gain, bandwidth.",
    ),
    Table(
        "settling_summary",
        "Table II",
        "Settling time (samples) of every variant on the main noise seed, with the paper's "
        "numbers and the reductions against the fixed inverse (Section V-C).",
    ),
    Table(
        "fidelity",
        "Table III",
        "Fidelity: each behaviour the paper reports, as a metric over the fidelity seeds, against"
        " its acceptance band (data/fidelity_targets.csv).",
    ),
    Table(
        "sensitivity",
        "Table IV",
        "Sensitivity: the whole study rerun under each alternative setting (means over the "
        "sensitivity seeds).",
    ),
    Table(
        "longrun",
        "Table V",
        "Long runs in blocks: mean settling time and the seeks slower than the ideal + 1 sample "
        "per block, with and without leakage.",
    ),
    Table(
        "inverse_comparison",
        "Table VI",
        "The NMP inverses compared: the paper's Taylor inverse (m_T = 0..3), ZPETC, ZMETC and "
        "NPZ-ignore, noise-free on the fitted model and in the seek runs of the sweeps.",
    ),
    Table(
        "nmp_tracking",
        "Table VII",
        "The NMP zeros of each adaptive estimate, seek by seek, against the true loop's: seeks "
        "with the true count, more or fewer, and how far the true NMP zeros are from the "
        "estimate's.",
    ),
    Table(
        "population_summary",
        "Table VIII",
        "A population of drives: the distribution over the drives of each variant's mean, "
        "steady-state, p90 and worst settling time and of the time saved against the fixed "
        "inverse of the nominal drive's model.",
    ),
    Table(
        "population",
        "Table VIII, per drive",
        "A population of drives: each drive's parameters, settling statistics per variant and the"
        " servo-track-writer time saved per 1000 seeks and per surface.",
    ),
    Table(
        "pivot",
        "Table I (b)",
        "The mechanism: the pivot friction's pre-sliding resonance during the identification and "
        "during the seeks, and the seek loop over the identified loop at "
        + ", ".join(f"{f:g}" for f in FIG3_AT_HZ)
        + " Hz.",
    ),
    Table(
        "mechanism",
        "Table I (b), per seek",
        "One encoder period of noise-free seeks with the fixed inverse: settling time, and the "
        "largest overshoot and undershoot after the ideal settling time with their samples.",
    ),
    Table(
        "first_seek",
        "Table IV (c)",
        "The start-up as evidence: seek 1 of RLS + LPF from the unity-gain start (r = y_d, the "
        "truth's own response to the trajectory), noise-free and over the fidelity seeds, on the "
        "calibrated truth, without its pivot friction, with the loop file at the seeks' amplitude"
        " and on the loop file alone, and how close its noise-free tail comes to the band's edge.",
    ),
    Table(
        "dsp_cost",
        "Table D1",
        "On a drive's DSP: each piece of the adaptive inverse's arithmetic (MAC, divisions, "
        "square roots, memory words), per sample inside the sample period or per seek from the "
        "cache, priced in cycles on the reference DSP against its budget.",
    ),
    Table(
        "dsp_precision",
        "Table D2",
        "On a drive's DSP: LPF + reset with its RLS and the inverse's coefficients in float64, "
        "float32 and fixed point (16-, 24- and 32-bit words), in the square-root, covariance, UD "
        "and fixed-covariance forms, with absolute and seek-relative regressors (the paper's "
        "Tables D2 and D3).",
    ),
    Table(
        "dsp_extensions",
        "Table D4",
        "On a drive's DSP: the paper's final scheme and its two extensions (a fixed covariance; "
        "the trajectory's d chosen on-line from the estimate) on the loop: settling, the d the "
        "seeks used, the ideal settling at that d and the cycles per seek.",
    ),
    Table(
        "loop_suite",
        "Table L2",
        "The loop suite: per loop, STW setting and variant, the start-up and steady-state mean "
        "settling time, p99, censored seeks and the seeks with a changed structure, over the "
        "suite's seeds.",
    ),
    Table(
        "loop_suite_check",
        "Table L2, check",
        "The loop suite: adaptive_safe against the fixed inverse per loop and STW setting (its "
        "steady-state mean within loop_suite.slack, no more censored seeks).",
    ),
    Table(
        "nmp_zeros",
        "Table II, NMP zeros",
        "Seeks per number of NMP zeros of the inverse in use, per variant.",
    ),
    Table(
        "fidelity_per_seed",
        "Table III, per seed",
        "The fidelity metrics of each noise seed (the rows Table III averages).",
    ),
)

#: stem -> item
FIGURE = {f.stem: f for f in FIGURES}
TABLE = {t.stem: t for t in TABLES}


def seek_figures(variants) -> dict[str, Figure]:
    """The seek figures (Figs. 4, 5, 8-13, S2-S4) of the variants the study runs.

    Parameters
    ----------
    variants : iterable of str
        The seek variants of the study (``seeks.variants``).

    Returns
    -------
    dict
        ``{stem: Figure}`` of the :data:`FIGURES` whose ``kind`` is a seek figure's
        (:data:`SEEK_KINDS`) and whose ``variant`` is one of ``variants``, in catalogue order.
    """
    variants = set(variants)
    return {f.stem: f for f in FIGURES if f.kind in SEEK_KINDS and f.variant in variants}


def sweep_caption(key: str, name: str) -> str:
    """A sweep figure's caption (the sweeps are the config's, not the catalogue's).

    Parameters
    ----------
    key : str
        The swept config key.
    name : str
        The sweep's name.

    Returns
    -------
    str
        ``"Sweep of <key> (<name>): mean settling time over the sweep seeds ..."``.
    """
    return (
        f"Sweep of {key} ({name}): mean settling time over the sweep seeds "
        "(bars: the spread over the seeds), start-up and steady state, per variant."
    )
