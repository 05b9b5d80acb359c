"""What supplies the model behind each seek's inverse (Fig. 6, Section IV).

One small object per kind, each owning its own state, so that the seek loop
only asks for a model after a seek and hands over the seek's regressors:

* :class:`FixedModel` -- the nonadaptive inverse of an off-line model (III-B);
* :class:`FastRLS` -- RLS over a whole seek as one square-root least-squares
  update (:func:`.rls.rls_seek_update`), carrying the square-root
  information factor ``R`` (``R^T R = P^{-1}``);
* :class:`ReferenceRLS` -- eq. (14)-(16) sample by sample
  (:func:`.rls.rls_reference`), carrying ``P`` itself, optionally in
  extended precision.

Both RLS forms implement covariance resetting (Section V-C): ``P`` at the
start of every seek after ``reset_seek`` is preloaded to ``P`` at the end of
seek ``reset_seek`` (the paper: ``P(i, 6) = P(2, k_f)``, ``i > 2``).
"""

from __future__ import annotations

import numpy as np

from .fixed_point import FixedPointKernel, RangeRecordingRLS, quantize, to_float
from .polynomials import theta_to_polys
from .rls import (
    covariance_trace,
    fixed_gain_block,
    rls_reference,
    rls_seek_update,
    rls_ud,
    unity_gain_theta,
)

__all__ = [
    "FastRLS",
    "FixedCovarianceRLS",
    "FixedModel",
    "FixedPointRLS",
    "RLS_FORMS",
    "RangeRLS",
    "ReferenceRLS",
    "UDRLS",
]


class FixedModel:
    """A fixed model ``(B, A)``: the nonadaptive inverse (no estimation).

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``), held as float64.
    """

    adaptive = False

    def __init__(self, B, A):
        self._B, self._A = np.asarray(B, float), np.asarray(A, float)

    def model(self):
        """``(B, A)`` as given."""
        return self._B, self._A


class _RLS:
    """State and covariance resetting shared by the two RLS forms."""

    adaptive = True

    def __init__(
        self,
        n: int,
        m: int,
        theta0=None,
        forgetting: float = 1.0,
        reset_seek: int | None = None,
        leak: float = 0.0,
        leak_seeks: float = 500.0,
        leak_start: int = 500,
    ):
        self.n, self.m = n, m
        # leakage (not in the paper): after each seek from leak_start on, theta moves a
        # fraction `leak` towards its exponential average over `leak_seeks` seeks
        self.leak, self.leak_seeks, self.leak_start = (
            float(leak),
            float(leak_seeks),
            int(leak_start),
        )
        self._theta_bar = None
        self.theta = unity_gain_theta(n, m) if theta0 is None else np.array(theta0, float)
        if self.theta.shape != (n + m + 1,):
            raise ValueError(f"theta0 must have shape ({n + m + 1},), got {self.theta.shape}")
        self.forgetting = forgetting
        self.reset_seek = reset_seek
        self._reset_state = None
        self._seek = 0

    def update(self, Phi, Y) -> None:
        """RLS over one seek's regressors (the seeks counted from 1 as they come).

        After seek ``reset_seek`` the state is saved, and every later seek starts from it
        (covariance resetting); leakage follows the update.

        Parameters
        ----------
        Phi : ndarray, shape (N, n + m + 1)
            The seek's regressors (eq. 12), one row per sample.
        Y : ndarray, shape (N,)
            The seek's targets ``y(j)``.
        """
        self._seek += 1
        if self._reset_state is not None and self._seek > self.reset_seek:
            self.state = self._reset_state.copy()
        self._update(Phi, Y)
        if self.reset_seek is not None and self._seek == self.reset_seek:
            self._reset_state = self.state.copy()
        if self.leak > 0 and self._seek >= self.leak_start:
            self._leak()

    def _leak(self) -> None:
        th = np.asarray(self.theta, float)
        if self._theta_bar is None:
            self._theta_bar = th.copy()
        else:
            self._theta_bar += (th - self._theta_bar) / self.leak_seeks
        self.theta = (th + self.leak * (self._theta_bar - th)).astype(np.asarray(self.theta).dtype)

    def model(self):
        """``(B, A)`` of the current estimate (eq. 13)."""
        return theta_to_polys(np.asarray(self.theta, float), self.n, self.m)

    def estimate(self) -> np.ndarray:
        """``theta_hat`` in float64."""
        return np.asarray(self.theta, float)


