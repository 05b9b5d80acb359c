"""Rule longrun_table: the long runs in blocks (table) and Fig. S6."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.plots.figures import fig_longrun, save_figure
from adaptive_inverse.studies.fidelity import block_summary
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.run_files import load_run
from adaptive_inverse.stw.seeks import ideal_settling_time

p = snakemake.params
with log_to(snakemake.log[0]):
    settings = settings_from_params(p.settings)
    ideal = ideal_settling_time(*load_model(snakemake.input.model), settings)
    rows = []
    for path in snakemake.input.runs:
        rows += block_summary(load_run(path), int(p.block), ideal, float(p.period))
    table = pd.DataFrame(rows)
    save_csv(snakemake.output.table, table)
    save_figure(fig_longrun(table, ideal), [snakemake.output.pdf, snakemake.output.png])
