"""Rules seek_runs, seek_run_nonadaptive, fidelity_runs_nonadaptive: one variant's seeks.

One run per noise seed (params.seeds, aligned with the outputs and the fitted models: the
nonadaptive run's fixed inverse, every run's reference of the structure monitor, and
adaptive_safe's fallback); the seeds run as one batch of drives
(:func:`adaptive_inverse.stw.many.run_many`, each run as ``run_seeks`` gives it).
"""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import numpy as np

from adaptive_inverse.io import load_model, log_to
from adaptive_inverse.stw.many import RunSpec, run_many
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.run_files import save_run

cfg = snakemake.params.cfg
seeds = [int(s) for s in snakemake.params.seeds]
outputs = list(snakemake.output)
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:
    plant, settings, variant = run_setup_from_config(cfg, snakemake.input.loop)
    models = snakemake.input.models
    models = [models] if isinstance(models, str) else list(models)
    if len(models) != len(seeds) or len(outputs) != len(seeds):
        raise ValueError(f"{len(seeds)} seeds, {len(models)} models and {len(outputs)} outputs")
    specs = [
        RunSpec(plant, variant, settings, seed, load_model(path))
        for seed, path in zip(seeds, models, strict=True)
    ]
    for seed, out, path, run in zip(seeds, outputs, models, run_many(specs), strict=True):
        run.meta["model"] = str(path)
        ts = run.settling
        log.info(
            "%s seed %s: t_s mean %.3f std %.3f median %.1f max %d, censored %d",
            name,
            seed,
            ts.mean(),
            ts.std(),
            np.median(ts),
            ts.max(),
            run.censored.sum(),
        )
        save_run(out, run)
