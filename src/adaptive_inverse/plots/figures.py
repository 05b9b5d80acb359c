"""Plotting functions: data in, matplotlib ``Figure`` out (numbered as in the paper).

Every function is called by exactly one pipeline rule and can be used from a
notebook.  Axes carry units: tracks, samples, Hz, dB, degrees.
"""

from __future__ import annotations

import functools

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from ..config.catalogue import FIG3_AT_HZ
from ..method.polynomials import freqresp

__all__ = [
    "SWEEP_AXES",
    "fig1_block_diagram",
    "fig2_frf",
    "fig3_magnitude_vs_track",
    "fig6_block_diagram",
    "fig7_timing_diagram",
    "fig_identified_vs_true",
    "fig_longrun",
    "fig_loop_suite",
    "fig_mechanism",
    "fig_nmp_tracking",
    "fig_population",
    "fig_settling_vs_seek",
    "fig_sweep",
    "fig_theta",
    "fig_trajectories",
    "STYLE",
    "save_figure",
    "styled",
    "theta_labels",
]

#: The figures' style: applied while a figure is made (:func:`styled`) and while it is
#: saved (:func:`save_figure`); importing this module changes no global state.
STYLE = {
    "figure.dpi": 100,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "font.size": 9,
    "legend.fontsize": 8,
    "svg.hashsalt": "adaptive-inverse",
}


def styled(make):
    """Decorate a figure function: it draws in :data:`STYLE` (``matplotlib.rc_context``).

    Parameters
    ----------
    make : callable
        A function returning a ``Figure``.
    """

    @functools.wraps(make)
    def in_style(*args, **kwargs):
        with plt.rc_context(STYLE):
            return make(*args, **kwargs)

    return in_style


def save_figure(fig, paths) -> None:
    """:func:`adaptive_inverse.io.save_figure` in :data:`STYLE` (ticks and labels that
    matplotlib makes only when it draws get the figure's style too).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to save.
    paths : str, Path or iterable of them
        One file or several (format from each suffix).
    """
    from ..io import save_figure as save

    with plt.rc_context(STYLE):
        save(fig, paths)


def theta_labels(n: int, m: int) -> list[str]:
    """Legend labels of ``theta = [a_1..a_n, b_0..b_m]`` (eq. 13).

    Parameters
    ----------
    n : int
        Number of poles: the labels of ``a_1`` to ``a_n``.
    m : int
        Number of zeros: the labels of ``b_0`` to ``b_m``.

    Returns
    -------
    list of str
        ``n + m + 1`` mathtext labels (a hat over each symbol), in the order of ``theta``.
    """
    return [f"$\\hat a_{{{i}}}$" for i in range(1, n + 1)] + [
        f"$\\hat b_{{{i}}}$" for i in range(m + 1)
    ]


def _title(ax, title: str | None, width: int = 66) -> None:
    """A title wrapped to the axes' width, if one is given.  The pipeline's figures have none:
    the paper's and the report's captions number and name them, and a title in the image
    would repeat the caption."""
    import textwrap

    if title:
        ax.set_title(textwrap.fill(title, width))


def _db(x):
    return 20 * np.log10(np.abs(x))


# --- block diagrams (Fig. 1, Fig. 6)


