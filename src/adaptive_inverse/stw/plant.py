"""The synthetic servo track writer: the "truth" closed loop of the study.

The STW is not available, so its closed loop is synthesised from a closed-loop
model: by default the paper's own, the DC-normalised eq. (10); any other
stable, strictly proper loop from a file (:mod:`.loop`).  With ``H = B/A``
that model, the loop transfer
function is ``L = B/(A - B)`` (so ``L/(1+L) = H``; ``A - B`` has its root at
``z = 1``: the loop contains an integrator).  An optional unmodelled
structural mode ``M(z)`` multiplies the loop, ``L' = L M``.

The optical encoder's gain varies with track ``x`` (Section III-A, Fig. 3):
``k(x) = k0 + delta sin(2 pi x / period)``, period 56 tracks.  With the gain
in the measurement path the measured position is

    y_m = H_k r + S_k v,   H_k = k L'/(1 + k L'),   S_k = 1/(1 + k L'),

which for ``M = 1`` is ``H_k = k B / (A + (k-1) B)`` (unity DC gain kept;
the variation is largest near the 1 kHz bandwidth).  ``v`` is the sensor
noise plus an optional output disturbance, both fed back by the loop as on
the real machine.

The recorded signal is quantised to the encoder
resolution.  A seek to track ``i`` uses ``H`` at track ``i`` (LTI within a
seek); the loop's state carries over from seek to seek.

The actuator's pivot bearing has Dahl friction (:func:`dahl_describing_function`):
below its break-away displacement it acts as a spring, stiffer the smaller the
motion.  Linearised by its describing function at the motion's amplitude, it
makes the loop depend on how far the arm moves (:func:`pivot_factor`): the
low-level identification (0.2 track rms) sees a stiffer pivot than a one-track
seek.  The nominal loop is the loop at the reference identification's amplitude
(``pivot_reference_rms``); :meth:`Plant.at_amplitude` and :meth:`Plant.seeking`
give the loop at another amplitude and during the seeks.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ..config.defaults import DEFAULTS
from ..method.libraries import scipy_module
from ..method.polynomials import polymul, tf_polys, trim_leading_zeros
from .loop import ClosedLoop, load_closed_loop
from .model import DEFAULT_MODEL_FILE

linalg = scipy_module("linalg")

if TYPE_CHECKING:  # python-control only where a TransferFunction is returned
    import control

__all__ = [
    "LOOP_KEYS",
    "SEEK_AMPLITUDE",
    "SMALL_AMPLITUDE",
    "Plant",
    "PlantParams",
    "SeekMaps",
    "dahl_describing_function",
    "encoder_gain",
    "identification_amplitude",
    "narrowband_disturbance",
    "params_from_config",
    "pivot_factor",
    "pivot_resonance",
    "plant_from_config",
    "structural_mode",
]

_P = DEFAULTS["plant"]

#: Config keys of the ``plant`` section that choose the loop rather than its variations.
LOOP_KEYS = ("model_file", "normalise_dc", "calibration")


@dataclass(frozen=True)
class PlantParams:
    """Parameters of the synthetic STW (units: tracks, Hz, samples); defaults
    from the config schema (``plant`` section).

    Attributes
    ----------
    encoder_gain_offset : float
        ``k0``, the mean encoder gain (1 = calibrated encoder).
    encoder_gain_variation : float
        ``delta``, amplitude of the periodic encoder-gain fluctuation.
    encoder_period : float
        Period of the fluctuation in tracks (56: the optical grating's
        angular fringe spacing, Section III-A).
    encoder_phase_deg : float
        Phase of the fluctuation at track 0 (degrees): where the grating's
        fringe pattern starts on this drive,
        ``k(x) = k0 + delta sin(2 pi x / period + phase)``.
    loop_gain : float
        Gain of the loop (VCM torque constant times power-amplifier gain)
        relative to the nominal loop: multiplies ``L`` (1 = the nominal).
    sensor_noise : float
        Standard deviation of white sensor noise (track).
    quantisation : float
        Encoder resolution (track); 0.5 nrad = 5e-4 track.  0 disables it.
    mode_freq_hz, mode_zero_freq_hz, mode_damping : float
        Unmodelled structural mode in the loop: a pole pair at
        ``mode_freq_hz`` and a zero pair at ``mode_zero_freq_hz`` with damping
        ``mode_damping``, unity DC gain.  ``mode_freq_hz = 0`` disables it.
    pivot_freq_hz, pivot_breakaway, pivot_damping, pivot_reference_rms : float
        Pivot-bearing friction: the pre-sliding resonance ``f0 = sqrt(sigma0/m)/2pi``
        of the actuator on the pivot's vanishing-amplitude stiffness ``sigma0``
        (0 disables the friction), the Dahl break-away displacement
        ``x_b = F_c/sigma0`` (track), the viscous damping ratio of that
        resonance, and the injection rms (track) of the identification that
        gave the nominal loop (``identification.rms``'s default; the paper does
        not state its own).
    loop_gain_drift : float
        Relative change of the loop gain during the seek runs with respect to
        the identification experiment (e.g. the VCM torque constant falling
        as the coil heats up under continuous seeking).  Multiplies the
        encoder gain in :meth:`Plant.seek_gain`; 0 = no drift.
    disturbance_rms, disturbance_freq_hz, disturbance_damping : float
        Narrowband output disturbance (e.g. disk flutter / windage): white
        noise through a 2nd-order resonance at ``disturbance_freq_hz``,
        scaled to ``disturbance_rms`` (track).  ``0`` rms disables it.

    The frequencies are checked against the loop's Nyquist frequency by
    :class:`Plant`, which knows the sample time.

    Raises
    ------
    ValueError
        Naming every parameter out of range: ``k0 <= 0``, ``delta`` not in
        ``[0, k0)``, ``encoder_period <= 0``, a non-finite phase, ``loop_gain``
        not in ``(0, 2]``, negative ``sensor_noise``, ``quantisation``,
        ``mode_freq_hz``, ``pivot_freq_hz`` or ``disturbance_rms``, ``mode_zero_freq_hz <= 0``
        with the mode on, ``mode_damping <= 0``, ``pivot_breakaway <= 0``,
        ``pivot_damping`` or ``disturbance_damping`` not in ``(0, 1)``,
        ``pivot_reference_rms <= 0``, ``loop_gain_drift`` not in ``(-0.5, 0.5)``,
        ``disturbance_freq_hz <= 0``.
    """

    encoder_gain_offset: float = _P["encoder_gain_offset"]
    encoder_gain_variation: float = _P["encoder_gain_variation"]
    encoder_period: float = _P["encoder_period"]
    encoder_phase_deg: float = _P["encoder_phase_deg"]
    loop_gain: float = _P["loop_gain"]
    sensor_noise: float = _P["sensor_noise"]
    quantisation: float = _P["quantisation"]
    mode_freq_hz: float = _P["mode_freq_hz"]
    mode_zero_freq_hz: float = _P["mode_zero_freq_hz"]
    mode_damping: float = _P["mode_damping"]
    pivot_freq_hz: float = _P["pivot_freq_hz"]
    pivot_breakaway: float = _P["pivot_breakaway"]
    pivot_damping: float = _P["pivot_damping"]
    pivot_reference_rms: float = _P["pivot_reference_rms"]
    loop_gain_drift: float = _P["loop_gain_drift"]
    disturbance_rms: float = _P["disturbance_rms"]
    disturbance_freq_hz: float = _P["disturbance_freq_hz"]
    disturbance_damping: float = _P["disturbance_damping"]

    def __post_init__(self):
        checks = {
            "encoder_gain_offset": self.encoder_gain_offset > 0,
            "encoder_gain_variation": 0 <= self.encoder_gain_variation < self.encoder_gain_offset,
            "encoder_period": self.encoder_period > 0,
            "encoder_phase_deg": bool(np.isfinite(self.encoder_phase_deg)),
            "loop_gain": 0 < self.loop_gain <= 2,
            "sensor_noise": self.sensor_noise >= 0,
            "quantisation": self.quantisation >= 0,
            "mode_freq_hz": self.mode_freq_hz >= 0,
            "mode_zero_freq_hz": self.mode_zero_freq_hz > 0 or self.mode_freq_hz == 0,
            "mode_damping": self.mode_damping > 0,
            "pivot_freq_hz": self.pivot_freq_hz >= 0,
            "pivot_breakaway": self.pivot_breakaway > 0,
            "pivot_damping": 0 < self.pivot_damping < 1,
            "pivot_reference_rms": self.pivot_reference_rms > 0,
            "loop_gain_drift": -0.5 < self.loop_gain_drift < 0.5,
            "disturbance_rms": self.disturbance_rms >= 0,
            "disturbance_freq_hz": self.disturbance_freq_hz > 0,
            "disturbance_damping": 0 < self.disturbance_damping < 1,
        }
        bad = [k for k, ok in checks.items() if not ok]
        if bad:
            raise ValueError(
                f"invalid plant parameters: {', '.join(f'{k}={getattr(self, k)!r}' for k in bad)}"
            )

    def frequencies_hz(self) -> dict:
        """The frequency-valued parameters in use (each must lie below Nyquist)."""
        out = {}
        if self.mode_freq_hz > 0:
            out.update(mode_freq_hz=self.mode_freq_hz, mode_zero_freq_hz=self.mode_zero_freq_hz)
        if self.disturbance_rms > 0:
            out["disturbance_freq_hz"] = self.disturbance_freq_hz
        if self.pivot_freq_hz > 0:
            out["pivot_freq_hz"] = self.pivot_freq_hz
        return out


#: Equivalent sinusoidal amplitude (track) of a single-track seek's motion: a
#: 1-track move is one half-cycle of the friction's hysteresis loop, amplitude 1/2.
SEEK_AMPLITUDE = 0.5


def identification_amplitude(rms: float) -> float:
    """Equivalent sinusoidal amplitude (track) of a multisine of ``rms`` track:
    the amplitude of a sinusoid with the same rms, ``sqrt(2) rms``.

    Parameters
    ----------
    rms : float
        Rms of the injected multisine (track).

    Returns
    -------
    float
        ``sqrt(2) rms`` (track).
    """
    return float(np.sqrt(2.0) * rms)


#: Below this ``A/x_b`` the describing function is its series ``g = 1 - 3a^2/8``,
#: ``eta = 4a/(3 pi)`` (matches the quadrature to 1e-12 at 1e-3; the quadrature's sums
#: cancel below ~1e-6 and give 0/0 at 1e-300).
SMALL_AMPLITUDE = 1e-3


def dahl_describing_function(a, n: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    """Describing function of Dahl friction under ``x = A sin(theta)``, ``a = A/x_b``.

    Dahl's model (rate-independent, exponent 1): ``dF/dx = sigma0 (1 - F sgn(dx)/F_c)``,
    ``x_b = F_c/sigma0``.  On the rising branch from ``(-A, -F_0)``,
    ``F = F_c - (F_c + F_0) exp(-(x + A)/x_b)``, and ``F_0 = F_c tanh(a)`` closes the
    loop.  ``g -> 1``, ``eta -> 0`` as ``a -> 0`` (a spring; below
    :data:`SMALL_AMPLITUDE` the series); ``g eta -> 4/(pi a)`` as ``a -> inf``
    (Coulomb friction).

    Parameters
    ----------
    a : float or 1-D array_like
        ``A/x_b``, the motion amplitude over the break-away displacement
        (dimensionless, > 0).
    n : int
        Points of the midpoint quadrature over one cycle of ``theta`` (for ``a`` at or
        above :data:`SMALL_AMPLITUDE`).

    Returns
    -------
    g, eta : ndarray, shape (len(a),) (a float gives shape (1,))
        The in-phase stiffness of the fundamental over ``sigma0``, and its loss
        factor (quadrature over in-phase part).
    """
    a = np.atleast_1d(np.asarray(a, float))
    small = a < SMALL_AMPLITUDE  # the quadrature cancels there: the series is exact to O(a^4)
    if small.any():
        g, eta = np.empty_like(a), np.empty_like(a)
        g[small], eta[small] = 1 - 3 * a[small] ** 2 / 8, 4 * a[small] / (3 * np.pi)
        if (~small).any():
            g[~small], eta[~small] = dahl_describing_function(a[~small], n)
        return g, eta
    a = a[:, None]
    th = (np.arange(n) + 0.5) * (2 * np.pi / n)
    x = a * np.sin(th)  # in units of x_b
    f0 = np.tanh(a)  # F/F_c at the turning points
    rising = np.cos(th) > 0
    F = np.where(rising, 1 - (1 + f0) * np.exp(-(x + a)), -1 + (1 + f0) * np.exp(x - a))
    w = 2 / n  # (1/pi) * dtheta
    g = np.sum(F * np.sin(th), axis=1) * w / a[:, 0]
    q = np.sum(F * np.cos(th), axis=1) * w / a[:, 0]
    return g, q / g


def pivot_resonance(params: PlantParams, amplitude: float) -> tuple[float, float]:
    """``(f, zeta)`` of the pivot's pre-sliding resonance at a motion amplitude (track):
    ``f = f0 sqrt(g)``, ``zeta = pivot_damping + eta/2`` (the friction's hysteresis
    loss as equivalent viscous damping at the resonance).

    Parameters
    ----------
    params : PlantParams
        ``f0 = pivot_freq_hz``, ``pivot_breakaway`` and ``pivot_damping`` are used.
    amplitude : float
        ``A``, the motion's sinusoidal amplitude (track); ``(g, eta)`` are
        :func:`dahl_describing_function` at ``A/pivot_breakaway``.

    Returns
    -------
    f, zeta : float
        Resonance frequency (Hz) and damping ratio.
    """
    g, eta = dahl_describing_function(amplitude / params.pivot_breakaway)
    return float(params.pivot_freq_hz * np.sqrt(g[0])), float(params.pivot_damping + eta[0] / 2)


def pivot_factor(params: PlantParams, dt: float, amplitude: float | None):
    """``(num, den)`` of ``F(z)``, the loop at motion ``amplitude`` over the nominal loop.

    With the pivot as a spring ``k(A) (1 + j eta(A))`` on the actuator's mass ``m``,
    ``P(A) = 1/(m s^2 + k(A)(1 + j eta))`` and the loop ``L(A) = L P(A)/P(A_ref)``:

        F(s) = (s^2 + 2 z_r w_r s + w_r^2) / (s^2 + 2 z_A w_A s + w_A^2),

    resonances from :func:`pivot_resonance` at ``A`` and at the reference amplitude
    (``pivot_reference_rms``); ``F(0) = (w_r/w_A)^2``: a softer pivot lowers the
    loop gain below the resonance, by about ``(w_r^2 - w_A^2)/w^2`` well above it.
    Tustin, prewarped at ``w_A``.  ``(1, 1)`` without friction, for ``amplitude``
    None and at the reference amplitude itself.

    Parameters
    ----------
    params : PlantParams
        The pivot's parameters (``pivot_freq_hz = 0``: no friction);
        ``pivot_reference_rms`` gives the reference amplitude
        (:func:`identification_amplitude`).
    dt : float
        Sample time (s).
    amplitude : float or None
        ``A``, the motion's sinusoidal amplitude (track).

    Returns
    -------
    num, den : ndarray
        Descending powers of ``z``, ``den`` monic; ``(array([1.]), array([1.]))``
        in the three cases above.
    """
    one = (np.ones(1), np.ones(1))
    a_ref = identification_amplitude(params.pivot_reference_rms)
    if params.pivot_freq_hz == 0 or amplitude is None or np.isclose(amplitude, a_ref, 1e-12, 0):
        return one
    fr, zr = pivot_resonance(params, a_ref)
    fa, za = pivot_resonance(params, amplitude)
    wr, wa = 2 * np.pi * fr, 2 * np.pi * fa
    num_c = np.array([1.0, 2 * zr * wr, wr**2])
    den_c = np.array([1.0, 2 * za * wa, wa**2])
    return tustin_prewarped(num_c, den_c, wa, dt)


def encoder_gain(track, params: PlantParams) -> np.ndarray:
    """``k(x) = k0 + delta sin(2 pi x / period + phase)`` at track(s) ``x``.

    The track is reduced modulo the period first, so that every visit of a track
    phase gives bit-identical gains.

    Parameters
    ----------
    track : float or array_like
        ``x``, the track(s).
    params : PlantParams
        ``k0 = encoder_gain_offset``, ``delta = encoder_gain_variation``,
        ``period = encoder_period`` (tracks), ``phase = encoder_phase_deg`` (degrees).

    Returns
    -------
    ndarray
        The encoder gain at each track (shape of ``track``).
    """
    # reduce modulo the period first, so every visit of a track phase gives
    # bit-identical gains (seek runs cache one seek map per distinct gain)
    x = np.mod(np.asarray(track, float), params.encoder_period)
    return params.encoder_gain_offset + params.encoder_gain_variation * np.sin(
        2 * np.pi * x / params.encoder_period + np.deg2rad(params.encoder_phase_deg)
    )


def structural_mode(params: PlantParams, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(num, den)`` of the unity-DC-gain mode ``M(z)`` at sample time ``dt``.

    Tustin, prewarped at the pole frequency: ``scipy.signal.cont2discrete`` at
    the warped sample time ``2 tan(w_p T/2)/w_p``, the arithmetic of
    ``control.sample_system(..., method="tustin", prewarp_frequency=w_p)``
    (tested equal), without importing python-control.  ``den`` is monic.

    ``M(s) = (s^2/w_z^2 + 2 zeta s/w_z + 1)/(s^2/w_p^2 + 2 zeta s/w_p + 1)``.

    Parameters
    ----------
    params : PlantParams
        ``w_p = 2 pi mode_freq_hz``, ``w_z = 2 pi mode_zero_freq_hz``,
        ``zeta = mode_damping`` (the same damping for poles and zeros).
    dt : float
        Sample time (s).

    Returns
    -------
    num, den : ndarray
        Descending powers of ``z``; ``(array([1.]), array([1.]))`` when
        ``mode_freq_hz = 0`` (no mode).
    """
    if params.mode_freq_hz == 0:
        return np.ones(1), np.ones(1)
    wp = 2 * np.pi * params.mode_freq_hz
    wz = 2 * np.pi * params.mode_zero_freq_hz
    z = params.mode_damping
    num_c = np.array([1 / wz**2, 2 * z / wz, 1.0])
    den_c = np.array([1 / wp**2, 2 * z / wp, 1.0])
    return tustin_prewarped(num_c, den_c, wp, dt)


