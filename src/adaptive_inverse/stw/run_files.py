"""A seek run's files and tables: the per-seek table (``results/seeks/*.csv``) and the
``.npz`` of a whole :class:`~adaptive_inverse.stw.seeks.SeekRun` (written and read back, the
same run, the same bytes)."""

from __future__ import annotations

import json
from dataclasses import fields

import numpy as np

from ..config.variants import VARIANTS
from .seeks import SeekRun

__all__ = ["load_run", "save_run", "seek_table", "theta_names"]


def theta_names(n: int, m: int) -> list[str]:
    """Names of the components of ``theta`` (eq. 13): ``a1..an``, ``b0..bm``.

    Parameters
    ----------
    n, m : int
        Orders of the estimate: poles and zeros.

    Returns
    -------
    list of str
        ``n + m + 1`` names, in the order of ``theta``.
    """
    return [f"a{i}" for i in range(1, n + 1)] + [f"b{i}" for i in range(m + 1)]


def seek_table(run: SeekRun):
    """Per-seek results as a ``pandas.DataFrame`` (one row per seek).

    Parameters
    ----------
    run : SeekRun
        The run.

    Returns
    -------
    pandas.DataFrame
        Columns ``seek`` (1-based), ``track``, ``encoder_gain``, ``settling_time``
        (samples), ``censored``, ``nmp_zeros``, ``k_p``, ``cancelled_pairs``,
        ``inverse_failed``, ``y_final`` and ``y_peak`` (tracks from the seek's start);
        ``structure_changed``, ``fixed_inverse_held``, ``trajectory_d`` and
        ``estimate_rejected`` where the run has a structure reference, an acceptance
        rule, on-line ``d`` or a guard; ``theta_<name>`` (:func:`theta_names`),
        ``p_trace`` and ``estimate_nmp_zeros`` if adaptive.
    """
    import pandas as pd

    cols = {
        "seek": np.arange(1, run.track.size + 1),
        "track": run.track,
        "encoder_gain": run.encoder_gain,
        "settling_time": run.settling,
        "censored": run.censored,
        "nmp_zeros": run.n_nmp,
        "k_p": run.k_p,
        "cancelled_pairs": run.cancelled_pairs,
        **(
            {"structure_changed": run.structure_changed}
            if run.meta.get("structure_reference")
            else {}
        ),
        **({"fixed_inverse_held": run.fixed_held} if run.meta.get("acceptance") else {}),
        **({"trajectory_d": run.trajectory_d} if run.meta.get("online_d") else {}),
        "inverse_failed": run.inverse_failed,
        **(
            {"estimate_rejected": run.estimate_rejected}
            if run.meta.get("guard", "none") != "none"
            else {}
        ),
        "y_final": run.y[:, -1],
        "y_peak": run.y.max(axis=1),
    }
    if np.isfinite(run.theta).any():
        for j, nm in enumerate(theta_names(run.meta["n"], run.meta["m"])):
            cols[f"theta_{nm}"] = run.theta[:, j]
        cols["p_trace"] = run.p_trace
        cols["estimate_nmp_zeros"] = run.estimate_nmp
    return pd.DataFrame(cols)


_ARRAYS = [f.name for f in fields(SeekRun) if f.name not in ("variant", "meta")]


def save_run(path, run: SeekRun) -> None:
    """Write a run to ``.npz``: every field of :class:`SeekRun`, ``meta`` as JSON.

    Parameters
    ----------
    path : str or Path
        The ``.npz`` file (written by :func:`~adaptive_inverse.io.save_npz`: the same run, the
        same bytes).
    run : SeekRun
        The run.
    """
    from ..io import save_npz

    save_npz(
        path,
        variant=np.array(run.variant),
        meta=np.array(json.dumps(run.meta, sort_keys=True)),
        **{name: getattr(run, name) for name in _ARRAYS},
    )


def load_run(path) -> SeekRun:
    """Read a run written by :func:`save_run`.

    Parameters
    ----------
    path : str or Path
        The ``.npz`` file.

    Returns
    -------
    SeekRun

    Raises
    ------
    CorruptFileError
        If the file cannot be read, lacks a field, holds NaN or inf in ``y``, ``r``,
        ``settling``, ``encoder_gain`` or ``track``, holds a variant other than the one its
        path names, or holds per-seek arrays of different lengths.
    """
    from pathlib import Path

    from ..io import corrupt_file, load_npz

    d = load_npz(
        path,
        require=[f.name for f in fields(SeekRun)],
        finite=("y", "r", "settling", "encoder_gain", "track"),
    )
    variant = str(d["variant"])
    named = [part for part in Path(path).parts if part in VARIANTS]
    if named and named[-1] != variant:
        raise corrupt_file(path, f"holds a run of {variant!r}, but its path names {named[-1]!r}")
    shapes = {d[name].shape[0] for name in _ARRAYS}
    if len(shapes) != 1:
        raise corrupt_file(path, f"members of different lengths {sorted(shapes)}")
    return SeekRun(
        variant=variant, meta=json.loads(str(d["meta"])), **{name: d[name] for name in _ARRAYS}
    )
