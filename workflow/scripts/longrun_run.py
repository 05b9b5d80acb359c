"""Rule longrun_run: one long run of an adaptive variant on the main noise seed."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import numpy as np

from adaptive_inverse.io import load_model, log_to
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.run_files import save_run
from adaptive_inverse.stw.seeks import run_seeks

cfg = snakemake.params.cfg
with log_to(snakemake.log[0]) as log:
    plant, settings, variant = run_setup_from_config(cfg, snakemake.input.loop)
    model = load_model(snakemake.input.model)  # the structure monitor's reference
    run = run_seeks(plant, variant, settings, seed=int(cfg["seed"]), model=model)
    run.meta["label"] = cfg["label"]
    log.info(
        "%s: %d seeks, t_s mean %.3f std %.3f, censored %d",
        cfg["label"],
        run.settling.size,
        run.settling.mean(),
        run.settling.std(),
        int(np.sum(run.censored)),
    )
    save_run(snakemake.output[0], run)
