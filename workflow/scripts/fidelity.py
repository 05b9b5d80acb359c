"""Rule fidelity: the paper's behaviours over the fidelity seeds, against their bands."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.studies.fidelity import (
    MetricContext,
    fidelity_table,
    ideal_metrics,
    nmp_zero_distance,
    run_metrics,
)
from adaptive_inverse.stw.loop import load_closed_loop
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.run_files import load_run
from adaptive_inverse.stw.seeks import ideal_response

p = snakemake.params
inp = snakemake.input
with log_to(snakemake.log[0]) as log:
    settings = settings_from_params(p.settings)
    truth = load_closed_loop(inp.loop, normalise_dc=p.normalise_dc)
    # each seed's files by name (common.smk's fidelity_files), not by the order of the inputs
    rows = []
    for files in p.files:
        seed = int(files["seed"])
        runs = {v: load_run(files["runs"][v]) for v in p.variants}
        for variant, run in runs.items():
            if run.variant != variant or int(run.meta["seed"]) != seed:
                raise ValueError(
                    f"{files['runs'][variant]}: holds {run.variant} seed {run.meta['seed']}, "
                    f"not {variant} seed {seed}"
                )
        B, A = load_model(files["model"])
        ideal = ideal_response(B, A, settings)
        row = {"seed": seed, **ideal_metrics(ideal, settings.window)}
        row["nmp_zero_distance"] = nmp_zero_distance(B, truth.num)
        context = MetricContext(
            ideal=ideal,
            startup_seeks=int(p.startup_seeks),
            B_true=truth.num,
        )
        row.update(run_metrics(runs, settings.window, p.encoder_period, context))
        rows.append(row)
        log.info("seed %s: %s", seed, row)
    per_seed = pd.DataFrame(rows)
    table = fidelity_table(per_seed, pd.read_csv(inp.targets), p.not_applicable)
    if p.not_applicable is None:
        log.info("pass %d of %d", int(table["pass"].sum()), len(table))
    else:
        log.info("bands not applicable: %s", p.not_applicable)
    save_csv(snakemake.output.per_seed, per_seed)
    save_csv(snakemake.output.table, table)
