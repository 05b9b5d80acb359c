"""The seek loop of :func:`.seeks.run_seeks`, vectorised across drives.

``D`` drives, each its own closed loop (same structure, its own coefficients, encoder ripple
and noise) and each with its own variant and settings where they may differ
(:data:`PER_DRIVE_VARIANT_FIELDS`, :data:`PER_DRIVE_SETTINGS_FIELDS`; the rest they share:
:func:`batch_key`), run in one pass: every array carries the drive as its first axis, and the
loop over the seeks holds no loop over the drives but for ``adaptive_safe``'s supervisors.
Each piece mirrors one object of the single-drive loop and keeps its arithmetic:

* the plant (:func:`plant_loop`, picked once): drives on a few loops step the single drive's
  own :class:`.seeks.PlantLoop` with its seek maps (:class:`MappedPlantLoop`, bit-identical);
  drives on many loops (a population) step stacked per-seek products (:class:`BatchedPlantLoop`,
  ``y = O x0 + T e + v``), a round-off difference the encoder's quantisation removes;
* :class:`BatchedCommand` -- :class:`.seeks.SeekCommand`: each drive's inverse held over a
  seek, its contribution carried for ``tail_seeks`` seeks, computed as the single-drive loop
  computes it (:func:`~adaptive_inverse.method.filtering.step_contributions`);
* the prefilters are :class:`~adaptive_inverse.method.prefilter.ButterworthPrefilter` itself,
  one per distinct order, corner and rest position, one state per drive (``n_drives``);
* :class:`BatchedRLS` -- :class:`~adaptive_inverse.method.estimators.FastRLS`: one square-root
  least-squares update per seek (a stacked QR), covariance resetting (Section V-C),
  forgetting, leakage, each drive with its own; :class:`BatchedCovarianceRLS` --
  :class:`~adaptive_inverse.method.estimators.ReferenceRLS` (the covariance form, sample by
  sample) and :class:`BatchedFixedCovarianceRLS` likewise;
* :func:`batched_inverse` -- :func:`~adaptive_inverse.method.nmp_inverses.nmp_inverse`: the
  zeros of every estimate (stacked companion eigenvalues), the split into minimum- and
  nonminimum-phase factors (eq. 2), and each method's inverse with the fixed coefficient count
  of its method (padded with trailing zeros, which leave a filter in powers of ``z^-1``
  unchanged; every sum over the single drive's own coefficient count);
* ``adaptive_safe``'s drives: each its own
  :class:`~adaptive_inverse.method.acceptance.Supervisor`, fed what :func:`.seeks.run_seeks`
  feeds it.

Every step that feeds the estimator (command, prefilter, RLS, inverse) does the single-drive
loop's operations in its order, so the results equal :func:`.seeks.run_seeks` on each drive
alone bit for bit (tested; :func:`.many.run_many` returns them as its ``SeekRun``).  One
difference is deliberate: a drive whose estimates could not be inverted in more than
:data:`.seeks.MAX_INVERSE_FAILURES` of its seeks is flagged (:attr:`BatchedRun.run_failed`)
instead of failing the whole batch.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import fields as dataclass_fields

import numpy as np

from ..errors import BatchError, RunError
from ..method.acceptance import HISTORY_SEEKS
from ..method.estimators import _RLS, FixedModel
from ..method.filtering import command_steps, convolve_rows, step_contributions
from ..method.inversion import InversionError
from ..method.nmp_inverses import nmp_inverse
from ..method.online_d import choose_d
from ..method.polynomials import UNIT_CIRCLE_TOL, is_nmp, theta_to_polys
from ..method.prefilter import ButterworthPrefilter, NoPrefilter
from ..method.rls import (
    covariance_trace,
    fixed_gain_block,
    rls_reference_rows,
    stacked_regressors,
    unity_gain_theta,
)
from ..method.settling import settling_time
from ..method.structure import Structure, companion_roots
from .seeks import (
    MAX_INVERSE_FAILURES,
    PlantLoop,
    SeekCommand,
    SeekSettings,
    Variant,
    acceptance_supervisor,
)

__all__ = [
    "BATCHED_FORMS",
    "BATCHED_GUARDS",
    "BATCHED_METHODS",
    "MAPPED_LOOPS",
    "PER_DRIVE_SETTINGS_FIELDS",
    "PER_DRIVE_VARIANT_FIELDS",
    "BatchError",
    "BatchedCommand",
    "BatchedCovarianceRLS",
    "BatchedFixedCovarianceRLS",
    "BatchedInverse",
    "BatchedPlantLoop",
    "BatchedRLS",
    "BatchedRun",
    "DriveBatch",
    "EachDriveRLS",
    "MappedPlantLoop",
    "batch_key",
    "batch_problem",
    "batched_inverse",
    "inverse_length",
    "is_supervised",
    "plant_loop",
    "run_batched",
    "steps_mapped",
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
        ``L' = h (zI - F)^-1 g`` per drive (:attr:`.plant.Plant.loop_ss`); drives of a
        smaller state dimension padded with zeros to the largest ``nx`` (decoupled states
        at rest; only :class:`BatchedPlantLoop` reads these, and it refuses mixed
        dimensions: :func:`plant_loop`).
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
    plants : tuple of Plant, optional
        Each drive's plant as the seeks see it (:meth:`.plant.Plant.seeking`), when known
        (:meth:`from_plants`): drives that share a few loops then step the single-drive
        loop's seek maps (:func:`plant_loop`).
    """

    F: np.ndarray
    g: np.ndarray
    h: np.ndarray
    gains: np.ndarray
    noise: np.ndarray
    quantisation: float
    sample_time: float
    seeds: np.ndarray
    plants: tuple | None = None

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
            sample time or encoder resolution.
        """
        plants = [p.seeking() for p in plants]  # as run_seeks: the loop during seeks
        seeds = np.asarray(seeds, int)
        if not plants or seeds.shape != (len(plants),):
            raise BatchError(f"need one noise seed per drive, got {seeds.size} for {len(plants)}")
        dts = {p.sample_time for p in plants}
        quants = {p.params.quantisation for p in plants}
        if len(dts) > 1 or len(quants) > 1:
            raise BatchError(
                "the drives of a batch must share the sample time and the encoder "
                f"resolution; got {sorted(dts)}, {sorted(quants)}"
            )
        N, S = settings.kf + 1, settings.n_seeks
        tracks = settings.first_track + np.arange(S)
        nx = max(_state_dim(p) for p in plants)
        return cls(
            F=np.stack([_padded_to(p.loop_ss[0], (nx, nx)) for p in plants]),
            g=np.stack([_padded_to(p.loop_ss[1], (nx,)) for p in plants]),
            h=np.stack([_padded_to(p.loop_ss[2], (nx,)) for p in plants]),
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
            plants=tuple(plants),
        )


def _state_dim(plant) -> int:
    """The state dimension of a plant's loop realisation (:attr:`.plant.Plant.loop_ss`)."""
    return int(np.shape(plant.loop_ss[1])[0])


def _padded_to(a, shape) -> np.ndarray:
    """``a`` in the top-left corner of zeros of ``shape``."""
    a = np.asarray(a, float)
    if a.shape == shape:
        return a
    out = np.zeros(shape)
    out[tuple(slice(0, n) for n in a.shape)] = a
    return out


