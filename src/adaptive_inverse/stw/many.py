"""Many seek runs at once: a study's runs grouped into batches of drives.

A study asks for many runs of :func:`.seeks.run_seeks`: variants, values of a swept key,
noise seeds, scenarios.  :func:`run_many` takes them as :class:`RunSpec` records and groups
the runs whose variant and settings share everything but the per-drive fields
(:func:`.batched.batch_key`: the prefilter, the forgetting factor, ``P0``, the
covariance-reset seek, leakage, the regressor's units, ``d`` and the settling band may differ)
into one :func:`.batched.run_batched` each; a run the batched loop does not implement
(:func:`.batched.batch_problem`: the acceptance supervisor with on-line ``d``, the structural
guard, the UD form) runs alone.  A run may also bring ``run_seeks``' own estimator (its
``rls``: any form or a factory, ``rls_dtype``: float32, a fixed-point word's) and its
``coefficients`` hook (the inverses stored in float32 or a word): such runs share a batch too,
each drive's estimator stepped drive by drive (:class:`.batched.EachDriveRLS`) and the rest of
the seek batched (the DSP precision table's runs).  Either way each run's
:class:`.seeks.SeekRun` is the one :func:`.seeks.run_seeks` returns for it, field for field
and bit for bit (tested): the batched loop does the single-drive loop's operations on each
drive's row, and the drives that share a loop step the single drive's own seek maps
(:class:`.batched.MappedPlantLoop`).

One difference: a run that fails (:class:`~adaptive_inverse.errors.RunError`) stops the
whole call, which may meet another failing run of the same call first; with
``run_many(..., stopped=True)`` it gives its message instead and the others run on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import RunError
from ..method.estimators import FixedModel
from ..method.polynomials import theta_to_polys
from ..method.rls import unity_gain_theta
from ..method.structure import monitor_run
from .batched import (
    DriveBatch,
    batch_key,
    batch_problem,
    is_supervised,
    run_batched,
    steps_mapped,
)
from .plant import Plant
from .seeks import (
    MAX_INVERSE_FAILURES,
    RLS_FORM_NAMES,
    SeekRun,
    SeekSettings,
    Variant,
    _estimator,
    model_polys,
    run_seeks,
)

__all__ = ["MAX_BATCH_DRIVES", "RunSpec", "run_many"]

#: At most this many drives in one batch (its records hold ``2 D S N`` floats: 150 drives of
#: 1000 seeks of 70 samples are 170 MB).
MAX_BATCH_DRIVES = 150


@dataclass(frozen=True)
class RunSpec:
    """One run of :func:`.seeks.run_seeks`: its arguments.

    Attributes
    ----------
    plant : Plant
        The truth.
    variant : Variant
        What the run does.
    settings : SeekSettings
        Its settings.
    seed : int
        Its noise seed.
    model : (B, A) or control.TransferFunction, optional
        The identified model (the fixed inverse's, the structure monitor's reference).
    rls : str or callable, optional
        ``run_seeks``' ``rls``: the estimator's form or a factory of one (e.g. a fixed-point
        word's, :class:`~adaptive_inverse.method.estimators.FixedPointRLS`); default the
        variant's ``rls_form``.  Given (or with ``rls_dtype`` or ``coefficients``), the run
        brings its own single-drive estimator into its batch
        (:class:`.batched.EachDriveRLS`).
    rls_dtype : numpy dtype, optional
        ``run_seeks``' ``rls_dtype`` (default float64).
    coefficients : callable, optional
        ``run_seeks``' ``coefficients``: how the inverses' coefficients are stored.
    """

    plant: Plant
    variant: Variant
    settings: SeekSettings
    seed: int
    model: object = None
    rls: object = None
    rls_dtype: object = None
    coefficients: object = None

    @property
    def own_estimator(self) -> bool:
        """The run brings its own estimator or stores its coefficients (the fields above)."""
        return self.rls is not None or self.rls_dtype is not None or self.coefficients is not None

    def single(self) -> SeekRun:
        """The run alone: :func:`.seeks.run_seeks` with these arguments."""
        return run_seeks(
            self.plant,
            self.variant,
            self.settings,
            seed=self.seed,
            model=self.model,
            rls=self.rls,
            rls_dtype=np.float64 if self.rls_dtype is None else self.rls_dtype,
            coefficients=self.coefficients,
        )


def run_many(specs, max_drives: int = MAX_BATCH_DRIVES, stopped: bool = False) -> list:
    """Every run of ``specs``, batched where the batched loop can (module doc).

    Parameters
    ----------
    specs : iterable of RunSpec
        The runs.
    max_drives : int
        The largest batch (memory, :data:`MAX_BATCH_DRIVES`).
    stopped : bool
        A run that stops (:class:`~adaptive_inverse.errors.RunError`: a non-finite position
        or estimate, too many estimates not inverted) gives its message in its place and the
        others run on (in a batch of runs that bring their own estimators, the batch goes on
        without it; in another batch, the batch's runs are then made alone); default the call
        raises.

    Returns
    -------
    list of SeekRun (or str)
        One per spec, in their order: what :func:`.seeks.run_seeks` returns for it (with
        ``stopped``, the message it raises where it stops).

    Raises
    ------
    RunError, InversionError, ValueError
        As :func:`.seeks.run_seeks` raises them for a run (RunError not with ``stopped``).
    """
    specs = list(specs)
    runs: list[SeekRun | None] = [None] * len(specs)
    groups: dict[tuple, list[int]] = {}
    seeking = {}
    for k, sp in enumerate(specs):
        own = sp.own_estimator and sp.variant.adaptive
        if batch_problem(sp.variant, sp.settings, own, sp.coefficients) is not None:
            runs[k] = _alone(sp, stopped)
            continue
        p = seeking[k] = sp.plant.seeking()  # as the batch holds it (DriveBatch.from_plants)
        shared = (p.sample_time, p.params.quantisation, own)
        groups.setdefault((batch_key(sp.variant, sp.settings), shared), []).append(k)
    for ks in _by_state_dimension(groups.values(), seeking):
        for first in range(0, len(ks), max_drives):
            chunk = ks[first : first + max_drives]
            for k, run in zip(chunk, _run_batch([specs[k] for k in chunk], stopped), strict=True):
                runs[k] = run
    return runs


def _by_state_dimension(groups, seeking: dict) -> list[list[int]]:
    """The groups of spec indices, each split by its loops' state dimension where it has more
    distinct loops than :data:`.batched.MAPPED_LOOPS` (the stacked plant loop needs one
    dimension; drives on a few loops step each loop's own maps, whatever its dimension: the
    loop suite's two STW settings, the sensitivity scenarios that add states)."""
    out = []
    for ks in groups:
        plants = [seeking[k] for k in ks]
        if steps_mapped(plants):
            out.append(list(ks))
            continue
        dims = {}
        for k, p in zip(ks, plants, strict=True):
            dims.setdefault(p.loop_ss[0].shape, []).append(k)
        out.extend(dims.values())
    return out


def _alone(spec: RunSpec, stopped: bool):
    """``spec.single()``; with ``stopped``, a RunError's message in place of the run."""
    try:
        return spec.single()
    except RunError as exc:
        if not stopped:
            raise
        return str(exc)


def _run_batch(specs: list[RunSpec], stopped: bool = False) -> list:
    """One batch of specs that share their :func:`.batched.batch_key` (``stopped``: as
    :func:`run_many`'s)."""
    settings = specs[0].settings
    batch = DriveBatch.from_plants(
        [sp.plant for sp in specs], settings, [int(sp.seed) for sp in specs]
    )
    variants = [sp.variant for sp in specs]
    fixed = [model_polys(sp.model) for sp in specs]
    needs_model = not variants[0].adaptive or any(is_supervised(v) for v in variants)
    estimators = None
    if variants[0].adaptive and specs[0].own_estimator:  # run_seeks' estimator for each run
        estimators = [
            _estimator(
                sp.variant,
                sp.settings,
                None,
                None,
                RLS_FORM_NAMES[sp.variant.rls_form] if sp.rls is None else sp.rls,
                np.float64 if sp.rls_dtype is None else sp.rls_dtype,
            )
            for sp in specs
        ]
    hooks = [sp.coefficients for sp in specs]
    alone = stopped and variants[0].adaptive and estimators is None
    try:
        run = run_batched(
            batch,
            variants,
            [sp.settings for sp in specs],
            model=fixed if needs_model else None,
            record=True,
            estimators=estimators,
            coefficients=None if all(h is None for h in hooks) else hooks,
            stop_drives=stopped and not alone,
        )
    except RunError:
        if not alone:
            raise
        return [_alone(sp, stopped) for sp in specs]  # a run stopped: each alone
    tracks = settings.first_track + np.arange(settings.n_seeks)
    out = []
    for d, sp in enumerate(specs):
        if run.stopped and run.stopped[d] is not None:
            out.append(run.stopped[d])
            continue
        try:
            out.append(_seek_run(run, d, sp, fixed[d], batch, tracks, estimators and estimators[d]))
        except RunError as exc:  # more estimates not inverted than a run may have
            if not stopped:
                raise
            out.append(str(exc))
    return out


def _rls_name(rls) -> str:
    """``meta["rls"]`` of a run: the form's name, or the factory's ``name``."""
    return rls if isinstance(rls, str) else getattr(rls, "name", type(rls).__name__)


def _seek_run(
    run, d: int, spec: RunSpec, fixed, batch: DriveBatch, tracks, estimator=None
) -> SeekRun:
    """Drive ``d`` of a :class:`.batched.BatchedRun` as :func:`.seeks.run_seeks` returns it."""
    v, s = spec.variant, spec.settings
    failed = run.inverse_failed[d]
    if failed.mean() > MAX_INVERSE_FAILURES:
        raise RunError(
            f"{v.name}: {int(failed.sum())} of {s.n_seeks} estimates could not be "
            f"inverted (more than {MAX_INVERSE_FAILURES:.0%}): the run would "
            "describe held inverses, not the method"
        )
    if is_supervised(v):
        initial = fixed
    elif v.adaptive:
        initial = theta_to_polys(np.asarray(unity_gain_theta(s.n, s.m), float), s.n, s.m)
    else:
        initial = FixedModel(*fixed).model()
    monitor = monitor_run(
        run.n_nmp[d], run.held[d], run.theta[d], initial, s.n, s.m, fixed, v.guard_cancellation
    )
    gains = batch.gains[d]
    return SeekRun(
        variant=v.name,
        track=tracks,
        encoder_gain=gains,
        y=run.y[d],
        r=run.r[d],
        settling=run.settling[d],
        censored=run.censored[d],
        n_nmp=run.n_nmp[d],
        inverse_failed=failed,
        estimate_rejected=run.rejected[d],
        theta=run.theta[d],
        p_trace=run.p_trace[d],
        k_p=run.k_p[d],
        cancelled_pairs=monitor.cancelled_pairs,
        estimate_nmp=monitor.estimate_nmp,
        structure_changed=monitor.structure_changed,
        fixed_held=run.fixed_held[d],
        trajectory_d=run.trajectory_d[d],
        meta=dict(
            seed=spec.seed,
            rls=_rls_name(RLS_FORM_NAMES[v.rls_form] if spec.rls is None else spec.rls),
            n=s.n,
            m=s.m,
            guard=v.guard,
            n_plants=len(set(gains.tolist())),
            structure_reference=monitor.reference is not None,
            acceptance=None if v.acceptance is None else v.acceptance.rule,
            **({"online_d": list(v.online_d)} if v.online_d else {}),
            **({"arithmetic": estimator.stats()} if hasattr(estimator, "stats") else {}),
        ),
    )