class _SingleDriveRLS(_RLS):
    """One drive's RLS from ``P0 = p0 I`` in ``dtype`` arithmetic; the form sets its state."""

    def __init__(
        self,
        n,
        m,
        p0: float,
        theta0=None,
        forgetting=1.0,
        reset_seek=None,
        dtype=np.float64,
        **leakage,
    ):
        super().__init__(n, m, theta0, forgetting, reset_seek, **leakage)
        self.dtype = dtype
        self._start(n + m + 1, p0)

    def _start(self, q: int, p0: float) -> None:
        raise NotImplementedError


class FastRLS(_SingleDriveRLS):
    """Per-seek square-root RLS (:func:`.rls.rls_seek_update`).

    The state is the square-root information factor ``R`` (``R^T R = P^{-1}``), starting from
    ``R = I / sqrt(p0)``.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    theta0 : array_like, shape (n + m + 1,), optional
        The initial estimate; default :func:`.rls.unity_gain_theta` (``y(j) = r(j - p)``).
    forgetting : float
        ``lambda`` in (0, 1] of eq. (15)-(16); the paper uses 1.
    reset_seek : int or None
        Covariance resetting (Section V-C): the seek (counted from 1) whose final state every
        later seek starts from; None disables it.
    dtype : numpy dtype
        The arithmetic of the update: ``np.float64`` or ``np.float32`` (any other raises
        ``ValueError`` at the first update); ``theta`` and ``R`` are stored in it.
    **leakage
        ``leak``, ``leak_seeks``, ``leak_start`` (not in the paper; ``leak = 0``: off): after
        every seek from ``leak_start`` on, ``theta`` moves a fraction ``leak`` towards its
        exponential average over ``leak_seeks`` seeks.

    Raises
    ------
    ValueError
        If ``theta0`` does not have shape ``(n + m + 1,)``.
    """

    def _start(self, q, p0):
        self.state = np.eye(q) / np.sqrt(p0)  # R with R^T R = P0^-1
        if np.dtype(self.dtype) != np.float64:  # float64: the arrays as they always were
            self.theta = self.theta.astype(self.dtype)
            self.state = self.state.astype(self.dtype)
        self._factors = []

    #: Whether the update runs compiled (:func:`.rls.rls_seek_update`'s ``compiled``; None:
    #: the process's choice); the seek loop sets it once for its run.
    compiled = None

    def _update(self, Phi, Y):
        self.theta, self.state = rls_seek_update(
            self.theta, self.state, Phi, Y, self.forgetting, self.dtype, self.compiled
        )
        self._factors.append(self.state)

    def traces(self) -> np.ndarray:
        """``trace P(i, k_f)`` of every seek so far, from all factors at once.

        Returns
        -------
        ndarray, shape (seeks,)
            One trace per seek updated (empty before the first).
        """
        if not self._factors:
            return np.zeros(0)
        return covariance_trace(np.stack(self._factors))


class ReferenceRLS(_SingleDriveRLS):
    """Eq. (14)-(16) sample by sample, ``P`` kept, in ``dtype`` arithmetic.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    theta0 : array_like, shape (n + m + 1,), optional
        The initial estimate; default :func:`.rls.unity_gain_theta` (``y(j) = r(j - p)``).
    forgetting : float
        ``lambda`` in (0, 1] of eq. (15)-(16); the paper uses 1.
    reset_seek : int or None
        Covariance resetting (Section V-C): the seek (counted from 1) whose final state every
        later seek starts from; None disables it.
    dtype : numpy dtype
        The floating type ``theta``, ``P`` and the regressors are stored and updated in
        (float64, float32 or long double).
    **leakage
        ``leak``, ``leak_seeks``, ``leak_start`` (not in the paper; ``leak = 0``: off): after
        every seek from ``leak_start`` on, ``theta`` moves a fraction ``leak`` towards its
        exponential average over ``leak_seeks`` seeks.

    Raises
    ------
    ValueError
        If ``theta0`` does not have shape ``(n + m + 1,)``.
    """

    def _start(self, q, p0):
        self.theta = self.theta.astype(self.dtype)
        self.state = p0 * np.eye(q, dtype=self.dtype)
        self._traces = []

    def _update(self, Phi, Y):
        self.theta, self.state = rls_reference(
            self.theta, self.state, Phi.astype(self.dtype), Y.astype(self.dtype), self.forgetting
        )
        self._traces.append(float(np.trace(self.state)))

    def traces(self) -> np.ndarray:
        """``trace P(i, k_f)`` of every seek so far (float64)."""
        return np.array(self._traces, float)


