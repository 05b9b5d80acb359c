"""Rule inverse_comparison: every NMP inverse on the noise-free model, with the seek runs."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_json, load_model, log_to, save_csv
from adaptive_inverse.method.nmp_inverses import comparison_table, noise_free_metrics
from adaptive_inverse.plots.figures import save_figure
from adaptive_inverse.plots.inverse_figures import fig_inverse_comparison
from adaptive_inverse.stw.run_config import settings_from_params

p = snakemake.params
inp = snakemake.input
with log_to(snakemake.log[0]) as log:
    settings = settings_from_params(p.settings)
    B, A = load_model(inp.model)
    dt = float(load_json(inp.model)["dt"])
    sweeps = {
        name: pd.read_csv(inp[name], dtype={"value": str}) if name in inp.keys() else None
        for name in ("method_sweep", "order_sweep")
    }
    table = comparison_table(
        noise_free_metrics(B, A, settings),
        sweeps["method_sweep"],
        sweeps["order_sweep"],
        method=settings.inverse_method,
        taylor_order=settings.taylor_order,
    )
    log.info("\n%s", table.to_string())
    save_csv(snakemake.output.table, table)
    save_figure(
        fig_inverse_comparison(B, A, dt, settings),
        [snakemake.output.pdf, snakemake.output.png],
    )
