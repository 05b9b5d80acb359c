"""Weighted least-squares fit of a discrete-time model to frequency-response data.

The model has ``n`` poles and ``m`` zeros (relative degree ``p = n - m``;
the paper's eq. (10): ``n = 7``, ``m = 5``)::

    H(z) = (b_0 z^m + ... + b_m) / (z^n + a_1 z^{n-1} + ... + a_n).

Sanathanan-Koerner (SK) iteration.  Levy's linearisation replaces the
output error ``H_k - B(z_k)/A(z_k)`` by the equation error
``A(z_k) H_k - B(z_k)``, linear in ``theta = [a_1..a_n, b_0..b_m]``; SK
divides it by the previous iterate's ``A``, so that at a fixed point it is
the output error itself.  Iteration ``i`` solves the real linear
least-squares problem (real and imaginary parts stacked, columns
normalised)

    min_theta  sum_k w_k |A(z_k) H_k - B(z_k)|^2 / |A_{i-1}(z_k)|^2,

``A_0 = 1``, ``z_k = exp(j 2 pi f_k T)``.  ``w_k`` are measurement weights
(naturally ``1 / variance``).  With ``unity_dc`` the equality constraint
``B(1) = A(1)`` is imposed exactly by solving in its null space.

Several data sets (e.g. one frequency response per track) are fitted either
through their inverse-variance weighted average (``pool=False``, default) or
pooled as separate rows (``pool=True``).  The equation-error cost of the
pooled problem splits as

    sum_s w_s |A H_s - B|^2 = W |A Hbar - B|^2 + sum_s w_s |A|^2 |H_s - Hbar|^2,

and the second term rewards a small ``|A|`` wherever the sets disagree: it
pulls poles towards the unit circle, which is why the pooled iteration can
diverge while the averaged one converges in a few iterations.

Divergence (non-finite parameters, a pole at or outside
``max_pole_radius``, the output-error cost growing by more than a factor
``cost_growth`` over the best iterate's, or no convergence in ``max_iter``
iterations) raises :class:`FitError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..config.defaults import DEFAULTS
from ..errors import FitError
from ..method.libraries import scipy_module
from ..method.polynomials import bandwidth_hz, dc_gain, freqresp, is_nmp, tf_polys

null_space = scipy_module("linalg").null_space

_F = DEFAULTS["fit"]

if TYPE_CHECKING:  # python-control only where a TransferFunction is made
    import control

__all__ = [
    "STALL_CHANGE",
    "STALL_ITERATIONS",
    "WEIGHTINGS",
    "FitError",
    "FitResult",
    "average_frf",
    "compile_tracks",
    "factored_form",
    "fit_frf",
    "fit_from_config",
    "fit_report",
    "model_comparison",
]


@dataclass(frozen=True)
class FitResult:
    """A fitted model ``B/A``.

    Attributes
    ----------
    B : ndarray, shape (m + 1,)
        Numerator, descending powers of ``z``.
    A : ndarray, shape (n + 1,)
        Monic denominator, descending powers of ``z``.
    iterations : int
        SK iterations performed (the first is Levy's linearised fit).
    cost : ndarray, shape (iterations,)
        Weighted output-error cost ``sum_k w_k |H_k - B(z_k)/A(z_k)|^2`` of
        the fitted data after each iteration (track^2 x weight units).
    dt : float
        Sample time (s).
    """

    B: np.ndarray
    A: np.ndarray
    iterations: int
    cost: np.ndarray
    dt: float

    def tf(self) -> control.TransferFunction:
        """The model as a discrete-time ``control.TransferFunction``."""
        from ..method.libraries import python_control

        control = python_control()

        return control.tf(self.B, self.A, self.dt)


def average_frf(H, weights=None) -> tuple[np.ndarray, np.ndarray]:
    """Weighted average of several frequency responses.

    Parameters
    ----------
    H : array_like of complex, shape (n_sets, F)
        The frequency responses (a 1-D ``H`` is one set).
    weights : array_like, shape (n_sets, F), optional
        Inverse variances; uniform if omitted.

    Returns
    -------
    H_avg : ndarray of complex, shape (F,)
        ``sum_s w_s H_s / sum_s w_s``.
    w_avg : ndarray, shape (F,)
        ``sum_s w_s``, the inverse variance of ``H_avg``.
    """
    H = np.atleast_2d(np.asarray(H, complex))
    w = (
        np.ones(H.shape)
        if weights is None
        else np.broadcast_to(np.asarray(weights, float), H.shape)
    )
    w_avg = w.sum(axis=0)
    return (w * H).sum(axis=0) / w_avg, w_avg


#: How the 100 data sets are compiled into the data of one fit.
WEIGHTINGS = ("track_scatter", "measurement", "uniform")


def compile_tracks(H, variance, weighting: str = "track_scatter") -> tuple[np.ndarray, np.ndarray]:
    """One FRF and its fit weights from the FRFs of all tracks.

    Parameters
    ----------
    H : array_like of complex, shape (n_tracks, F)
        The frequency response of each track.
    variance : array_like, shape (n_tracks, F)
        Measurement variance of each track's estimate (used by ``measurement`` only).
    weighting : {"track_scatter", "measurement", "uniform"}
        * ``track_scatter`` (default): the mean over tracks, weighted per
          line by the inverse of the tracks' scatter about it.  The scatter
          holds the measurement noise *and* the position-dependent dynamics,
          i.e. how far a single model for "all data sets" can be trusted at
          that frequency.
        * ``measurement``: the inverse-variance mean, weights ``sum 1/var``
          (noise only; it trusts lines where the tracks disagree).
        * ``uniform``: the plain mean, unit weights.

    Returns
    -------
    H_avg : ndarray of complex, shape (F,)
        The compiled frequency response.
    weights : ndarray, shape (F,)
        Its fit weights: for ``track_scatter`` the inverse of
        ``mean_s |H_s - H_avg|^2 / n_tracks``.

    Raises
    ------
    ValueError
        For an unknown ``weighting`` (not one of :data:`WEIGHTINGS`), or
        ``track_scatter`` with fewer than 2 tracks.
    """
    H = np.atleast_2d(np.asarray(H, complex))
    if weighting == "track_scatter":
        if H.shape[0] < 2:
            raise ValueError("track_scatter weighting needs at least 2 tracks")
        H_avg = H.mean(axis=0)
        scatter = np.mean(np.abs(H - H_avg) ** 2, axis=0) / H.shape[0]
        return H_avg, 1.0 / scatter
    if weighting == "measurement":
        return average_frf(H, 1.0 / np.asarray(variance, float))
    if weighting == "uniform":
        return H.mean(axis=0), np.ones(H.shape[1])
    raise ValueError(f"weighting must be one of {WEIGHTINGS}, got {weighting!r}")


def _regressors(z, H, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Levy's equation error ``z^-n (A H - B) = Phi @ theta + H`` as ``(Phi, H)``.

    ``Phi`` has shape (K, n + m + 1): columns ``z^-k H`` (``a_k``) and
    ``-z^-(p + l)`` (``b_l``), ``p = n - m``.
    """
    zi = 1.0 / z
    cols_a = [zi**k * H for k in range(1, n + 1)]
    cols_b = [-(zi ** (n - m + l)) for l in range(m + 1)]
    return np.column_stack(cols_a + cols_b), H


def _constraint(n: int, m: int, unity_dc: bool) -> tuple[np.ndarray, np.ndarray]:
    """``theta = theta_p + N xi`` parametrising ``sum b - sum a = 1`` (``B(1) = A(1)``)."""
    q = n + m + 1
    if not unity_dc:
        return np.zeros(q), np.eye(q)
    c = np.concatenate((-np.ones(n), np.ones(m + 1)))
    return c / (c @ c), null_space(c[None, :])


def _weighted_lstsq(Phi, target, sqrt_w) -> np.ndarray:
    """Real ``argmin ||diag(sqrt_w) (Phi x - target)||`` over stacked Re/Im parts,
    with the columns normalised to unit length before ``lstsq``."""
    M = sqrt_w[:, None] * Phi
    rhs = sqrt_w * target
    M = np.vstack((M.real, M.imag))
    rhs = np.concatenate((rhs.real, rhs.imag))
    scale = np.linalg.norm(M, axis=0)
    scale[scale == 0] = 1.0
    x, *_ = np.linalg.lstsq(M / scale, rhs, rcond=None)
    return x / scale


def _polys(theta, n: int) -> tuple[np.ndarray, np.ndarray]:
    return theta[n:].copy(), np.concatenate(([1.0], theta[:n]))


def _flatten_data(freqs_hz, H, weights, pool: bool):
    """Frequencies, data and weights as 1-D arrays of the rows to fit."""
    freqs_hz = np.asarray(freqs_hz, float)
    H = np.asarray(H, complex)
    if H.shape[-1] != freqs_hz.size or H.ndim not in (1, 2):
        raise ValueError(
            f"H must have shape (F,) or (n_sets, F) with F = {freqs_hz.size}, got {H.shape}"
        )
    w = (
        np.ones(H.shape)
        if weights is None
        else np.broadcast_to(np.asarray(weights, float), H.shape)
    )
    if not (np.all(np.isfinite(w)) and np.all(w >= 0) and np.any(w > 0)):
        raise ValueError("weights must be finite, >= 0 and not all zero")
    if H.ndim == 1:
        return freqs_hz, H, w
    if pool:
        return np.tile(freqs_hz, H.shape[0]), H.ravel(), w.ravel()
    H_avg, w_avg = average_frf(H, w)
    return freqs_hz, H_avg, w_avg


def fit_frf(
    freqs_hz,
    H,
    weights=None,
    *,
    dt: float,
    n: int = _F["n_poles"],
    m: int = _F["n_zeros"],
    unity_dc: bool = _F["dc_constraint"],
    pool: bool = False,
    max_iter: int = _F["max_iterations"],
    tol: float = _F["tolerance"],
    max_pole_radius: float = 1.0,
    cost_growth: float = 1.5,
) -> FitResult:
    """Sanathanan-Koerner weighted least-squares fit of ``B/A`` to frequency-response data.

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        Frequencies of the data (Hz), in ``(0, 1/(2 dt))``.
    H : array_like of complex, shape (F,) or (n_sets, F)
        Measured frequency response(s) (track/track).
    weights : array_like, shape like ``H``, optional
        Measurement weights, e.g. ``1 / variance``; uniform if omitted.
    dt : float
        Sample time (s), keyword only.
    n, m : int
        Number of poles and zeros, ``n >= m >= 0`` (default: the schema's).
    unity_dc : bool
        Impose ``B(1) = A(1)`` exactly.
    pool : bool
        For 2-D ``H``: fit all sets as separate rows (``True``) or their
        inverse-variance weighted average (``False``, default; robust).
    max_iter : int
        Iteration budget.
    tol : float
        Stop when ``||theta_i - theta_{i-1}|| <= tol ||theta_i||``.
    max_pole_radius : float
        An iterate with a pole of modulus ``>= max_pole_radius`` is divergence.
    cost_growth : float
        An iterate whose output-error cost exceeds ``cost_growth`` times the
        best so far (plus a round-off floor) is divergence.  SK does not
        decrease the cost monotonically: on the synthetic-STW data the
        converging averaged fits of orders 2/0 to 9/7 rose at most 1.28x
        transiently, while the pooled 7/5 fit ends 1.6x above its best
        iterate.

    Returns
    -------
    FitResult

    Raises
    ------
    FitError
        On divergence or when ``max_iter`` iterations do not converge.
    ValueError
        On inconsistent inputs.
    """
    if not (n >= 1 and 0 <= m <= n):
        raise ValueError(f"need n >= 1 and 0 <= m <= n, got n={n}, m={m}")
    if not (
        np.all(np.isfinite(np.asarray(freqs_hz, float))) and np.all(np.isfinite(np.asarray(H)))
    ):
        raise ValueError(
            "freqs_hz and H must be finite: the frequency-response data hold NaN or inf"
        )
    if max_iter < 1:
        raise ValueError(f"max_iter must be >= 1, got {max_iter}")
    if np.any(np.asarray(freqs_hz) <= 0) or np.any(np.asarray(freqs_hz) >= 0.5 / dt):
        raise ValueError("freqs_hz must lie strictly between 0 and the Nyquist frequency")
    f, Hk, w = _flatten_data(freqs_hz, H, weights, pool)
    z = np.exp(2j * np.pi * f * dt)
    Phi, target = _regressors(z, Hk, n, m)
    theta_p, N = _constraint(n, m, unity_dc)
    Phi_xi, target_xi = Phi @ N, -(target + Phi @ theta_p)
    sqrt_w = np.sqrt(w)
    cost_floor = np.finfo(float).eps * float(np.sum(w * np.abs(Hk) ** 2))  # round-off level
    theta, A = None, np.ones(1)
    costs = []
    best_change, best_at = np.inf, 0
    for it in range(1, max_iter + 1):
        sk_weight = sqrt_w / np.abs(np.polyval(A, z))  # A of the previous iterate (1 at first)
        new = theta_p + N @ _weighted_lstsq(Phi_xi, target_xi, sk_weight)
        B, A = _polys(new, n)
        costs.append(
            _check_iterate(B, A, z, Hk, w, it, costs, max_pole_radius, cost_growth, cost_floor)
        )
        change = np.inf if theta is None else np.linalg.norm(new - theta) / np.linalg.norm(new)
        theta = new
        if change <= tol:
            return FitResult(B=B, A=A, iterations=it, cost=np.array(costs), dt=dt)
        if change < best_change:
            best_change, best_at = change, it
        elif best_change <= STALL_CHANGE and it - best_at >= STALL_ITERATIONS:
            # a fixed point to round-off: the change no longer falls (it wanders at the
            # conditioning of the problem, e.g. 4e-10 against tol 1e-10)
            return FitResult(B=B, A=A, iterations=it, cost=np.array(costs), dt=dt)
    raise FitError(
        f"the SK iteration of the {n}-pole, {m}-zero fit did not converge in {max_iter} "
        f"iterations (last relative parameter change {change:.3g} > tol {tol:g})"
    )


#: A change that no longer falls below its smallest value for :data:`STALL_ITERATIONS`
#: iterations, once that value is at most :data:`STALL_CHANGE`, is convergence to round-off.
STALL_CHANGE = 1e-7
STALL_ITERATIONS = 10


def _check_iterate(B, A, z, H, w, it, costs, max_pole_radius, cost_growth, cost_floor) -> float:
    """Output-error cost of an iterate; :class:`FitError` if it signals divergence.

    Cost growth below ``cost_floor`` (round-off of a perfect fit) is ignored."""
    if not (np.all(np.isfinite(B)) and np.all(np.isfinite(A))):
        raise FitError(f"SK iteration {it}: non-finite parameters")
    radius = np.max(np.abs(np.roots(A)), initial=0.0)
    if radius >= max_pole_radius:
        raise FitError(
            f"SK iteration {it}: pole of modulus {radius:.6f} >= {max_pole_radius}: "
            "the iterate is unstable (the fit diverged, or the data are not "
            "those of a stable system)"
        )
    cost = float(np.sum(w * np.abs(H - np.polyval(B, z) / np.polyval(A, z)) ** 2))
    if not np.isfinite(cost):
        raise FitError(f"SK iteration {it}: non-finite cost")
    if costs and cost > cost_growth * min(costs) + cost_floor:
        raise FitError(
            f"SK iteration {it}: cost {cost:.4g} grew above {cost_growth:g} x "
            f"the best iterate's {min(costs):.4g}; the fit diverged"
        )
    return cost


def factored_form(B, A, tol: float = 1e-9) -> dict:
    """``B/A`` as in eq. (10): gain times first-order and quadratic factors.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator, descending powers of ``z``.
    tol : float
        A root is one of a complex pair when ``|Im| > tol max(|root|, 1)``; the other
        roots are taken as real (their imaginary part dropped).

    Returns
    -------
    dict
        ``gain`` (leading coefficient of ``B`` over that of ``A``) and
        ``numerator_factors``, ``denominator_factors``: lists of monic
        factors ``[1, c0]`` (real root ``-c0``) followed by ``[1, c1, c0]``
        (complex pair), the quadratics ordered by the angle of their roots
        (the layout of ``data/paper_model.json``).
    """
    return {
        "gain": float(B[0] / A[0]),
        "numerator_factors": _factors(np.roots(B), tol),
        "denominator_factors": _factors(np.roots(A), tol),
    }


def _factors(roots, tol: float) -> list[list[float]]:
    roots = np.asarray(roots, complex)
    pair = np.abs(roots.imag) > tol * np.maximum(np.abs(roots), 1.0)
    real = np.sort(roots[~pair].real)[::-1]
    upper = roots[pair & (roots.imag > 0)]
    upper = upper[np.argsort(np.angle(upper))]
    return [[1.0, float(-r)] for r in real] + [
        [1.0, float(-2 * r.real), float(abs(r) ** 2)] for r in upper
    ]


def max_relative_error(H_model, H_data) -> np.ndarray:
    """``max_k |H_model - H_data| / |H_data|`` along the last axis."""
    H_data = np.asarray(H_data, complex)
    return np.max(np.abs(H_model - H_data) / np.abs(H_data), axis=-1)


def fit_report(result: FitResult, freqs_hz, H_tracks, reference, nmp_tol: float = 0.0) -> dict:
    """Summary of a fit against the data and against a reference model.

    Parameters
    ----------
    result : FitResult
        The fit.
    freqs_hz : array_like, shape (F,)
        The excited lines (Hz); relative errors are taken over them.
    H_tracks : array_like of complex, shape (n_tracks, F) or (F,)
        Measured frequency response of every track.
    reference : control.TransferFunction or (B, A)
        The model the fit is compared with (the truth loop); anything with a ``num``
        attribute is read as a transfer function
        (:func:`~adaptive_inverse.method.polynomials.tf_polys`).
    nmp_tol : float
        Zeros with ``|z| > 1 + nmp_tol`` are marked nonminimum phase.

    Returns
    -------
    dict
        ``gain``, ``numerator_factors``, ``denominator_factors`` (see
        :func:`factored_form`); ``poles``, ``zeros`` (complex arrays),
        ``zero_is_nmp`` (bool array), ``nmp_zeros``; ``max_pole_radius``;
        ``dc_gain``; ``bandwidth_hz`` (-3 dB,
        :func:`~adaptive_inverse.method.polynomials.bandwidth_hz`);
        ``rel_error_tracks`` (per-track max relative error, shape
        (n_tracks,)), ``max_rel_error_tracks``, ``median_rel_error_tracks``
        (over all tracks and lines), ``max_rel_error_average``
        (against the uniformly averaged track FRF), ``max_rel_error_reference``;
        ``iterations``, ``final_cost``.
    """
    B, A = result.B, result.A
    zeros, poles = np.roots(B).astype(complex), np.roots(A).astype(complex)
    nmp = is_nmp(zeros, nmp_tol)
    H_tracks = np.atleast_2d(np.asarray(H_tracks, complex))
    H_fit = freqresp(B, A, freqs_hz, result.dt)
    ref = tf_polys(reference) if hasattr(reference, "num") else reference
    H_ref = freqresp(*ref, freqs_hz, result.dt)
    rel = np.abs(H_fit - H_tracks) / np.abs(H_tracks)
    return {
        **factored_form(B, A),
        "poles": poles,
        "zeros": zeros,
        "zero_is_nmp": nmp,
        "nmp_zeros": zeros[nmp],
        "max_pole_radius": float(np.max(np.abs(poles), initial=0.0)),
        "dc_gain": dc_gain(B, A),
        "bandwidth_hz": bandwidth_hz(B, A, result.dt),
        "rel_error_tracks": rel.max(axis=1),
        "max_rel_error_tracks": float(rel.max()),
        "median_rel_error_tracks": float(np.median(rel)),
        "max_rel_error_average": float(max_relative_error(H_fit, H_tracks.mean(axis=0))),
        "max_rel_error_reference": float(max_relative_error(H_fit, H_ref)),
        "iterations": result.iterations,
        "final_cost": float(result.cost[-1]),
    }


def model_comparison(result: FitResult, printed, normalised) -> dict:
    """The fit next to the truth loop: a long table
    ``quantity, fitted, loop_as_written, loop_used``.

    Poles and zeros of the fit are paired with the nearest ones of the loop as
    written (optimal assignment, ordered by the angle of the loop's roots), so the
    rows line up root by root; with different numbers of roots each list is sorted
    and the shorter padded with NaN.

    Parameters
    ----------
    result : FitResult
        The fit.
    printed : (B, A) or control.TransferFunction
        The loop as written in its file (eq. 10 as printed, by default).
    normalised : (B, A) or control.TransferFunction
        The loop the synthetic STW uses (after any DC rescaling).  Its leading gain,
        DC gain and bandwidth fill ``loop_used``; its roots are taken to be those of
        ``printed`` (a DC rescaling does not move them): the root rows of
        ``loop_used`` repeat ``loop_as_written``.

    Returns
    -------
    dict of list
        Columns ``quantity`` (``leading_gain_b0``, ``dc_gain``, ``bandwidth_hz``, then
        ``zero_<k>_real``/``_imag``/``_modulus`` and the same for ``pole_<k>``),
        ``fitted``, ``loop_as_written``, ``loop_used`` (floats).
    """
    linear_sum_assignment = scipy_module("optimize").linear_sum_assignment

    rows = {"quantity": [], "fitted": [], "loop_as_written": [], "loop_used": []}

    def add(name, f, p, q):
        rows["quantity"].append(name)
        rows["fitted"].append(float(f))
        rows["loop_as_written"].append(float(p))
        rows["loop_used"].append(float(q))

    def polys(model):
        return (
            tf_polys(model) if hasattr(model, "num") else tuple(np.asarray(p, float) for p in model)
        )

    Bf, Af = result.B, result.A
    Bp, Ap = polys(printed)
    Bq, Aq = polys(normalised)
    add("leading_gain_b0", Bf[0], Bp[0], Bq[0])
    add("dc_gain", dc_gain(Bf, Af), dc_gain(Bp, Ap), dc_gain(Bq, Aq))
    add(
        "bandwidth_hz",
        bandwidth_hz(Bf, Af, result.dt),
        bandwidth_hz(Bp, Ap, result.dt),
        bandwidth_hz(Bq, Aq, result.dt),
    )
    for kind, rf, rp in (
        ("zero", np.roots(Bf).astype(complex), np.roots(Bp).astype(complex)),
        ("pole", np.roots(Af).astype(complex), np.roots(Ap).astype(complex)),
    ):
        if rf.size == rp.size:
            cost = np.abs(rf[:, None] - rp[None, :])
            i, j = linear_sum_assignment(cost)
            order = np.argsort(np.angle(rp[j]))
            rf, rp = rf[i][order], rp[j][order]
        else:  # different orders: list each sorted, paired where possible
            rf, rp = np.sort_complex(rf), np.sort_complex(rp)
        for k in range(max(rf.size, rp.size)):
            f = rf[k] if k < rf.size else np.nan
            p = rp[k] if k < rp.size else np.nan
            add(f"{kind}_{k + 1}_real", np.real(f), np.real(p), np.real(p))
            add(f"{kind}_{k + 1}_imag", np.imag(f), np.imag(p), np.imag(p))
            add(f"{kind}_{k + 1}_modulus", np.abs(f), np.abs(p), np.abs(p))
    return rows


def fit_hint(fit: dict, loop=None, where: str = "") -> str:
    """What to change when a fit fails: the keys, and the loop file's own orders."""
    hint = (
        f"{where + ': ' if where else ''}fit.n_poles = {fit['n_poles']}, fit.n_zeros = "
        f"{fit['n_zeros']}, fit.max_iterations = {fit['max_iterations']}, fit.tolerance = "
        f"{fit['tolerance']:g}"
    )
    if loop is not None and hasattr(loop, "n_zeros"):  # a ClosedLoop (the loop file's)
        hint += f"; plant.model_file ({loop.name}) has {loop.order} poles and {loop.n_zeros} zeros"
        if (loop.order, loop.n_zeros) != (int(fit["n_poles"]), int(fit["n_zeros"])):
            hint += f": try fit.n_poles: {loop.order} and fit.n_zeros: {loop.n_zeros}"
    return hint + "; or raise fit.max_iterations or fit.tolerance"


def fit_from_config(
    freqs_hz, H_tracks, variance, fit: dict, dt: float, *, loop=None, where: str = ""
) -> FitResult:
    """:func:`fit_frf` as configured by the pipeline's ``fit`` section, at sample time ``dt``.

    ``method: pooled`` fits every track as separate rows with weights ``1/variance``;
    otherwise the tracks are compiled into one FRF first (:func:`compile_tracks` with
    ``fit.weighting``).

    Parameters
    ----------
    freqs_hz : array_like, shape (F,)
        The excited lines (Hz).
    H_tracks : array_like of complex, shape (n_tracks, F)
        Measured frequency response of every track.
    variance : array_like, shape (n_tracks, F)
        Its measurement variance.
    fit : dict
        The config's ``fit`` section: ``method``, ``weighting``, ``n_poles``,
        ``n_zeros``, ``dc_constraint``, ``max_iterations``, ``tolerance``.
    dt : float
        Sample time (s).
    loop : ClosedLoop, optional
        The loop file's loop, keyword only: its orders are suggested in the error
        message when the fit fails.
    where : str
        What is being fitted (the seed or scenario), keyword only: prefixes the
        error message's hint.

    Returns
    -------
    FitResult

    Raises
    ------
    FitError
        As :func:`fit_frf`'s, raised again with :func:`fit_hint`: the fit's keys,
        ``where`` and the orders of ``loop`` when it is given.
    ValueError
        On inconsistent inputs (:func:`fit_frf`, :func:`compile_tracks`).
    """
    try:
        return _fit_from_config(freqs_hz, H_tracks, variance, fit, dt)
    except FitError as exc:
        raise FitError(f"{exc} -- {fit_hint(fit, loop, where)}") from None


def _fit_from_config(freqs_hz, H_tracks, variance, fit: dict, dt: float) -> FitResult:
    if fit["method"] == "pooled":
        H, weights = H_tracks, 1.0 / np.asarray(variance)
    else:
        H, weights = compile_tracks(H_tracks, variance, fit["weighting"])
    return fit_frf(
        freqs_hz,
        H,
        weights,
        dt=dt,
        n=int(fit["n_poles"]),
        m=int(fit["n_zeros"]),
        unity_dc=bool(fit["dc_constraint"]),
        pool=fit["method"] == "pooled",
        max_iter=int(fit["max_iterations"]),
        tol=float(fit["tolerance"]),
    )
