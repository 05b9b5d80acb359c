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
  mechanism of the paper's baseline failure (see docs/internals.md, "Why the
  baseline fails").

The loop of :func:`run_seeks` reads like Fig. 6 and 7: per seek it takes
``r`` from the :class:`SeekCommand` (the inverse held over the seek, with the
carried tail), runs the :class:`PlantLoop`, and, if adaptive, hands the
prefiltered signals in regressor units to the estimator
(:mod:`~adaptive_inverse.method.estimators`), then re-inverts its model for the next seek.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config.defaults import DEFAULTS
from ..config.variants import VARIANTS
from ..errors import RunError
from ..method.acceptance import HISTORY_SEEKS, AcceptanceRule, SeekPredictor, Supervisor
from ..method.compiled import wanted
from ..method.estimators import RLS_FORMS, FixedModel
from ..method.filtering import command_steps, step_contributions
from ..method.guards import GUARDS, structural_problem
from ..method.inversion import Inverse, InversionError
from ..method.nmp_inverses import METHODS, nmp_inverse
from ..method.nmp_inverses import ideal_response as _ideal_response
from ..method.online_d import choose_d
from ..method.polynomials import tf_polys
from ..method.prefilter import ButterworthPrefilter, NoPrefilter
from ..method.rls import stacked_regressors
from ..method.settling import settling_time
from ..method.structure import Structure, monitor_run
from .plant import Plant

__all__ = [
    "MAX_INVERSE_FAILURES",
    "PlantLoop",
    "RLS_FORM_NAMES",
    "SeekCommand",
    "SeekRun",
    "SeekSettings",
    "Variant",
    "acceptance_supervisor",
    "ideal_response",
    "ideal_settling_time",
    "model_polys",
    "paper_variant",
    "run_seeks",
]

_D = DEFAULTS

#: A run fails when more than this fraction of its seeks could not re-invert
#: their estimate: its numbers would describe the held inverses, not the method.
MAX_INVERSE_FAILURES = 0.05