class BatchedPlantLoop:
    """:class:`.seeks.PlantLoop` for ``D`` drives on their own loops: the loop state carried
    from seek to seek, each seek a few stacked products.

    For the gains ``k`` of a seek every drive's closed loop (``x(j+1) = Ac x(j) + g e(j)``,
    ``y_m = C x + v``, ``Ac = F - k g h``, ``C = k h``, ``e = r - v``) gives the stacked
    response of :meth:`.plant.Plant.seek_maps`: ``y = O x0 + T e + v`` with the observability
    rows ``O`` (``C Ac^j``) and the Toeplitz matrix ``T`` of the Markov parameters
    ``C Ac^(l-1) g`` (applied as a convolution over a sliding window, ``T`` never formed),
    and the final state ``Ac^N x0 + sum Ac^(N-1-j) g e(j)``.  These are computed once per
    distinct gain column (up to 256 are kept; 56 for the paper's encoder) and the state starts
    at rest (zero).  The single drive's loop multiplies the same matrices in another order, a
    round-off difference (``1e-15`` track) that the encoder's quantisation removes.

    Parameters
    ----------
    batch : DriveBatch
        The drives: their ``F``, ``g``, ``h`` and the shared ``quantisation``.
    n_samples : int
        Samples per seek, ``N = kf + 1``.
    """

    def __init__(self, batch: DriveBatch, n_samples: int):
        self.F, self.g, self.h = batch.F, batch.g, batch.h
        self.q = batch.quantisation
        self.N = int(n_samples)
        D, nx = batch.g.shape
        self._x = np.zeros((D, nx))
        self._gh = batch.g[:, :, None] * batch.h[:, None, :]
        self._eye = np.eye(nx)
        self._cache = {}
        self._e = np.zeros((D, 2 * self.N - 1))  # e(j), zero-padded for the convolution

    def _closed(self, k: np.ndarray):
        """``(O, m reversed, Ac^N, reach, rest state)`` of the drives at gains ``k`` (D,)."""
        key = k.tobytes()
        hit = self._cache.get(key)
        if hit is None:
            hit = self._maps(k)
            if len(self._cache) < 256:  # one per distinct gain column (56 for the paper's)
                self._cache[key] = hit
        return hit

    def _maps(self, k: np.ndarray):
        N, g = self.N, self.g
        D, nx = g.shape
        Ac = self.F - k[:, None, None] * self._gh
        O = np.empty((D, N, nx))
        Wg = np.empty((D, nx, N))
        row, col = k[:, None] * self.h, g
        for j in range(N):
            O[:, j], Wg[:, :, j] = row, col
            row = np.einsum("di,dij->dj", row, Ac)
            col = np.einsum("dij,dj->di", Ac, col)
        AcN = np.broadcast_to(self._eye, Ac.shape)
        for _ in range(N):  # by N products, as Plant.seek_maps (not by squaring)
            AcN = Ac @ AcN
        markov = np.zeros((D, N))
        markov[:, 1:] = np.einsum("dni,di->dn", O[:, :-1], g)
        eq = np.linalg.solve(self._eye - Ac, g[:, :, None])[:, :, 0]
        return O, np.ascontiguousarray(markov[:, ::-1]), AcN, Wg[:, :, ::-1].copy(), eq

    def seek(self, k: np.ndarray, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Measured positions (D, N) of one seek at gains ``k`` (D,), inputs ``r``, noise ``v``."""
        O, mrev, AcN, reach, eq = self._closed(k)
        N, x = self.N, self._x
        e = r - v
        self._e[:, N - 1 :] = e
        window = np.lib.stride_tricks.sliding_window_view(self._e, N, axis=1)  # e(i-N+1..i)
        y = np.einsum("dni,di->dn", O, x) + np.einsum("dnk,dk->dn", window, mrev) + v
        self._x = np.einsum("dij,dj->di", AcN, x) + np.einsum("dij,dj->di", reach, e) - eq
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


class _PerDriveRLS(_RLS):
    """:class:`~adaptive_inverse.method.estimators._RLS` with each drive's own forgetting
    factor, ``P0``, covariance-reset seek and leakage: the same steps elementwise, each
    drive's row doing what the single drive's estimator does (the resets and the leakage
    on the rows whose seek it is)."""

    def __init__(
        self,
        n,
        m,
        n_drives,
        p0,
        theta0=None,
        forgetting=1.0,
        reset_seek=None,
        leak=0.0,
        leak_seeks=500.0,
        leak_start=500,
    ):
        super().__init__(n, m, theta0)
        D, q = n_drives, n + m + 1

        def per_drive(v, dtype=float):
            return np.broadcast_to(np.asarray(v, dtype), (D,)).copy()

        resets = [reset_seek] * D if reset_seek is None or np.ndim(reset_seek) == 0 else reset_seek
        self.reset_seeks = np.array([-1 if r is None else int(r) for r in resets], int)
        if self.reset_seeks.shape != (D,):
            raise BatchError(f"need one covariance-reset seek per drive, got {len(resets)}")
        self.forgetting = per_drive(forgetting)
        self.p0 = per_drive(p0)
        # _RLS's attributes, one per drive
        self.leak, self.leak_seeks, self.leak_start = (
            per_drive(leak),
            per_drive(leak_seeks),
            per_drive(leak_start, int),
        )
        self.theta = np.broadcast_to(self.theta, (D, q)).copy()
        self._saved = np.zeros(D, bool)
        self._bar_set = np.zeros(D, bool)
        self._theta_bar = np.zeros((D, q))

    def update(self, Phi, Y) -> None:
        """One seek's update of every drive (:meth:`~adaptive_inverse.method.estimators._RLS.update`
        row by row: a drive past its reset seek starts from the state it saved there)."""
        self._seek += 1
        restore = self._saved & (self._seek > self.reset_seeks)
        if restore.any():  # a new array: the recorded factors keep their values
            self.state = np.where(restore[:, None, None], self._reset_state, self.state)
        self._update(Phi, Y)
        save = self.reset_seeks == self._seek
        if save.any():
            if self._reset_state is None:
                self._reset_state = np.zeros_like(self.state)
            self._reset_state[save] = self.state[save]
            self._saved |= save
        leaking = (self.leak > 0) & (self._seek >= self.leak_start)
        if leaking.any():
            th = self.theta
            new, old = leaking & ~self._bar_set, leaking & self._bar_set
            bar = self._theta_bar
            bar[new] = th[new]
            bar[old] += (th[old] - bar[old]) / self.leak_seeks[old, None]
            self._bar_set |= leaking
            th[leaking] = th[leaking] + self.leak[leaking, None] * (bar[leaking] - th[leaking])

    def traces(self) -> np.ndarray:
        """``trace P(i, k_f)`` (D, seeks) of every seek so far, each drive as its single-drive
        estimator computes it."""
        raise NotImplementedError


class BatchedRLS(_PerDriveRLS):
    """:class:`~adaptive_inverse.method.estimators.FastRLS` for ``D`` drives: the same covariance
    resetting and leakage (each drive its own), the seek's square-root update as one stacked
    QR (``state``: the (D, q, q) factors ``R``).

    Parameters
    ----------
    n, m : int
        Orders of the estimate, poles and zeros (``q = n + m + 1`` parameters, eq. 13).
    n_drives : int
        Number of drives ``D``.
    p0 : float or (D,) array_like
        ``P0 = p0 I`` (regressor units): each drive starts from ``R = I / sqrt(p0)``.
    theta0 : (q,) array_like, optional
        Initial estimate, the same for every drive; default unity gain.
    forgetting : float or (D,) array_like
        ``lambda`` (eq. 15-16).
    reset_seek : int, None or (D,) sequence of them
        Covariance resetting (Section V-C): the seek whose final factor later seeks start
        from; None disables it.
    record : bool
        Keep every seek's factors, for :meth:`traces`.
    **leak
        ``leak``, ``leak_seeks``, ``leak_start`` (each a float or one per drive): leakage
        (:class:`.seeks.Variant`).
    """

    def __init__(
        self, n, m, n_drives, p0, theta0=None, forgetting=1.0, reset_seek=None, record=False, **leak
    ):
        super().__init__(n, m, n_drives, p0, theta0, forgetting, reset_seek, **leak)
        q = n + m + 1
        self.state = np.eye(q)[None] / np.sqrt(self.p0)[:, None, None]
        self._factors = [] if record else None

    def _update(self, Phi, Y) -> None:
        D, Nr, q = Phi.shape
        M = np.empty((D, q + Nr, q + 1))
        M[:, :q, :q] = self.state
        M[:, :q, q] = (self.state @ self.theta[:, :, None])[:, :, 0]
        M[:, q:, :q] = Phi
        M[:, q:, q] = Y
        lam = self.forgetting
        if np.any(lam != 1.0):  # a row at 1 is multiplied by 1.0: unchanged, as it is alone
            M[:, :q] *= np.sqrt(lam**Nr)[:, None, None]
            M[:, q:] *= np.sqrt(lam[:, None] ** np.arange(Nr - 1, -1, -1.0))[:, :, None]
        T = np.linalg.qr(M, mode="r")
        self.state = T[:, :q, :q]
        self.theta = np.linalg.solve(self.state, T[:, :q, q, None])[:, :, 0]
        if self._factors is not None:
            self._factors.append(self.state)

    def traces(self) -> np.ndarray:
        if not self._factors:
            return np.zeros((self.theta.shape[0], 0))
        factors = np.stack(self._factors, axis=1)  # (D, S, q, q)
        return np.stack([covariance_trace(f) for f in factors])


class BatchedCovarianceRLS(_PerDriveRLS):
    """:class:`~adaptive_inverse.method.estimators.ReferenceRLS` (the covariance form,
    eq. (14)-(16) sample by sample) for ``D`` drives: every sample's step on all drives at once
    (:func:`~adaptive_inverse.method.rls.rls_reference_rows`, each drive's row the single
    drive's products), the same covariance resetting and leakage (``state``: the (D, q, q)
    matrices ``P``).

    Parameters
    ----------
    n, m : int
        Orders of the estimate, poles and zeros (``q = n + m + 1`` parameters, eq. 13).
    n_drives : int
        Number of drives ``D``.
    p0 : float or (D,) array_like
        ``P0 = p0 I`` (regressor units).
    theta0 : (q,) array_like, optional
        Initial estimate, the same for every drive; default unity gain.
    forgetting : float or (D,) array_like
        ``lambda`` (eq. 15-16).
    reset_seek : int, None or (D,) sequence of them
        Covariance resetting (Section V-C); None disables it.
    record : bool
        Keep every seek's ``trace P``, for :meth:`traces`.
    **leak
        ``leak``, ``leak_seeks``, ``leak_start``: leakage (:class:`.seeks.Variant`).
    """

    def __init__(
        self, n, m, n_drives, p0, theta0=None, forgetting=1.0, reset_seek=None, record=False, **leak
    ):
        super().__init__(n, m, n_drives, p0, theta0, forgetting, reset_seek, **leak)
        q = n + m + 1
        self.state = self.p0[:, None, None] * np.eye(q)
        self._traces = [] if record else None

    def _update(self, Phi, Y) -> None:
        self.theta, self.state = rls_reference_rows(self.theta, self.state, Phi, Y, self.forgetting)
        self._record()

    def _record(self) -> None:
        if self._traces is not None:  # np.trace of each drive's P, as its ReferenceRLS
            self._traces.append([float(np.trace(P)) for P in self.state])

    def traces(self) -> np.ndarray:
        if not self._traces:
            return np.zeros((self.theta.shape[0], 0))
        return np.array(self._traces, float).T


class BatchedFixedCovarianceRLS(BatchedCovarianceRLS):
    """:class:`~adaptive_inverse.method.estimators.FixedCovarianceRLS` for ``D`` drives: up to
    its covariance-reset seek each drive's eq. (14)-(16) as that class runs it
    (:class:`BatchedCovarianceRLS`'s step on those drives' rows), then ``P(reset_seek, k_f)``
    held and eq. (14)-(15) for the drives past it at once
    (:func:`~adaptive_inverse.method.rls.fixed_gain_block` on the stack, one call per distinct
    forgetting factor: the same sums as for one drive).

    Parameters
    ----------
    n, m, n_drives, p0, theta0, forgetting, record, **leak
        As :class:`BatchedCovarianceRLS`'s.
    reset_seek : int or (D,) sequence of int
        The seek whose final ``P`` is held from then on (required for every drive).

    Raises
    ------
    ValueError
        If a drive's ``reset_seek`` is None.
    """

    def __init__(
        self, n, m, n_drives, p0, theta0=None, forgetting=1.0, reset_seek=None, record=False, **leak
    ):
        if reset_seek is None or (np.ndim(reset_seek) and any(r is None for r in reset_seek)):
            raise ValueError("a fixed covariance needs the seek whose P it holds (reset_seek)")
        super().__init__(n, m, n_drives, p0, theta0, forgetting, reset_seek, record, **leak)

    def _update(self, Phi, Y) -> None:
        before = self._seek <= self.reset_seeks  # eq. (14)-(16), each drive's own products
        if before.any():
            self.theta[before], self.state[before] = rls_reference_rows(
                self.theta[before],
                self.state[before],
                Phi[before],
                Y[before],
                self.forgetting[before],
            )
        for lam in np.unique(self.forgetting[~before]):
            rows = ~before & (self.forgetting == lam)
            self.theta[rows] = fixed_gain_block(
                self.theta[rows], self.state[rows], Phi[rows], Y[rows], float(lam)
            )
        self._record()


class EachDriveRLS:
    """Each drive's own single-drive estimator (the one :func:`.seeks.run_seeks` builds for
    its run: any form of :data:`~adaptive_inverse.method.estimators.RLS_FORMS` or a factory,
    in any arithmetic, e.g. float32 or a fixed-point word), stepped drive by drive with the
    regressors that drive's loop would build alone; the rest of the seek (plant, prefilter,
    inverse, settling) runs batched around it.

    Parameters
    ----------
    estimators : sequence
        One single-drive estimator per drive (:mod:`~adaptive_inverse.method.estimators`).
    n, m : int
        Orders of the estimates (``q = n + m + 1``, eq. 13).
    """

    adaptive = True

    def __init__(self, estimators, n: int, m: int):
        self.estimators = list(estimators)
        self.n, self.m = n, m
        self.theta = self._estimates()

    def _estimates(self) -> np.ndarray:
        return np.stack([e.estimate() for e in self.estimators])

    def update_rows(self, rows: np.ndarray, N: int, skip=None) -> None:
        """One seek's update of every drive from its signal row (D, 2N) (the prefiltered,
        unit-converted ``y`` and ``r``): each drive's regressors built from its own contiguous
        row, as :func:`.seeks.run_seeks` builds them from its signal; the drives ``skip``
        marks (stopped runs) are left as they are."""
        for d, (e, row) in enumerate(zip(self.estimators, rows, strict=True)):
            if skip is None or not skip[d]:
                e.update(*stacked_regressors(np.ascontiguousarray(row), N, self.n, self.m))
        self.theta = self._estimates()

    def traces(self) -> np.ndarray:
        """Each drive's ``trace P`` of every seek (D, S), as its estimator records it (a
        stopped drive's, which it no longer updated, padded with NaN)."""
        traces = [np.asarray(e.traces(), float) for e in self.estimators]
        out = np.full((len(traces), max(t.size for t in traces)), np.nan)
        for row, t in zip(out, traces, strict=True):
            row[: t.size] = t
        return out


