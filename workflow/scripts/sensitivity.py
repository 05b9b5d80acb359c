"""Rule sensitivity: the paper's behaviours under each scenario, means over the seeds."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.config.params import SCENARIO_SECTIONS
from adaptive_inverse.io import load_scenario_fits, log_to, save_csv
from adaptive_inverse.studies.fidelity import MetricContext, scenario_metrics
from adaptive_inverse.stw.loop import load_closed_loop
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.run_files import load_run
from adaptive_inverse.stw.seeks import ideal_response

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    fits = load_scenario_fits(snakemake.input.fits, len(p.scenarios))
    settings = settings_from_params(p.settings)
    truth = load_closed_loop(snakemake.input.loop, normalise_dc=p.normalise_dc)
    # each run says its variant, scenario and seed: no reliance on the order of the inputs
    runs = {}
    for path in snakemake.input.runs:
        run = load_run(path)
        runs[(int(run.meta["scenario"]), int(run.meta["seed"]), run.variant)] = run
    rows = []
    for k, sc in enumerate(p.scenarios):
        context = MetricContext(
            ideal=ideal_response(fits[k]["B"], fits[k]["A"], settings),
            startup_seeks=int(p.startup_seeks),
            B_true=truth.num,
        )
        per_seed = [
            scenario_metrics(
                {v: runs[(k, int(seed), v)] for v in p.variants},
                seed,
                fits[k]["nmp_zero_distance"],
                p.window,
                p.periods[k],
                context,
            )
            for seed in p.seeds
        ]
        mean = pd.DataFrame(per_seed).drop(columns="seed").mean()
        changes = "; ".join(
            f"{sec}.{key} = {v}" for sec in SCENARIO_SECTIONS for key, v in sc.get(sec, {}).items()
        )
        rows.append({"scenario": sc["name"], "changes": changes or "-", **mean.to_dict()})
        log.info("%s: %s", sc["name"], mean.to_dict())
    save_csv(snakemake.output.table, pd.DataFrame(rows))