@dataclass(frozen=True)
class Variant:
    """What one seek run does (defaults: the config schema's).

    Attributes
    ----------
    name : str
        The variant's name (one of :data:`VARIANTS`), recorded in its :class:`SeekRun`.
    adaptive : bool
        RLS + re-inversion after every seek (Section IV) or a fixed inverse.
    prefilter_order, prefilter_corner_hz : int, float
        Butterworth low-pass prefilters on ``r`` and ``y`` before RLS
        (Section V-B): the order and the corner frequency (Hz); order 0 disables them
        ("set to 1", Section V-A).
    prefilter_initial_state : {"rest", "zero"}
        The prefilters' memories when adaptation starts: at the arm's rest
        position, or cleared (:meth:`prefilter_rest`).
    covariance_reset_seek : int or None
        Covariance resetting (Section V-C): ``P`` at the start of every seek
        ``i > covariance_reset_seek`` is preloaded to ``P`` at the end of
        seek ``covariance_reset_seek`` (the paper: 2).  None disables it.
    forgetting : float
        ``lambda`` in (0, 1] (eq. 15-16); the paper uses 1.
    p0 : float
        ``P0 = p0 I`` in the units of the regressor (see :mod:`~adaptive_inverse.method.rls`),
        ``p0 > 0``.
    regressor : {"relative", "absolute"}
        The units of the signals handed to the RLS (:meth:`to_regressor_units`): tracks
        relative to each seek's start track, or absolute encoder counts.
    encoder_offset_tracks, counts_per_track : float
        Used by ``regressor="absolute"``: the offset (tracks) added to the absolute
        position, so that track 0 reads ``encoder_offset_tracks * counts_per_track``
        counts, and the encoder counts per track.
    guard : {"none", "structural"}
        Check each new estimate before inverting it (:mod:`~adaptive_inverse.method.guards`); an
        estimate that fails keeps the held inverse.  The paper: none.
    guard_pole_radius, guard_zero_margin, guard_cancellation : float
        Thresholds of the structural check
        (:func:`~adaptive_inverse.method.guards.structural_problem`): the
        largest pole modulus allowed, the smallest distance of a zero's modulus from 1,
        and the smallest pole-zero distance.  ``guard_cancellation`` is also the
        structure monitor's and ``adaptive_safe``'s cancellation threshold.
    leak, leak_seeks, leak_start : float, float, int
        Leakage (not in the paper; 0 = off): after every seek from
        ``leak_start`` on, ``theta`` moves a fraction ``leak`` towards its
        exponential average over ``leak_seeks`` seeks.  A remedy for the slow
        degradation of covariance resetting over long runs (the long-run study).
    rls_form : {"square_root", "covariance", "fixed_covariance"}
        The RLS arithmetic (``rls.form``): the per-seek square-root least-squares
        form (this study's default), or the paper's per-sample covariance form,
        eq. (14)-(16).  Both minimise the same cost.  ``fixed_covariance`` (set by
        ``adaptive_fixed_covariance``): ``P`` held at ``P(covariance_reset_seek, k_f)``,
        eq. (14)-(15) only.  Mapped to an estimator by :data:`RLS_FORM_NAMES`.
    acceptance : AcceptanceRule or None
        ``adaptive_safe`` (not in the paper): which estimates the seeks hold
        (:mod:`~adaptive_inverse.method.acceptance`); None re-inverts every estimate, as the paper
        does.
    online_d : tuple of int
        ``adaptive_online_d`` (the paper's [14]): the trajectory's ``d`` values the next seek
        may use, chosen after every seek from ``online_d_from - 1`` on from the estimate
        (:func:`~adaptive_inverse.method.online_d.choose_d`); empty: ``d`` fixed
        (``SeekSettings.d``).
    online_d_from : int
        The first seek (1-based, ``>= 2``) whose ``d`` is chosen.

    Raises
    ------
    ValueError
        If a value is out of range: ``leak`` not in [0, 1), ``leak_seeks`` or
        ``leak_start`` below 1, an unknown ``guard``, ``rls_form``, ``regressor`` or
        ``prefilter_initial_state``, ``forgetting`` not in (0, 1], ``p0 <= 0``, a negative
        ``prefilter_order``, a corner ``<= 0`` with the prefilters on, an ``online_d``
        value below 1 or ``online_d_from < 2``.
    """

    name: str
    adaptive: bool = True
    prefilter_order: int = 0
    prefilter_corner_hz: float = _D["prefilter"]["corner_hz"]
    prefilter_initial_state: str = _D["prefilter"]["initial_state"]
    covariance_reset_seek: int | None = None
    forgetting: float = _D["rls"]["forgetting"]
    p0: float = _D["rls"]["p0"]
    regressor: str = _D["rls"]["regressor"]
    encoder_offset_tracks: float = _D["rls"]["encoder_offset_tracks"]
    counts_per_track: float = _D["rls"]["counts_per_track"]
    guard: str = _D["rls"]["guard"]
    guard_pole_radius: float = _D["rls"]["guard_pole_radius"]
    guard_zero_margin: float = _D["rls"]["guard_zero_margin"]
    guard_cancellation: float = _D["rls"]["guard_cancellation"]
    leak: float = _D["rls"]["leak"]
    leak_seeks: float = _D["rls"]["leak_seeks"]
    leak_start: int = _D["rls"]["leak_start"]
    rls_form: str = _D["rls"]["form"]
    acceptance: AcceptanceRule | None = None
    online_d: tuple = ()
    online_d_from: int = _D["online_d"]["from_seek"]

    def __post_init__(self):
        if not (0 <= self.leak < 1 and self.leak_seeks >= 1 and self.leak_start >= 1):
            raise ValueError(
                "need 0 <= leak < 1, leak_seeks >= 1, leak_start >= 1, got "
                f"{self.leak}, {self.leak_seeks}, {self.leak_start}"
            )
        if self.guard not in GUARDS:
            raise ValueError(f"guard must be one of {GUARDS}, got {self.guard!r}")
        if self.rls_form not in RLS_FORM_NAMES:
            raise ValueError(
                f"rls_form must be one of {tuple(RLS_FORM_NAMES)}, got {self.rls_form!r}"
            )
        if not 0 < self.forgetting <= 1:
            raise ValueError(f"forgetting must be in (0, 1], got {self.forgetting}")
        if self.regressor not in ("relative", "absolute"):
            raise ValueError(f"regressor must be 'relative' or 'absolute', got {self.regressor!r}")
        if not self.p0 > 0:
            raise ValueError(f"p0 must be > 0, got {self.p0}")
        if self.prefilter_order < 0:
            raise ValueError("prefilter_order must be >= 0")
        if self.prefilter_initial_state not in ("rest", "zero"):
            raise ValueError(
                "prefilter_initial_state must be 'rest' or 'zero', got "
                f"{self.prefilter_initial_state!r}"
            )
        if self.prefilter_order > 0 and not self.prefilter_corner_hz > 0:
            raise ValueError(f"prefilter_corner_hz must be > 0, got {self.prefilter_corner_hz}")
        if any(int(d) < 1 for d in self.online_d) or self.online_d_from < 2:
            raise ValueError(
                f"online_d values must be >= 1 and online_d_from >= 2, got {self.online_d}, "
                f"{self.online_d_from}"
            )

    def rejects(self, B, A) -> str | None:
        """Why the guard keeps the held inverse instead of inverting ``B/A`` (None: invert)."""
        if self.guard == "none":
            return None
        return structural_problem(
            B, A, self.guard_pole_radius, self.guard_zero_margin, self.guard_cancellation
        )

    def prefilter_rest(self, first_start: float) -> float:
        """Position (track) the prefilters' memories hold before the first seek, which
        starts at ``first_start``: that position ("rest"), or the position that reads 0
        in the regressor's units ("zero": memories cleared when adaptation is switched
        on, so the first seek's absolute reading enters the filters as a step)."""
        if self.prefilter_initial_state == "rest":
            return first_start
        return -self.encoder_offset_tracks if self.regressor == "absolute" else 0.0

    def to_regressor_units(self, sig, start: float):
        """Absolute positions (tracks) of one seek, starting at ``start``, in the regressor's
        units (``"relative"``: ``sig`` itself, shifted in place)."""
        if self.regressor == "relative":
            sig -= start
            return sig
        return (sig + self.encoder_offset_tracks) * self.counts_per_track


