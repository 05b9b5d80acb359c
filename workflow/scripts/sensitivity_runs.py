"""Rule sensitivity_runs: one variant's seek runs under every sensitivity scenario."""
import numpy as np

from adaptive_inverse.io import load_json, log_to
from adaptive_inverse.plant import plant_from_config
from adaptive_inverse.seeks import run_seeks, save_run, settings_from_config, variant_from_config
from adaptive_inverse.variants import VARIANT_SECTIONS

cfg = snakemake.params.cfg  # noqa: F821
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:  # noqa: F821
    sec = cfg["sections"]
    settings = settings_from_config(cfg["seeks"], sec["trajectory"], sec["inverse"], sec["settling"],
                                    cfg["fit"])
    fits = load_json(snakemake.input.fits) if name == "nonadaptive" else None  # noqa: F821
    outputs = iter(snakemake.output)  # noqa: F821  (scenario-major, seed-minor: common.smk)
    for k, scenario in enumerate(cfg["scenarios"]):
        plant = plant_from_config(scenario["plant"], snakemake.input.loop)  # noqa: F821
        variant = variant_from_config(name, **{s: scenario[s] for s in VARIANT_SECTIONS[name]})
        model = (np.array(fits[k]["B"]), np.array(fits[k]["A"])) if fits else None
        for seed in cfg["seeds"]:
            run = run_seeks(plant, variant, settings, seed=int(seed), model=model)
            run.meta["scenario"] = k
            save_run(next(outputs), run)
        log.info("scenario %d done", k)