def _box(ax, xy, text, w=1.6, h=0.7, color="#dde8f5"):
    x, y = xy
    ax.add_patch(
        FancyBboxPatch(
            (x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.05", fc=color, ec="black", lw=1
        )
    )
    ax.text(x, y, text, ha="center", va="center", fontsize=10)


def _arrow(ax, p0, p1, label=None, pos=0.5, dy=0.18):
    ax.add_patch(
        FancyArrowPatch(p0, p1, arrowstyle="-|>", mutation_scale=12, lw=1.2, shrinkA=0, shrinkB=0)
    )
    if label:
        x = p0[0] + pos * (p1[0] - p0[0])
        y = p0[1] + pos * (p1[1] - p0[1])
        ax.text(x, y + dy, label, ha="center", va="bottom", fontsize=10)


def _diagram_axes(width, height):
    fig, ax = plt.subplots(figsize=(width, height))
    ax.set_axis_off()
    ax.grid(False)
    return fig, ax


@styled
def fig1_block_diagram():
    """Fig. 1: trajectory generator -> inverse -> closed loop.

    Returns
    -------
    matplotlib.figure.Figure
        The block diagram: ``y_d`` into the inverse of the model, ``r`` into ``H_CL``,
        ``y`` out.
    """
    fig, ax = _diagram_axes(7.5, 1.6)
    _box(ax, (1.3, 0.5), "trajectory\ngenerator (d)", w=1.9)
    _box(ax, (4.0, 0.5), r"$\tilde H_{CL}^{-1}$")
    _box(ax, (6.7, 0.5), r"$H_{CL}$")
    _arrow(ax, (2.25, 0.5), (3.2, 0.5), r"$y_d$")
    _arrow(ax, (4.8, 0.5), (5.9, 0.5), r"$r$")
    _arrow(ax, (7.5, 0.5), (8.4, 0.5), r"$y$")
    ax.set_xlim(0, 8.6)
    ax.set_ylim(-0.1, 1.1)
    return fig


@styled
def fig7_timing_diagram(n: int, kf: int):
    """Fig. 7: when phi(i, j) is measured and theta_hat, theta_hat_inv are updated (Section IV).

    Parameters
    ----------
    n : int
        The model's number of poles: the RLS updates ``theta_hat(i, j)`` from sample
        ``j = n`` of the seek (marked, and labelled with its value).
    kf : int
        The seek's last sample ``k_f``: a seek spans samples ``0..k_f``, and ``n`` is drawn
        at ``n / (k_f + 1)`` of its width.

    Returns
    -------
    matplotlib.figure.Figure
        Two consecutive seeks, the RLS band over samples ``n..k_f`` of seek ``i`` and the
        inverse of ``theta_hat(i, k_f)`` held over seek ``i + 1``.
    """
    fig, ax = _diagram_axes(7.5, 2.8)
    w, xs = 3.6, (0.3, 4.3)

    def band(x0, y, width, text, color):
        ax.add_patch(
            FancyBboxPatch(
                (x0, y), width, 0.42, boxstyle="square,pad=0", fc=color, ec="black", lw=0.8
            )
        )
        ax.text(x0 + width / 2, y + 0.21, text, ha="center", va="center", fontsize=8)

    for x0, label in zip(xs, ("seek $i$", "seek $i+1$"), strict=True):
        band(x0, 1.6, w, f"{label}: $r$, $y$ measured and cached", "#dde8f5")
        xn = x0 + w * n / (kf + 1)
        ax.plot([xn, xn], [1.5, 2.1], color="C3", lw=1)
        ax.text(xn, 2.16, f"$j = n = {n}$", ha="center", fontsize=8, color="C3")
        ax.text(x0, 1.4, "$j = 0$", ha="left", va="center", fontsize=8)
        ax.text(x0 + w, 1.4, f"$j = k_f = {kf}$", ha="right", va="center", fontsize=8)
    xn = xs[0] + w * n / (kf + 1)
    band(xn, 0.85, xs[0] + w - xn, r"RLS: $\hat\theta(i, j)$, $j = n..k_f$", "#e3f0dc")
    band(xs[1], 0.2, w, r"inverse of $\hat\theta(i, k_f)$ held over seek $i+1$", "#f5e6d3")
    _arrow(ax, (xs[0] + w, 1.06), (xs[1] + 0.3, 0.62))
    ax.text(
        xs[1] + 0.45,
        0.95,
        "after seek $i$: re-invert (eq. 7-8)",
        ha="left",
        va="center",
        fontsize=8,
    )
    ax.text(
        xs[0],
        0.41,
        r"starts from $\theta(i-1, k_f)$, $P(i-1, k_f)$",
        ha="left",
        va="center",
        fontsize=8,
    )
    ax.set_xlim(0, 8.2)
    ax.set_ylim(0.0, 2.45)
    return fig


@styled
def fig6_block_diagram():
    """Fig. 6: indirect adaptive inversion (RLS on prefiltered r and y).

    Returns
    -------
    matplotlib.figure.Figure
        The block diagram: ``y_d``, the inverse of ``theta_hat_inv``, the STW loop, the two
        low-pass prefilters and the RLS and inversion (eq. 14-16, eq. 7-8).
    """
    fig, ax = _diagram_axes(7.5, 3.0)
    _box(ax, (1.0, 2.0), r"$y_d$ (eq. 1)", w=1.4)
    _box(ax, (3.6, 2.0), r"$\tilde H_{CL}^{-1}(\hat\theta_{inv})$", w=2.0)
    _box(ax, (6.4, 2.0), r"$H_{CL}$ (STW)", w=1.6)
    _box(ax, (3.6, 0.9), "LPF", w=1.0, color="#f5e6d3")
    _box(ax, (6.4, 0.9), "LPF", w=1.0, color="#f5e6d3")
    _box(
        ax,
        (5.0, -0.3),
        r"RLS (eq. 14-16) $\to \hat\theta$ $\to$ inversion (eq. 7-8)",
        w=4.6,
        color="#e3f0dc",
    )
    _arrow(ax, (1.7, 2.0), (2.6, 2.0), r"$y_d$")
    _arrow(ax, (4.6, 2.0), (5.6, 2.0), r"$r$")
    _arrow(ax, (7.2, 2.0), (8.2, 2.0), r"$y$")
    _arrow(ax, (5.1, 2.0), (4.1, 0.9))
    _arrow(ax, (7.7, 2.0), (6.9, 0.9))
    _arrow(ax, (3.6, 0.55), (4.2, 0.05), r"$r_f$", dy=0.0)
    _arrow(ax, (6.4, 0.55), (5.8, 0.05), r"$y_f$", dy=0.0)
    _arrow(ax, (2.7, -0.3), (2.9, 1.65))
    ax.text(1.2, 0.7, r"$\hat\theta_{inv}$" "\n(held over the\nnext seek)", ha="center", fontsize=9)
    ax.set_xlim(0, 8.6)
    ax.set_ylim(-0.8, 2.6)
    return fig


# --- identification (Fig. 2, Fig. 3)


@styled
def fig2_frf(
    freqs_hz,
    H_tracks,
    fit_B,
    fit_A,
    paper_B=None,
    paper_A=None,
    *,
    dt,
    reference_label="paper eq. (10)",
):
    """Fig. 2: the identified FRF at every track, the fitted model and a reference model.

    Magnitude (dB, drawn from -40 to 15 dB) and wrapped phase (degrees) against frequency
    (Hz, log): the identified responses in grey, the models on 800 log-spaced frequencies
    from the lowest identified one to just below the Nyquist frequency.

    Parameters
    ----------
    freqs_hz : ndarray, shape (F,)
        Frequencies of the identified responses (Hz, positive).
    H_tracks : ndarray of complex, shape (n_tracks, F)
        The identified frequency response at each track.
    fit_B, fit_A : array_like
        Numerator and denominator coefficients of the fitted model (its number of poles
        and zeros, ``len(fit_A) - 1`` and ``len(fit_B) - 1``, are in its legend label).
    paper_B, paper_A : array_like or None
        Numerator and denominator of the reference model (the pipeline passes the true
        closed loop), drawn dashed; not drawn if ``paper_B`` is None (``paper_A`` is then
        not used, and must be given when ``paper_B`` is).
    dt : float
        Sample time (seconds).
    reference_label : str
        The reference model's legend label.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (am, ap) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True)
    f_dense = np.logspace(np.log10(freqs_hz.min()), np.log10(0.5 / dt * 0.999), 800)
    for i, H in enumerate(H_tracks):
        lab = f"identified, {len(H_tracks)} tracks" if i == 0 else None
        am.semilogx(freqs_hz, _db(H), color="0.6", lw=0.4, alpha=0.5, label=lab)
        ap.semilogx(freqs_hz, np.degrees(np.angle(H)), color="0.6", lw=0.4, alpha=0.5)
    Hf = freqresp(fit_B, fit_A, f_dense, dt)
    fit_label = f"weighted LS fit ({len(fit_A) - 1} poles, {len(fit_B) - 1} zeros)"
    am.semilogx(f_dense, _db(Hf), "C0", lw=1.5, label=fit_label)
    ap.semilogx(f_dense, np.degrees(np.angle(Hf)), "C0", lw=1.5)
    if paper_B is not None:
        Hp = freqresp(paper_B, paper_A, f_dense, dt)
        am.semilogx(f_dense, _db(Hp), "C3--", lw=1.0, label=reference_label)
        ap.semilogx(f_dense, np.degrees(np.angle(Hp)), "C3--", lw=1.0)
    am.set_ylabel("magnitude (dB)")
    ap.set_ylabel("phase (deg, wrapped)")
    ap.set_ylim(-185, 185)
    ap.set_yticks([-180, -90, 0, 90, 180])
    ap.set_xlabel("frequency (Hz)")
    am.set_ylim(-40, 15)
    am.legend(loc="lower left")
    fig.tight_layout()
    return fig


@styled
def fig3_magnitude_vs_track(tracks, mags, at_hz=FIG3_AT_HZ):
    """Fig. 3: |H| at the frequencies ``at_hz`` versus track, mean removed.

    Parameters
    ----------
    tracks : array_like, shape (n_tracks,)
        The identified tracks (the x axis).
    mags : ndarray, shape (n_tracks, K)
        The magnitude at each frequency minus its mean over the tracks (dimensionless;
        :func:`adaptive_inverse.stw.identification.magnitude_vs_track`).
    at_hz : sequence of float, length K
        The frequencies of the columns of ``mags`` (Hz): only the legend labels; the
        default (and the pipeline's) is the catalogue's
        :data:`~adaptive_inverse.config.catalogue.FIG3_AT_HZ`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    for j, f in enumerate(at_hz):
        ax.plot(tracks, mags[:, j], marker=".", ms=3, lw=0.8, label=f"{f:g} Hz")
    ax.set_xlabel("track")
    ax.set_ylabel(r"$|H_{CL}|$ minus its mean over tracks (dimensionless)")
    ax.legend()
    fig.tight_layout()
    return fig


# --- seek runs


@styled
def fig_settling_vs_seek(settling, censored, title=None, ideal=None, ylim_max=None):
    """Settling time per seek (Figs. 4, 11, 13), simulated ideal drawn as a line, and
    the distribution of t_s beside it (a histogram on the same axis).

    Parameters
    ----------
    settling : array_like of int, shape (S,)
        Settling time ``t_s`` of each seek (samples); seek ``i`` is entry ``i - 1``. The
        histogram has one bin per sample.
    censored : array_like of bool, shape (S,)
        Seeks that did not settle within the seek, marked with a cross.
    title : str or None
        A title above the seeks' axes (wrapped); None: none (the pipeline's figures).
    ideal : int or None
        The ideal model's settling time (samples), drawn dashed on both axes; None: not
        drawn.
    ylim_max : float or None
        The top of the y axis (samples); None (or 0): ``max(10, max(settling) + 2)``.

    Returns
    -------
    matplotlib.figure.Figure
        The seeks (left) and the histogram of ``t_s`` (right, seeks on a log axis).
    """
    settling = np.asarray(settling)
    seeks = np.arange(1, settling.size + 1)
    fig, (ax, hx) = plt.subplots(
        1, 2, figsize=(7.2, 3.0), sharey=True, gridspec_kw={"width_ratios": [4.2, 1]}
    )
    ax.plot(seeks, settling, ".", ms=2.5, color="C0", label='synthetic STW ("experimental")')
    if np.any(censored):
        ax.plot(
            seeks[censored],
            settling[censored],
            "x",
            ms=4,
            color="C3",
            label="not settled within the seek (censored)",
        )
    if ideal is not None:
        for axis in (ax, hx):
            axis.axhline(ideal, color="k", lw=1.2, ls="--")
        ax.lines[-1].set_label(f"simulated, ideal model ({ideal} samples)")
    top = ylim_max or max(10, settling.max() + 2)
    edges = np.arange(-0.5, top + 1.5)
    hx.hist(settling, bins=edges, orientation="horizontal", color="C0")
    hx.set_xscale("log")
    hx.set_xlim(0.6, max(10.0, 2.0 * np.bincount(settling[settling >= 0]).max()))
    hx.set_xlabel("seeks (log)")
    hx.set_title("distribution", fontsize=9)
    ax.set_xlabel("seek number")
    ax.set_ylabel("settling time $t_s$ (samples)")
    ax.set_ylim(0, top)
    # above the axes, never over the seeks
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=2, frameon=False, fontsize=7)
    _title(ax, title)
    fig.tight_layout()
    return fig


@styled
def fig_trajectories(y, ideal, window, title=None, highlight=None, show_all=True, *, dt):
    """Output trajectories (Figs. 5, 8, 10): all seeks, their average, the ideal, the band.

    Parameters
    ----------
    y : array_like, shape (S, N)
        The measured position of each seek over its samples ``k = 0..N-1`` (tracks,
        relative to the seek's start track: the target is 1).
    ideal : array_like, shape (N,)
        The ideal model's response (eq. 9), drawn dashed.
    window : float
        The settling band's half-width (tracks), shaded around 1 track.
    title : str or None
        A title above the axes (wrapped); None: none (the pipeline's figures).
    highlight : dict or None
        ``{seek number: trajectory of shape (N,)}``: seeks drawn in colour, each labelled
        with its number; None: none.
    show_all : bool
        Draw every seek in grey (one rasterised collection) under the average.
    dt : float
        Sample time (seconds), stated in the x label in microseconds.

    Returns
    -------
    matplotlib.figure.Figure
        Position (tracks, y from -0.1 to 1.35) against the sample.
    """
    y = np.asarray(y)
    k = np.arange(y.shape[1])
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    if show_all:
        # one collection, rasterised in vector outputs: 1000 seeks draw in a fraction of the time
        from matplotlib.collections import LineCollection

        segments = np.stack((np.broadcast_to(k, y.shape), y), axis=-1)
        ax.add_collection(
            LineCollection(
                segments,
                colors="0.75",
                linewidths=0.3,
                alpha=0.35,
                label="individual seeks",
                rasterized=True,
            )
        )
    ax.plot(k, ideal, "k--", lw=1.5, label="simulated, ideal model")
    ax.plot(k, y.mean(axis=0), "C0", lw=2, label=f"average of {y.shape[0]} seeks")
    for n, (seek, yi) in enumerate((highlight or {}).items()):
        ax.plot(k, yi, color=f"C{n + 1}", lw=1.2, label=f"seek {seek}")
    ax.axhspan(
        1 - window,
        1 + window,
        color="C2",
        alpha=0.12,
        label=f"settling band $\\pm${window:g} track",
    )
    ax.axhline(1 - window, color="C2", lw=0.6)
    ax.axhline(1 + window, color="C2", lw=0.6)
    ax.set_xlabel(f"sample $k$ (T = {dt * 1e6:.4g} $\\mu$s)")
    ax.set_ylabel("position (tracks)")
    ax.set_ylim(-0.1, 1.35)
    ax.legend(loc="lower right", ncol=2)
    _title(ax, title)
    fig.tight_layout()
    return fig


@styled
def fig_theta(theta, n, title=None):
    """Parameter estimates at the end of each seek (Figs. 9, 12); ``n`` poles.

    Parameters
    ----------
    theta : array_like, shape (S, n + m + 1)
        ``theta_hat(i, k_f)`` of each seek, ``[a_1..a_n, b_0..b_m]`` (eq. 13); the number
        of zeros ``m`` is taken from its width.
    n : int
        Number of poles: the first ``n`` columns (the ``a_i``) are drawn on the top axes,
        the rest (the ``b_i``) on the bottom axes.
    title : str or None
        A title above the top axes (wrapped); None: none (the pipeline's figures).

    Returns
    -------
    matplotlib.figure.Figure
    """
    theta = np.asarray(theta)
    m = theta.shape[1] - n - 1
    labels = theta_labels(n, m)
    seeks = np.arange(1, theta.shape[0] + 1)
    fig, (aa, ab) = plt.subplots(2, 1, figsize=(7.4, 5.0), sharex=True)
    for j in range(n):
        aa.plot(seeks, theta[:, j], lw=0.8, label=labels[j])
    for j in range(n, theta.shape[1]):
        ab.plot(seeks, theta[:, j], lw=0.8, label=labels[j])
    aa.set_ylabel(r"$\hat a_i(i, k_f)$ (dimensionless)")
    ab.set_ylabel(r"$\hat b_i(i, k_f)$ (dimensionless)")
    ab.set_xlabel("seek number")
    # beside the axes, never over the estimates
    for ax in (aa, ab):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    _title(aa, title)
    fig.tight_layout()
    return fig


@styled
def fig_identified_vs_true(freqs_hz, H_true, models, title=None):
    """Diagnostic: final RLS models of each variant vs the true closed loop.

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        Frequencies (Hz, positive: a log axis).
    H_true : array_like of complex, shape (F,)
        The true closed loop's frequency response (labelled as that of the last track).
    models : dict
        ``{legend label: frequency response of shape (F,)}``, one per model.
    title : str or None
        A title above the magnitude axes (wrapped); None: none.

    Returns
    -------
    matplotlib.figure.Figure
        Magnitude (dB, drawn from -40 to 30 dB) and unwrapped phase (degrees).
    """
    fig, (am, ap) = plt.subplots(2, 1, figsize=(6.5, 5.0), sharex=True)
    am.semilogx(freqs_hz, _db(H_true), "k", lw=2, label="true closed loop (last track)")
    ap.semilogx(freqs_hz, np.degrees(np.unwrap(np.angle(H_true))), "k", lw=2)
    for n, (name, Hm) in enumerate(models.items()):
        am.semilogx(freqs_hz, _db(Hm), f"C{n}", lw=1.1, label=name)
        ap.semilogx(freqs_hz, np.degrees(np.unwrap(np.angle(Hm))), f"C{n}", lw=1.1)
    am.set_ylabel("magnitude (dB)")
    ap.set_ylabel("phase (deg)")
    ap.set_xlabel("frequency (Hz)")
    am.set_ylim(-40, 30)
    am.legend(loc="lower left")
    _title(am, title)
    fig.tight_layout()
    return fig


@styled
def fig_longrun(blocks, ideal: int):
    """Long runs in blocks (Fig. S6): mean t_s (+- std) and the seeks slower than ideal + 1.

    Parameters
    ----------
    blocks : pandas.DataFrame
        The long-run table (:func:`adaptive_inverse.studies.fidelity.block_summary`'s
        rows): one row per run and block, ``variant`` naming the run (a variant, or a
        variant with ``_leak`` for leakage), ``first_seek``, ``last_seek`` (the block
        is drawn at their midpoint), ``mean`` and ``std`` of ``t_s`` (samples) and
        ``slower_than_ideal_plus_1`` (seeks).
    ideal : int
        The ideal settling time (samples), drawn dashed; the bottom axes' label states
        ``ideal + 1``.

    Returns
    -------
    matplotlib.figure.Figure
        Mean ``t_s`` per block with its std as error bars (top), and the count of seeks
        slower than ``ideal + 1`` per block (bottom), one line per run.
    """
    from ..config.variants import VARIANT_LABELS

    fig, (at, an) = plt.subplots(2, 1, figsize=(8.0, 5.6), sharex=True)
    for n, (name, rows) in enumerate(blocks.groupby("variant", sort=False)):
        base = name.removesuffix("_leak")
        label = VARIANT_LABELS.get(base, base) + (
            ", with leakage" if name.endswith("_leak") else ""
        )
        mid = 0.5 * (rows["first_seek"] + rows["last_seek"])
        at.errorbar(
            mid,
            rows["mean"],
            yerr=rows["std"],
            color=f"C{n}",
            marker="o",
            ms=3,
            lw=1,
            capsize=2,
            label=label,
        )
        an.plot(mid, rows["slower_than_ideal_plus_1"], color=f"C{n}", marker="o", ms=3, lw=1)
    at.axhline(ideal, color="k", ls="--", lw=1, label=f"ideal ({ideal} samples)")
    at.set_ylabel("$t_s$ per block, mean $\\pm$ std (samples)")
    an.set_ylabel(f"seeks with $t_s > {ideal + 1}$ per block")
    an.set_xlabel("seek number (block centre)")
    handles, labels = at.get_legend_handles_labels()  # below the panels, never over the blocks
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


#: How the sweep figures name a swept key (with its unit).
#: A swept key's name in words (the axis label, the paper's captions) and whether its axis is
#: logarithmic; a key not listed is shown as itself.
SWEEP_AXES = {
    "prefilter.corner_hz": ("prefilter corner frequency (Hz)", True),
    "trajectory.d": ("trajectory half-length $d$ (samples)", False),
    "inverse.taylor_order": ("Taylor order $m_T$", False),
    "inverse.method": ("NMP inverse", False),
    "covariance_reset.seek": ("covariance reset seek", True),
    "rls.forgetting": ("forgetting factor $\\lambda$", False),
    "settling.window": ("settling band half-width $w$ (track)", True),
    "seeks.kf": ("seek length $k_f$ (samples)", False),
}


@styled
def fig_sweep(table, key: str, values, startup_seeks: int, name: str = ""):
    """A sweep (Fig. W): mean t_s against the swept value, start-up and steady state.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`adaptive_inverse.studies.sweeps.sweep_summary`'s table, in the order of
        ``values``: ``value`` (the value's label), ``variant``, ``startup_mean``,
        ``startup_spread``, ``steady_mean``, ``steady_spread`` (samples; the spreads, over
        the seeds, are the error bars). A non-numeric sweep needs every variant at every
        value.
    key : str
        The swept config key (``"prefilter.corner_hz"``): its axis label and scale are
        :data:`SWEEP_AXES`'s (the key itself, linear, if not listed).
    values : sequence
        The swept values, one per distinct ``table["value"]`` in its order (another
        count raises ``ValueError``). Numbers are placed at their value (on a log axis
        where :data:`SWEEP_AXES` says so and all are positive); otherwise the values are
        evenly spaced, labelled as text.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up (named in the panels' titles only).
    name : str
        The sweep's name; not used (the figure does not show it).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, start-up and steady state, one line per variant.
    """
    from ..config.variants import VARIANT_LABELS

    xlabel, log_x = SWEEP_AXES.get(key, (key, False))
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
    x_of = dict(zip(table["value"].drop_duplicates(), values, strict=True))
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.9), sharey=True)
    phases = (
        ("startup", f"start-up (seeks 1-{startup_seeks})"),
        ("steady", f"steady state (seeks {startup_seeks + 1}-)"),
    )
    for ax, (phase, title) in zip(axes, phases, strict=True):
        for n, (variant, rows) in enumerate(table.groupby("variant", sort=False)):
            x = [x_of[v] for v in rows["value"]] if numeric else np.arange(len(rows))
            ax.errorbar(
                x,
                rows[f"{phase}_mean"],
                yerr=rows[f"{phase}_spread"],
                color=f"C{n}",
                marker="o",
                ms=4,
                lw=1,
                capsize=3,
                label=VARIANT_LABELS.get(variant, variant),
            )
        if numeric and log_x and min(values) > 0:
            ax.set_xscale("log")
            ax.set_xticks(values)
            ax.set_xticklabels([f"{v:g}" for v in values])
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        elif numeric:
            ax.set_xticks(values)
            ax.set_xticklabels([f"{v:g}" for v in values])
        else:
            ax.set_xticks(np.arange(len(values)))
            ax.set_xticklabels([str(v) for v in values])
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("mean settling time $t_s$ (samples)")
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.16, 1, 1))
    return fig