def tustin_prewarped(num_c, den_c, w: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(num, den)`` (``den`` monic) of ``num_c(s)/den_c(s)`` by Tustin prewarped at ``w``
    (rad/s): ``scipy.signal.cont2discrete`` at the warped sample time ``2 tan(w T/2)/w``."""
    t_warp = 2 * np.tan(w * dt / 2) / w
    from ..method.libraries import scipy_signal

    signal = scipy_signal()

    numd, dend, _ = signal.cont2discrete((num_c, den_c), t_warp, method="bilinear")
    num, den = trim_leading_zeros(numd[0, :]), trim_leading_zeros(dend)
    return num / den[0], den / den[0]


@dataclass(frozen=True)
class SeekMaps:
    """Linear map of one seek of ``N`` samples at a fixed encoder gain.

    With ``u = [x0; r; v]`` (state, reference, noise; length ``nx + 2N``):
    ``y = out @ u`` (N,) and ``x_N = end @ u`` (nx,).  Made by :meth:`Plant.seek_maps`.

    Attributes
    ----------
    out : ndarray, shape (N, nx + 2N)
        Map from ``u`` to the measured positions ``y_m`` of the seek (track).
    end : ndarray, shape (nx, nx + 2N)
        Map from ``u`` to the state after the seek, ``x_N``.
    equilibrium : ndarray, shape (nx,)
        The state at rest with ``r = 1`` (and ``v = 0``).
    """

    out: np.ndarray
    end: np.ndarray
    equilibrium: np.ndarray


def _default_nominal():
    return load_closed_loop(DEFAULT_MODEL_FILE)  # eq. (10), its stated unity DC gain


#: Largest condition number of the closed loop's eigenvector matrix for which
#: :func:`modal_coordinates` changes coordinates (above it the modes are nearly defective).
MODAL_CONDITION_LIMIT = 1e10


def modal_coordinates(F, g, h):
    """``(F, g, h)`` in the real modal coordinates of the closed loop ``F - g h``.

    ``scipy.signal.tf2ss`` gives the controllable companion form, whose states for a loop
    with integrators and poles near ``z = 1`` differ by orders of magnitude: on a 20 us
    loop ``cond(I - Ac)`` is 1e11 and the rest state per track 2e6, so the seek maps'
    products lose the response to round-off (a 0.01-track error, a divergent ``Ac^N``).  In
    the closed loop's modal coordinates (one real 1x1 or 2x2 block per pole, ``cdf2rdf``)
    ``cond(I - Ac)`` is 20-100 on every loop tried.  The transfer function is the same; a
    nearly defective closed loop keeps the companion form."""
    Ac = F - np.outer(g, h)
    w, V = linalg.eig(Ac)
    if not np.all(np.isfinite(w)) or np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
        return F, g, h
    order = np.lexsort((-w.imag, np.round(w.real, 12), np.abs(w.imag) == 0))
    w, V = w[order], V[:, order]
    try:
        _, Vr = linalg.cdf2rdf(w, V)
    except ValueError:  # conjugates not paired as cdf2rdf needs them
        return F, g, h
    Vr = np.real(Vr)
    Ti = linalg.inv(Vr)
    return Ti @ F @ Vr, Ti @ g, h @ Vr


@dataclass(frozen=True)
class Plant:
    """The synthetic STW: a closed-loop model plus :class:`PlantParams`.

    Attributes
    ----------
    params : PlantParams
        The STW's encoder, noise, structural-mode, pivot, drift and disturbance
        parameters (default: the schema's).
    nominal : ClosedLoop or control.TransferFunction
        The closed loop it is built on (a discrete-time transfer function if not
        a :class:`ClosedLoop`; default eq. 10 from :data:`DEFAULT_MODEL_FILE`
        with its stated unity DC gain); its sample time is the plant's.
    amplitude : float or None
        Amplitude (track) of the motion the loop is linearised at (pivot
        friction, :func:`pivot_factor`); None: the nominal loop's (the
        reference identification's).

    Raises
    ------
    ValueError
        When the nominal loop's sample time is not finite and > 0, or a frequency
        in use (:meth:`PlantParams.frequencies_hz`) is at or above its Nyquist
        frequency.
    """

    params: PlantParams = field(default_factory=PlantParams)
    nominal: ClosedLoop | control.TransferFunction = field(default_factory=_default_nominal)
    #: amplitude (track) of the motion the loop is linearised at (pivot friction);
    #: None: the nominal loop's (the reference identification's)
    amplitude: float | None = None

    def __post_init__(self):
        dt = self.sample_time
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"the nominal loop needs a sample time > 0, got {dt!r}")
        nyq = 0.5 / dt
        bad = {k: f for k, f in self.params.frequencies_hz().items() if not f < nyq}
        if bad:
            raise ValueError(
                "plant frequencies at or above the loop's Nyquist frequency "
                f"{nyq:.1f} Hz: " + ", ".join(f"{k}={f!r}" for k, f in bad.items())
            )

    @property
    def sample_time(self) -> float:
        """``T`` (s), the nominal loop's."""
        return float(self.nominal.dt)

    @cached_property
    def nominal_polys(self) -> tuple[np.ndarray, np.ndarray]:
        """``(B, A)`` of the nominal closed loop (``A`` monic)."""
        if isinstance(self.nominal, ClosedLoop):
            return self.nominal.num, self.nominal.den
        return tf_polys(self.nominal)

    @cached_property
    def loop_polys(self) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of ``L' = L M F`` (descending powers): the
        structural mode ``M`` and the pivot friction ``F`` at :attr:`amplitude`."""
        B, A = self.nominal_polys
        Bp = np.concatenate((np.zeros(A.size - B.size), B))
        Ln, Ld = B * self.params.loop_gain, A - Bp
        Mn, Md = structural_mode(self.params, self.sample_time)
        Ln, Ld = polymul(Ln, Mn), polymul(Ld, Md)
        Fn, Fd = pivot_factor(self.params, self.sample_time, self.amplitude)
        if Fn.size == 1:
            return Ln, Ld
        return polymul(Ln, Fn), polymul(Ld, Fd)

    def at_amplitude(self, amplitude: float | None) -> Plant:
        """The plant linearised at a motion amplitude (track; None: the nominal loop's)."""
        return replace(self, amplitude=None if amplitude is None else float(amplitude))

    def seeking(self) -> Plant:
        """The plant during single-track seeks (:data:`SEEK_AMPLITUDE`)."""
        return self.at_amplitude(SEEK_AMPLITUDE)

    def identifying(self, rms: float) -> Plant:
        """The plant during an identification with a multisine of ``rms`` track
        (:func:`identification_amplitude`)."""
        return self.at_amplitude(identification_amplitude(rms))

    def gain(self, track) -> np.ndarray:
        """Loop gain factor ``k(x)`` at track(s) ``x`` during identification."""
        return encoder_gain(track, self.params)

    def seek_gain(self, track) -> np.ndarray:
        """Loop gain factor during the seek runs: ``k(x) (1 + loop_gain_drift)``."""
        return encoder_gain(track, self.params) * (1.0 + self.params.loop_gain_drift)

    def closed_loop_polys(self, k: float):
        """``(num, den)`` of ``H_k`` and ``(num, den)`` of ``S_k``.

        Descending powers of ``z``, every numerator zero-padded to the length
        of its denominator, so the pairs can go to ``scipy.signal.lfilter``
        (which reads coefficients as powers of ``z^-1``) unchanged.
        """
        Ln, Ld = self.loop_polys
        Lnp = np.concatenate((np.zeros(Ld.size - Ln.size), Ln))
        den = Ld + k * Lnp
        return (k * Lnp, den), (Ld, den)

    def closed_loop(self, track) -> control.TransferFunction:
        """``H_k`` at a track, as a python-control transfer function."""
        from ..method.libraries import python_control

        control = python_control()

        (num, den), _ = self.closed_loop_polys(float(self.gain(track)))
        return control.tf(num, den, self.sample_time)

    def sensitivity(self, track) -> control.TransferFunction:
        """``S_k`` at a track: the path from sensor noise to measured position."""
        from ..method.libraries import python_control

        control = python_control()

        _, (num, den) = self.closed_loop_polys(float(self.gain(track)))
        return control.tf(num, den, self.sample_time)

    @cached_property
    def loop_ss(self):
        """``(F, g, h)`` of a realisation of ``L'`` (strictly proper)."""
        Ln, Ld = self.loop_polys
        from ..method.libraries import scipy_signal

        signal = scipy_signal()

        F, g, h, D = signal.tf2ss(Ln, Ld)
        if np.any(np.abs(D) > 0):
            raise ValueError("loop must be strictly proper")
        return modal_coordinates(F, g[:, 0], h[0])

    def seek_maps(self, k: float, n_samples: int) -> SeekMaps:
        """Stacked response of a seek at encoder gain ``k`` (see :class:`SeekMaps`).

        State equations (``e = r - y_m`` into the loop, ``y_m = k h x + v``)::

            x(j+1) = (F - k g h) x(j) + g r(j) - g v(j)
            y_m(j) = k h x(j) + v(j)
        """
        F, g, h = self.loop_ss
        nx = F.shape[0]
        N = int(n_samples)
        Ac = F - k * np.outer(g, h)
        C = k * h
        # observability rows C Ac^j and reachability columns Ac^j g, j = 0..N-1
        O = np.empty((N, nx))
        Wg = np.empty((nx, N))
        row, col = C.copy(), g.copy()
        for j in range(N):
            O[j], Wg[:, j] = row, col
            row, col = row @ Ac, Ac @ col
        # Ac^N by N products, not by squaring: a companion form's Ac has a large norm, and
        # the squares' round-off (eps ||Ac^(2^k)||^2) gives a fast-sampled loop an Ac^N of
        # spectral radius > 1 (4.4 instead of 0.49 on a 20 us loop), a divergence
        AcN = np.eye(nx)
        for _ in range(N):
            AcN = Ac @ AcN
        # Markov parameters m_l = C Ac^(l-1) g; Toeplitz: y(j) gets m_(j-i) r(i), i < j
        markov = np.concatenate(([0.0], O[:-1] @ g))
        T = linalg.toeplitz(markov, np.zeros(N))
        out = np.hstack((O, T, np.eye(N) - T))  # u = [x0; r; v]
        reach = Wg[:, ::-1]  # Ac^(N-1-i) g for input i
        end = np.hstack((AcN, reach, -reach))
        equilibrium = np.linalg.solve(np.eye(nx) - Ac, g)
        return SeekMaps(out=out, end=end, equilibrium=equilibrium)

    def noise(self, rng: np.random.Generator, n_samples: int) -> np.ndarray:
        """Sensor noise plus output disturbance ``v`` (track), shape (n_samples,)."""
        p = self.params
        v = (
            p.sensor_noise * rng.standard_normal(n_samples)
            if p.sensor_noise > 0
            else np.zeros(n_samples)
        )
        if p.disturbance_rms > 0:
            v = v + narrowband_disturbance(
                rng,
                n_samples,
                p.disturbance_rms,
                p.disturbance_freq_hz,
                p.disturbance_damping,
                self.sample_time,
            )
        return v

    def quantise(self, y) -> np.ndarray:
        """Encoder quantisation of a measured position (track)."""
        q = self.params.quantisation
        y = np.asarray(y, float)
        return np.rint(y * (1.0 / q)) * q if q > 0 else y

    def simulate(self, track, r, rng: np.random.Generator | None = None) -> np.ndarray:
        """Measured position for reference ``r`` at a fixed track, from rest.

        Used by the frequency-response identification: LTI at one track,
        ``y = Q(H_k r + S_k v)``.
        """
        (hn, hd), (sn, sd) = self.closed_loop_polys(float(self.gain(track)))
        r = np.asarray(r, float)
        from ..method.libraries import scipy_signal

        signal = scipy_signal()

        y = signal.lfilter(hn, hd, r)
        if rng is not None:
            y = y + signal.lfilter(sn, sd, self.noise(rng, r.size))
        return self.quantise(y)

    def with_params(self, **changes) -> Plant:
        """The plant with some :class:`PlantParams` fields replaced (checked again)."""
        return replace(self, params=replace(self.params, **changes))


def plant_from_config(plant: dict, loop_file) -> Plant:
    """The synthetic STW of the config's ``plant`` section, on the loop in ``loop_file``.

    Parameters
    ----------
    plant : dict
        The config's ``plant`` section: ``normalise_dc`` (default False) is passed to
        :func:`~adaptive_inverse.stw.loop.load_closed_loop`, the other keys but
        :data:`LOOP_KEYS` become the :class:`PlantParams`.  ``model_file`` is not read.
    loop_file : path-like
        The closed-loop file, passed explicitly (the rule's declared input), never
        read from the config, so that every file a result depends on is declared.

    Returns
    -------
    Plant

    Raises
    ------
    LoopFileError
        When the loop file is not a valid loop.
    ValueError
        When a parameter is out of range, or a frequency is at or above the loop's
        Nyquist frequency.
    TypeError
        When the section holds a key that is not a :class:`PlantParams` field.
    """
    loop = load_closed_loop(loop_file, normalise_dc=bool(plant.get("normalise_dc", False)))
    return Plant(params=params_from_config(plant), nominal=loop)


def params_from_config(plant: dict) -> PlantParams:
    """The :class:`PlantParams` of the config's ``plant`` section (the keys that are
    not :data:`LOOP_KEYS`).

    Parameters
    ----------
    plant : dict
        The config's ``plant`` section.

    Returns
    -------
    PlantParams

    Raises
    ------
    ValueError
        Naming the keys out of range.
    TypeError
        When the section holds a key that is not a :class:`PlantParams` field.
    """
    return PlantParams(**{k: v for k, v in plant.items() if k not in LOOP_KEYS})


def narrowband_disturbance(rng, n_samples, rms, freq_hz, damping, dt) -> np.ndarray:
    """White noise through a resonance ``w^2/(s^2 + 2 z w s + w^2)`` (matched),
    scaled so its stationary rms equals ``rms`` (track).

    The resonance is discretised by matching its poles, ``exp(s_p dt)``, with a
    numerator that keeps unity DC gain; the filter runs over a burn-in of
    ``min(5/(z w dt) + 10, 100000)`` samples first, which are dropped.

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of the white noise (``n_samples`` + burn-in standard normals).
    n_samples : int
        Length of the disturbance (samples).
    rms : float
        Stationary rms of the disturbance (track).
    freq_hz : float
        Resonance frequency ``w/(2 pi)`` (Hz).
    damping : float
        ``z``, the resonance's damping ratio, in ``(0, 1)``.
    dt : float
        Sample time (s).

    Returns
    -------
    ndarray, shape (n_samples,)
        The disturbance (track).
    """
    w = 2 * np.pi * freq_hz
    poles = np.exp(dt * w * (-damping + 1j * np.sqrt(1 - damping**2)))
    a = np.real(np.poly([poles, np.conj(poles)]))
    b = [np.sum(a)]
    # stationary variance of the AR(2) driven by unit white noise, via its impulse response
    from ..method.libraries import scipy_signal

    signal = scipy_signal()

    imp = signal.lfilter(b, a, np.r_[1.0, np.zeros(int(20 / (damping * w * dt)) + 100)])
    scale = rms / np.sqrt(np.sum(imp**2))
    burn = min(int(5 / (damping * w * dt)) + 10, 100000)
    e = rng.standard_normal(n_samples + burn)
    return scale * signal.lfilter(b, a, e)[burn:]
