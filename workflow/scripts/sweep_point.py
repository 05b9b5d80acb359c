"""Rule sweep_point: one value of one sweep, every variant that reads the key, every seed."""

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.studies.sweeps import point_rows
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.seeks import run_seeks

point = snakemake.params.point
with log_to(snakemake.log[0]) as log:
    model = load_model(snakemake.input.model)
    runs = []
    for cfg in point["runs"]:
        plant, settings, variant = run_setup_from_config(cfg, snakemake.input.loop)
        for seed in point["seeds"]:
            run = run_seeks(plant, variant, settings, seed=int(seed), model=model)
            log.info(
                "%s = %s, %s seed %s: t_s mean %.3f",
                point["key"],
                point["value"],
                cfg["variant"],
                seed,
                run.settling.mean(),
            )
            runs.append(run)
    save_csv(snakemake.output[0], pd.DataFrame(point_rows(runs)))
