"""The identification and fit steps as the rules run them: one seed's ``frf.npz``, then its
fitted model (JSON) and its table next to the loop's own (CSV).

Rule ``identify`` and ``fit_model`` run them for the main seed (``identification.seed``),
rule ``fidelity_models`` for every fidelity seed in one job: an identification and a fit take
well under a second each, less than the job's start-up, and every fidelity seed reads the same
sections, so a changed ``identification`` or ``fit`` key reruns all of them either way.  The two
steps share this module, so a change to the identification's code reruns the fits too, and a
change to the fit's code the identifications: the steps are cheap, and one module keeps one
copy of what a step writes.
"""

from __future__ import annotations

import logging

from ..io import FRF_MEMBERS, load_npz, save_csv, save_json, save_npz
from ..stw.fitting import fit_from_config, fit_report, model_comparison
from ..stw.identification import identify_from_config
from ..stw.loop import load_closed_loop

__all__ = ["fit_model", "identify"]

_LOG = logging.getLogger("adaptive_inverse")


def identify(plant, identification: dict, seed: int, out) -> None:
    """Identify every track of ``plant`` (Section II's multisine) and write ``out``.

    Parameters
    ----------
    plant : Plant
        The synthetic STW at its nominal amplitude
        (:func:`~adaptive_inverse.stw.plant.plant_from_config`).
    identification : dict
        The config's ``identification`` keys the run reads
        (:func:`~adaptive_inverse.config.params.identification_params`).
    seed : int
        The identification's seed (phases and noise).
    out : path-like
        The ``frf.npz`` written: ``tracks``, ``freqs_hz``, ``H``, ``variance``, ``dt``.
    """
    loop = plant.nominal
    _LOG.info(
        "seed %d: loop %s: %d poles, %d zeros, T = %g s; DC gain %.6g as written%s",
        seed,
        loop.name,
        loop.order,
        loop.n_zeros,
        loop.dt,
        loop.dc_gain_file,
        "" if loop.dc_scale == 1.0 else f", rescaled by {loop.dc_scale:.6g} to {loop.dc_gain:.6g}",
    )
    frf = identify_from_config(plant, identification, int(seed))
    _LOG.info(
        "seed %d: identified %d tracks on %d lines (%.1f-%.1f Hz)",
        seed,
        frf.tracks.size,
        frf.freqs_hz.size,
        frf.freqs_hz[0],
        frf.freqs_hz[-1],
    )
    save_npz(
        out, tracks=frf.tracks, freqs_hz=frf.freqs_hz, H=frf.H, variance=frf.variance, dt=loop.dt
    )


def fit_model(frf_file, loop_file, fit: dict, normalise_dc: bool, seed: int, model_out, table_out):
    """Fit the closed-loop model (eq. 10) to ``frf_file`` and write the model and its table.

    Parameters
    ----------
    frf_file : path-like
        The identification (:func:`identify`).
    loop_file : path-like
        The closed loop the STW was built on: the truth the fit is reported against.
    fit : dict
        The config's ``fit`` section.
    normalise_dc : bool
        ``plant.normalise_dc``: the truth as the plant simulates it.
    seed : int
        The identification's seed, named in an error.
    model_out : path-like
        The model (JSON): ``B``, ``A``, ``iterations``, ``cost``, ``dt``, ``report``, the
        ``config`` it was fitted with and the ``truth``.
    table_out : path-like
        The fit next to the loop as written and as simulated (CSV).
    """
    import pandas as pd

    frf = load_npz(frf_file, finite=FRF_MEMBERS)
    truth = load_closed_loop(loop_file, normalise_dc=normalise_dc)
    as_written = load_closed_loop(loop_file, honour_stated=False)
    result = fit_from_config(
        frf["freqs_hz"],
        frf["H"],
        frf["variance"],
        fit,
        float(frf["dt"]),
        loop=truth,
        where=f"identification seed {seed}",
    )
    report = fit_report(result, frf["freqs_hz"], frf["H"], (truth.num, truth.den))
    _LOG.info(
        "seed %d: fit converged in %d iterations; NMP zeros %s; DC gain %.6f",
        seed,
        result.iterations,
        report["nmp_zeros"],
        report["dc_gain"],
    )
    save_json(
        model_out,
        {
            "B": result.B,
            "A": result.A,
            "iterations": result.iterations,
            "cost": result.cost,
            "dt": result.dt,
            "report": report,
            "config": fit,
            "truth": {
                **truth.to_json(),
                "dc_gain_as_written": truth.dc_gain_file,
                "nmp_zeros": truth.nmp_zeros(),
            },
        },
    )
    table = model_comparison(result, (as_written.num, as_written.den), (truth.num, truth.den))
    save_csv(table_out, pd.DataFrame(table))
