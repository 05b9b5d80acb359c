"""Rule dsp_precision: the RLS and the inverse's coefficients in float64, float32 and fixed
point, every form, for one regressor unit."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.studies.dsp import precision_table

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    rows = precision_table(
        p.cfg,
        snakemake.input.loop,
        load_model(snakemake.input.model),
        p.seeds,
        int(p.startup_seeks),
        regressors=(snakemake.wildcards.regressor,),
    )
    precision = pd.DataFrame(rows)
    log.info("\n%s", precision.drop(columns=["first_stop", "binary_points"]).to_string())
    save_csv(snakemake.output[0], precision)