@dataclass(frozen=True)
class _Held:
    """A batch row's inverse as a ``coefficients`` hook of :func:`.seeks.run_seeks` sees one:
    its ``num``, ``den`` (the single drive's coefficient count) and ``dc_gain``."""

    num: np.ndarray
    den: np.ndarray
    dc_gain: float


#: ``rls.form`` -> the batched estimator.
BATCHED_FORMS = {
    "square_root": BatchedRLS,
    "covariance": BatchedCovarianceRLS,
    "fixed_covariance": BatchedFixedCovarianceRLS,
}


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
    return companion_roots(B)


def _poly_left(zeros: np.ndarray, use: np.ndarray) -> np.ndarray:
    """Monic polynomials (D, m+1) of the zeros ``use`` marks, in descending powers and
    left-aligned (degree = the count; zeros after it), multiplied in the order given.

    The arithmetic of :func:`~adaptive_inverse.method.inversion._poly` operation by operation (the
    complex products written out in real arithmetic, as Python evaluates them), so that both
    give the same bits; a row that does not use a zero keeps its coefficients."""
    D, m = zeros.shape
    re = np.zeros((D, m + 1))
    im = np.zeros((D, m + 1))
    re[:, 0] = 1.0
    for i in range(m):
        u = use[:, i]
        every = u.all()
        if not every and not u.any():
            continue
        zr, zi = zeros[:, i].real[:, None], zeros[:, i].imag[:, None]
        sr, si = re[:, :-1], im[:, :-1]  # c[k - 1] for k = 1..m
        pr = zr * sr - zi * si  # z * c[k - 1]
        pi = zr * si + zi * sr
        if every:
            re[:, 1:] -= pr
            im[:, 1:] -= pi
        else:
            u = u[:, None]
            re[:, 1:] = np.where(u, re[:, 1:] - pr, re[:, 1:])
            im[:, 1:] = np.where(u, im[:, 1:] - pi, im[:, 1:])
    return re


