"""Fig. S7: the NMP inverses compared (kept apart from :mod:`.figures`, which the
workflow's other figure rules use, because it runs the inverses and the seek module's
ideal response: a change there reruns only this figure)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .figures import styled

__all__ = ["fig_inverse_comparison"]


@styled
def fig_inverse_comparison(B, A, dt: float, settings):
    """Fig. S7: each NMP inverse on the noise-free model: its ideal response (eq. 9 for
    Taylor) and the magnitude and phase of ``T = H H_inv`` with its delay removed.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator coefficients of the model (the fitted one, noise-free).
    dt : float
        Sample time (seconds): the frequencies of ``T`` are
        :data:`adaptive_inverse.method.nmp_inverses.OMEGA` ``/ (2 pi dt)`` (Hz).
    settings : SeekSettings
        The seek settings (:class:`adaptive_inverse.stw.seeks.SeekSettings`): each method
        is run with its trajectory (``d``) and seek length (``kf``); ``window`` is the
        settling band drawn (tracks).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: the ideal responses over samples 0..20 (tracks), the magnitude of
        ``T`` and its phase (degrees), one line per method
        (:func:`adaptive_inverse.method.nmp_inverses.compared`).
    """
    from ..method.nmp_inverses import OMEGA, compared

    fig, (ay, am, ap) = plt.subplots(1, 3, figsize=(10.5, 3.4))
    f_hz = OMEGA / (2 * np.pi * dt)
    k = np.arange(settings.kf + 1)
    styles = {"zpetc": "--", "zmetc": "-.", "npz_ignore": ":"}
    window = settings.window
    for n, (method, _, label, _, y, T) in enumerate(compared(B, A, settings)):
        ls = styles.get(method, "-")
        # NPZ-ignore can coincide with the zero-order Taylor inverse (the paper's): open
        # markers on top keep it visible where the two lines are one
        marks = (
            {"marker": "o", "mfc": "none", "ms": 4, "zorder": 5} if method == "npz_ignore" else {}
        )
        every = max(f_hz.size // 12, 1)
        ay.plot(k, y, ls, color=f"C{n}", lw=1.2, label=label, **marks)
        am.plot(f_hz, np.abs(T), ls, color=f"C{n}", lw=1.2, markevery=every, **marks)
        ap.plot(
            f_hz,
            np.degrees(np.unwrap(np.angle(T))),
            ls,
            color=f"C{n}",
            lw=1.2,
            markevery=every,
            **marks,
        )
    ay.axhspan(
        1 - window, 1 + window, color="tab:green", alpha=0.12, label=f"$\\pm${window:g} track"
    )
    ay.set(xlim=(0, 20), xlabel="sample $k$", ylabel="position (tracks)")
    ay.set_title("ideal response to $y_d$", fontsize=9)
    ay.legend(fontsize=6, loc="lower right")
    am.set(xlabel="frequency (Hz)", ylabel="$|T|$", title="magnitude of $T = H H_{inv}$")
    ap.set(xlabel="frequency (Hz)", ylabel="phase of $T$, delay removed (deg)", title="phase")
    for ax in (am, ap):
        ax.title.set_fontsize(9)
        ax.grid(alpha=0.3)
    ay.grid(alpha=0.3)
    fig.tight_layout()
    return fig
