"""The seek loop of :func:`.seeks.run_seeks`, vectorised across drives.

A population of ``D`` drives, each its own closed loop (same structure, its
own coefficients, encoder ripple and noise), runs the same variant in one
pass: every array carries the drive as its first axis, and the loop over the
seeks holds no loop over the drives.  Each piece mirrors one object of the
single-drive loop and keeps its arithmetic:

* :class:`BatchedPlantLoop` -- :class:`.seeks.PlantLoop`: the state
  equations of :meth:`.plant.Plant.seek_maps` stepped sample by sample
  (``x(j+1) = (F - k g h) x(j) + g (r(j) - v(j))``, ``y_m = k h x + v``),
  the state carried as its deviation from the rest state at the new track;
* :class:`BatchedCommand` -- :class:`.seeks.SeekCommand`: each drive's
  inverse held over a seek, its contribution carried for ``tail_seeks``
  seeks, computed as the single-drive loop computes it
  (:func:`~adaptive_inverse.method.filtering.step_contributions`);
* the prefilters are :class:`~adaptive_inverse.method.prefilter.ButterworthPrefilter` itself, with
one
  state per drive (``n_drives``);
* :class:`BatchedRLS` -- :class:`~adaptive_inverse.method.estimators.FastRLS`: one square-root
  least-squares update per seek (a stacked QR), covariance resetting
  (Section V-C), forgetting, leakage;
* :func:`batched_inverse` -- :func:`~adaptive_inverse.method.nmp_inverses.nmp_inverse`: the zeros of
  every estimate (stacked companion eigenvalues), the split into minimum-
  and nonminimum-phase factors (eq. 2), and each method's inverse with the
  fixed coefficient count of its method (padded with trailing zeros, which
  leave a filter in powers of ``z^-1`` unchanged).

Every step that feeds the estimator (command, prefilter, RLS, inverse) does
the single-drive loop's operations in its order, so the results equal
:func:`.seeks.run_seeks` on each drive alone bit for bit (tested); only the
plant's state is stepped differently (sample by sample instead of the
seek maps), a round-off difference the encoder's quantisation removes.  One difference is
deliberate: a drive whose estimates could not be inverted in more than
:data:`.seeks.MAX_INVERSE_FAILURES` of its seeks is flagged
(:attr:`BatchedRun.run_failed`) instead of failing the whole population.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import BatchError, RunError
from ..method.estimators import _RLS, FixedModel
from ..method.filtering import command_steps, convolve_rows, step_contributions
from ..method.inversion import InversionError
from ..method.nmp_inverses import nmp_inverse
from ..method.online_d import choose_d
from ..method.polynomials import UNIT_CIRCLE_TOL, is_nmp, theta_to_polys
from ..method.prefilter import ButterworthPrefilter, NoPrefilter
from ..method.rls import fixed_gain_block, rls_reference, stacked_regressors, unity_gain_theta
from ..method.settling import settling_time
from .seeks import MAX_INVERSE_FAILURES, SeekCommand, SeekSettings, Variant

__all__ = [
    "BATCHED_FORMS",
    "BATCHED_GUARDS",
    "BATCHED_METHODS",
    "BatchError",
    "BatchedCommand",
    "BatchedFixedCovarianceRLS",
    "BatchedInverse",
    "BatchedPlantLoop",
    "BatchedRLS",
    "BatchedRun",
    "DriveBatch",
    "batched_inverse",
    "inverse_length",
    "run_batched",
]

#: Inverse methods :func:`batched_inverse` implements (all of
# :data:`~adaptive_inverse.method.nmp_inverses.METHODS`).
BATCHED_METHODS = ("taylor", "zpetc", "zmetc", "npz_ignore")
#: Estimator guards the batched loop implements.
BATCHED_GUARDS = ("none",)


@dataclass
class DriveBatch:
    """``D`` drives as arrays: each one's loop realisation, seek gains and noise.

    Build it with :meth:`from_plants` to get what :func:`.seeks.run_seeks` would use.

    Attributes
    ----------
    F, g, h : (D, nx, nx), (D, nx), (D, nx) float
        ``L' = h (zI - F)^-1 g`` per drive (:attr:`.plant.Plant.loop_ss`).
    gains : (D, S) float
        The encoder gain of every seek (:meth:`.plant.Plant.seek_gain`).
    noise : (D, S, N) float
        Sensor noise and disturbance (track; :meth:`.plant.Plant.noise`).
    quantisation : float
        The encoder resolution (track), shared; 0: no quantisation.
    sample_time : float
        The sample time (seconds), shared.
    seeds : (D,) int
        The noise seed of each drive.
    """

    F: np.ndarray
    g: np.ndarray
    h: np.ndarray
    gains: np.ndarray
    noise: np.ndarray
    quantisation: float
    sample_time: float
    seeds: np.ndarray

    @property
    def n_drives(self) -> int:
        return self.F.shape[0]

    @classmethod
    def from_plants(cls, plants, settings: SeekSettings, seeds) -> DriveBatch:
        """The drives ``plants`` (:class:`.plant.Plant`) with noise seeds ``seeds``: what
        :func:`.seeks.run_seeks` would use for each (same gains, same noise stream).

        Parameters
        ----------
        plants : sequence of Plant
            The drives; each is used as :meth:`.plant.Plant.seeking` of it.
        settings : SeekSettings
            Its ``n_seeks``, ``kf`` and ``first_track`` (the seeks' tracks and lengths).
        seeds : array_like of int
            One noise seed per drive (``numpy.random.default_rng``).

        Returns
        -------
        DriveBatch

        Raises
        ------
        BatchError
            If there is not one seed per drive (or no drive), or the drives differ in
            sample time, encoder resolution or the loop's state dimension.
        """
        plants = [p.seeking() for p in plants]  # as run_seeks: the loop during seeks
        seeds = np.asarray(seeds, int)
        if not plants or seeds.shape != (len(plants),):
            raise BatchError(f"need one noise seed per drive, got {seeds.size} for {len(plants)}")
        dts = {p.sample_time for p in plants}
        quants = {p.params.quantisation for p in plants}
        shapes = {p.loop_ss[0].shape for p in plants}
        if len(dts) > 1 or len(quants) > 1 or len(shapes) > 1:
            raise BatchError(
                "the drives of a batch must share the sample time, the encoder resolution "
                f"and the loop's state dimension; got {sorted(dts)}, {sorted(quants)}, "
                f"{sorted(shapes)}"
            )
        N, S = settings.kf + 1, settings.n_seeks
        tracks = settings.first_track + np.arange(S)
        return cls(
            F=np.stack([p.loop_ss[0] for p in plants]),
            g=np.stack([p.loop_ss[1] for p in plants]),
            h=np.stack([p.loop_ss[2] for p in plants]),
            gains=np.stack([p.seek_gain(tracks) for p in plants]),
            noise=np.stack(
                [
                    p.noise(np.random.default_rng(int(s)), S * N).reshape(S, N)
                    for p, s in zip(plants, seeds, strict=True)
                ]
            ),
            quantisation=float(quants.pop()),
            sample_time=float(dts.pop()),
            seeds=seeds,
        )


class BatchedPlantLoop:
    """:class:`.seeks.PlantLoop` for ``D`` drives: the loop state carried from seek to seek.

    The state starts at rest (zero); the closed-loop matrices of up to 256 distinct gain
    columns are cached.

    Parameters
    ----------
    batch : DriveBatch
        The drives: their ``F``, ``g``, ``h`` and the shared ``quantisation``.
    """

    def __init__(self, batch: DriveBatch):
        self.F, self.g, self.h = batch.F, batch.g, batch.h
        self.q = batch.quantisation
        D, nx = batch.g.shape
        self._x = np.zeros((D, nx))
        self._gh = batch.g[:, :, None] * batch.h[:, None, :]
        self._eye = np.eye(nx)
        self._cache = {}

    def _closed(self, k: np.ndarray):
        """``(F - k g h)^T`` and the rest state at ``r = 1`` for the gains ``k`` (D,)."""
        key = k.tobytes()
        hit = self._cache.get(key)
        if hit is None:
            Ac = self.F - k[:, None, None] * self._gh
            eq = np.linalg.solve(self._eye - Ac, self.g[:, :, None])[:, :, 0]
            hit = (np.ascontiguousarray(Ac.transpose(0, 2, 1)), eq)
            if len(self._cache) < 256:  # one per distinct gain column (56 for the paper's)
                self._cache[key] = hit
        return hit

    def seek(self, k: np.ndarray, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Measured positions (D, N) of one seek at gains ``k`` (D,), inputs ``r``, noise ``v``."""
        AcT, eq = self._closed(k)
        C = k[:, None] * self.h
        g = self.g
        x = self._x
        D, N = r.shape
        y = np.empty((D, N))
        e = r - v
        for j in range(N):
            y[:, j] = np.einsum("di,di->d", C, x)
            x = np.einsum("di,dij->dj", x, AcT) + g * e[:, j, None]
        y += v
        self._x = x - eq
        q = self.q
        return np.rint(y * (1.0 / q)) * q if q > 0 else y


class BatchedCommand(SeekCommand):
    """:class:`.seeks.SeekCommand` for ``D`` drives, each holding its own inverse (one row of
    the carried tail per drive; the same :meth:`~.seeks.SeekCommand.next_seek`).

    Every drive starts on the trajectory of ``settings.d``; ``d`` is a (D,) array that the
    caller may change per drive before the next :meth:`hold`.  No inverse is held (zero
    contribution, DC gain 0) until :meth:`hold` is called.

    Parameters
    ----------
    settings : SeekSettings
        Its ``kf``, ``tail_seeks`` and ``d`` (as :class:`.seeks.SeekCommand`).
    n_drives : int
        Number of drives ``D``.
    """

    def __init__(self, settings: SeekSettings, n_drives: int):
        super().__init__(settings)
        self.settings_d = settings.d
        self.d = np.full(n_drives, settings.d)
        self._tail = np.zeros((n_drives, self.K))
        self._contrib = np.zeros((n_drives, self.K))
        self._dc = np.zeros(n_drives)
        self.n_nmp = np.zeros(n_drives, int)

    def hold(self, num, den, dc_gain, n_nmp, which=None) -> None:
        """Hold the inverses ``num/den`` (D', L) from the next seek on, for the drives
        ``which`` (a boolean mask, default all), each on its own trajectory (``d``).

        Parameters
        ----------
        num, den : (D', L) ndarray
            The inverses' coefficients in powers of ``z^-1``, one row per drive held.
        dc_gain : (D',) array_like
            Their DC gains: each drive's final value of ``r`` for a unit ``y_d``.
        n_nmp : (D',) ndarray of int
            Their NMP-zero counts.
        which : (D,) ndarray of bool, optional
            The drives the rows belong to (``D'`` of them); default all.
        """
        ds = self.d if which is None else self.d[which]
        if np.all(ds == self.settings_d):
            contrib = step_contributions(num, den, self._steps, self.K)
        else:  # the drives grouped by their d: the same computation row by row
            contrib = np.empty((num.shape[0], self.K))
            for d in np.unique(ds):
                rows = ds == d
                contrib[rows] = step_contributions(
                    num[rows], den[rows], command_steps(d, self.K), self.K
                )
        if which is None:
            self._contrib, self._dc, self.n_nmp = contrib, np.asarray(dc_gain, float), n_nmp
        else:
            self._contrib[which] = contrib
            self._dc[which] = dc_gain
            self.n_nmp[which] = n_nmp

    def dc_gain(self):
        return self._dc[:, None]


class BatchedRLS(_RLS):
    """:class:`~adaptive_inverse.method.estimators.FastRLS` for ``D`` drives: the same covariance
    resetting and
    leakage (:class:`~adaptive_inverse.method.estimators._RLS`, elementwise on the (D, q)
    estimates), the seek's
    square-root update as one stacked QR (``state``: the (D, q, q) factors ``R``).

    Parameters
    ----------
    n, m : int
        Orders of the estimate, poles and zeros (``q = n + m + 1`` parameters, eq. 13).
    n_drives : int
        Number of drives ``D``.
    p0 : float
        ``P0 = p0 I`` (regressor units): every drive starts from ``R = I / sqrt(p0)``.
    theta0 : (q,) array_like, optional
        Initial estimate, the same for every drive; default unity gain.
    forgetting : float
        ``lambda`` (eq. 15-16).
    reset_seek : int or None
        Covariance resetting (Section V-C): the seek whose final factor later seeks start
        from; None disables it.
    **leak
        ``leak``, ``leak_seeks``, ``leak_start``: leakage (:class:`.seeks.Variant`).
    """

    def __init__(self, n, m, n_drives, p0, theta0=None, forgetting=1.0, reset_seek=None, **leak):
        super().__init__(n, m, theta0, forgetting, reset_seek, **leak)
        q = n + m + 1
        self.theta = np.broadcast_to(self.theta, (n_drives, q)).copy()
        self.state = np.broadcast_to(np.eye(q) / np.sqrt(p0), (n_drives, q, q)).copy()

    def _update(self, Phi, Y) -> None:
        D, Nr, q = Phi.shape
        M = np.empty((D, q + Nr, q + 1))
        M[:, :q, :q] = self.state
        M[:, :q, q] = (self.state @ self.theta[:, :, None])[:, :, 0]
        M[:, q:, :q] = Phi
        M[:, q:, q] = Y
        lam = self.forgetting
        if lam != 1.0:
            M[:, :q] *= np.sqrt(lam**Nr)
            M[:, q:] *= np.sqrt(lam ** np.arange(Nr - 1, -1, -1.0))[:, None]
        T = np.linalg.qr(M, mode="r")
        self.state = T[:, :q, :q]
        self.theta = np.linalg.solve(self.state, T[:, :q, q, None])[:, :, 0]


class BatchedFixedCovarianceRLS(_RLS):
    """:class:`~adaptive_inverse.method.estimators.FixedCovarianceRLS` for ``D`` drives: up to the
    covariance-reset
    seek each drive's eq. (14)-(16) as that class runs it
    (:func:`~adaptive_inverse.method.rls.rls_reference`, drive by
    drive), then ``P(reset_seek, k_f)`` held and eq. (14)-(15) for all drives at once
    (:func:`~adaptive_inverse.method.rls.fixed_gain_block` on the stack: the same sums as for one
    drive).

    Parameters
    ----------
    n, m : int
        Orders of the estimate, poles and zeros (``q = n + m + 1`` parameters, eq. 13).
    n_drives : int
        Number of drives ``D``.
    p0 : float
        ``P0 = p0 I`` (regressor units), the same for every drive.
    theta0 : (q,) array_like, optional
        Initial estimate, the same for every drive; default unity gain.
    forgetting : float
        ``lambda`` (eq. 15-16).
    reset_seek : int
        The seek whose final ``P`` is held from then on (required).
    **leak
        ``leak``, ``leak_seeks``, ``leak_start``: leakage (:class:`.seeks.Variant`).

    Raises
    ------
    ValueError
        If ``reset_seek`` is None.
    """

    def __init__(self, n, m, n_drives, p0, theta0=None, forgetting=1.0, reset_seek=None, **leak):
        if reset_seek is None:
            raise ValueError("a fixed covariance needs the seek whose P it holds (reset_seek)")
        super().__init__(n, m, theta0, forgetting, reset_seek, **leak)
        q = n + m + 1
        self.theta = np.broadcast_to(self.theta, (n_drives, q)).copy()
        self.state = np.broadcast_to(p0 * np.eye(q), (n_drives, q, q)).copy()

    def _update(self, Phi, Y) -> None:
        if self._reset_state is None:  # up to the reset seek: eq. (14)-(16), drive by drive
            for k in range(Phi.shape[0]):  # fresh copies, as the single drive's (BLAS's
                # dot products may depend on where a row lies in memory)
                self.theta[k], self.state[k] = rls_reference(
                    self.theta[k], self.state[k], Phi[k].copy(), Y[k].copy(), self.forgetting
                )
            return
        self.theta = fixed_gain_block(self.theta, self.state, Phi, Y, self.forgetting)


#: ``rls.form`` -> the batched estimator.
BATCHED_FORMS = {"square_root": BatchedRLS, "fixed_covariance": BatchedFixedCovarianceRLS}


def _zeros(B: np.ndarray) -> np.ndarray:
    """Zeros (D, m) of the polynomials ``B`` (D, m+1), leading coefficients nonzero, as
    :func:`~adaptive_inverse.method.inversion._roots` finds them (companion eigenvalues, LAPACK
    ``dgeev``)."""
    D, m1 = B.shape
    deg = m1 - 1
    if deg == 0:
        return np.zeros((D, 0), complex)
    if deg == 1:
        return (-B[:, 1] / B[:, 0])[:, None].astype(complex)
    C = np.zeros((D, deg, deg))
    C[:, 0, :] = -B[:, 1:] / B[:, :1]
    C[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    return np.linalg.eigvals(C).astype(complex)


def _poly_left(zeros: np.ndarray, use: np.ndarray) -> np.ndarray:
    """Monic polynomials (D, m+1) of the zeros ``use`` marks, in descending powers and
    left-aligned (degree = the count; zeros after it), multiplied in the order given.

    The arithmetic of :func:`~adaptive_inverse.method.inversion._poly` operation by operation (the
    complex
    products written out in real arithmetic, as Python evaluates them), so that both
    give the same bits."""
    D, m = zeros.shape
    re = np.zeros((D, m + 1))
    im = np.zeros((D, m + 1))
    re[:, 0] = 1.0
    for i in range(m):
        zr, zi = zeros[:, i].real[:, None], zeros[:, i].imag[:, None]
        sr, si = re[:, :-1], im[:, :-1]  # c[k - 1] for k = 1..m
        pr = zr * sr - zi * si  # z * c[k - 1]
        pi = zr * si + zi * sr
        new_re, new_im = re.copy(), im.copy()
        new_re[:, 1:] = re[:, 1:] - pr
        new_im[:, 1:] = im[:, 1:] - pi
        u = use[:, i, None]
        re = np.where(u, new_re, re)
        im = np.where(u, new_im, im)
    return re


def _reverse_left(p: np.ndarray, deg: np.ndarray) -> np.ndarray:
    """The reciprocal polynomials ``z^deg p(1/z)`` of left-aligned ``p`` of degrees ``deg``."""
    D, L = p.shape
    j = np.arange(L)
    idx = deg[:, None] - j[None, :]
    return np.where(idx >= 0, np.take_along_axis(p, np.clip(idx, 0, L - 1), axis=1), 0.0)


def _horner_at_one(p: np.ndarray) -> np.ndarray:
    v = np.zeros(p.shape[0])
    for k in range(p.shape[1]):
        v = v * 1.0 + p[:, k]
    return v


@dataclass
class BatchedInverse:
    """Inverses of ``D`` models: ``num``, ``den`` (D, L) in powers of ``z^-1``, their DC
    gains and NMP-zero counts, and ``ok``: False where the model could not be inverted.

    Attributes
    ----------
    num, den : (D, L) ndarray
        The inverses' coefficients in powers of ``z^-1`` (``den[:, 0] = 1``), padded with
        trailing zeros to :func:`inverse_length`.
    dc_gain : (D,) ndarray
        Each inverse's DC gain, ``sum(num) / sum(den)``.
    n_nmp : (D,) ndarray of int
        NMP zeros of each model.
    ok : (D,) ndarray of bool
        False where the model could not be inverted (its row is then not usable).
    """

    num: np.ndarray
    den: np.ndarray
    dc_gain: np.ndarray
    n_nmp: np.ndarray
    ok: np.ndarray


def inverse_length(method: str, n: int, m: int, taylor_order: int) -> int:
    """The coefficient count of every batched inverse of an ``n``-pole, ``m``-zero model.

    Parameters
    ----------
    method : str
        The inverse method (:data:`BATCHED_METHODS`).
    n, m : int
        Poles and zeros of the model.
    taylor_order : int
        ``m_T`` of eq. (8) (``taylor`` only).

    Returns
    -------
    int
        ``n + m_T + 1`` (``taylor``), ``n + m + 1`` (``zpetc``), else ``n + 1``.
    """
    return {"taylor": n + taylor_order, "zpetc": n + m}.get(method, n) + 1


def batched_inverse(
    theta,
    n: int,
    m: int,
    method: str = "taylor",
    taylor_order: int = 0,
    unit_circle_tol: float = UNIT_CIRCLE_TOL,
    dc_tol: float = 1e-9,
) -> BatchedInverse:
    """:func:`~adaptive_inverse.method.nmp_inverses.nmp_inverse` of the RLS estimates ``theta``
    (D, n+m+1) (eq. 13).

    Zeros with ``|z| > 1 - unit_circle_tol`` are NMP (eq. 2-5); ``ok`` is False where
    the estimate is not finite, ``b_0 = 0``, or the DC normalisation is undefined
    (the single-drive code's :class:`~adaptive_inverse.method.inversion.InversionError`).  The
    rows that are not
    ok are computed from the unity-gain estimate instead.

    Parameters
    ----------
    theta : (D, n+m+1) array_like
        The estimates ``[a_1..a_n, b_0..b_m]``, one row per drive.
    n, m : int
        Poles and zeros of the estimates.
    method : str
        The inverse method (:data:`BATCHED_METHODS`; the paper's: ``taylor``).
    taylor_order : int
        ``m_T`` of eq. (8) (``taylor`` only).
    unit_circle_tol : float
        Zeros with ``|z| > 1 - unit_circle_tol`` count as NMP.
    dc_tol : float
        The DC normalisation is undefined where ``|B_u(1) sum(alpha)|`` is below
        ``dc_tol`` times the largest ``|B_u|`` coefficient (``taylor``), or ``|B_u(1)|``
        below ``dc_tol`` (the others).

    Returns
    -------
    BatchedInverse
        Coefficients padded to :func:`inverse_length`.

    Raises
    ------
    InversionError
        If ``method`` is unknown.
    """
    theta = np.asarray(theta, float)
    D = theta.shape[0]
    ok = np.all(np.isfinite(theta), axis=1) & (theta[:, n] != 0.0)
    th = np.where(ok[:, None], theta, unity_gain_theta(n, m))
    A = np.concatenate((np.ones((D, 1)), th[:, :n]), axis=1)
    B = th[:, n:]
    z = _zeros(B)
    nmp = is_nmp(z, -unit_circle_tol)
    s = nmp.sum(axis=1)
    Bm = B[:, :1] * _poly_left(z, ~nmp)  # degree m - s, left-aligned
    Bu = _poly_left(z, nmp)  # monic, degree s
    L = inverse_length(method, n, m, taylor_order)
    num = np.zeros((D, L))
    den = np.zeros((D, L))
    if method == "taylor":
        mT = np.where(s > 0, taylor_order, 0)
        # Maclaurin coefficients of 1/B_u (eq. 8); ascending coefficient l of B_u = Bu[s - l]
        asc = _reverse_left(Bu, s)
        alpha = np.zeros((D, taylor_order + 1))
        for i in range(taylor_order + 1):
            acc = np.full(D, 1.0 if i == 0 else 0.0)
            for l in range(1, min(i, m) + 1):
                acc = acc - np.where(l <= s, asc[:, l], 0.0) * alpha[:, i - l]
            alpha[:, i] = acc / asc[:, 0]
        alpha = np.where(np.arange(taylor_order + 1)[None, :] <= mT[:, None], alpha, 0.0)
        alpha[s == 0, 0] = 1.0
        norm = Bu.sum(axis=1) * alpha.sum(axis=1)
        ok &= ~(np.abs(norm) < dc_tol * np.abs(Bu).max(axis=1))
        # num = A * alpha reversed (degree n + m_T); alpha reversed over its own order m_T
        arev = _reverse_left(alpha, mT)
        num[:] = convolve_rows(A, arev)[:, :L]
        den[:, : m + 1] = Bm * norm[:, None]
        dc = num.sum(axis=1) / den.sum(axis=1)
        d0 = den[:, :1]
        num, den = num / d0, den / d0
    else:
        bu1 = _horner_at_one(Bu)
        ok &= ~(np.abs(bu1) < dc_tol)
        if method == "npz_ignore":
            num[:, : n + 1] = A
            den[:, : m + 1] = Bm * bu1[:, None]
        elif method == "zpetc":
            num[:] = convolve_rows(A, _reverse_left(Bu, s))[:, :L]
            den[:, : m + 1] = Bm * (bu1**2)[:, None]
        elif method == "zmetc":
            num[:, : n + 1] = A
            den[:, : m + 1] = convolve_rows(Bm, _reverse_left(Bu, s))[:, : m + 1]
        else:
            raise InversionError(f"unknown inverse method {method!r}; allowed: {BATCHED_METHODS}")
        d0 = den[:, :1]
        num, den = num / d0, den / d0
        dc = num.sum(axis=1) / den.sum(axis=1)
    ok &= np.all(np.isfinite(num), axis=1) & np.all(np.isfinite(den), axis=1)
    return BatchedInverse(num=num, den=den, dc_gain=dc, n_nmp=s, ok=ok)


def _padded(inv, L: int):
    """A single :class:`~adaptive_inverse.method.inversion.Inverse`'s ``num``, ``den`` padded to
    ``L`` coefficients."""
    num, den = np.zeros(L), np.zeros(L)
    num[: inv.num.size], den[: inv.den.size] = inv.num, inv.den
    return num, den


@dataclass
class BatchedRun:
    """Per-drive, per-seek results of one variant over ``D`` drives (``S`` seeks).

    Attributes
    ----------
    variant : str
        The variant's name.
    settling, censored, n_nmp, inverse_failed : (D, S) int, bool, int, bool
        As in :class:`.seeks.SeekRun`: settling time (samples), not settled by the last
        sample, NMP zeros of the inverse used, estimate not invertible after the
        previous seek (the previous inverse kept).
    run_failed : (D,) bool
        More than :data:`.seeks.MAX_INVERSE_FAILURES` of the drive's estimates could not
        be inverted.
    y, r : (D, S, N) ndarray or None
        Measured position and closed-loop input relative to each seek's start track
        (tracks), if recorded.
    theta : (D, S, q) ndarray or None
        The estimate after every seek (NaN if nonadaptive), if recorded.
    """

    variant: str
    settling: np.ndarray
    censored: np.ndarray
    n_nmp: np.ndarray
    inverse_failed: np.ndarray
    run_failed: np.ndarray
    y: np.ndarray | None = None
    r: np.ndarray | None = None
    theta: np.ndarray | None = None


def run_batched(
    batch: DriveBatch,
    variant: Variant,
    settings: SeekSettings | None = None,
    model=None,
    theta0=None,
    record: bool = False,
) -> BatchedRun:
    """:func:`.seeks.run_seeks` (``rls="fast"``) on every drive of ``batch`` at once.

    Parameters
    ----------
    batch : DriveBatch
        The drives, their gains and noise for ``settings``' seeks.
    variant : Variant
        What every drive does.  Its ``rls_form`` picks the estimator of
        :data:`BATCHED_FORMS` (``square_root``: :class:`BatchedRLS`, ``rls="fast"``;
        ``fixed_covariance``: :class:`BatchedFixedCovarianceRLS`, ``rls="fixed"``); its
        ``guard`` must be in :data:`BATCHED_GUARDS`; it has no ``acceptance`` rule.
    settings : SeekSettings, optional
        Default ``SeekSettings()``; its ``inverse_method`` must be in
        :data:`BATCHED_METHODS`.
    model : (B, A), optional
        The fixed inverse's model, the same for every drive (nonadaptive; required there).
    theta0 : array_like, optional
        Initial estimate (adaptive), the same for every drive; default unity gain.
    record : bool
        Keep ``y``, ``r`` and ``theta`` of every seek (memory ``D S N``), for tests and
        figures.

    Returns
    -------
    BatchedRun

    Raises
    ------
    BatchError
        If the variant's guard, RLS form, acceptance rule or the inverse method is not
        implemented for batched drives, or the batch's noise and gains do not match the settings.
    ValueError
        If the nonadaptive run has no ``model``.
    InversionError
        If the first seek's model cannot be inverted.
    RunError
        If a drive's measured position or RLS estimate is not finite.
    """
    s = settings = SeekSettings() if settings is None else settings
    if variant.guard not in BATCHED_GUARDS:
        raise BatchError(
            f"{variant.name}: rls.guard {variant.guard!r} is not implemented for batched "
            f"drives; allowed: {', '.join(BATCHED_GUARDS)}"
        )
    if variant.adaptive and variant.rls_form not in BATCHED_FORMS:
        raise BatchError(
            f"{variant.name}: rls.form {variant.rls_form!r} is not implemented for batched "
            f"drives; allowed: {', '.join(BATCHED_FORMS)}"
        )
    if s.inverse_method not in BATCHED_METHODS:
        raise BatchError(f"inverse.method {s.inverse_method!r}: allowed {BATCHED_METHODS}")
    if variant.acceptance is not None:  # it would run as plain adaptive, silently
        raise BatchError(
            f"{variant.name}: the acceptance supervisor (adaptive_safe) is not implemented "
            "for batched drives; run it drive by drive (run_seeks)"
        )
    D, S, N = batch.n_drives, s.n_seeks, s.kf + 1
    if batch.noise.shape != (D, S, N) or batch.gains.shape != (D, S):
        raise BatchError(
            f"the batch holds noise {batch.noise.shape} and gains {batch.gains.shape}, "
            f"but the settings ask for {S} seeks of {N} samples"
        )
    L = inverse_length(s.inverse_method, s.n, s.m, s.taylor_order)
    command = BatchedCommand(s, D)
    if variant.adaptive:
        estimator = BATCHED_FORMS[variant.rls_form](
            s.n,
            s.m,
            D,
            variant.p0,
            theta0,
            variant.forgetting,
            variant.covariance_reset_seek,
            leak=variant.leak,
            leak_seeks=variant.leak_seeks,
            leak_start=variant.leak_start,
        )
        start_model = theta_to_polys(estimator.theta[0], s.n, s.m)
        if variant.prefilter_order > 0:
            prefilter = ButterworthPrefilter(
                variant.prefilter_order,
                variant.prefilter_corner_hz,
                batch.sample_time,
                N,
                variant.prefilter_rest(s.first_track - 1),
                n_drives=D,
            )
        else:
            prefilter = NoPrefilter()
    else:
        if model is None:
            raise ValueError("the nonadaptive run needs a model for its fixed inverse")
        start_model = FixedModel(*model).model()
    inv0 = nmp_inverse(*start_model, s.inverse_method, s.taylor_order)
    num0, den0 = _padded(inv0, max(L, inv0.num.size))
    ones = np.ones(D)
    command.hold(
        np.broadcast_to(num0, (D, num0.size)),
        np.broadcast_to(den0, (D, den0.size)),
        inv0.dc_gain * ones,
        np.full(D, inv0.n_nmp),
    )
    loop = BatchedPlantLoop(batch)
    tracks = s.first_track + np.arange(S)
    settling = np.empty((D, S), int)
    censored = np.empty((D, S), bool)
    n_nmp = np.empty((D, S), int)
    failed = np.zeros((D, S), bool)
    if record:
        y_rec, r_rec = np.empty((D, S, N)), np.empty((D, S, N))
        th_rec = np.full((D, S, s.n + s.m + 1), np.nan)
    for i in range(S):
        n_nmp[:, i] = command.n_nmp
        r = command.next_seek()
        y = loop.seek(batch.gains[:, i], r, batch.noise[:, i])
        bad = ~np.all(np.isfinite(y), axis=1)
        if bad.any():
            raise RunError(
                f"{variant.name}: seek {i + 1}: the measured position of drive(s) "
                f"{np.flatnonzero(bad).tolist()} is not finite (the loop or the inverse diverged)"
            )
        st = settling_time(y, 1.0, s.window)
        settling[:, i], censored[:, i] = st.samples, st.censored
        if record:
            y_rec[:, i], r_rec[:, i] = y, r
        if not variant.adaptive:
            continue
        start = tracks[i] - 1.0
        sig = variant.to_regressor_units(prefilter(y, r, start), start)
        estimator.update(*stacked_regressors(sig.reshape(D, 2 * N), N, s.n, s.m))
        theta = estimator.theta
        if not np.all(np.isfinite(theta)):
            raise RunError(
                f"{variant.name}: seek {i + 1}: the RLS estimate of drive(s) "
                f"{np.flatnonzero(~np.all(np.isfinite(theta), axis=1)).tolist()} is not "
                "finite (check rls.p0 and the regressor units)"
            )
        if record:
            th_rec[:, i] = theta
        if i + 1 < S:
            inv = batched_inverse(theta, s.n, s.m, s.inverse_method, s.taylor_order)
            failed[:, i + 1] = ~inv.ok
            if variant.online_d and i + 2 >= variant.online_d_from and inv.ok.any():
                w = inv.ok  # seek i + 2's d, where the estimate was inverted (as one drive)
                A = np.concatenate((np.ones((int(w.sum()), 1)), theta[w, : s.n]), axis=1)
                command.d[w] = choose_d(
                    theta[w, s.n :], A, inv.num[w], inv.den[w], variant.online_d, N, s.window
                )
            if inv.ok.all():
                command.hold(inv.num, inv.den, inv.dc_gain, inv.n_nmp)
            elif inv.ok.any():
                w = inv.ok
                command.hold(inv.num[w], inv.den[w], inv.dc_gain[w], inv.n_nmp[w], which=w)
    return BatchedRun(
        variant=variant.name,
        settling=settling,
        censored=censored,
        n_nmp=n_nmp,
        inverse_failed=failed,
        run_failed=failed.mean(axis=1) > MAX_INVERSE_FAILURES,
        y=y_rec if record else None,
        r=r_rec if record else None,
        theta=th_rec if record else None,
    )