def paper_variant(name: str, **overrides) -> Variant:
    """The runs of the paper and this study's, by name (:data:`VARIANTS`).

    Parameters
    ----------
    name : str
        The variant: ``nonadaptive``, ``adaptive_baseline``, ``adaptive_lpf``,
        ``adaptive_lpf_reset`` (the paper's four), ``adaptive_safe``,
        ``adaptive_fixed_covariance`` or ``adaptive_online_d``.
    **overrides
        :class:`Variant` fields that replace the variant's own settings and the defaults.

    Returns
    -------
    Variant

    Raises
    ------
    ValueError
        If ``name`` is not a known variant (or an override is out of range,
        :class:`Variant`).
    """
    lpf = dict(prefilter_order=_D["prefilter"]["order"])
    base = {
        "nonadaptive": dict(adaptive=False),
        "adaptive_baseline": dict(),
        "adaptive_lpf": lpf,
        "adaptive_lpf_reset": dict(lpf, covariance_reset_seek=_D["covariance_reset"]["seek"]),
    }
    base["adaptive_safe"] = dict(
        base["adaptive_lpf_reset"], acceptance=AcceptanceRule(**_D["acceptance"])
    )
    base["adaptive_fixed_covariance"] = dict(
        base["adaptive_lpf_reset"], rls_form="fixed_covariance"
    )
    base["adaptive_online_d"] = dict(
        base["adaptive_lpf_reset"],
        online_d=tuple(_D["online_d"]["d_values"]),
        online_d_from=_D["online_d"]["from_seek"],
    )
    if name not in base:
        raise ValueError(f"unknown variant {name!r}; choose from {VARIANTS}")
    return Variant(name=name, **{**base[name], **overrides})


@dataclass(frozen=True)
class SeekSettings:
    """Settings shared by all variants (defaults: the config schema's).

    Attributes
    ----------
    n_seeks : int
        Number of consecutive single-track seeks ``S`` (>= 1).
    kf : int
        Last sample of a seek: each seek has ``kf + 1`` samples (``kf > n``).
    d : int
        ``d`` of the desired trajectory, eq. (1) (samples, >= 1).
    taylor_order : int
        ``m_T`` of eq. (8) (>= 0).
    inverse_method : str
        The inverse (one of :data:`~adaptive_inverse.method.nmp_inverses.METHODS`; the paper's:
        ``taylor``).
    window : float
        Half-width of the settling band (track, > 0).
    n, m : int
        Orders of the RLS estimate, poles and zeros (eq. 12-13; the config's
        ``fit.n_poles``, ``fit.n_zeros``), ``0 <= m < n``.
    tail_seeks : int
        How many seeks each seek's ``r`` contribution is carried (>= 1), the seek itself
        included.
    first_track : int
        Target track of the first seek: seek ``i`` (1-based) moves from track
        ``first_track + i - 2`` to ``first_track + i - 1``.

    Raises
    ------
    ValueError
        If a setting is out of the ranges above, or ``inverse_method`` is unknown.
    """

    n_seeks: int = _D["seeks"]["n_seeks"]
    kf: int = _D["seeks"]["kf"]
    d: int = _D["trajectory"]["d"]
    taylor_order: int = _D["inverse"]["taylor_order"]
    inverse_method: str = _D["inverse"]["method"]
    window: float = _D["settling"]["window"]
    n: int = _D["fit"]["n_poles"]
    m: int = _D["fit"]["n_zeros"]
    tail_seeks: int = _D["seeks"]["tail_seeks"]
    first_track: int = 1

    def __post_init__(self):
        if not 0 <= self.m < self.n:
            raise ValueError(f"need 0 <= m < n, got n = {self.n}, m = {self.m}")
        if self.kf < self.n + 1:
            raise ValueError(f"kf must be > n = {self.n}, got {self.kf}")
        if self.n_seeks < 1 or self.d < 1 or self.taylor_order < 0 or not self.window > 0:
            raise ValueError("n_seeks, d >= 1, taylor_order >= 0, window > 0 required")
        if self.tail_seeks < 1:
            raise ValueError("tail_seeks must be >= 1")
        if self.inverse_method not in METHODS:
            raise ValueError(
                f"inverse_method must be one of {METHODS}, got {self.inverse_method!r}"
            )


