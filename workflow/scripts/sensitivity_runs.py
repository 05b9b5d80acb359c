"""Rule sensitivity_runs: one variant's seek runs under every sensitivity scenario."""

import numpy as np

from adaptive_inverse.io import load_json, log_to
from adaptive_inverse.seeks import run_seeks, run_setup_from_config, save_run

cfg = snakemake.params.cfg
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:
    fits = load_json(snakemake.input.fits)  # the fixed inverse, the monitor's reference
    outputs = iter(snakemake.output)  # (scenario-major, seed-minor: common.smk)
    for k, scenario in enumerate(cfg["scenarios"]):
        # the run's params as seek_params gives them, with this scenario's sections
        run_cfg = {
            "variant": name,
            "seeks": cfg["seeks"],
            "fit": cfg["fit"],
            **cfg["sections"],
            **scenario,
        }
        plant, settings, variant = run_setup_from_config(run_cfg, snakemake.input.loop)
        model = (np.array(fits[k]["B"]), np.array(fits[k]["A"]))
        for seed in cfg["seeds"]:
            run = run_seeks(plant, variant, settings, seed=int(seed), model=model)
            run.meta["scenario"] = k
            save_run(next(outputs), run)
        log.info("scenario %d done", k)
