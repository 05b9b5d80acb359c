"""Rule longrun_run: one long run of an adaptive variant on the main noise seed."""
import numpy as np

from adaptive_inverse.io import log_to
from adaptive_inverse.plant import plant_from_config
from adaptive_inverse.seeks import run_seeks, save_run, settings_from_config, variant_from_config
from adaptive_inverse.variants import VARIANT_SECTIONS

cfg = snakemake.params.cfg  # noqa: F821
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:  # noqa: F821
    plant = plant_from_config(cfg["plant"], snakemake.input.loop)  # noqa: F821
    settings = settings_from_config(cfg["seeks"], cfg["trajectory"], cfg["inverse"], cfg["settling"],
                                    cfg["fit"])
    variant = variant_from_config(name, **{k: cfg[k] for k in VARIANT_SECTIONS[name]})
    seed = int(snakemake.config["seeks"]["seed"])  # noqa: F821
    run = run_seeks(plant, variant, settings, seed=seed)
    run.meta["label"] = cfg["label"]
    log.info("%s: %d seeks, t_s mean %.3f std %.3f, censored %d", cfg["label"], run.settling.size,
             run.settling.mean(), run.settling.std(), int(np.sum(run.censored)))
    save_run(snakemake.output[0], run)  # noqa: F821
