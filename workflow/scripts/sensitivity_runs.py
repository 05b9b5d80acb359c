"""Rule sensitivity_runs: one variant's seek runs under every sensitivity scenario."""

from adaptive_inverse.io import load_scenario_fits, log_to
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.run_files import save_run
from adaptive_inverse.stw.seeks import run_seeks

cfg = snakemake.params.cfg
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:
    # the fixed inverse, the monitor's reference
    fits = load_scenario_fits(snakemake.input.fits, len(cfg["scenarios"]))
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
        model = (fits[k]["B"], fits[k]["A"])
        for seed in cfg["seeds"]:
            run = run_seeks(plant, variant, settings, seed=int(seed), model=model)
            run.meta["scenario"] = k
            save_run(next(outputs), run)
        log.info("scenario %d done", k)
