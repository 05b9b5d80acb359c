"""Rule sweep_point: one value of one sweep, every variant that reads the key, every seed
(one batch of drives: :func:`adaptive_inverse.stw.many.run_many`)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.studies.sweeps import point_rows
from adaptive_inverse.stw.many import RunSpec, run_many
from adaptive_inverse.stw.run_config import run_setup_from_config

point = snakemake.params.point
with log_to(snakemake.log[0]) as log:
    model = load_model(snakemake.input.model)
    specs = []
    for cfg in point["runs"]:
        plant, settings, variant = run_setup_from_config(cfg, snakemake.input.loop)
        specs += [RunSpec(plant, variant, settings, int(seed), model) for seed in point["seeds"]]
    runs = run_many(specs)
    for run in runs:
        log.info(
            "%s = %s, %s seed %s: t_s mean %.3f",
            point["key"],
            point["value"],
            run.variant,
            run.meta["seed"],
            run.settling.mean(),
        )
    save_csv(snakemake.output[0], pd.DataFrame(point_rows(runs)))