class FixedCovarianceRLS(ReferenceRLS):
    """Eq. (14)-(16) until the covariance-reset seek, then ``P`` held at ``P(reset_seek, k_f)``
    and only eq. (14)-(15) run (:func:`.rls.fixed_gain_block`): the paper's "fixed covariance
    matrices" (Section VI), with the matrix covariance resetting would preload.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    theta0 : array_like, shape (n + m + 1,), optional
        The initial estimate; default :func:`.rls.unity_gain_theta`.
    forgetting : float
        ``lambda`` in (0, 1] of eq. (15)-(16).
    reset_seek : int
        The seek (counted from 1) whose final ``P`` is held from the next seek on; required.
    **kw
        :class:`ReferenceRLS`'s ``dtype`` and the leakage parameters.

    Raises
    ------
    ValueError
        If ``reset_seek`` is None, or ``theta0`` has the wrong shape.
    """

    def __init__(self, n, m, p0: float, theta0=None, forgetting=1.0, reset_seek=None, **kw):
        if reset_seek is None:
            raise ValueError("a fixed covariance needs the seek whose P it holds (reset_seek)")
        super().__init__(n, m, p0, theta0, forgetting, reset_seek, **kw)

    def _update(self, Phi, Y):
        if self._reset_state is None:  # up to the reset seek: eq. (14)-(16)
            super()._update(Phi, Y)
            return
        self.theta = fixed_gain_block(self.theta, self.state, Phi, Y, self.forgetting)
        self._traces.append(float(np.trace(self.state)))


class UDRLS(_SingleDriveRLS):
    """Eq. (14)-(16) sample by sample on ``P = U D U^T`` (Bierman's UD factorisation,
    :func:`.rls.rls_ud`): no square roots, ``P`` symmetric and positive by construction.

    The state is ``[U | D]``, ``q x (q + 1)``, starting from ``U = I``, ``D = p0``.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    theta0 : array_like, shape (n + m + 1,), optional
        The initial estimate; default :func:`.rls.unity_gain_theta` (``y(j) = r(j - p)``).
    forgetting : float
        ``lambda`` in (0, 1] of eq. (15)-(16); the paper uses 1.
    reset_seek : int or None
        Covariance resetting (Section V-C): the seek (counted from 1) whose final state every
        later seek starts from; None disables it.
    dtype : numpy dtype
        The floating type of ``theta`` and the factors, and of the update's arithmetic.
    **leakage
        ``leak``, ``leak_seeks``, ``leak_start`` (not in the paper; ``leak = 0``: off): after
        every seek from ``leak_start`` on, ``theta`` moves a fraction ``leak`` towards its
        exponential average over ``leak_seeks`` seeks.

    Raises
    ------
    ValueError
        If ``theta0`` does not have shape ``(n + m + 1,)``.
    """

    def _start(self, q, p0):
        self.theta = self.theta.astype(self.dtype)
        self.state = np.column_stack((np.eye(q), np.full(q, p0))).astype(self.dtype)
        self._traces = []

    def _update(self, Phi, Y):
        self.theta, self.state = rls_ud(self.theta, self.state, Phi, Y, self.forgetting)
        q = self.state.shape[0]
        U, D = self.state[:, :q].astype(float), self.state[:, q].astype(float)
        self._traces.append(float(np.sum(U**2 * D)))  # trace(U D U^T)

    def traces(self) -> np.ndarray:
        """``trace P(i, k_f)`` of every seek so far (float64)."""
        return np.array(self._traces, float)


class RangeRLS(ReferenceRLS):
    """Eq. (14)-(16) in float64 in :class:`ReferenceRLS`'s arithmetic (``hold``: ``P`` held
    after the reset seek, :class:`FixedCovarianceRLS`'s), recording the largest magnitude of
    every quantity the fixed-point update stores (``ranges``; with ``hold``, over the seeks
    that hold ``P``): the simulation a fixed-point scaling is chosen from.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    theta0 : array_like, shape (n + m + 1,), optional
        The initial estimate; default :func:`.rls.unity_gain_theta`.
    forgetting : float
        ``lambda`` in (0, 1] of eq. (15)-(16).
    reset_seek : int or None
        The covariance-reset seek (counted from 1); required with ``hold``.
    **kw
        ``hold`` (bool, default False): hold ``P`` after ``reset_seek``, recording only the
        seeks after it; the others are :class:`ReferenceRLS`'s (``dtype``, leakage).

    Raises
    ------
    ValueError
        If ``hold`` is set without a ``reset_seek``, or ``theta0`` has the wrong shape.
    """

    def __init__(self, n, m, p0: float, theta0=None, forgetting=1.0, reset_seek=None, **kw):
        self.hold = bool(kw.pop("hold", False))
        if self.hold and reset_seek is None:
            raise ValueError("a fixed covariance needs the seek whose P it holds (reset_seek)")
        super().__init__(n, m, p0, theta0, forgetting, reset_seek, **kw)
        self.recorder = RangeRecordingRLS()

    def _update(self, Phi, Y):
        if self.hold and self._reset_state is None:  # up to the reset seek: not recorded
            super()._update(Phi, Y)
            return
        self.theta, self.state = self.recorder.block(
            self.theta, self.state, Phi, Y, self.forgetting, self.hold
        )
        self._traces.append(float(np.trace(self.state)))

    @property
    def ranges(self) -> dict:
        """The largest magnitude of each quantity and ``P``'s smallest diagonal entry
        (``P_diag_min``) recorded so far (:class:`.fixed_point.RangeRecordingRLS`)."""
        return {**self.recorder.ranges, "P_diag_min": self.recorder.p_diag_min}


