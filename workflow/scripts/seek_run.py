"""Rule seek_run: one variant's seeks with one noise seed on the synthetic STW."""
import numpy as np

from adaptive_inverse.io import load_model, log_to
from adaptive_inverse.plant import Plant, PlantParams
from adaptive_inverse.seeks import run_seeks, save_run, settings_from_config, variant_from_config
from adaptive_inverse.variants import VARIANT_SECTIONS

cfg = snakemake.params.cfg  # noqa: F821
name = snakemake.wildcards.variant  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    plant = Plant(PlantParams(**cfg["plant"]))
    settings = settings_from_config(cfg["seeks"], cfg["trajectory"], cfg["inverse"], cfg["settling"])
    variant = variant_from_config(name, **{k: cfg[k] for k in VARIANT_SECTIONS[name]})
    model = None
    if not variant.adaptive:
        model = load_model(snakemake.input.model)  # noqa: F821
    run = run_seeks(plant, variant, settings, seed=int(snakemake.wildcards.seed), model=model)  # noqa: F821
    ts = run.settling
    log.info("%s seed %s: t_s mean %.3f std %.3f median %.1f max %d, censored %d",
             name, snakemake.wildcards.seed, ts.mean(), ts.std(), np.median(ts), ts.max(),  # noqa: F821
             run.censored.sum())
    save_run(snakemake.output[0], run)  # noqa: F821