@styled
def fig_nmp_tracking(tracks: dict, true_count: int):
    """Fig. S8: per seek, the NMP zeros of each adaptive estimate and how far the true NMP
    zeros are from the estimate's nearest zeros.

    Parameters
    ----------
    tracks : dict
        ``{variant: record}``, each record
        :func:`adaptive_inverse.studies.fidelity.nmp_tracking`'s: arrays ``n_nmp`` (the
        estimate's NMP zeros after each seek; drawn offset by 0.08 per variant so that
        the variants do not hide one another) and ``distance`` (drawn on a log axis,
        floored at 1e-6).
    true_count : int
        The true loop's number of NMP zeros, drawn dashed.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..config.variants import VARIANT_LABELS

    fig, (ac, ad) = plt.subplots(2, 1, figsize=(8.0, 5.6), sharex=True)
    for n, (variant, t) in enumerate(tracks.items()):
        seek = np.arange(1, t["n_nmp"].size + 1)
        label = VARIANT_LABELS.get(variant, variant)
        ac.plot(seek, t["n_nmp"] + 0.08 * (n - 1), ".", ms=2, color=f"C{n + 1}", label=label)
        ad.semilogy(seek, np.maximum(t["distance"], 1e-6), lw=0.8, color=f"C{n + 1}")
    ac.axhline(true_count, color="k", ls="--", lw=1, label=f"true loop ({true_count})")
    ac.set_ylabel("NMP zeros of the estimate")
    top = max(int(t["n_nmp"].max()) for t in tracks.values()) if tracks else true_count
    ac.set_yticks(range(0, max(top, true_count) + 1))
    handles, labels = ac.get_legend_handles_labels()  # below the panels, never over the zeros
    fig.legend(
        handles, labels, loc="lower center", ncol=2, fontsize=7, markerscale=4, frameon=False
    )
    ad.set_ylabel("true NMP zeros to the\nestimate's nearest zero")
    ad.set_xlabel("seek number (estimate after the seek)")
    for ax in (ac, ad):
        ax.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


@styled
def fig_population(table, variants, tracks_per_surface: int, startup_seeks: int):
    """Fig. S9: a population of drives -- the distribution over the drives of the mean
    settling time (all seeks; dashed: the steady state) and of the worst steady-state seek
    per variant (ECDFs), and of the servo-track-writer time each adaptive variant saves
    per surface (histogram).

    Parameters
    ----------
    table : pandas.DataFrame
        The per-drive table (:func:`adaptive_inverse.studies.population.population_table`),
        one row per drive: ``{v}_mean``, ``{v}_steady_mean``, ``{v}_steady_worst``
        (samples) of each variant ``v`` and ``saved_s_per_surface_{v}`` (seconds) of each
        variant but ``nonadaptive``.
    variants : sequence of str
        The variants to draw, in order (their colours); ``nonadaptive`` is left out of
        the histogram.
    tracks_per_surface : int
        Seeks per surface: named in the histogram's x label only.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up: named in the worst seek's x label
        only.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: the ECDFs of the mean and of the worst steady-state settling time,
        and the histogram of the time saved.
    """
    from ..config.variants import VARIANT_LABELS

    D = len(table)
    fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.9))
    frac = np.arange(1, D + 1) / D
    for n, v in enumerate(variants):
        label = VARIANT_LABELS.get(v, v)
        axes[0].step(
            np.sort(table[f"{v}_mean"]),
            frac,
            where="post",
            color=f"C{n}",
            lw=1.2,
            label=f"{label}: all seeks",
        )
        axes[0].step(
            np.sort(table[f"{v}_steady_mean"]),
            frac,
            where="post",
            color=f"C{n}",
            lw=0.9,
            ls="--",
            label=f"{label}: steady state",
        )
        axes[1].step(np.sort(table[f"{v}_steady_worst"]), frac, where="post", color=f"C{n}", lw=1.2)
    axes[0].set_xlabel("mean $t_s$ of the drive (samples)")
    axes[0].set_title("mean settling time per drive", fontsize=9)
    axes[1].set_xlabel(f"worst $t_s$ of the drive, seeks {startup_seeks + 1}- (samples)")
    axes[1].set_title("worst steady-state seek per drive", fontsize=9)
    for ax in axes[:2]:
        ax.grid(alpha=0.3)
        ax.set_ylim(0, 1.02)
    axes[0].set_ylabel("fraction of drives")
    ax = axes[2]
    for n, v in enumerate(variants):
        if v == "nonadaptive":
            continue
        ax.hist(
            table[f"saved_s_per_surface_{v}"],
            bins=min(40, max(5, D // 8)),
            color=f"C{n}",
            alpha=0.6,
        )
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel(f"time saved per surface of {tracks_per_surface:,} seeks (s)")
    ax.set_ylabel("drives")
    ax.set_title("settling time saved against the fixed inverse", fontsize=9)
    ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    return fig


@styled
def fig_mechanism(freqs_hz, ratio, run, window: float, ideal: int, title: str | None = None):
    """Fig. S1: the seek loop over the identified loop (magnitude and phase), and the
    noise-free errors of one encoder period of fixed-inverse seeks, coloured by the
    encoder gain, against the settling band.

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        Frequencies (Hz, positive: a log axis).
    ratio : array_like of complex, shape (F,)
        ``L_seek / L_id`` at ``freqs_hz``
        (:func:`adaptive_inverse.studies.mechanism.loop_ratio`): drawn as its magnitude's
        deviation from 1 (percent) and its phase (degrees).
    run : SeekRun
        The noise-free seeks (:func:`adaptive_inverse.studies.mechanism.noise_free_period`):
        its ``y`` (tracks) is drawn as the error ``y - 1``, coloured by its
        ``encoder_gain``.
    window : float
        The settling band's half-width (tracks); the error axis spans ``+-3 window``.
    ideal : int
        The ideal settling time (samples), drawn dashed.
    title : str or None
        The figure's title; None: none.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.5, 3.6))
    a1.semilogx(freqs_hz, 100 * (np.abs(ratio) - 1), "C0", label="magnitude (%)")
    a1.semilogx(freqs_hz, np.degrees(np.angle(ratio)), "C1--", label="phase (deg)")
    a1.axhline(0, color="k", lw=0.6)
    a1.set_xlabel("frequency (Hz)")
    a1.set_ylabel("$L_{seek}/L_{id}$: % and deg")
    a1.set_title("seek loop over the identified loop", fontsize=9)
    a1.legend(loc="lower right")
    k = np.arange(run.y.shape[1])
    gains = np.asarray(run.encoder_gain)
    norm = plt.Normalize(gains.min(), gains.max() if gains.max() > gains.min() else gains.min() + 1)
    cmap = plt.get_cmap("viridis")
    for yi, g in zip(run.y, gains, strict=True):
        a2.plot(k, yi - 1.0, color=cmap(norm(g)), lw=0.8)
    a2.axhspan(-window, window, color="C2", alpha=0.12, label=f"settling band $\\pm${window:g}")
    a2.axvline(ideal, color="k", ls="--", lw=1, label=f"ideal $t_s$ = {ideal}")
    a2.set_ylim(-3 * window, 3 * window)
    a2.set_xlabel("sample $k$")
    a2.set_ylabel("error $y - 1$ (track)")
    a2.set_title("noise-free seeks, fixed inverse, one encoder period", fontsize=9)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=a2, label="encoder gain $k(x)$")
    a2.legend(loc="lower right", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


@styled
def fig_loop_suite(table, ideal_label: str = "ideal $t_s$ of the fit"):
    """Fig. S10: the loop suite -- per loop, the steady-state mean settling time of each
    variant (bars; the whiskers: the spread over the seeds) against the ideal of the loop's
    fit (a tick), without and with the paper drive's STW effects (one panel each).

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`adaptive_inverse.pipeline.loop_suite.suite_table`'s rows of one corner, one
        per loop, STW setting and variant: ``loop``, ``stw_effects`` (``stw_off``,
        ``stw_on``: a panel each, in order of appearance), ``variant``, ``steady_mean``,
        ``steady_spread`` and ``ideal`` (samples; the ideal is read from the first
        variant's row).
    ideal_label : str
        The legend label of the ideal's ticks.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..config.variants import VARIANT_LABELS

    settings = list(dict.fromkeys(table["stw_effects"]))
    variants = list(dict.fromkeys(table["variant"]))
    loops = list(dict.fromkeys(table["loop"]))
    fig, axes = plt.subplots(
        len(settings), 1, figsize=(10.0, 2.9 * len(settings) + 0.9), squeeze=False
    )
    width = 0.8 / len(variants)
    x = np.arange(len(loops))
    titles = {
        "stw_off": "without the paper drive's STW effects (generic STW)",
        "stw_on": "with the paper drive's pivot friction and structural mode",
    }
    for ax, stw in zip(axes[:, 0], settings, strict=True):
        part = table[table["stw_effects"] == stw].set_index(["loop", "variant"])
        for n, v in enumerate(variants):
            mean = [part.loc[(lp, v), "steady_mean"] for lp in loops]
            spread = [part.loc[(lp, v), "steady_spread"] for lp in loops]
            ax.bar(
                x + (n - (len(variants) - 1) / 2) * width,
                mean,
                width,
                yerr=spread,
                color=f"C{n}",
                label=VARIANT_LABELS.get(v, v),
                error_kw={"lw": 0.8},
            )
        ideal = [part.loc[(lp, variants[0]), "ideal"] for lp in loops]
        ax.hlines(ideal, x - 0.42, x + 0.42, color="k", lw=1.2, zorder=3, label=ideal_label)
        ax.set_xticks(x, loops, fontsize=8)
        ax.set_ylabel("steady-state mean $t_s$ (samples)")
        ax.set_title(titles.get(stw, stw), fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig
