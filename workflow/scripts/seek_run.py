"""Rule seek_run / seek_run_nonadaptive: one variant's seeks with one noise seed."""
import numpy as np

from adaptive_inverse.io import load_model, log_to
from adaptive_inverse.plant import plant_from_config
from adaptive_inverse.seeks import run_seeks, save_run, settings_from_config, variant_from_config
from adaptive_inverse.variants import VARIANT_SECTIONS

cfg = snakemake.params.cfg  # noqa: F821
name = cfg["variant"]
seed = int(snakemake.wildcards.seed)  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    plant = plant_from_config(cfg["plant"], snakemake.input.loop)  # noqa: F821
    settings = settings_from_config(cfg["seeks"], cfg["trajectory"], cfg["inverse"], cfg["settling"],
                                    cfg["fit"])
    variant = variant_from_config(name, **{k: cfg[k] for k in VARIANT_SECTIONS[name]})
    model = load_model(snakemake.input.model) if not variant.adaptive else None  # noqa: F821
    run = run_seeks(plant, variant, settings, seed=seed, model=model)
    if model is not None:
        run.meta["model"] = str(snakemake.input.model)  # noqa: F821
    ts = run.settling
    log.info("%s seed %s: t_s mean %.3f std %.3f median %.1f max %d, censored %d",
             name, seed, ts.mean(), ts.std(), np.median(ts), ts.max(), run.censored.sum())
    save_run(snakemake.output[0], run)  # noqa: F821