class FixedPointRLS(ReferenceRLS):
    """Eq. (14)-(16) on a fixed-point DSP's words (:class:`.fixed_point.FixedPointKernel`,
    binary points ``frac``): the cached prefiltered regressors are stored in the words, and
    ``theta_hat`` handed to the inverse's recomputation is the value its words stand for.

    ``hold``: the fixed covariance -- eq. (14)-(16) in float64 up to the covariance-reset seek
    (the stored matrix is computed once, between seeks), then ``P(reset_seek, k_f)`` stored in
    the words and eq. (14)-(15) only, in fixed point.

    Parameters
    ----------
    n, m : int
        Model orders: ``deg A = n``, ``deg B = m``; ``theta`` has ``n + m + 1`` entries
        ``[a_1..a_n, b_0..b_m]`` (eq. 13).
    p0 : float
        ``P0 = p0 I``, the initial covariance, in the units of the regressor (``1/phi^2``,
        :mod:`.rls`).
    word : WordFormat
        The DSP's word (:data:`.fixed_point.WORDS`).
    frac : dict
        The binary point of each quantity of :data:`.fixed_point.QUANTITIES`
        (:func:`.fixed_point.scaling`).
    hold : bool
        The fixed covariance (above); needs ``reset_seek``.
    leak : float
        Must be 0: leakage is not implemented in fixed point.
    **kw
        :class:`ReferenceRLS`'s (``theta0``, ``forgetting``, ``reset_seek``, leakage's
        others); ``dtype`` is float64 (the float part), whatever is passed.

    Raises
    ------
    ValueError
        If ``leak`` is nonzero, or ``hold`` is set without a ``reset_seek``.
    FixedPointError
        If ``frac`` lacks a quantity or ``theta``'s binary point does not fit the word.
    """

    def __init__(self, n, m, p0: float, *, word, frac: dict, hold=False, leak=0.0, **kw):
        if leak:
            raise ValueError("leakage is not implemented in fixed point")
        if hold and kw.get("reset_seek") is None:
            raise ValueError("a fixed covariance needs the seek whose P it holds (reset_seek)")
        kw["dtype"] = np.float64
        super().__init__(n, m, p0, **kw)
        self.hold = bool(hold)
        self.kernel = FixedPointKernel(word, frac, self.forgetting)
        self._held = None  # the held P in words
        if not self.hold:  # everything in the words from P0 on
            f, sat = self.kernel.f, self.kernel.sat
            self.state = quantize(self.state, f["P"], sat)
            self._theta_q = quantize(self.theta, f["theta"], sat)
            self.theta = to_float(self._theta_q, f["theta"])

    def _update(self, Phi, Y):
        f, sat = self.kernel.f, self.kernel.sat
        if self.hold and self._reset_state is None:  # up to the reset seek: float64
            super()._update(Phi, Y)
            return
        phi_q, y_q = quantize(Phi, f["phi"], sat), quantize(Y, f["phi"], sat)
        if self.hold:
            if self._held is None:
                self._held = quantize(self._reset_state, f["P"], sat)
                self._theta_q = quantize(self.theta, f["theta"], sat)
            self._theta_q = self.kernel.held_block(self._theta_q, self._held, phi_q, y_q)
            P = self._held
        else:
            self._theta_q, self.state = self.kernel.block(self._theta_q, self.state, phi_q, y_q)
            P = self.state
        self.theta = to_float(self._theta_q, f["theta"])
        self._traces.append(float(np.trace(to_float(P, f["P"]))))

    def stats(self) -> dict:
        """Values saturated and updates lost (denominator not positive) over the run."""
        return {"saturations": self.kernel.sat.count, "lost_updates": self.kernel.lost}


#: ``run_seeks(rls=...)``: the RLS form of the adaptive variants.
RLS_FORMS = {
    "fast": FastRLS,
    "reference": ReferenceRLS,
    "fixed": FixedCovarianceRLS,
    "ud": UDRLS,
}
