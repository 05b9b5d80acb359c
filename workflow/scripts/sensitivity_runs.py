"""Rule sensitivity_runs: one variant's seek runs under every sensitivity scenario, batched
(:func:`adaptive_inverse.stw.many.run_many`)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import load_scenario_fits, log_to
from adaptive_inverse.stw.many import RunSpec, run_many
from adaptive_inverse.stw.run_config import run_setup_from_config
from adaptive_inverse.stw.run_files import save_run

cfg = snakemake.params.cfg
name = cfg["variant"]
with log_to(snakemake.log[0]) as log:
    # the fixed inverse, the monitor's reference
    fits = load_scenario_fits(snakemake.input.fits, len(cfg["scenarios"]))
    specs, scenarios = [], []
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
        specs += [RunSpec(plant, variant, settings, int(seed), model) for seed in cfg["seeds"]]
        scenarios += [k] * len(cfg["seeds"])
    # scenario-major, seed-minor: the outputs' order (common.smk); one batch of drives
    for path, k, run in zip(snakemake.output, scenarios, run_many(specs), strict=True):
        run.meta["scenario"] = k
        save_run(path, run)
    log.info("%d scenarios x %d seeds done", len(cfg["scenarios"]), len(cfg["seeds"]))
