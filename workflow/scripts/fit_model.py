"""Rule fit_model: weighted least-squares fit of the closed-loop model (eq. 10)."""

import pandas as pd

from adaptive_inverse.io import FRF_MEMBERS, load_npz, log_to, save_csv, save_json
from adaptive_inverse.stw.fitting import fit_from_config, fit_report, model_comparison
from adaptive_inverse.stw.loop import load_closed_loop

cfg = snakemake.params.fit
with log_to(snakemake.log[0]) as log:
    frf = load_npz(snakemake.input.frf, finite=FRF_MEMBERS)
    dt = float(frf["dt"])
    truth = load_closed_loop(snakemake.input.loop, normalise_dc=snakemake.params.normalise_dc)
    as_written = load_closed_loop(snakemake.input.loop, honour_stated=False)
    result = fit_from_config(
        frf["freqs_hz"],
        frf["H"],
        frf["variance"],
        cfg,
        dt,
        loop=truth,
        where=f"identification seed {snakemake.wildcards.iseed}",
    )
    report = fit_report(result, frf["freqs_hz"], frf["H"], (truth.num, truth.den))
    log.info(
        "fit converged in %d iterations; NMP zeros %s; DC gain %.6f",
        result.iterations,
        report["nmp_zeros"],
        report["dc_gain"],
    )
    save_json(
        snakemake.output.model,
        {
            "B": result.B,
            "A": result.A,
            "iterations": result.iterations,
            "cost": result.cost,
            "dt": result.dt,
            "report": report,
            "config": cfg,
            "truth": {
                **truth.to_json(),
                "dc_gain_as_written": truth.dc_gain_file,
                "nmp_zeros": truth.nmp_zeros(),
            },
        },
    )
    table = model_comparison(result, (as_written.num, as_written.den), (truth.num, truth.den))
    save_csv(snakemake.output.table, pd.DataFrame(table))