@dataclass
class SeekRun:
    """Per-seek results of a run (``S`` seeks, ``N = kf + 1`` samples).

    Attributes
    ----------
    variant : str
        The :class:`Variant`'s name.
    track : (S,) int
        Target track of each seek.
    encoder_gain : (S,) float
        The loop gain factor of each seek (:meth:`.plant.Plant.seek_gain`).
    y, r : (S, N) float
        Measured position and closed-loop input, relative to the seek's start track
        (tracks).
    settling : (S,) int
        Settling time (samples) in the band ``SeekSettings.window``, see
        :func:`settling_time`.
    censored : (S,) bool
        The seek had not settled by its last sample (see :func:`settling_time`).
    n_nmp : (S,) int
        NMP zeros of the inverse used in the seek.
    inverse_failed : (S,) bool
        The estimate could not be inverted after the previous seek, so the previous
        inverse was kept.
    estimate_rejected : (S,) bool
        The guard (or ``adaptive_safe``'s supervisor) rejected the estimate after the
        previous seek, so the previous inverse was kept.
    theta : (S, n+m+1) float
        ``theta_hat(i, kf)`` (NaN if nonadaptive).
    p_trace : (S,) float
        Trace of ``P(i, kf)`` in regressor units (NaN if nonadaptive): how much the
        estimator can still move.
    k_p : (S,) int
        The delay ``k_p`` (eq. 7) of the inverse used in the seek.
    cancelled_pairs, estimate_nmp, structure_changed : (S,) int, int, bool
        The structure monitor (:mod:`~adaptive_inverse.method.structure`): nearly cancelled pairs
        of the held
        model, NMP zeros of the estimate after the seek (-1 nonadaptive), the held
        model's structure differs from the identified model's (all False without one:
        ``meta["structure_reference"]``).
    fixed_held : (S,) bool
        ``adaptive_safe``: the seek held the fixed inverse.
    trajectory_d : (S,) int
        The ``d`` of eq. (1) each seek was commanded with.
    meta : dict
        Seed, RLS form, orders, guard, number of distinct seek maps, and whether the run
        had a structure reference, an acceptance rule, on-line ``d`` or arithmetic
        statistics.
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
    estimate_rejected: np.ndarray
    theta: np.ndarray
    p_trace: np.ndarray
    k_p: np.ndarray
    cancelled_pairs: np.ndarray
    estimate_nmp: np.ndarray
    structure_changed: np.ndarray
    fixed_held: np.ndarray
    trajectory_d: np.ndarray
    meta: dict = field(default_factory=dict)


class SeekCommand:
    """The closed-loop input ``r`` of consecutive seeks from the inverse held in each.

    Each seek's ``y_d`` (eq. 1) passes through the inverse held in that seek;
    the unfinished transient of its contribution (its difference from the
    inverse's DC gain) is carried into the next ``tail_seeks - 1`` seeks.
    No inverse is held until :meth:`invert` or :meth:`hold` is called.

    Parameters
    ----------
    settings : SeekSettings
        Its ``kf`` (seek length ``N = kf + 1`` samples), ``tail_seeks`` (the carried tail,
        ``N * tail_seeks`` samples), ``d`` (the trajectory, eq. 1, until :meth:`use_d`),
        ``inverse_method`` and ``taylor_order`` (what :meth:`invert` computes).
    coefficients : callable, optional
        ``coefficients(inverse) -> inverse``: how each held inverse's coefficients are
        stored (e.g. rounded to a DSP's words); default None: float64 as computed.
    compiled : bool or None
        Whether the inverses and their responses run compiled (the same bits,
        :mod:`~adaptive_inverse.method.blas_kernels`); None: the process's choice
        (:func:`~adaptive_inverse.method.compiled.wanted`), fixed here for the whole run.
    """

    def __init__(self, settings: SeekSettings, coefficients=None, compiled: bool | None = None):
        self.compiled = wanted(compiled)
        self.N = settings.kf + 1
        #: how the inverse's coefficients are stored (None: float64 as computed)
        self.coefficients = coefficients
        self.taylor_order = settings.taylor_order
        self.method = settings.inverse_method
        self.K = self.N * settings.tail_seeks
        self.d = settings.d
        self._steps = command_steps(settings.d, self.K)
        self._tail = np.zeros(self.K)
        self.inverse: Inverse | None = None

    def use_d(self, d: int) -> None:
        """The trajectory of eq. (1) with ``d`` from the next seek on (the held inverse's
        response to it recomputed); the seeks already commanded keep theirs in the tail."""
        if d != self.d:
            self.d = int(d)
            self._steps = command_steps(self.d, self.K)
            if self.inverse is not None:
                self.hold(self.inverse)

    def hold(self, inverse: Inverse) -> None:
        """Use ``inverse`` from the next seek on: its response to ``y_d``
        (``lfilter(num, den, y_d)``, computed as
        :func:`~adaptive_inverse.method.filtering.step_contributions`
        does for the batched drives), its coefficients stored as ``coefficients`` says."""
        if self.coefficients is not None:
            inverse = self.coefficients(inverse)
        self.inverse = inverse
        self._contrib = step_contributions(
            inverse.num[None], inverse.den[None], self._steps, self.K, self.compiled
        )[0]

    def invert(self, B, A, inverse: Inverse | None = None) -> None:
        """Hold the inverse of ``B/A`` (the paper's: Taylor, eq. 7-8; or another
        :mod:`~adaptive_inverse.method.nmp_inverses` method); :class:`InversionError` if
        impossible.  ``inverse``: that inverse, already computed (``adaptive_safe``'s
        prediction gate inverts the candidate first)."""
        if inverse is None:
            inverse = nmp_inverse(B, A, self.method, self.taylor_order, self.compiled)
        self.hold(inverse)

    def dc_gain(self):
        """The held inverse's final value of ``r`` for a unit ``y_d``."""
        return self.inverse.dc_gain

    def next_seek(self) -> np.ndarray:
        """``r`` of the next seek (relative to its start track); the last axis is time
        (:class:`.batched.BatchedCommand` holds one row per drive)."""
        N, tail, contrib = self.N, self._tail, self._contrib
        r = tail[..., :N] + contrib[..., :N]
        tail[..., :-N] = tail[..., N:] + contrib[..., N:] - self.dc_gain()
        tail[..., -N:] = 0.0
        return r


class PlantLoop:
    """The synthetic STW over consecutive seeks: one linear map per encoder gain,
    the loop state carried from seek to seek.

    The maps (:meth:`.plant.Plant.seek_maps`) are computed the first time a gain occurs
    and kept in ``maps``; the state starts at rest (zero).

    Parameters
    ----------
    plant : Plant
        The truth (as the seeks see it: :meth:`.plant.Plant.seeking`).
    n_samples : int
        Samples per seek, ``N = kf + 1``.
    """

    def __init__(self, plant: Plant, n_samples: int):
        self.plant = plant
        self.N = n_samples
        self.maps = {}
        nx = plant.loop_ss[0].shape[0]
        self._x = np.zeros(nx)
        self._u = np.empty(nx + 2 * n_samples)
        self._nx = nx

    def seek(self, gain: float, r, v) -> np.ndarray:
        """Measured position of one seek at encoder gain ``gain`` with input ``r``, noise ``v``."""
        mp = self.maps.get(gain)
        if mp is None:
            mp = self.maps[gain] = self.plant.seek_maps(gain, self.N)
        u, nx, N = self._u, self._nx, self.N
        u[:nx] = self._x
        u[nx : nx + N] = r
        u[nx + N :] = v
        y = self.plant.quantise(mp.out @ u)
        self._x = mp.end @ u - mp.equilibrium
        return y


#: ``rls.form`` -> the estimator of :data:`~adaptive_inverse.method.estimators.RLS_FORMS`
# (``fixed_covariance``: the
#: form of ``adaptive_fixed_covariance``, which sets it).
RLS_FORM_NAMES = {"square_root": "fast", "covariance": "reference", "fixed_covariance": "fixed"}


def model_polys(model):
    """The identified model as ``(B, A)``, from a pair or a ``control.TransferFunction``.

    Parameters
    ----------
    model : (B, A), control.TransferFunction or None
        What :func:`run_seeks` takes as ``model``.

    Returns
    -------
    (B, A) or None
        ``model`` itself when it is a pair (or None), else its polynomials
        (:func:`~adaptive_inverse.method.polynomials.tf_polys`).
    """
    return None if model is None else tf_polys(model) if hasattr(model, "num") else model


def _estimator(variant: Variant, settings: SeekSettings, model, theta0, rls, rls_dtype):
    if not variant.adaptive:
        if model is None:
            raise ValueError("the nonadaptive run needs a model for its fixed inverse")
        return FixedModel(*model)  # (B, A): run_seeks passes model_polys(model)
    if not callable(rls) and rls not in RLS_FORMS:
        raise ValueError(f"rls must be one of {tuple(RLS_FORMS)} or a factory, got {rls!r}")
    kwargs = dict(
        p0=variant.p0,
        theta0=theta0,
        forgetting=variant.forgetting,
        reset_seek=variant.covariance_reset_seek,
        leak=variant.leak,
        leak_seeks=variant.leak_seeks,
        leak_start=variant.leak_start,
    )
    kwargs["dtype"] = rls_dtype
    factory = rls if callable(rls) else RLS_FORMS[rls]
    return factory(settings.n, settings.m, **kwargs)


def _prefilter(variant: Variant, settings: SeekSettings, dt: float):
    if variant.prefilter_order > 0:
        return ButterworthPrefilter(
            variant.prefilter_order,
            variant.prefilter_corner_hz,
            dt,
            settings.kf + 1,
            rest=variant.prefilter_rest(settings.first_track - 1),
        )
    return NoPrefilter()


def run_seeks(
    plant: Plant,
    variant: Variant,
    settings: SeekSettings = SeekSettings(),
    seed: int = 0,
    model=None,
    theta0=None,
    rls=None,
    rls_dtype=np.float64,
    coefficients=None,
) -> SeekRun:
    """Run consecutive single-track seeks on the synthetic STW.

    Parameters
    ----------
    plant : Plant
        The truth; the run uses :meth:`.plant.Plant.seeking` of it (the loop linearised at a
        single-track seek's motion).
    variant : Variant
        What the run does (:func:`paper_variant`).
    settings : SeekSettings
        Seek count and length, trajectory, inverse, settling band and RLS orders.
    seed : int
        Seed of the noise stream (``numpy.random.default_rng``).  The same
        seed gives the same noise for every variant.
    model : (B, A) or control.TransferFunction, optional
        The identified (fitted) model: the fixed inverse's (nonadaptive; required there),
        the reference of the structure monitor (:mod:`~adaptive_inverse.method.structure`; every
        variant), and the
        fixed inverse ``adaptive_safe`` starts from and falls back to (required there).
    theta0 : array_like, optional
        Initial estimate (adaptive); default unity gain.
    rls : {"fast", "reference", "fixed", "ud"} or callable, optional
        Per-seek square-root least-squares form, per-sample eq. (14)-(16), eq. (14)-(16)
        with ``P`` held after the covariance-reset seek (the paper's fixed covariance), or
        Bierman's UD form (:data:`~adaptive_inverse.method.estimators.RLS_FORMS`); or a factory
        ``rls(n, m, p0=, theta0=, forgetting=, reset_seek=, leak=, leak_seeks=, leak_start=,
        dtype=)`` of an estimator (e.g.
        :class:`~adaptive_inverse.method.estimators.FixedPointRLS`); default the
        variant's ``rls_form`` (``square_root`` is ``fast``).
    rls_dtype : numpy dtype
        Arithmetic of the RLS: the reference form in any (``np.longdouble`` for 80-bit), the
        square-root form in ``np.float64`` or ``np.float32``.
    coefficients : callable, optional
        ``coefficients(inverse) -> inverse``: how each inverse's coefficients are stored
        (e.g. rounded to a DSP's words,
        :func:`~adaptive_inverse.studies.dsp.stored_coefficients`); default float64.

    Returns
    -------
    SeekRun
        The per-seek results.

    Raises
    ------
    ValueError
        If the nonadaptive run, or an adaptive run with an acceptance rule other than
        ``always``, has no ``model``, or ``rls`` is neither a known form nor callable.
    InversionError
        If the first seek's model (the initial estimate, ``theta0`` or unity gain, or the
        fixed model) cannot be inverted.
    RunError
        If a seek's measured position or the RLS estimate is not finite, or more than
        :data:`MAX_INVERSE_FAILURES` of the seeks could not re-invert their estimate.
    """
    s = settings
    rls = RLS_FORM_NAMES[variant.rls_form] if rls is None else rls
    plant = plant.seeking()  # linearised at a single-track seek's motion (pivot friction)
    fixed = model_polys(model)
    estimator = _estimator(variant, s, fixed, theta0, rls, rls_dtype)
    prefilter = _prefilter(variant, s, plant.sample_time) if estimator.adaptive else None
    supervisor = acceptance_supervisor(variant, s, fixed) if estimator.adaptive else None
    N, S = s.kf + 1, s.n_seeks
    noise = plant.noise(np.random.default_rng(seed), S * N).reshape(S, N)
    tracks = s.first_track + np.arange(S)
    gains = plant.seek_gain(tracks)
    command = SeekCommand(s, coefficients)
    if hasattr(estimator, "compiled"):  # the run's one choice (FastRLS's update reads it)
        estimator.compiled = command.compiled
    initial = fixed if supervisor is not None else estimator.model()
    command.invert(*initial)
    initial_inverse = command.inverse
    loop = PlantLoop(plant, N)

    y_rec = np.empty((S, N))
    r_rec = np.empty((S, N))
    n_nmp = np.empty(S, int)
    k_p = np.empty(S, int)
    held = np.full(S, -1)  # the estimate each seek holds (-1: the initial model)
    current = -1
    accepted_at = -1  # adaptive_safe: the seek whose estimate it accepted last (-1: none)
    failed = np.zeros(S, bool)
    rejected = np.zeros(S, bool)
    thetas = np.full((S, s.n + s.m + 1), np.nan)
    d_rec = np.empty(S, int)
    for i in range(S):
        d_rec[i] = command.d
        n_nmp[i] = command.inverse.n_nmp
        k_p[i] = command.inverse.delay
        held[i] = current
        r = r_rec[i] = command.next_seek()
        y = y_rec[i] = loop.seek(gains[i], r, noise[i])
        if not np.all(np.isfinite(y)):
            raise RunError(
                f"{variant.name}: seek {i + 1}: the measured position is not "
                "finite (the loop or the inverse diverged)"
            )
        if not estimator.adaptive:
            continue
        start = tracks[i] - 1.0  # absolute position of the seek start
        sig = variant.to_regressor_units(prefilter(y, r, start), start)
        estimator.update(*stacked_regressors(sig.ravel(), N, s.n, s.m))
        thetas[i] = estimator.estimate()
        if not np.all(np.isfinite(thetas[i])):
            raise RunError(
                f"{variant.name}: seek {i + 1}: the RLS estimate is not finite "
                "(check rls.p0 and the regressor units)"
            )
        # re-invert for the next seek; keep the held inverse if impossible
        if i + 1 < S:
            model = estimator.model()
            if supervisor is not None:
                st = settling_time(y, 1.0, s.window)
                first = max(0, i + 1 - HISTORY_SEEKS)  # the prediction gate's data
                base = tracks[first] - 1.0
                shift = (tracks[first : i + 1] - 1.0 - base)[:, None]
                action = supervisor.after_seek(
                    int(st.samples),
                    bool(st.censored),
                    *model,
                    (r_rec[first : i + 1] + shift).ravel(),
                    (y_rec[first : i + 1] + shift).ravel(),
                )
                if action == "fixed":
                    command.hold(initial_inverse)
                    current = -1
                    continue
                if action != "adapt":
                    rejected[i + 1] = True
                    if not supervisor.structure_ok and accepted_at >= 0:
                        # projection (.acceptance, step 6)
                        estimator.theta = thetas[accepted_at].copy()
                    if action == "readopt":
                        command.invert(
                            *supervisor.accepted, inverse=supervisor.inverse(*supervisor.accepted)
                        )
                        current = accepted_at
                    continue
            elif variant.rejects(*model):
                rejected[i + 1] = True
                continue
            try:
                command.invert(*model, inverse=supervisor and supervisor.inverse(*model))
                current = i
                if supervisor is not None:
                    accepted_at = i
                    supervisor.accept(*model)
                if variant.online_d and i + 2 >= variant.online_d_from:  # seek i + 2's d
                    inv = command.inverse
                    d = choose_d(*model, inv.num, inv.den, variant.online_d, N, s.window)
                    command.use_d(int(d[0]))
            except InversionError:
                failed[i + 1] = True
                if supervisor is not None:
                    supervisor.inversion_failed()

    if failed.mean() > MAX_INVERSE_FAILURES:
        raise RunError(
            f"{variant.name}: {int(failed.sum())} of {S} estimates could not be "
            f"inverted (more than {MAX_INVERSE_FAILURES:.0%}): the run would "
            "describe held inverses, not the method"
        )
    p_trace = estimator.traces() if estimator.adaptive else np.full(S, np.nan)
    st = settling_time(y_rec, 1.0, s.window)
    monitor = monitor_run(n_nmp, held, thetas, initial, s.n, s.m, fixed, variant.guard_cancellation)
    return SeekRun(
        variant=variant.name,
        track=tracks,
        encoder_gain=gains,
        y=y_rec,
        r=r_rec,
        settling=st.samples,
        censored=st.censored,
        n_nmp=n_nmp,
        inverse_failed=failed,
        estimate_rejected=rejected,
        theta=thetas,
        p_trace=p_trace,
        k_p=k_p,
        cancelled_pairs=monitor.cancelled_pairs,
        estimate_nmp=monitor.estimate_nmp,
        structure_changed=monitor.structure_changed,
        fixed_held=(held < 0) if supervisor is not None else np.zeros(S, bool),
        trajectory_d=d_rec,
        meta=dict(
            seed=seed,
            rls=rls if isinstance(rls, str) else getattr(rls, "name", type(rls).__name__),
            n=s.n,
            m=s.m,
            guard=variant.guard,
            n_plants=len(loop.maps),
            structure_reference=monitor.reference is not None,
            acceptance=None if variant.acceptance is None else variant.acceptance.rule,
            **({"online_d": list(variant.online_d)} if variant.online_d else {}),
            **({"arithmetic": estimator.stats()} if hasattr(estimator, "stats") else {}),
        ),
    )


def acceptance_supervisor(variant: Variant, settings: SeekSettings, fixed):
    """``adaptive_safe``'s :class:`~adaptive_inverse.method.acceptance.Supervisor` for one run
    (None: every estimate is inverted).

    Parameters
    ----------
    variant : Variant
        The run's variant: its ``acceptance`` rule and guard thresholds.
    settings : SeekSettings
        Its settings: the prediction gate's seek length, ``d``, inverse and band.
    fixed : (B, A) or None
        The identified model: the structure gate's reference, the fixed inverse's.

    Returns
    -------
    Supervisor or None
        None without an acceptance rule or with the rule ``always``.

    Raises
    ------
    ValueError
        If the rule needs the identified model and ``fixed`` is None.
    """
    rule = variant.acceptance
    if rule is None or rule.rule == "always":
        return None
    if fixed is None:
        raise ValueError(
            f"{variant.name} needs the identified model: it starts from and falls back to "
            "its fixed inverse"
        )
    return Supervisor(
        rule,
        Structure.of(*fixed, cancellation=variant.guard_cancellation),
        pole_radius=variant.guard_pole_radius,
        cancellation=variant.guard_cancellation,
        censored_value=settings.kf + 1,
        predictor=SeekPredictor(
            settings.kf + 1,
            settings.d,
            settings.inverse_method,
            settings.taylor_order,
            settings.window * (1.0 - rule.band_margin),
        ),
    )


def ideal_settling_time(B, A, settings: SeekSettings = SeekSettings()) -> int:
    """Settling time (samples) of :func:`ideal_response` in the band ``settings.window``.

    Parameters
    ----------
    B, A : array_like
        The model ``B/A`` (numerator and denominator coefficients).
    settings : SeekSettings
        Its ``kf``, ``d``, ``inverse_method``, ``taylor_order`` and ``window`` (track).

    Returns
    -------
    int
        The last sample outside the band (-1 if none; :func:`settling_time`).
    """
    return int(settling_time(ideal_response(B, A, settings), 1.0, settings.window).samples)


def ideal_response(B, A, settings: SeekSettings = SeekSettings()) -> np.ndarray:
    """Noise-free response of the model ``B/A`` to its own inverse (eq. 9), N samples
    (:func:`~adaptive_inverse.method.nmp_inverses.ideal_response` with the default settings).

    Parameters
    ----------
    B, A : array_like
        The model ``B/A`` (numerator and denominator coefficients).
    settings : SeekSettings
        Its ``kf`` (``N = kf + 1``), ``d``, ``inverse_method`` and ``taylor_order``.

    Returns
    -------
    ndarray
        ``(N,)`` position (tracks) for a single-track seek (target 1).
    """
    return _ideal_response(B, A, settings)
