"""Consecutive single-track seek runs, nonadaptive and adaptive (Sections III-B, IV, V).

One seek loop serves every variant; a :class:`Variant` record says what it
does (adapt or not, prefilter, covariance resetting, forgetting factor).

Timing (Fig. 7): during seek ``i`` the inverse from the end of seek ``i-1``
is held; after the seek, RLS runs over samples ``j = n..kf`` of the cached
``r`` and ``y`` from ``(theta, P)`` of the previous seek's final sample, and
the inverse is recomputed once for seek ``i+1``.

Signals.  Seek ``i`` (1-based) moves from track ``i-1`` to ``i``; inside
the seek positions are relative to ``i-1`` (target 1).  Each seek's command
``y_d`` passes through the inverse held in that seek; its ``r``
contribution converges to its final value (the inverse's DC gain, 1 for a
unity-DC model) only slowly (the inverse's poles are the slow MP zeros of
``B``), so the unfinished transient of every seek's contribution (its
difference from that final value) is carried into the following seeks
(``tail_seeks`` seeks long) instead of restarting ``r`` from zero, which
would kick the plant.  The final value itself is not carried: each seek's
command is relative to the previous seek's target track, so a model DC
error offsets the seek it is used in, not the later ones.  The plant's state
also carries over, as its deviation from the rest state at the new track.
The prefilters run continuously on the absolute signals.

Regressor representation (``regressor``):

* ``"relative"``: ``r`` and ``y`` relative to the seek's start track (tracks);
* ``"absolute"``: absolute encoder counts,
  ``(encoder_offset_tracks + position) * counts_per_track``, as a servo
  system logs them.  With the seeks far from the encoder origin this makes
  the equation-error fit pin the DC gain and absorb a free intercept, the
  mechanism of the paper's baseline failure (shared/research).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import signal

from .inversion import InversionError, taylor_inverse
from .model import tf_polys, theta_to_polys
from .plant import Plant
from .rls import (covariance_trace, rls_reference, rls_seek_update, stacked_regressors,
                  unity_gain_theta)
from .settling import settling_time
from .trajectory import desired_trajectory
from .variants import VARIANTS



@dataclass(frozen=True)
class Variant:
    """What one seek run does.

    Attributes
    ----------
    name : str
    adaptive : bool
        RLS + re-inversion after every seek (Section IV) or a fixed inverse.
    prefilter_order, prefilter_corner_hz : int, float
        Butterworth low-pass prefilters on ``r`` and ``y`` before RLS
        (Section V-B); order 0 disables them ("set to 1", Section V-A).
    covariance_reset_seek : int or None
        Covariance resetting (Section V-C): ``P`` at the start of every seek
        ``i > covariance_reset_seek`` is preloaded to ``P`` at the end of
        seek ``covariance_reset_seek`` (the paper: 2).  None disables it.
    forgetting : float
        ``lambda`` in (0, 1] (eq. 15-16); the paper uses 1.
    p0 : float
        ``P0 = p0 I`` in the units of the regressor (see :mod:`.rls`).
    regressor : {"relative", "absolute"}
    encoder_offset_tracks, counts_per_track : float
        Used by ``regressor="absolute"``.
    """

    name: str
    adaptive: bool = True
    prefilter_order: int = 0
    prefilter_corner_hz: float = 100.0
    covariance_reset_seek: int | None = None
    forgetting: float = 1.0
    p0: float = 1.0
    regressor: str = "absolute"
    encoder_offset_tracks: float = 1000.0
    counts_per_track: float = 2000.0

    def __post_init__(self):
        if not 0 < self.forgetting <= 1:
            raise ValueError(f"forgetting must be in (0, 1], got {self.forgetting}")
        if self.regressor not in ("relative", "absolute"):
            raise ValueError(f"regressor must be 'relative' or 'absolute', got {self.regressor!r}")
        if self.p0 <= 0:
            raise ValueError(f"p0 must be > 0, got {self.p0}")
        if self.prefilter_order < 0:
            raise ValueError("prefilter_order must be >= 0")


def paper_variant(name: str, **overrides) -> Variant:
    """The four runs of the paper, by name (:data:`VARIANTS`)."""
    base = {
        "nonadaptive": dict(adaptive=False),
        "adaptive_baseline": dict(),
        "adaptive_lpf": dict(prefilter_order=2),
        "adaptive_lpf_reset": dict(prefilter_order=2, covariance_reset_seek=2),
    }
    if name not in base:
        raise ValueError(f"unknown variant {name!r}; choose from {VARIANTS}")
    return Variant(name=name, **{**base[name], **overrides})


@dataclass(frozen=True)
class SeekSettings:
    """Settings shared by all variants.

    ``n_seeks`` seeks of ``kf + 1`` samples; ``d`` of eq. (1); ``taylor_order``
    ``m_T`` of eq. (8); settling ``window`` (track); model orders ``n, m``;
    ``tail_seeks``: how many seeks each seek's ``r`` contribution is carried.
    """

    n_seeks: int = 1000
    kf: int = 49
    d: int = 3
    taylor_order: int = 0
    window: float = 0.05
    n: int = 7
    m: int = 5
    tail_seeks: int = 8
    first_track: int = 1

    def __post_init__(self):
        if self.kf < self.n + 1:
            raise ValueError(f"kf must be > n = {self.n}, got {self.kf}")
        if self.n_seeks < 1 or self.d < 1 or self.taylor_order < 0 or self.window <= 0:
            raise ValueError("n_seeks, d >= 1, taylor_order >= 0, window > 0 required")
        if self.tail_seeks < 1:
            raise ValueError("tail_seeks must be >= 1")


@dataclass
class SeekRun:
    """Per-seek results of a run (``S`` seeks, ``N = kf + 1`` samples).

    Attributes
    ----------
    track : (S,) int -- target track of each seek
    encoder_gain : (S,) float
    y, r : (S, N) float -- measured position and closed-loop input, relative
        to the seek's start track (tracks)
    settling : (S,) int, censored : (S,) bool -- see :func:`settling_time`
    n_nmp : (S,) int -- NMP zeros of the inverse used in the seek
    inverse_failed : (S,) bool -- the estimate could not be inverted after
        the previous seek, so the previous inverse was kept
    theta : (S, n+m+1) float -- ``theta_hat(i, kf)`` (NaN if nonadaptive)
    p_trace : (S,) float -- trace of ``P(i, kf)`` in regressor units (NaN if
        nonadaptive): how much the estimator can still move
    """

    variant: str
    track: np.ndarray
    encoder_gain: np.ndarray
    y: np.ndarray
    r: np.ndarray
    settling: np.ndarray
    censored: np.ndarray
    n_nmp: np.ndarray
    inverse_failed: np.ndarray
    theta: np.ndarray
    p_trace: np.ndarray
    meta: dict = field(default_factory=dict)


def filter_maps(b, a, n_samples: int):
    """``scipy.signal.lfilter`` over a block as two matrices.

    For ``u = [zi; x]`` (initial state of the transposed direct form II, then
    ``n_samples`` inputs): ``lfilter(b, a, x, zi=zi) == (out @ u, state @ u)``.
    A block of a fixed linear filter is one matrix-vector product.
    """
    nz = max(len(a), len(b)) - 1
    dim = nz + n_samples
    out = np.empty((n_samples, dim))
    state = np.empty((nz, dim))
    for c in range(dim):
        e = np.zeros(dim)
        e[c] = 1.0
        yc, zc = signal.lfilter(b, a, e[nz:], zi=e[:nz])
        out[:, c], state[:, c] = yc, zc
    return out, state


def _inverse_step_response(inv, horizon_yd):
    return signal.lfilter(inv.num, inv.den, horizon_yd)


def run_seeks(plant: Plant, variant: Variant, settings: SeekSettings = SeekSettings(),
              seed: int = 0, model=None, theta0=None, rls: str = "fast",
              rls_dtype=np.float64) -> SeekRun:
    """Run consecutive single-track seeks on the synthetic STW.

    Parameters
    ----------
    plant : Plant
        The truth.
    variant : Variant
    settings : SeekSettings
    seed : int
        Seed of the noise stream (``numpy.random.default_rng``).  The same
        seed gives the same noise for every variant.
    model : (B, A) or control.TransferFunction, optional
        Model of the fixed inverse (nonadaptive; required there).
    theta0 : array_like, optional
        Initial estimate (adaptive); default unity gain.
    rls : {"fast", "reference"}
        Per-seek square-root least-squares form, or per-sample eq. (14)-(16).
    rls_dtype : numpy dtype
        Arithmetic of the reference form (``np.longdouble`` for 80-bit).

    Returns
    -------
    SeekRun
    """
    if rls not in ("fast", "reference"):
        raise ValueError(f"rls must be 'fast' or 'reference', got {rls!r}")
    s = settings
    N = s.kf + 1
    S = s.n_seeks
    q = s.n + s.m + 1
    H = N * s.tail_seeks
    yd = desired_trajectory(s.d, H)
    rng = np.random.default_rng(seed)
    noise = plant.noise(rng, S * N).reshape(S, N)

    tracks = s.first_track + np.arange(S)
    gains = plant.seek_gain(tracks)
    maps = {}
    nx = plant.loop_ss[0].shape[0]

    # --- the inverse of the first seek
    if variant.adaptive:
        theta = unity_gain_theta(s.n, s.m) if theta0 is None else np.array(theta0, float)
        # fast form carries the square-root information factor R (R^T R = P^-1),
        # the reference carries P itself (in extended precision if asked)
        if rls == "fast":
            P = np.eye(q) / np.sqrt(variant.p0)
        else:
            P = variant.p0 * np.eye(q, dtype=rls_dtype)
            theta = theta.astype(rls_dtype)
        B, A = theta_to_polys(theta, s.n, s.m)
    else:
        if model is None:
            raise ValueError("the nonadaptive run needs a model for its fixed inverse")
        if hasattr(model, "num"):
            B, A = tf_polys(model)
        else:
            B, A = (np.asarray(p, float) for p in model)
        theta = None
    inv = taylor_inverse(B, A, s.taylor_order)
    contrib = _inverse_step_response(inv, yd)
    contrib_final = inv.dc_gain

    # --- prefilters (continuous, on absolute positions, at rest at track first-1)
    use_lpf = variant.adaptive and variant.prefilter_order > 0
    if use_lpf:
        lb, la = signal.butter(variant.prefilter_order, variant.prefilter_corner_hz,
                               fs=1.0 / plant.params.sample_time)
        lpf_out, lpf_state = filter_maps(lb, la, N)
        lpf_out_T, lpf_state_T = lpf_out.T.copy(), lpf_state.T.copy()
        zi0 = signal.lfilter_zi(lb, la)
        nz = zi0.size
        z_lpf = np.vstack((zi0, zi0)) * (s.first_track - 1)  # at rest at the first start
        lpf_in = np.empty((2, nz + N))
    P_reset = None

    y_rec = np.empty((S, N))
    r_rec = np.empty((S, N))
    n_nmp = np.empty(S, int)
    failed = np.zeros(S, bool)
    thetas = np.full((S, q), np.nan)
    p_trace = np.full(S, np.nan)
    factors = np.full((S, q, q), np.nan) if (variant.adaptive and rls == "fast") else None
    tail = np.zeros(H)
    x = np.zeros(nx)
    u = np.empty(nx + 2 * N)
    update = rls_seek_update if rls == "fast" else rls_reference
    offset_counts = variant.encoder_offset_tracks
    cpt = variant.counts_per_track
    for i in range(S):
        k = gains[i]
        mp = maps.get(k)
        if mp is None:
            mp = maps[k] = plant.seek_maps(k, N)
        r = tail[:N] + contrib[:N]
        u[:nx] = x
        u[nx:nx + N] = r
        u[nx + N:] = noise[i]
        y = plant.quantise(mp.out @ u)
        x = mp.end @ u - mp.equilibrium
        r_rec[i] = r
        y_rec[i] = y
        n_nmp[i] = inv.n_nmp
        # carry the unfinished tail of this seek's r contribution
        tail[:-N] = tail[N:] + contrib[N:] - contrib_final
        tail[-N:] = 0.0

        if not variant.adaptive:
            continue
        start = tracks[i] - 1.0  # absolute position of the seek start
        # rows y and r of this seek, absolute, then prefiltered (one product
        # for both signals and both filter states)
        if use_lpf:
            lpf_in[:, :nz] = z_lpf
            lpf_in[0, nz:] = y + start
            lpf_in[1, nz:] = r + start
            sig = lpf_in @ lpf_out_T
            z_lpf = lpf_in @ lpf_state_T
        else:
            sig = np.vstack((y, r)) + start
        if variant.regressor == "relative":
            sig -= start
        else:
            sig = (sig + offset_counts) * cpt
        Phi, Yt = stacked_regressors(sig.ravel(), N, s.n, s.m)
        if rls != "fast":
            Phi, Yt = Phi.astype(rls_dtype), Yt.astype(rls_dtype)
        if P_reset is not None and i + 1 > variant.covariance_reset_seek:
            P = P_reset.copy()
        theta, P = update(theta, P, Phi, Yt, variant.forgetting)
        if variant.covariance_reset_seek is not None and i + 1 == variant.covariance_reset_seek:
            P_reset = P.copy()
        thetas[i] = theta
        if rls == "fast":
            factors[i] = P   # trace(P) from all factors at once, after the loop
        else:
            p_trace[i] = float(np.trace(P))
        # re-invert for the next seek; keep the old inverse if impossible
        if i + 1 < S:
            try:
                Bh, Ah = theta_to_polys(theta if rls == "fast" else np.asarray(theta, float),
                                        s.n, s.m)
                inv = taylor_inverse(Bh, Ah, s.taylor_order)
                contrib = _inverse_step_response(inv, yd)
                contrib_final = inv.dc_gain
            except InversionError:
                failed[i + 1] = True

    if factors is not None:
        p_trace = covariance_trace(factors)
    st = settling_time(y_rec, 1.0, s.window)
    return SeekRun(variant=variant.name, track=tracks, encoder_gain=gains, y=y_rec, r=r_rec,
                   settling=st.samples, censored=st.censored, n_nmp=n_nmp,
                   inverse_failed=failed, theta=thetas, p_trace=p_trace,
                   meta=dict(seed=seed, rls=rls, n_plants=len(maps)))


def settings_from_config(seeks: dict, trajectory: dict, inverse: dict, settling: dict
                         ) -> SeekSettings:
    """``SeekSettings`` from the pipeline config's ``seeks``, ``trajectory``,
    ``inverse`` and ``settling`` sections (plain dicts)."""
    return SeekSettings(n_seeks=int(seeks["n_seeks"]), kf=int(seeks["kf"]),
                        d=int(trajectory["d"]), taylor_order=int(inverse["taylor_order"]),
                        window=float(settling["window"]), tail_seeks=int(seeks["tail_seeks"]))


def variant_from_config(name: str, rls: dict | None = None, prefilter: dict | None = None,
                        covariance_reset: dict | None = None) -> Variant:
    """The named paper variant configured by the config sections that concern it
    (pass ``None`` for a section it does not use; see ``VARIANT_SECTIONS``)."""
    overrides = {}
    if rls is not None:
        overrides.update(p0=float(rls["p0"]), forgetting=float(rls["forgetting"]),
                         regressor=rls["regressor"],
                         encoder_offset_tracks=float(rls["encoder_offset_tracks"]),
                         counts_per_track=float(rls["counts_per_track"]))
    if prefilter is not None:
        overrides.update(prefilter_order=int(prefilter["order"]),
                         prefilter_corner_hz=float(prefilter["corner_hz"]))
    if covariance_reset is not None:
        overrides.update(covariance_reset_seek=int(covariance_reset["seek"]))
    return paper_variant(name, **overrides)


def seek_table(run: SeekRun):
    """Per-seek results as a ``pandas.DataFrame`` (one row per seek)."""
    import pandas as pd

    cols = {
        "seek": np.arange(1, run.track.size + 1),
        "track": run.track,
        "encoder_gain": run.encoder_gain,
        "settling_time": run.settling,
        "censored": run.censored,
        "nmp_zeros": run.n_nmp,
        "inverse_failed": run.inverse_failed,
        "y_final": run.y[:, -1],
        "y_peak": run.y.max(axis=1),
    }
    if np.isfinite(run.theta).any():
        names = [f"a{i}" for i in range(1, 8)] + [f"b{i}" for i in range(6)]
        for j, nm in enumerate(names[: run.theta.shape[1]]):
            cols[f"theta_{nm}"] = run.theta[:, j]
        cols["p_trace"] = run.p_trace
    return pd.DataFrame(cols)


def save_run(path, run: SeekRun) -> None:
    """Write a run's arrays to ``.npz`` (see :func:`load_run`)."""
    from .io import save_npz

    save_npz(path, track=run.track, encoder_gain=run.encoder_gain, y=run.y, r=run.r,
             settling=run.settling, censored=run.censored, n_nmp=run.n_nmp,
             inverse_failed=run.inverse_failed, theta=run.theta, p_trace=run.p_trace,
             variant=np.array(run.variant), seed=np.array(run.meta.get("seed", -1)))


def load_run(path) -> SeekRun:
    from .io import load_npz

    d = load_npz(path)
    return SeekRun(variant=str(d["variant"]), track=d["track"], encoder_gain=d["encoder_gain"],
                   y=d["y"], r=d["r"], settling=d["settling"], censored=d["censored"],
                   n_nmp=d["n_nmp"], inverse_failed=d["inverse_failed"], theta=d["theta"],
                   p_trace=d["p_trace"], meta={"seed": int(d["seed"])})


def ideal_response(B, A, settings: SeekSettings = SeekSettings()) -> np.ndarray:
    """Noise-free response of the model ``B/A`` to its own inverse (eq. 9), N samples."""
    N = settings.kf + 1
    inv = taylor_inverse(B, A, settings.taylor_order)
    r = signal.lfilter(inv.num, inv.den, desired_trajectory(settings.d, N))
    Bp = np.concatenate((np.zeros(len(A) - len(B)), B))
    return signal.lfilter(Bp, A, r)
