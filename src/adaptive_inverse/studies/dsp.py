"""On a drive's DSP: the adaptive inverse's arithmetic counted, per sample and per seek.

The paper favours the method as "computationally simple, lending itself to implementation on
low-cost HDD digital signal processors" and schedules it around the real-time loop (Fig. 7):
the prefiltered ``r`` and ``y`` are cached during seek ``i``, ``theta_hat`` is computed from the
cache after it, and the inverse is recomputed once and held over seek ``i + 1``.  This module
counts what each piece costs -- multiply-accumulates (MAC), divisions, square roots and memory
words -- as functions of the orders ``n``, ``m``, the seek length ``k_f``, the prefilter order and
the inverse's structure, and prices them on a stated reference DSP (:data:`REFERENCE_DSP`).

Counting conventions (each a DSP's, and each tested against an instrumented implementation in
``tests/studies/test_dsp.py``):

* a multiply and an add that follow it are one MAC; a lone multiply or add is one MAC too;
* a direct-form-II-transposed biquad is 5 MAC per sample (its leading coefficient is 1);
* the covariance form, eq. (14)-(16), keeps the symmetric ``P`` as its upper triangle;
* the square-root form is one Householder QR of the stacked ``[R, R theta; Phi, Y]`` per seek
  (:func:`adaptive_inverse.method.rls.rls_seek_update`) and a back substitution;
* the inverse's recomputation is the roots of ``B_hat`` (the QR algorithm on the companion
  matrix, ~10 m^3 MAC: an estimate, as its iteration count depends on the data), the NMP
  split (``|z|^2`` against 1, no square root), the two factors' coefficients, the Taylor
  coefficients and the DC normalisation of eq. (8).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial

import numpy as np

from ..method.fixed_point import WORDS, Saturation, frac_bits, quantize, scaling, to_float

__all__ = [
    "DSP_FORMS",
    "EXTENSION_VARIANTS",
    "FIXED_POINT_FORMS",
    "FLOATS",
    "PARTS",
    "PRECISIONS",
    "REFERENCE_DSP",
    "REGRESSORS",
    "Piece",
    "biquads",
    "budget",
    "cache_cost",
    "cost_table",
    "covariance_rls_cost",
    "extension_pieces",
    "extension_row",
    "extension_table",
    "fixed_covariance_cost",
    "householder_cost",
    "inverse_filter_cost",
    "inverse_update_cost",
    "online_d_cost",
    "precision_table",
    "prefilter_cost",
    "regressor_rls",
    "run_summary",
    "square_root_rls_cost",
    "stored_coefficients",
    "ud_rls_cost",
]

#: The reference DSP the cycles are priced on: a 200 MHz core with one single-cycle MAC unit,
#: divisions and square roots by iteration (a Newton-Raphson reciprocal or root from a table
#: seed, about 20 and 30 cycles): the class of a drive's servo DSP (e.g. a TI C28x or an ARM
#: Cortex-M4F servo core at 150-300 MHz), without assuming a vector unit.
REFERENCE_DSP = {"name": "200 MHz single-MAC DSP", "clock_hz": 200e6, "division": 20, "sqrt": 30}

PARTS = ("real time, per sample", "per seek")


@dataclass(frozen=True)
class Piece:
    """One piece of the adaptive inverse's arithmetic: per sample (inside the sample period)
    or per seek (between seeks, from the cached data).

    Attributes
    ----------
    piece : str
        What it is (the table's row name, with the paper's equation or figure).
    part : str
        When it runs: one of :data:`PARTS` (``PARTS[0]`` per sample, ``PARTS[1]`` per seek).
    macs : int
        Multiply-accumulates per sample (real-time part) or per seek (per-seek part).
    divisions : int
        Divisions, in the same unit.
    square_roots : int
        Square roots, in the same unit.
    words : int
        Memory words it keeps (coefficients, states, cached data).
    note : str
        How the counts are made up.
    """

    piece: str
    part: str
    macs: int
    divisions: int
    square_roots: int
    words: int
    note: str

    def cycles(self, dsp: dict = REFERENCE_DSP) -> int:
        """Cycles on ``dsp`` (:data:`REFERENCE_DSP`'s keys): one per MAC, ``dsp["division"]``
        per division and ``dsp["sqrt"]`` per square root."""
        return int(self.macs + dsp["division"] * self.divisions + dsp["sqrt"] * self.square_roots)


def biquads(order: int) -> int:
    """Second-order sections of an ``order``-th order prefilter (a first-order one if odd).

    Parameters
    ----------
    order : int
        The prefilter's order.

    Returns
    -------
    int
        ``ceil(order / 2)``; a first-order section counts as one.
    """
    return (order + 1) // 2


def prefilter_cost(order: int) -> Piece:
    """Both prefilters (on ``r`` and on ``y``), per sample: 5 MAC per biquad and signal.

    Parameters
    ----------
    order : int
        The prefilter's order (Section V-B; config ``prefilter.order``).

    Returns
    -------
    Piece
        Real-time: ``10 s`` MAC and ``14 s`` words (5 coefficients and 2 states per
        section and signal), ``s`` = :func:`biquads` of ``order``.
    """
    s = biquads(order)
    return Piece(
        "prefilters on r and y (Section V-B)",
        PARTS[0],
        macs=2 * 5 * s,
        divisions=0,
        square_roots=0,
        words=2 * s * (5 + 2),
        note=f"{s} second-order section(s) per signal, direct form II transposed",
    )


def cache_cost(kf: int) -> Piece:
    """The cache of the prefiltered ``r`` and ``y`` over the seek (Fig. 7): two stores per
    sample; the regressors ``phi(i, j)`` are read from it, not built.

    Parameters
    ----------
    kf : int
        The seek's last sample ``k_f`` (a seek has ``k_f + 1`` samples).

    Returns
    -------
    Piece
        Real-time: no arithmetic, ``2 (k_f + 1)`` words.
    """
    return Piece(
        "cache of prefiltered r and y (Fig. 7)",
        PARTS[0],
        macs=0,
        divisions=0,
        square_roots=0,
        words=2 * (kf + 1),
        note="two stores per sample; phi(i, j) is a window of the cache",
    )


def inverse_filter_cost(n: int, m_m: int, taylor_order: int) -> Piece:
    """The held inverse, eq. (8), per sample: numerator ``A alpha`` (``n + m_T + 1`` taps) and
    the recursive part ``B_m`` (``m_m`` taps; its leading coefficient scaled out).

    Parameters
    ----------
    n : int
        Poles of the model (the degree of ``A``).
    m_m : int
        Minimum-phase zeros (the degree of ``B_m``).
    taylor_order : int
        The Taylor order ``m_T`` of eq. (8) (0 without NMP zeros).

    Returns
    -------
    Piece
        Real-time: ``n + m_T + 1 + m_m`` MAC, twice as many words (coefficients and states).
    """
    taps = n + taylor_order + 1
    return Piece(
        "held inverse filter (eq. 8)",
        PARTS[0],
        macs=taps + m_m,
        divisions=0,
        square_roots=0,
        words=2 * (taps + m_m),
        note=f"{taps} feed-forward and {m_m} feedback taps, coefficients and states",
    )


def covariance_rls_cost(p: int, rows: int, forgetting: bool = False) -> Piece:
    """Eq. (14)-(16) over ``rows`` cached samples, ``p`` parameters, ``P`` symmetric:
    ``P phi`` (p^2), ``phi^T P phi`` (p), the error (p), the gain (1 division, p), the
    estimate (p) and ``P - K (P phi)^T`` on the upper triangle (p(p+1)/2); with forgetting,
    ``/lambda`` on the triangle (p(p+1)/2) and one division more.

    Parameters
    ----------
    p : int
        Parameters of the estimate, ``n + m + 1``.
    rows : int
        Cached samples the RLS runs over per seek.
    forgetting : bool
        Whether a forgetting factor ``lambda != 1`` scales ``P``.

    Returns
    -------
    Piece
        Per seek: ``rows`` times the per-sample MAC and divisions; ``p(p+1)/2 + 3p`` words.
    """
    tri = p * (p + 1) // 2
    per = p * p + 4 * p + tri + (tri if forgetting else 0)
    return Piece(
        "RLS, covariance form (eq. 14-16)",
        PARTS[1],
        macs=rows * per,
        divisions=rows * (2 if forgetting else 1),
        square_roots=0,
        words=tri + 3 * p,
        note=f"{rows} samples x ({per} MAC, {2 if forgetting else 1} division)",
    )


def fixed_covariance_cost(p: int, rows: int) -> Piece:
    """Eq. (14)-(15) with ``P`` held (the paper's fixed covariance matrices): ``P phi`` (p^2),
    ``phi^T P phi`` (p), the error (p), the gain (1 division, p), the estimate (p); no eq. (16).
    The held ``P`` (its upper triangle) is stored once.

    Parameters
    ----------
    p : int
        Parameters of the estimate, ``n + m + 1``.
    rows : int
        Cached samples the RLS runs over per seek.

    Returns
    -------
    Piece
        Per seek: ``rows (p^2 + 4p)`` MAC, ``rows`` divisions, ``p(p+1)/2 + 3p`` words.
    """
    per = p * p + 4 * p
    return Piece(
        "RLS, fixed covariance (eq. 14-15, P held)",
        PARTS[1],
        macs=rows * per,
        divisions=rows,
        square_roots=0,
        words=p * (p + 1) // 2 + 3 * p,
        note=f"{rows} samples x ({per} MAC, 1 division); P stored after the reset seek",
    )


def ud_rls_cost(p: int, rows: int, forgetting: bool = False) -> Piece:
    """Bierman's UD update (:func:`adaptive_inverse.method.rls.ud_step`) over ``rows`` samples:
    ``f = U^T phi`` (p(p-1)/2), ``v = D f`` (p), per column ``j`` the running ``alpha`` (1),
    ``lambda = -f_j/beta`` (1 division), ``D_j beta/alpha`` (1 division, 1 MAC) and 2 MAC per
    entry above the diagonal (p(p-1)), the error (p) and the estimate (1 division, p); with
    forgetting ``D / lambda`` (p).

    Parameters
    ----------
    p : int
        Parameters of the estimate, ``n + m + 1``.
    rows : int
        Cached samples the RLS runs over per seek.
    forgetting : bool
        Whether a forgetting factor ``lambda != 1`` scales ``D`` (p MAC and one division
        more per sample).

    Returns
    -------
    Piece
        Per seek: ``rows`` times the per-sample MAC and divisions, no square roots;
        ``p(p+1)/2 + 3p`` words.
    """
    per = p * (p - 1) // 2 + p + p + p + p * (p - 1) + p + p + (p if forgetting else 0)
    divs = 1 + 2 * (p - 1) + 1 + (1 if forgetting else 0)  # D_0, per column 2, the error
    return Piece(
        "RLS, UD factorisation (Bierman)",
        PARTS[1],
        macs=rows * per,
        divisions=rows * divs,
        square_roots=0,
        words=p * (p + 1) // 2 + 3 * p,
        note=f"{rows} samples x ({per} MAC, {divs} divisions), no square roots",
    )


def householder_cost(a: int, b: int) -> tuple[int, int, int]:
    """(MAC, divisions, square roots) of a Householder QR of an ``a x b`` matrix (``a >= b``),
    R only: per column ``k`` its norm (a - k MAC, 1 square root), the reflector (1 division,
    a - k MAC) and its application to the ``b - k - 1`` columns on its right (2 (a - k) MAC
    each).

    Parameters
    ----------
    a : int
        Rows of the matrix.
    b : int
        Columns of the matrix (``a >= b``); ``min(a - 1, b)`` reflectors are applied.

    Returns
    -------
    macs, divisions, square_roots : int
        The counts of the whole factorisation.
    """
    macs = divs = roots = 0
    for k in range(min(a - 1, b)):
        rows = a - k
        macs += rows + rows + 2 * rows * (b - k - 1)
        divs += 1
        roots += 1
    return macs, divs, roots


def square_root_rls_cost(p: int, rows: int) -> Piece:
    """One Householder QR of the stacked ``(p + rows) x (p + 1)`` matrix
    (:func:`adaptive_inverse.method.rls.rls_seek_update`), ``R theta`` to stack it (p(p+1)/2) and
    the back substitution for ``theta`` (p(p-1)/2 MAC, p divisions).

    Parameters
    ----------
    p : int
        Parameters of the estimate, ``n + m + 1``.
    rows : int
        Cached samples stacked under ``[R, R theta]`` per seek.

    Returns
    -------
    Piece
        Per seek: the QR's counts (:func:`householder_cost`) and the back substitution's;
        ``(p + rows)(p + 1)`` words.
    """
    macs, divs, roots = householder_cost(p + rows, p + 1)
    tri = p * (p + 1) // 2
    return Piece(
        "RLS, square-root form (one QR per seek)",
        PARTS[1],
        macs=macs + tri + p * (p - 1) // 2,
        divisions=divs + p,
        square_roots=roots,
        words=(p + rows) * (p + 1),
        note=f"Householder QR of {p + rows} x {p + 1}, back substitution",
    )


def inverse_update_cost(n: int, m: int, m_n: int, taylor_order: int) -> Piece:
    """The inverse recomputed from ``theta_hat`` once per seek (eq. 7-8).

    The roots of ``B_hat`` (~10 m^3 MAC, an estimate), the NMP split (2m), the two factors'
    coefficients from their zeros, the Taylor coefficients and the DC normalisation.

    Parameters
    ----------
    n : int
        Poles of the model.
    m : int
        Zeros of the model.
    m_n : int
        Its NMP zeros.
    taylor_order : int
        The Taylor order ``m_T`` of eq. (8) (0 without NMP zeros).

    Returns
    -------
    Piece
        Per seek: ``1 + m_T`` divisions, ``m^2 + 2 (n + m + 2)`` words.
    """
    m_m = m - m_n
    roots = 10 * m**3  # QR algorithm on the m x m companion matrix (an estimate)
    split = 2 * m  # |z|^2 against 1
    factors = 2 * (m_m * (m_m + 1) // 2 + m_n * (m_n + 1) // 2)  # polynomials from zeros
    taylor = (taylor_order + 1) * m_n  # alpha (order 0: 1 / B_n(0))
    norm = m_n + 1 + (n + 1) * (taylor_order + 1)  # B_n(1), A alpha
    return Piece(
        "inverse recomputed (eq. 7-8)",
        PARTS[1],
        macs=roots + split + factors + taylor + norm,
        divisions=1 + max(taylor_order, 0),
        square_roots=0,
        words=m * m + 2 * (n + m + 2),
        note=f"roots of a degree-{m} B (companion QR, ~10 m^3: an estimate), NMP split",
    )


def online_d_cost(n: int, m: int, kf: int, n_d: int, m_n: int = 0, taylor_order: int = 0) -> Piece:
    """The on-line choice of ``d`` (:mod:`adaptive_inverse.method.online_d`) per seek: for each of
    ``n_d`` candidates the estimate times its inverse run as one direct-form filter over the
    seek (numerator ``B (A alpha)``: ``m + n + m_T + 1`` taps; denominator ``A B_m``:
    ``n + m - m_n`` taps past its leading 1) on that ``d``'s ``y_d``, and the settling check
    (one comparison per sample); the cascade's coefficients once (two polynomial products).

    Parameters
    ----------
    n : int
        Poles of the model.
    m : int
        Zeros of the model.
    kf : int
        The seek's last sample ``k_f`` (``k_f + 1`` samples per candidate).
    n_d : int
        Candidate values of ``d`` (config ``online_d.d_values``).
    m_n : int
        NMP zeros of the model.
    taylor_order : int
        The Taylor order ``m_T`` of eq. (8) (0 without NMP zeros).

    Returns
    -------
    Piece
        Per seek: no divisions or square roots.
    """
    N = kf + 1
    ln = (m + 1) + (n + taylor_order + 1) - 1  # B (delayed) * (A alpha)
    ld = (n + 1) + (m - m_n + 1) - 1  # A * B_m
    per_candidate = N * (ln + ld - 1) + N
    cascade = (m + 1) * (n + taylor_order + 1) + (n + 1) * (m - m_n + 1)
    return Piece(
        "on-line choice of d (adaptive_online_d)",
        PARTS[1],
        macs=n_d * per_candidate + cascade,
        divisions=0,
        square_roots=0,
        words=ln + ld + 2 * N,
        note=f"{n_d} candidate d x {N} samples of a {ln}/{ld}-tap filter and the band check",
    )


def cost_table(
    n: int,
    m: int,
    kf: int,
    prefilter_order: int,
    m_n: int,
    taylor_order: int = 0,
    forgetting: bool = False,
    n_d: int = 0,
) -> list[Piece]:
    """Every piece of one adaptive seek with ``n`` poles, ``m`` zeros (``m_n`` NMP), a seek of
    ``k_f + 1`` samples and RLS over samples ``n..k_f`` (Section IV), in every RLS form; with
    ``n_d`` candidates the on-line choice of ``d`` as well.

    Parameters
    ----------
    n : int
        Poles of the model (config ``fit.n_poles``).
    m : int
        Zeros of the model (config ``fit.n_zeros``).
    kf : int
        The seek's last sample ``k_f``.
    prefilter_order : int
        The prefilter's order (Section V-B).
    m_n : int
        NMP zeros of the model (the inverse's structure).
    taylor_order : int
        The Taylor order ``m_T`` of eq. (8); used only with NMP zeros (``m_n > 0``).
    forgetting : bool
        Whether the RLS uses a forgetting factor (covariance and UD forms).
    n_d : int
        Candidate ``d`` of the on-line choice; 0 leaves it out.

    Returns
    -------
    list of Piece
        Prefilters, cache, held inverse, the covariance, UD, fixed-covariance and
        square-root RLS, the inverse's recomputation and, with ``n_d``, the choice of ``d``.
    """
    p = n + m + 1
    rows = kf + 1 - n
    return [
        prefilter_cost(prefilter_order),
        cache_cost(kf),
        inverse_filter_cost(n, m - m_n, taylor_order if m_n else 0),
        covariance_rls_cost(p, rows, forgetting),
        ud_rls_cost(p, rows, forgetting),
        fixed_covariance_cost(p, rows),
        square_root_rls_cost(p, rows),
        inverse_update_cost(n, m, m_n, taylor_order if m_n else 0),
        *([online_d_cost(n, m, kf, n_d, m_n, taylor_order if m_n else 0)] if n_d else []),
    ]


def budget(pieces: list[Piece], sample_time: float, kf: int, dsp: dict = REFERENCE_DSP):
    """Rows of the table: each piece with its cycles and their share of the budget it must fit
    in -- one sample period for the real-time part, one seek (``k_f + 1`` samples) for the
    per-seek part, which runs between seeks from the cache.

    Parameters
    ----------
    pieces : list of Piece
        The pieces (:func:`cost_table`).
    sample_time : float
        The sample time (seconds).
    kf : int
        The seek's last sample ``k_f``.
    dsp : dict
        The DSP the cycles are priced on (``clock_hz``, ``division``, ``sqrt``).

    Returns
    -------
    list of dict
        One row per piece: ``piece``, ``part``, ``macs``, ``divisions``, ``square_roots``,
        ``memory_words``, ``cycles``, ``budget_cycles``, ``budget_percent`` and ``note``.
    """
    per_sample = dsp["clock_hz"] * sample_time
    per_seek = per_sample * (kf + 1)
    rows = []
    for piece in pieces:
        cycles = piece.cycles(dsp)
        within = per_sample if piece.part == PARTS[0] else per_seek
        rows.append(
            {
                **{k: getattr(piece, k) for k in ("piece", "part", "macs", "divisions")},
                "square_roots": piece.square_roots,
                "memory_words": piece.words,
                "cycles": cycles,
                "budget_cycles": int(round(within)),
                "budget_percent": 100.0 * cycles / within,
                "note": piece.note,
            }
        )
    return rows


# --- precision: the RLS and the inverse's coefficients in float64, float32 and fixed point

#: Floating-point arithmetics of the RLS (and of the inverse's stored coefficients).
FLOATS = ("float64", "float32")
#: Every precision of the table: the floats and the fixed-point words
# (:data:`~adaptive_inverse.method.fixed_point.WORDS`).
PRECISIONS = (*FLOATS, *WORDS)
#: ``rls.form`` -> ``run_seeks(rls=...)``.
DSP_FORMS = {
    "square_root": "fast",
    "covariance": "reference",
    "ud": "ud",
    "fixed_covariance": "fixed",
}
#: The forms simulated in fixed point: eq. (14)-(16), and eq. (14)-(15) with ``P`` held.
FIXED_POINT_FORMS = ("covariance", "fixed_covariance")
REGRESSORS = ("absolute", "relative")


def _in_words(c, word) -> np.ndarray:
    """Coefficients stored in ``word`` with the binary point of their largest magnitude."""
    sat = Saturation(word)
    f = frac_bits(float(np.max(np.abs(c))), word)
    return to_float(quantize(c, f, sat), f)


def stored_coefficients(precision: str):
    """``coefficients(inverse) -> inverse`` for :func:`~adaptive_inverse.stw.seeks.run_seeks`: the
    inverse's
    ``num`` and ``den``, recomputed in float64 between seeks, stored in ``precision`` (float32,
    or a word with one binary point per vector); the filter of eq. (8) runs on them.  None:
    float64 as computed.

    Parameters
    ----------
    precision : str
        One of :data:`PRECISIONS`: ``float64``, ``float32`` or a word of
        :data:`adaptive_inverse.method.fixed_point.WORDS`.

    Returns
    -------
    callable or None
        ``coefficients(inverse)``: the inverse with ``num`` and ``den`` stored and its
        ``dc_gain`` recomputed from them; None for ``float64``.

    Raises
    ------
    ValueError
        If ``precision`` is not one of :data:`PRECISIONS`.
    """
    if precision == "float64":
        return None
    if precision == "float32":

        def store(c):
            return np.asarray(c, np.float32).astype(float)

    elif precision in WORDS:

        def store(c):
            return _in_words(c, WORDS[precision])

    else:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")

    def coefficients(inverse):
        num, den = store(inverse.num), store(inverse.den)
        return replace(inverse, num=num, den=den, dc_gain=float(num.sum() / den.sum()))

    return coefficients


def regressor_rls(rls: dict, regressor: str) -> dict:
    """The ``rls`` section with ``regressor``, and ``p0`` carried over as the same prior in the
    new unit (``P0 = p0 I`` in counts is ``p0 c^2 I`` in tracks, c counts per track).

    Parameters
    ----------
    rls : dict
        The config's ``rls`` section (``regressor``, ``p0``, ``counts_per_track``).
    regressor : str
        ``absolute`` or ``relative`` (:data:`REGRESSORS`); ``p0`` is multiplied by ``c^2``
        from absolute to relative and divided by it from relative to absolute.

    Returns
    -------
    dict
        A copy of ``rls`` with ``regressor`` and the converted ``p0``.
    """
    c2 = float(rls["counts_per_track"]) ** 2
    p0 = float(rls["p0"])
    if rls["regressor"] == "absolute" and regressor == "relative":
        p0 *= c2
    elif rls["regressor"] == "relative" and regressor == "absolute":
        p0 /= c2
    return {**rls, "regressor": regressor, "p0": p0}


def run_summary(run, startup_seeks: int) -> dict:
    """A run's steady state and start-up means, censored seeks, and its lost estimates (a
    non-finite ``theta_hat`` or one that could not be inverted); in fixed point also the
    values saturated and the updates lost (denominator not positive).

    Parameters
    ----------
    run : SeekRun
        The run (its ``meta["arithmetic"]`` in fixed point).
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up; the rest the steady state.

    Returns
    -------
    dict
        ``steady_mean``, ``startup_mean`` (samples), ``censored``, ``lost``,
        ``saturations`` and ``lost_updates`` (NaN in floating point).
    """
    ts = run.settling
    lost = ~np.isfinite(run.theta).all(axis=1) | np.asarray(run.inverse_failed, bool)
    arithmetic = run.meta.get("arithmetic", {})
    return {
        "steady_mean": float(ts[startup_seeks:].mean()),
        "startup_mean": float(ts[:startup_seeks].mean()),
        "censored": int(np.sum(run.censored)),
        "lost": int(lost.sum()),
        "saturations": arithmetic.get("saturations", np.nan),
        "lost_updates": arithmetic.get("lost_updates", np.nan),
    }


class _Recording:
    """``run_seeks(rls=...)`` factory of :class:`~adaptive_inverse.method.estimators.RangeRLS`
    that keeps its last
    estimator: the float64 run whose ranges scale the fixed-point words."""

    def __init__(self, hold: bool):
        self.hold, self.name, self.last = hold, "reference (ranges recorded)", None

    def __call__(self, n, m, **kw):
        from ..method.estimators import RangeRLS

        self.last = RangeRLS(n, m, hold=self.hold, **kw)
        return self.last


def _mean_row(runs, stopped, seeds) -> dict:
    keys = ("steady_mean", "startup_mean", "censored", "lost", "saturations", "lost_updates")
    ok = runs and not stopped
    return {
        **{k: float(np.mean([r[k] for r in runs])) if ok else np.nan for k in keys},
        "steady_spread": float(np.ptp([r["steady_mean"] for r in runs])) if ok else np.nan,
        "seeds": len(seeds),
        "runs_stopped": len(stopped),
        "first_stop": stopped[0].split(": ", 1)[-1] if stopped else "",
    }


def precision_table(
    run_cfg: dict, loop_file, model, seeds, startup_seeks: int, regressors=REGRESSORS
) -> list[dict]:
    """Form x precision x regressor: the variant of ``run_cfg`` (its rule's seek params) on
    ``seeds``, means over the seeds, and the steady state against float64 square-root with the
    same regressors.  The RLS runs in the precision and the inverse's coefficients are stored in
    it (:func:`stored_coefficients`).

    Fixed point (:mod:`~adaptive_inverse.method.fixed_point`): the forms of
    :data:`FIXED_POINT_FORMS`, each quantity's
    binary point from the float64 run of the same form on ``seeds[0]`` (its ranges recorded);
    the fixed covariance on every seed, the covariance form (its ``P`` update simulated sample by
    sample in integers, compiled: :mod:`~adaptive_inverse.method.fixed_point_compiled`) on
    ``seeds[0]`` only.  A run whose estimate becomes
    non-finite stops (``RunError``): it is counted in ``runs_stopped`` with the first message,
    and the row's means are NaN.

    Parameters
    ----------
    run_cfg : dict
        The run's params (its rule's seek params,
        :func:`~adaptive_inverse.stw.run_config.run_setup_from_config`);
        its ``rls`` section is converted to each regressor (:func:`regressor_rls`).
    loop_file : str or path-like
        The closed-loop file the plant is built on.
    model : tuple
        The fitted model ``(B, A)``.
    seeds : sequence of int
        The noise seeds.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up.
    regressors : iterable of str
        The regressors of the table (:data:`REGRESSORS`).

    Returns
    -------
    list of dict
        One row per form, precision and regressor: ``form``, ``precision``, ``regressor``,
        ``p0``, the means of :func:`run_summary` over the seeds, ``steady_spread`` (the
        range of the seeds' steady-state means), ``seeds``, ``runs_stopped``,
        ``first_stop``, ``format``, ``binary_points``, ``p_condition_log2`` and
        ``steady_vs_float64_square_root`` (samples).
    """
    from ..method.estimators import FixedPointRLS
    from ..stw.run_config import run_setup_from_config

    rows = []
    for regressor in regressors:
        cfg = {**run_cfg, "rls": regressor_rls(run_cfg["rls"], regressor)}
        plant, settings, variant = run_setup_from_config(cfg, loop_file)

        spec = partial(_spec, plant, variant, settings, model)
        recordings = {f: _Recording(hold=f == "fixed_covariance") for f in FIXED_POINT_FORMS}
        # the floats first, in one batch: the fixed-point forms' float64 run on seeds[0]
        # records the ranges that scale their words
        floats = {
            (form, precision): [
                spec(
                    seed,
                    recordings[form]
                    if precision == "float64" and form in FIXED_POINT_FORMS and j == 0
                    else rls,
                    precision,
                    precision,
                )
                for j, seed in enumerate(seeds)
            ]
            for form, rls in DSP_FORMS.items()
            for precision in FLOATS
        }
        done = _runs_or_stops(floats)
        scaled = {}  # form -> (ranges, condition) of its recorded run (None if it stopped)
        for form, recording in recordings.items():
            ranges = condition = None
            if not isinstance(done[form, "float64"][0], str):
                ranges = recording.last.ranges
                eig = np.linalg.eigvalsh(recording.last.state)
                condition = float(np.log2(eig.max() / eig.min())) if eig.min() > 0 else np.inf
            scaled[form] = (ranges, condition)
        words = {}
        for form in FIXED_POINT_FORMS:
            ranges, condition = scaled[form]
            for precision, word in WORDS.items():
                frac = scaling(ranges, word)
                factory = partial(FixedPointRLS, word=word, frac=frac, hold=recordings[form].hold)
                factory.name = f"{form} in {precision}"
                run_seeds = seeds if recordings[form].hold else seeds[:1]
                words[form, precision] = [spec(seed, factory, precision) for seed in run_seeds]
                scaled[form, precision] = {
                    "format": word.describe(),
                    "binary_points": " ".join(f"{k}:{v}" for k, v in frac.items()),
                    "p_condition_log2": condition,
                }
        done.update(_runs_or_stops(words))
        for form in DSP_FORMS:
            for precision in PRECISIONS:
                if (form, precision) not in done:  # a word, for a form not in fixed point
                    continue
                results = done[form, precision]
                runs = [run_summary(r, startup_seeks) for r in results if not isinstance(r, str)]
                stopped = [r for r in results if isinstance(r, str)]
                extra = scaled.get(
                    (form, precision),
                    {"format": precision, "binary_points": "", "p_condition_log2": np.nan},
                )
                rows.append(
                    {
                        "form": form,
                        "precision": precision,
                        "regressor": regressor,
                        "p0": cfg["rls"]["p0"],
                        **_mean_row(runs, stopped, results),
                        **extra,
                    }
                )
    ref = {
        r["regressor"]: r["steady_mean"]
        for r in rows
        if r["form"] == "square_root" and r["precision"] == "float64"
    }
    for r in rows:
        r["steady_vs_float64_square_root"] = r["steady_mean"] - ref[r["regressor"]]
    return rows


def _spec(plant, variant, settings, model, seed, rls, precision, dtype="f8"):
    """One run of :func:`precision_table`: ``rls`` (a form or a factory) in ``dtype``, the
    inverse's coefficients stored in ``precision`` (:func:`stored_coefficients`)."""
    from ..stw.many import RunSpec

    return RunSpec(
        plant,
        variant,
        settings,
        int(seed),
        model,
        rls=rls,
        rls_dtype=np.dtype(dtype),
        coefficients=stored_coefficients(precision),
    )


def _runs_or_stops(groups: dict) -> dict:
    """The runs of ``groups`` (``key -> [RunSpec, ...]``), each a ``SeekRun`` or, where the run
    stopped (:class:`~adaptive_inverse.errors.RunError`: a non-finite estimate), its message.

    All of them in one :func:`~adaptive_inverse.stw.many.run_many` call, each run with its own
    estimator and stored coefficients in the batch (the run ``run_seeks`` gives, bit for bit);
    a run that stops leaves the batch with the message ``run_seeks`` raises, and the others run
    on (float32 and short words may overflow: that is measured, so floating-point warnings are
    off).

    Parameters
    ----------
    groups : dict
        ``key -> [RunSpec, ...]``: the runs, grouped as the caller summarises them.

    Returns
    -------
    dict
        ``key -> [SeekRun or str, ...]``, in the order of ``groups``.
    """
    from ..stw.many import run_many

    keys = [(key, j) for key, specs in groups.items() for j in range(len(specs))]
    with np.errstate(all="ignore"):
        results = run_many([spec for specs in groups.values() for spec in specs], stopped=True)
    out = {key: [None] * len(specs) for key, specs in groups.items()}
    for (key, j), result in zip(keys, results, strict=True):
        out[key][j] = result
    return out


# --- the paper's two extensions as variants: fixed covariance and the on-line choice of d

#: The variants of Table D4: the paper's final scheme and its two extensions.
EXTENSION_VARIANTS = ("adaptive_lpf_reset", "adaptive_fixed_covariance", "adaptive_online_d")


def extension_pieces(cfg: dict, model) -> list[Piece]:
    """The per-seek pieces of a variant from its rule's seek params: its RLS form (the fixed
    covariance's eq. (14)-(15) for ``adaptive_fixed_covariance``; the seeks up to the reset
    run eq. (14)-(16) once), the inverse's recomputation and, for ``adaptive_online_d``, the
    choice of ``d``.

    Parameters
    ----------
    cfg : dict
        The variant's seek params (``variant``, ``fit``, ``seeks``, ``inverse``, ``rls``
        and, for ``adaptive_online_d``, ``online_d``).
    model : tuple
        The fitted model ``(B, A)``: its NMP zeros set the inverse's structure.

    Returns
    -------
    list of Piece
        The per-seek pieces: the RLS (fixed covariance, covariance or else square-root
        form), the inverse's recomputation and, for ``adaptive_online_d``, the choice of
        ``d``.
    """
    from ..method.inversion import split_zeros

    n, m = int(cfg["fit"]["n_poles"]), int(cfg["fit"]["n_zeros"])
    kf = int(cfg["seeks"]["kf"])
    m_n = int(split_zeros(model[0])[3].size)
    mt = int(cfg["inverse"]["taylor_order"]) if m_n else 0
    p, rows = n + m + 1, kf + 1 - n
    forgetting = float(cfg["rls"]["forgetting"]) != 1.0
    if cfg["variant"] == "adaptive_fixed_covariance":
        rls = fixed_covariance_cost(p, rows)
    elif cfg["rls"]["form"] == "covariance":
        rls = covariance_rls_cost(p, rows, forgetting)
    else:
        rls = square_root_rls_cost(p, rows)
    pieces = [rls, inverse_update_cost(n, m, m_n, mt)]
    if cfg["variant"] == "adaptive_online_d":
        pieces.append(online_d_cost(n, m, kf, len(cfg["online_d"]["d_values"]), m_n, mt))
    return pieces


def extension_row(runs, startup_seeks: int, ideal_at) -> dict:
    """One variant's row over its runs (one per seed): steady state and start-up means, the
    99th percentile of the steady state, censored seeks, the ``d`` the seeks used (modal
    ``d``, its share of the steady state, every ``d`` with its count) and the ideal settling
    time of the fitted model at the modal ``d`` (``ideal_at(d)``: no run can beat it).

    Parameters
    ----------
    runs : list of SeekRun
        The variant's runs, one per seed, of equal length.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up; the modal ``d`` is the steady state's.
    ideal_at : callable
        ``ideal_at(d)``: the fitted model's ideal settling time (samples) at ``d``.

    Returns
    -------
    dict
        ``seeds``, ``steady_mean``, ``startup_mean``, ``steady_p99`` (samples),
        ``censored`` (mean count per run), ``modal_d``, ``modal_d_share``, ``d_counts``
        (``d:count`` over all seeks) and ``ideal_at_modal_d``.
    """
    ts = np.stack([r.settling for r in runs])
    d = np.stack([r.trajectory_d for r in runs])
    steady_d = d[:, startup_seeks:].ravel()
    values, counts = np.unique(d, return_counts=True)
    modal = int(np.bincount(steady_d).argmax())
    return {
        "seeds": len(runs),
        "steady_mean": float(ts[:, startup_seeks:].mean()),
        "startup_mean": float(ts[:, :startup_seeks].mean()),
        "steady_p99": float(np.percentile(ts[:, startup_seeks:], 99)),
        "censored": float(np.mean([r.censored.sum() for r in runs])),
        "modal_d": modal,
        "modal_d_share": float(np.mean(steady_d == modal)),
        "d_counts": " ".join(f"{int(v)}:{int(c)}" for v, c in zip(values, counts, strict=True)),
        "ideal_at_modal_d": int(ideal_at(modal)),
    }


def extension_table(cfgs: dict, loop_file, model, seeds, startup_seeks: int, cycles: dict):
    """Table D4: each variant of ``cfgs`` (name -> its rule's seek params) on ``seeds`` of the
    loop, with its per-seek RLS (and on-line ``d``) cycles from ``cycles`` (variant -> cycles)
    and its steady state against the first variant's.

    Parameters
    ----------
    cfgs : dict
        ``{name: the variant's seek params}``, the reference first.
    loop_file : str or path-like
        The closed-loop file the plant is built on.
    model : tuple
        The fitted model ``(B, A)``.
    seeds : iterable of int
        The noise seeds.
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up.
    cycles : dict
        ``{name: per-seek cycles}`` (:func:`extension_pieces`, :func:`budget`).

    Returns
    -------
    list of dict
        One row per variant: ``variant``, the :func:`extension_row` columns,
        ``cycles_per_seek`` and ``steady_vs_first`` (samples).
    """
    from ..stw.many import RunSpec, run_many
    from ..stw.run_config import run_setup_from_config
    from ..stw.seeks import ideal_settling_time

    setups = {name: run_setup_from_config(cfg, loop_file) for name, cfg in cfgs.items()}
    seeds = [int(s) for s in seeds]
    # every variant on every seed, batched where the batched loop can run them
    specs = [
        RunSpec(plant, variant, settings, seed, model)
        for plant, settings, variant in setups.values()
        for seed in seeds
    ]
    every = run_many(specs)
    rows = []
    for j, (name, (_, settings, _)) in enumerate(setups.items()):
        runs = every[j * len(seeds) : (j + 1) * len(seeds)]

        def ideal_at(d, settings=settings):
            return ideal_settling_time(*model, replace(settings, d=int(d)))

        rows.append(
            {
                "variant": name,
                **extension_row(runs, startup_seeks, ideal_at),
                "cycles_per_seek": int(cycles[name]),
            }
        )
    ref = rows[0]["steady_mean"]
    for r in rows:
        r["steady_vs_first"] = r["steady_mean"] - ref
    return rows