def _reverse_left(p: np.ndarray, deg: np.ndarray) -> np.ndarray:
    """The reciprocal polynomials ``z^deg p(1/z)`` of left-aligned ``p`` of degrees ``deg``."""
    out = np.zeros_like(p)
    for k in np.unique(deg):
        rows = deg == k
        out[rows, : k + 1] = p[rows, k::-1]
    return out


def _row_sums(x: np.ndarray, lengths) -> np.ndarray:
    """Each row's sum over its first ``lengths`` entries (D,) (or one length for all), as
    numpy sums a 1-D array of that length: the single drive's ``sum()`` of its unpadded
    coefficients.  Summing the zero-padded rows instead would change the order of the additions
    where the padding takes a row past numpy's 8-element unrolled summation."""
    lengths = np.broadcast_to(np.asarray(lengths, int), (x.shape[0],))
    out = np.empty(x.shape[0])
    for k in np.unique(lengths):
        rows = lengths == k
        out[rows] = x[rows, :k].sum(axis=1)
    return out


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
    delay : (D,) ndarray of int
        Each inverse's ``k_p`` (eq. 7).
    zeros : (D, m) ndarray of complex, optional
        The zeros of each estimate's ``B`` (:func:`_zeros`), of the unity-gain estimate where
        the estimate is not finite or has ``b_0 = 0`` (rows
        :meth:`.structure.Structure.of_rows` does alone).
    """

    num: np.ndarray
    den: np.ndarray
    dc_gain: np.ndarray
    n_nmp: np.ndarray
    ok: np.ndarray
    delay: np.ndarray
    zeros: np.ndarray | None = None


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
    the estimate is not finite or the DC normalisation is undefined (the single-drive code's
    :class:`~adaptive_inverse.method.inversion.InversionError`).  The rows that are not ok are
    computed from the unity-gain estimate instead.  An estimate with ``b_0 = 0`` exactly (a
    fixed-point word can round it to zero) is inverted as the single drive inverts it
    (:func:`_invert_without_b0`).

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
        norm = _row_sums(Bu, s + 1) * _row_sums(alpha, mT + 1)  # B_u(1) sum(alpha), eq. (8)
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
            # B_u(1)^2 as the single drive's Python float computes it (C pow, which may
            # differ from the product bu1 * bu1 in the last bit)
            den[:, : m + 1] = Bm * np.array([float(b) ** 2 for b in bu1])[:, None]
        elif method == "zmetc":
            num[:, : n + 1] = A
            den[:, : m + 1] = convolve_rows(Bm, _reverse_left(Bu, s))[:, : m + 1]
        else:
            raise InversionError(f"unknown inverse method {method!r}; allowed: {BATCHED_METHODS}")
        d0 = den[:, :1]
        num, den = num / d0, den / d0
        # summed over the single drive's coefficient count (ZPETC's n + s + 1, before padding)
        count = n + 1 + (s if method == "zpetc" else 0)
        dc = _row_sums(num, count) / _row_sums(den, count)
    ok &= np.all(np.isfinite(num), axis=1) & np.all(np.isfinite(den), axis=1)
    inv = BatchedInverse(
        num=num,
        den=den,
        dc_gain=dc,
        n_nmp=s,
        ok=ok,
        delay=_delays(method, n, m, taylor_order, s),
        zeros=z,
    )
    _invert_without_b0(inv, theta, n, m, method, taylor_order)
    return inv


def _padded(inv, L: int):
    """A single :class:`~adaptive_inverse.method.inversion.Inverse`'s ``num``, ``den`` padded to
    ``L`` coefficients."""
    num, den = np.zeros(L), np.zeros(L)
    num[: inv.num.size], den[: inv.den.size] = inv.num, inv.den
    return num, den


#: :class:`.seeks.Variant` fields each drive of one batch may set for itself (every other field
#: is shared by the batch's drives: :func:`batch_key`).
PER_DRIVE_VARIANT_FIELDS = (
    "name",
    "prefilter_order",
    "prefilter_corner_hz",
    "prefilter_initial_state",
    "covariance_reset_seek",
    "forgetting",
    "p0",
    "regressor",
    "encoder_offset_tracks",
    "counts_per_track",
    "guard_pole_radius",
    "guard_zero_margin",
    "guard_cancellation",
    "leak",
    "leak_seeks",
    "leak_start",
)
#: :class:`.seeks.SeekSettings` fields each drive of one batch may set for itself.
PER_DRIVE_SETTINGS_FIELDS = ("d", "window")


def batch_key(variant: Variant, settings: SeekSettings) -> tuple:
    """What the drives of one batch share: every field of ``variant`` and ``settings`` but
    :data:`PER_DRIVE_VARIANT_FIELDS` and :data:`PER_DRIVE_SETTINGS_FIELDS` (the fixed
    covariance form holds its ``P`` from one seek with one forgetting factor: those too).

    Parameters
    ----------
    variant : Variant
        One drive's variant.
    settings : SeekSettings
        Its settings.

    Returns
    -------
    tuple
        Hashable; two runs with equal keys can run in one batch.
    """
    per_drive = set(PER_DRIVE_VARIANT_FIELDS)
    if variant.adaptive and not variant.online_d:  # adaptive_safe's drives with the others
        per_drive.add("acceptance")
    if variant.adaptive and variant.rls_form == "fixed_covariance":
        per_drive -= {"covariance_reset_seek", "forgetting"}
    if not variant.adaptive:  # a fixed inverse: no estimator, prefilter or regressor
        per_drive = set(_fields_of(variant)) - {"adaptive"}
    v = tuple((f, getattr(variant, f)) for f in _fields_of(variant) if f not in per_drive)
    s = tuple(
        (f, getattr(settings, f))
        for f in _fields_of(settings)
        if f not in PER_DRIVE_SETTINGS_FIELDS
    )
    return v + s


def _fields_of(record) -> tuple:
    """The field names of a dataclass instance, in order."""
    return tuple(f.name for f in dataclass_fields(record))


def batch_problem(
    variant: Variant, settings: SeekSettings, own_estimator: bool = False, coefficients=None
) -> str | None:
    """Why :func:`run_batched` cannot run ``variant`` (None: it can).

    Parameters
    ----------
    variant : Variant
        The variant.
    settings : SeekSettings
        Its settings (the inverse method).
    own_estimator : bool
        The drive brings its own single-drive estimator (:class:`EachDriveRLS`): any RLS form
        then, but no acceptance supervisor (its projection writes the batch's estimate).
    coefficients : callable, optional
        The drive stores its inverses' coefficients with this hook (``run_seeks``'
        ``coefficients``): the Taylor inverse only (whose coefficient count is the batch's for
        every estimate), and no acceptance supervisor (its prediction filters with the
        inverse as computed).

    Returns
    -------
    str or None
        A sentence naming the key and what the batched drives implement.
    """
    if variant.guard not in BATCHED_GUARDS:
        return (
            f"{variant.name}: rls.guard {variant.guard!r} is not implemented for batched "
            f"drives; allowed: {', '.join(BATCHED_GUARDS)}"
        )
    if (own_estimator or coefficients is not None) and is_supervised(variant):
        return (
            f"{variant.name}: the acceptance supervisor with the run's own estimator or stored "
            "coefficients is not implemented for batched drives; run it drive by drive"
        )
    if coefficients is not None and settings.inverse_method != "taylor":
        return (
            f"inverse.method {settings.inverse_method!r} with stored coefficients: batched "
            "drives store the Taylor inverse's only"
        )
    if variant.adaptive and not own_estimator and variant.rls_form not in BATCHED_FORMS:
        return (
            f"{variant.name}: rls.form {variant.rls_form!r} is not implemented for batched "
            f"drives; allowed: {', '.join(BATCHED_FORMS)}"
        )
    if settings.inverse_method not in BATCHED_METHODS:
        return f"inverse.method {settings.inverse_method!r}: allowed {BATCHED_METHODS}"
    if is_supervised(variant) and variant.online_d:
        return (
            f"{variant.name}: the acceptance supervisor with on-line d is not implemented "
            "for batched drives; run it drive by drive (run_seeks)"
        )
    return None


def is_supervised(variant: Variant) -> bool:
    """Whether the variant's estimates pass ``adaptive_safe``'s supervisor.

    Parameters
    ----------
    variant : Variant
        The variant.

    Returns
    -------
    bool
        True for an adaptive variant with an acceptance rule other than ``always``.
    """
    return (
        variant.adaptive and variant.acceptance is not None and variant.acceptance.rule != "always"
    )


def _groups(values) -> list[tuple[object, np.ndarray]]:
    """``(value, rows)`` for each distinct value of ``values`` (one per drive), in order of
    first appearance; ``rows`` a boolean mask."""
    firsts = {}
    for k, v in enumerate(values):
        firsts.setdefault(v, []).append(k)
    D = len(values)
    out = []
    for v, ks in firsts.items():
        rows = np.zeros(D, bool)
        rows[ks] = True
        out.append((v, rows))
    return out


class _Drives:
    """The per-drive settings of one batch: every drive's :class:`.seeks.Variant` and
    :class:`.seeks.SeekSettings`, checked to share their :func:`batch_key`, and the pieces
    that differ grouped by value (each group one computation on its rows, the single-drive
    loop's arithmetic)."""

    def __init__(self, variants, settings, n_drives: int):
        variants = [variants] * n_drives if isinstance(variants, Variant) else list(variants)
        settings = [settings] * n_drives if isinstance(settings, SeekSettings) else list(settings)
        if len(variants) != n_drives or len(settings) != n_drives:
            raise BatchError(
                f"need one variant and one settings per drive: got {len(variants)} and "
                f"{len(settings)} for {n_drives} drives"
            )
        keys = {batch_key(v, s) for v, s in zip(variants, settings, strict=True)}
        if len(keys) > 1:
            first = dict(batch_key(variants[0], settings[0]))
            differ = sorted(
                {f for key in keys for f, value in key if first.get(f, object()) != value}
            )
            raise BatchError(
                "the drives of a batch may differ only in "
                f"{', '.join(PER_DRIVE_VARIANT_FIELDS + PER_DRIVE_SETTINGS_FIELDS)}; "
                f"they differ in {', '.join(differ)}"
            )
        self.variants, self.settings = variants, settings
        self.v, self.s = variants[0], settings[0]  # the shared fields

    def column(self, name: str, of: str = "variant") -> list:
        return [getattr(x, name) for x in (self.variants if of == "variant" else self.settings)]

    def windows(self):
        return _groups(self.column("window", "settings"))


class _GroupedPrefilter:
    """Each drive's prefilter (Section V-B): one
    :class:`~adaptive_inverse.method.prefilter.ButterworthPrefilter` (or
    :class:`~adaptive_inverse.method.prefilter.NoPrefilter`) per distinct order, corner and
    rest position, on its rows."""

    def __init__(self, drives: _Drives, dt: float, n_samples: int, first_start: float):
        keys = [
            (v.prefilter_order, v.prefilter_corner_hz, v.prefilter_rest(first_start))
            for v in drives.variants
        ]
        self.parts = []
        for (order, corner, rest), rows in _groups(keys):
            if order > 0:
                f = ButterworthPrefilter(
                    order, corner, dt, n_samples, rest, n_drives=int(rows.sum())
                )
            else:
                f = NoPrefilter()
            self.parts.append((rows, f))

    def __call__(self, y, r, start: float) -> np.ndarray:
        if len(self.parts) == 1:
            return self.parts[0][1](y, r, start)
        out = np.empty((y.shape[0], 2, y.shape[1]))
        for rows, f in self.parts:
            out[rows] = f(y[rows], r[rows], start)
        return out


class _GroupedUnits:
    """Each drive's regressor units (:meth:`.seeks.Variant.to_regressor_units`), one call per
    distinct regressor, offset and counts per track."""

    def __init__(self, drives: _Drives):
        keys = [(v.regressor, v.encoder_offset_tracks, v.counts_per_track) for v in drives.variants]
        first = {}
        for k, v in zip(keys, drives.variants, strict=True):
            first.setdefault(k, v)
        self.parts = [(rows, first[k]) for k, rows in _groups(keys)]

    def __call__(self, sig, start: float) -> np.ndarray:
        if len(self.parts) == 1:
            return self.parts[0][1].to_regressor_units(sig, start)
        out = np.empty_like(sig)
        for rows, v in self.parts:
            out[rows] = v.to_regressor_units(sig[rows], start)
        return out


#: At most this many distinct loops in a batch: its drives step the single-drive
#: :class:`.seeks.PlantLoop` (each loop's seek maps shared by its drives); more: the stacked
#: per-seek products of :class:`BatchedPlantLoop`.
MAPPED_LOOPS = 64


class MappedPlantLoop:
    """The single drive's :class:`.seeks.PlantLoop` arithmetic for the drives of a batch that
    share a few loops: each loop's seek maps computed once for all of its drives (the single
    drive's own cache, :meth:`.plant.Plant.seek_maps`), and the drives at the same map in one
    seek stepped by one stacked product ``matmul(map, u[..., None])``, which numpy does as one
    BLAS matrix-vector product per drive -- the single drive's own ``map @ u`` (so the measured
    positions equal :func:`.seeks.run_seeks`'s bit for bit; a matrix-matrix product would sum
    in another order).

    Parameters
    ----------
    plants : sequence of Plant
        Each drive's plant, as the seeks see it (:meth:`.plant.Plant.seeking`); their loops
        may differ in state dimension (each drive's state is the first entries of a row
        of the largest).
    n_samples : int
        Samples per seek, ``N = kf + 1``.
    """

    def __init__(self, plants, n_samples: int):
        shared, index = {}, {}
        self.loops = []  # each drive's PlantLoop (its plant and its loop's map cache)
        self._loop = np.empty(len(plants), int)  # each drive's loop, as an index
        for d, p in enumerate(plants):
            loop = PlantLoop(p, n_samples)
            key = _loop_key(p)
            loop.maps = shared.setdefault(key, {})
            self._loop[d] = index.setdefault(key, d)
            self.loops.append(loop)
        self._nx = np.array([loop._nx for loop in self.loops], int)  # each drive's dimension
        self.N = n_samples
        self._x = np.zeros((len(plants), self._nx.max()))  # each drive's loop state (at rest)

    def _map(self, d: int, gain):
        """Drive ``d``'s loop's seek maps at ``gain`` (computed once per loop and gain)."""
        loop = self.loops[d]
        mp = loop.maps.get(gain)
        if mp is None:
            mp = loop.maps[gain] = loop.plant.seek_maps(gain, self.N)
        return mp

    def seek(self, k: np.ndarray, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Measured positions (D, N) of one seek at gains ``k`` (D,), inputs ``r``, noise ``v``."""
        N = self.N
        y = np.empty((k.size, N))
        groups = {}
        for d, key in enumerate(zip(self._loop.tolist(), k.tolist(), strict=True)):
            groups.setdefault(key, []).append(d)
        for rows in groups.values():
            mp = self._map(rows[0], k[rows[0]])
            nx = int(self._nx[rows[0]])
            # [x0, r, v] of each drive as one contiguous row, as the single drive's u
            ur = np.empty((len(rows), nx + 2 * N))
            ur[:, :nx], ur[:, nx : nx + N], ur[:, nx + N :] = self._x[rows, :nx], r[rows], v[rows]
            ur = ur[:, :, None]
            y[rows] = self.loops[rows[0]].plant.quantise(np.matmul(mp.out, ur)[:, :, 0])
            self._x[rows, :nx] = np.matmul(mp.end, ur)[:, :, 0] - mp.equilibrium
        return y


def _loop_key(plant) -> tuple:
    return tuple(np.asarray(a).tobytes() for a in plant.loop_ss) + (plant.params.quantisation,)


def steps_mapped(plants) -> bool:
    """Whether drives on ``plants`` (as the seeks see them) step :class:`MappedPlantLoop`: at
    most :data:`MAPPED_LOOPS` distinct loops, of any state dimensions.

    Parameters
    ----------
    plants : iterable of Plant
        The drives' plants (:meth:`.plant.Plant.seeking`).

    Returns
    -------
    bool
        True for the mapped loop (bit for bit the single drive's), False for the stacked
        :class:`BatchedPlantLoop` (one state dimension).
    """
    return len({_loop_key(p) for p in plants}) <= MAPPED_LOOPS


def plant_loop(batch: DriveBatch, n_samples: int):
    """The plant loop of a batch, picked once: :class:`MappedPlantLoop` when the batch knows its
    plants and they are at most :data:`MAPPED_LOOPS` distinct loops, else
    :class:`BatchedPlantLoop`.

    Parameters
    ----------
    batch : DriveBatch
        The drives.
    n_samples : int
        Samples per seek.

    Returns
    -------
    MappedPlantLoop or BatchedPlantLoop
    """
    if batch.plants is not None and steps_mapped(batch.plants):
        return MappedPlantLoop(batch.plants, n_samples)
    dims = sorted({_state_dim(p) for p in batch.plants or ()})
    if len(dims) > 1:
        raise BatchError(
            f"more than {MAPPED_LOOPS} distinct loops of different state dimensions {dims}: "
            "the stacked plant loop needs one"
        )
    return BatchedPlantLoop(batch, n_samples)


@dataclass
class BatchedRun:
    """Per-drive, per-seek results of ``D`` drives (``S`` seeks).

    Attributes
    ----------
    variant : str
        The variant's name (the first drive's, when the drives name theirs).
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
    held, k_p, trajectory_d : (D, S) int or None
        If recorded: the seek whose estimate each seek held (-1: the initial model), the
        inverse's delay ``k_p`` (eq. 7) and the ``d`` of eq. (1) of each seek.
    p_trace : (D, S) ndarray or None
        ``trace P(i, k_f)`` (NaN if nonadaptive), if recorded.
    rejected, fixed_held : (D, S) bool or None
        If recorded: ``adaptive_safe``'s supervisor rejected the estimate after the previous
        seek (the held inverse kept), and the seek held the fixed inverse.
    stopped : list of (str or None), optional
        With ``run_batched(stop_drives=True)``: each drive's :class:`RunError` message where
        its run stopped (its rows after that are not results), None where it ran through.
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
    held: np.ndarray | None = None
    k_p: np.ndarray | None = None
    trajectory_d: np.ndarray | None = None
    p_trace: np.ndarray | None = None
    rejected: np.ndarray | None = None
    fixed_held: np.ndarray | None = None
    stopped: list | None = None


def _delays(method: str, n: int, m: int, taylor_order: int, s: np.ndarray) -> np.ndarray:
    """The delays ``k_p`` of the batched inverses of ``n``-pole, ``m``-zero models with ``s``
    NMP zeros (:mod:`~adaptive_inverse.method.nmp_inverses`: ``p + s (+ m_T)`` with the relative
    degree ``p = n - m``; ``p`` for ZMETC)."""
    p = n - m
    if method == "taylor":
        return p + s + np.where(s > 0, taylor_order, 0)
    return p + s if method in ("zpetc", "npz_ignore") else np.full_like(s, p)


def run_batched(
    batch: DriveBatch,
    variant,
    settings=None,
    model=None,
    theta0=None,
    record: bool = False,
    estimators=None,
    coefficients=None,
    stop_drives: bool = False,
) -> BatchedRun:
    """:func:`.seeks.run_seeks` (``rls="fast"``) on every drive of ``batch`` at once.

    Parameters
    ----------
    batch : DriveBatch
        The drives, their gains and noise for ``settings``' seeks.
    variant : Variant or sequence of Variant
        What every drive does, or each drive's own (one per drive, differing only in
        :data:`PER_DRIVE_VARIANT_FIELDS`).  Its ``rls_form`` picks the estimator of
        :data:`BATCHED_FORMS` (``square_root``: :class:`BatchedRLS`, ``rls="fast"``;
        ``covariance``: :class:`BatchedCovarianceRLS`, ``rls="reference"``;
        ``fixed_covariance``: :class:`BatchedFixedCovarianceRLS`, ``rls="fixed"``); its
        ``guard`` must be in :data:`BATCHED_GUARDS` (:func:`batch_problem`).  A drive with an
        acceptance rule (``adaptive_safe``) runs its own supervisor and needs its ``model``.
    settings : SeekSettings or sequence of SeekSettings, optional
        Default ``SeekSettings()``; or one per drive, differing only in
        :data:`PER_DRIVE_SETTINGS_FIELDS`.  Its ``inverse_method`` must be in
        :data:`BATCHED_METHODS`.
    model : (B, A) or sequence of (B, A), optional
        The fixed inverse's model (nonadaptive and ``adaptive_safe``; required there), the
        same for every drive or one per drive.
    theta0 : array_like, optional
        Initial estimate (adaptive), the same for every drive; default unity gain.
    record : bool
        Keep ``y``, ``r``, ``theta``, the held estimates, delays, ``d`` and ``trace P`` of
        every seek (memory ``D S N``), for each drive's :class:`.seeks.SeekRun`
        (:func:`.many.run_many`), tests and figures.
    estimators : sequence, optional
        Adaptive only: each drive's own single-drive estimator (what ``run_seeks(rls=...,
        rls_dtype=...)`` builds for it: any form, any arithmetic), stepped drive by drive
        (:class:`EachDriveRLS`) instead of the batched form of ``rls_form``; ``theta0`` is
        then theirs.  Not with an acceptance supervisor.
    coefficients : sequence, optional
        Each drive's ``coefficients`` hook of ``run_seeks`` (None: float64 as computed): how
        the inverses it holds are stored (e.g. in float32 or a fixed-point word,
        :func:`~adaptive_inverse.studies.dsp.stored_coefficients`).  The Taylor inverse only,
        not with an acceptance supervisor (:func:`batch_problem`).
    stop_drives : bool
        A drive whose measured position or estimate is not finite stops alone, as its run
        alone stops (:class:`RunError`: its message in :attr:`BatchedRun.stopped`, its
        estimator no longer updated), and the others run on; default the call raises.  With
        ``estimators`` or a nonadaptive variant (the batched forms step every row).

    Returns
    -------
    BatchedRun

    Raises
    ------
    BatchError
        If the variant's guard, RLS form, acceptance rule or the inverse method is not
        implemented for batched drives, the drives differ in a field they must share, or the
        batch's noise and gains do not match the settings.
    ValueError
        If the nonadaptive run, or a drive with an acceptance rule, has no ``model``.
    InversionError
        If the first seek's model cannot be inverted.
    RunError
        If a drive's measured position or RLS estimate is not finite.
    """
    D = batch.n_drives
    drives = _Drives(variant, SeekSettings() if settings is None else settings, D)
    v, s = drives.v, drives.s
    own = estimators is not None
    hooks = [None] * D if coefficients is None else list(coefficients)
    if len(hooks) != D or (own and len(estimators) != D):
        raise BatchError(f"need one estimator and one coefficients hook per drive ({D})")
    if own and not v.adaptive:
        raise BatchError(f"{v.name} is nonadaptive: it has no estimator to bring")
    for vd, sd, hook in zip(drives.variants, drives.settings, hooks, strict=True):
        problem = batch_problem(vd, sd, own, hook)
        if problem:
            raise BatchError(problem)
    hooked = [d for d in range(D) if hooks[d] is not None]
    if stop_drives and v.adaptive and not own:
        raise BatchError("stop_drives needs each drive's own estimator (estimators=...)")
    stopped = [None] * D
    S, N = s.n_seeks, s.kf + 1
    if batch.noise.shape != (D, S, N) or batch.gains.shape != (D, S):
        raise BatchError(
            f"the batch holds noise {batch.noise.shape} and gains {batch.gains.shape}, "
            f"but the settings ask for {S} seeks of {N} samples"
        )
    L = inverse_length(s.inverse_method, s.n, s.m, s.taylor_order)
    command = BatchedCommand(s, D)
    command.d = np.array(drives.column("d", "settings"), int)
    if own:
        estimator = EachDriveRLS(estimators, s.n, s.m)
    elif v.adaptive:
        estimator = BATCHED_FORMS[v.rls_form](
            s.n,
            s.m,
            D,
            drives.column("p0"),
            theta0,
            drives.column("forgetting"),
            drives.column("covariance_reset_seek"),
            record=record,
            leak=drives.column("leak"),
            leak_seeks=drives.column("leak_seeks"),
            leak_start=drives.column("leak_start"),
        )
    if v.adaptive:
        prefilter = _GroupedPrefilter(drives, batch.sample_time, N, s.first_track - 1)
        units = _GroupedUnits(drives)
    # adaptive_safe's drives (an acceptance rule other than "always") start from their fixed
    # models; the other adaptive drives from theta0's
    sup_rows = np.array([is_supervised(vd) for vd in drives.variants], bool)
    supervised = bool(sup_rows.any())
    fixed_rows = sup_rows if v.adaptive else np.ones(D, bool)
    starts = []
    if v.adaptive and not sup_rows.all():  # each distinct initial estimate's model (theta0's)
        first_theta = [
            None if sup else estimator.theta[d].tobytes() for d, sup in enumerate(sup_rows)
        ]
        starts += [
            (theta_to_polys(estimator.theta[int(np.argmax(rows))], s.n, s.m), rows)
            for key, rows in _groups(first_theta)
            if key is not None
        ]
    models = [None] * D
    if fixed_rows.any():  # each drive's fixed model: its inverse, or its start
        if model is None:
            raise ValueError(
                "the nonadaptive run needs a model for its fixed inverse"
                if not v.adaptive
                else f"{drives.variants[int(np.argmax(sup_rows))].name} needs the identified "
                "model: it starts from and falls back to its fixed inverse"
            )
        models = [model] * D if _is_model(model) else list(model)
        keys = [
            tuple(np.asarray(c, float).tobytes() for c in mdl) if use else None
            for mdl, use in zip(models, fixed_rows, strict=True)
        ]
        first = {}
        for k, mdl in zip(keys, models, strict=True):
            first.setdefault(k, mdl)
        starts += [(FixedModel(*first[k]).model(), rows) for k, rows in _groups(keys) if k]
    k_p0 = np.zeros(D, int)
    initial = [None] * D  # each drive's first inverse (padded): adaptive_safe's fixed one
    for start_model, rows in starts:
        inv0 = nmp_inverse(*start_model, s.inverse_method, s.taylor_order)
        num0, den0 = _padded(inv0, max(L, inv0.num.size))
        count = int(rows.sum())
        command.hold(
            np.broadcast_to(num0, (count, num0.size)),
            np.broadcast_to(den0, (count, den0.size)),
            inv0.dc_gain * np.ones(count),
            np.full(count, inv0.n_nmp),
            which=None if count == D else rows,
        )
        k_p0[rows] = inv0.delay
        for d in np.flatnonzero(rows):
            initial[d] = (num0, den0, inv0.dc_gain, inv0.n_nmp, inv0.delay)
            if hooks[d] is not None:  # stored as the single drive stores its first inverse
                held = hooks[d](inv0)
                num1, den1 = _padded(held, max(L, held.num.size))
                _hold_one(command, d, num1, den1, held.dc_gain, held.n_nmp)
                initial[d] = (num1, den1, held.dc_gain, held.n_nmp, inv0.delay)
    if supervised:
        supervisors = [
            acceptance_supervisor(vd, sd, mdl) if use else None
            for vd, sd, mdl, use in zip(
                drives.variants, drives.settings, models, sup_rows, strict=True
            )
        ]
        accepted_at = np.full(D, -1)
        accepted_theta = np.zeros((D, s.n + s.m + 1))
    sup_drives = np.flatnonzero(sup_rows).tolist()  # adaptive_safe's drives
    sup_cancellation = [supervisors[d].cancellation for d in sup_drives] if supervised else []
    keep = record or supervised  # the supervisor's prediction gate reads the last seeks
    loop = plant_loop(batch, N)
    windows = drives.windows()
    tracks = s.first_track + np.arange(S)
    settling = np.empty((D, S), int)
    censored = np.empty((D, S), bool)
    n_nmp = np.empty((D, S), int)
    failed = np.zeros((D, S), bool)
    k_p, held_now = k_p0.copy(), np.full(D, -1)
    rejected = np.zeros((D, S), bool)
    if keep:
        y_rec, r_rec = np.empty((D, S, N)), np.empty((D, S, N))
    if record:
        th_rec = np.full((D, S, s.n + s.m + 1), np.nan)
        held_rec, kp_rec, d_rec = (np.empty((D, S), int) for _ in range(3))
    for i in range(S):
        n_nmp[:, i] = command.n_nmp
        if record:
            held_rec[:, i], kp_rec[:, i], d_rec[:, i] = held_now, k_p, command.d
        r = command.next_seek()
        y = loop.seek(batch.gains[:, i], r, batch.noise[:, i])
        bad = ~np.all(np.isfinite(y), axis=1)
        if bad.any() and stop_drives:
            what = "the measured position is not finite (the loop or the inverse diverged)"
            _stop(stopped, bad, drives, f"seek {i + 1}: {what}")
        elif bad.any():
            raise RunError(
                f"{v.name}: seek {i + 1}: the measured position of drive(s) "
                f"{np.flatnonzero(bad).tolist()} is not finite (the loop or the inverse diverged)"
            )
        for window, rows in windows:
            st = settling_time(y[rows], 1.0, window)
            settling[rows, i], censored[rows, i] = st.samples, st.censored
        if keep:
            y_rec[:, i], r_rec[:, i] = y, r
        if not v.adaptive:
            continue
        start = tracks[i] - 1.0
        sig = units(prefilter(y, r, start), start).reshape(D, 2 * N)
        if own:
            estimator.update_rows(sig, N, [m is not None for m in stopped] if stop_drives else None)
        else:
            estimator.update(*stacked_regressors(sig, N, s.n, s.m))
        theta = estimator.theta
        lost = ~np.all(np.isfinite(theta), axis=1)
        if lost.any() and stop_drives:
            what = "the RLS estimate is not finite (check rls.p0 and the regressor units)"
            _stop(stopped, lost, drives, f"seek {i + 1}: {what}")
        elif lost.any():
            raise RunError(
                f"{v.name}: seek {i + 1}: the RLS estimate of drive(s) "
                f"{np.flatnonzero(~np.all(np.isfinite(theta), axis=1)).tolist()} is not "
                "finite (check rls.p0 and the regressor units)"
            )
        if record:
            th_rec[:, i] = theta
        if i + 1 < S:
            inv = batched_inverse(theta, s.n, s.m, s.inverse_method, s.taylor_order)
            for d in hooked:  # each stored as the single drive's hook stores it
                if inv.ok[d]:
                    held = hooks[d](_Held(inv.num[d], inv.den[d], float(inv.dc_gain[d])))
                    inv.num[d], inv.den[d], inv.dc_gain[d] = held.num, held.den, held.dc_gain
            adopt = inv.ok.copy()  # every invertible estimate, but what a supervisor decides
            failed[:, i + 1] = ~inv.ok
            # the structure gates of every supervised drive at once
            gates = (
                _structures(
                    theta[sup_drives],
                    s,
                    sup_cancellation,
                    inv.zeros[sup_drives],
                )
                if supervised
                else []
            )
            for d, gate in zip(sup_drives, gates, strict=True):
                action = _supervise(
                    supervisors[d],
                    i,
                    d,
                    theta,
                    s,
                    (tracks, settling, censored, r_rec, y_rec),
                    (inv.num[d], inv.den[d]) if inv.ok[d] else None,
                    gate,
                )
                if action != "adapt":  # the supervisor holds another inverse, or keeps it
                    adopt[d] = failed[d, i + 1] = False
                if action == "fixed":
                    _hold_one(command, d, *initial[d][:4])
                    held_now[d], k_p[d] = -1, initial[d][4]
                elif action != "adapt":
                    rejected[d, i + 1] = True
                    if not supervisors[d].structure_ok and accepted_at[d] >= 0:
                        estimator.theta[d] = accepted_theta[d]  # projection (step 6)
                    if action == "readopt":
                        accepted = supervisors[d].accepted
                        held = supervisors[d].inverse(*accepted) or nmp_inverse(
                            *accepted, s.inverse_method, s.taylor_order
                        )
                        num1, den1 = _padded(held, max(L, held.num.size))
                        _hold_one(command, d, num1, den1, held.dc_gain, held.n_nmp)
                        held_now[d], k_p[d] = accepted_at[d], held.delay
                elif inv.ok[d]:
                    accepted_at[d] = i
                    accepted_theta[d] = theta[d]
                    supervisors[d].accept(*supervisors[d].candidate)
                else:
                    supervisors[d].inversion_failed()
            if v.online_d and i + 2 >= v.online_d_from and inv.ok.any():
                for window, rows in windows:  # seek i + 2's d, where the estimate was inverted
                    w = inv.ok & rows
                    if not w.any():
                        continue
                    A = np.concatenate((np.ones((int(w.sum()), 1)), theta[w, : s.n]), axis=1)
                    command.d[w] = choose_d(
                        theta[w, s.n :], A, inv.num[w], inv.den[w], v.online_d, N, window
                    )
            if adopt.all():
                command.hold(inv.num, inv.den, inv.dc_gain, inv.n_nmp)
            elif adopt.any():
                w = adopt
                command.hold(inv.num[w], inv.den[w], inv.dc_gain[w], inv.n_nmp[w], which=w)
            k_p = np.where(adopt, inv.delay, k_p)
            held_now = np.where(adopt, i, held_now)
    recorded = {}
    if record:
        recorded = dict(
            rejected=rejected,
            fixed_held=(held_rec < 0) & sup_rows[:, None],
            y=y_rec,
            r=r_rec,
            theta=th_rec,
            held=held_rec,
            k_p=kp_rec,
            trajectory_d=d_rec,
            p_trace=estimator.traces() if v.adaptive else np.full((D, S), np.nan),
        )
    return BatchedRun(
        variant=v.name,
        settling=settling,
        censored=censored,
        n_nmp=n_nmp,
        inverse_failed=failed,
        run_failed=failed.mean(axis=1) > MAX_INVERSE_FAILURES,
        stopped=stopped if stop_drives else None,
        **recorded,
    )


def _stop(stopped: list, rows, drives: _Drives, what: str) -> None:
    """Drives ``rows`` stop where they have not already: each gets the message its run alone
    raises (``"<variant>: <what>"``)."""
    for d in np.flatnonzero(rows):
        if stopped[d] is None:
            stopped[d] = f"{drives.variants[d].name}: {what}"


def _invert_without_b0(inv: BatchedInverse, theta, n: int, m: int, method, taylor_order) -> None:
    """The rows of ``inv`` whose estimate has ``b_0 = 0`` exactly, inverted as the single
    drive inverts them: :func:`nmp_inverse` drops the zero leading coefficient and inverts the
    lower-degree ``B`` (one more sample of relative degree); the single drive's inverse padded
    to ``inv``'s coefficient count, or the row left not ok where that fails too."""
    L = inv.num.shape[1]
    for d in np.flatnonzero(~inv.ok & (theta[:, n] == 0.0) & np.all(np.isfinite(theta), axis=1)):
        try:
            one = nmp_inverse(*theta_to_polys(theta[d], n, m), method, taylor_order)
        except InversionError:
            continue
        if one.num.size > L:  # every method's coefficient count is at most L (inverse_length)
            raise BatchError(f"{method}: {one.num.size} coefficients, more than {L}")
        inv.num[d], inv.den[d] = _padded(one, L)
        inv.dc_gain[d], inv.n_nmp[d], inv.ok[d] = one.dc_gain, one.n_nmp, True
        inv.delay[d] = one.delay


def _structures(theta, s, cancellation, zeros=None) -> list:
    """:meth:`.structure.Structure.of_rows` of the estimates ``theta`` (R, n+m+1), each with
    its supervisor's cancellation distance: what each supervisor's structure gate computes for
    its estimate (:meth:`.acceptance.Supervisor.admissible`); ``zeros``: the batched
    inverse's of the same estimates (the same values)."""
    A = np.concatenate((np.ones((theta.shape[0], 1)), theta[:, : s.n]), axis=1)
    return Structure.of_rows(theta[:, s.n :], A, cancellation, zeros)


def _supervise(sup, i, d, theta, s, history, inverse, structure) -> str:
    """Drive ``d``'s supervisor after seek ``i``: what :func:`.seeks.run_seeks` hands it (the
    new estimate as ``(B, A)``, the seek's settling time, the last seeks' ``r`` and ``y``
    shifted to the first one's start), its action; the candidate kept in ``sup.candidate``.
    ``history`` is ``(tracks, settling, censored, r_rec, y_rec)``; ``inverse`` the batch's
    ``(num, den)`` of the estimate (the prediction gate filters with it instead of inverting
    the estimate again), or None where the batch could not invert it (the gate then tries,
    as the single drive's does); ``structure`` the estimate's (:func:`_structures`)."""
    tracks, settling, censored, r_rec, y_rec = history
    B, A = theta_to_polys(np.asarray(theta[d], float), s.n, s.m)
    sup.candidate = (B, A)
    first = max(0, i + 1 - HISTORY_SEEKS)  # the prediction gate's data
    base = tracks[first] - 1.0
    shift = (tracks[first : i + 1] - 1.0 - base)[:, None]
    return sup.after_seek(
        int(settling[d, i]),
        bool(censored[d, i]),
        B,
        A,
        (r_rec[d, first : i + 1] + shift).ravel(),
        (y_rec[d, first : i + 1] + shift).ravel(),
        inverse,
        structure,
    )


def _hold_one(command, d, num, den, dc_gain, n_nmp) -> None:
    """Drive ``d`` of ``command`` holds the inverse ``num/den`` from the next seek on."""
    which = np.zeros(command.d.size, bool)
    which[d] = True
    command.hold(num[None], den[None], np.array([dc_gain]), np.array([n_nmp]), which=which)


def _is_model(model) -> bool:
    """``model`` is one ``(B, A)`` (two 1-D coefficient arrays), not a sequence of them."""
    return np.ndim(model[0][0]) == 0  # B's first coefficient; of a sequence: a model's B
