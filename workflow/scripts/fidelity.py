"""Rule fidelity: the paper's behaviours over the fidelity seeds, against their bands."""
import pandas as pd

from adaptive_inverse.fidelity import fidelity_table, ideal_metrics, nmp_zero_distance, run_metrics
from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.loop import load_closed_loop
from adaptive_inverse.seeks import ideal_response, load_run, settings_from_config

p = snakemake.params  # noqa: F821
inp = snakemake.input  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    settings = settings_from_config(p.seeks, p.trajectory, p.inverse, {"window": p.window}, p.fit)
    truth = load_closed_loop(inp.loop, normalise_dc=p.normalise_dc)
    # each run says which variant and noise seed it is: no reliance on the order of the inputs
    runs = {}
    for path in inp.runs:
        run = load_run(path)
        runs.setdefault(int(run.meta["seed"]), {})[run.variant] = run
    rows = []
    for seed, model_path in zip(p.seeds, inp.models):
        B, A = load_model(model_path)
        row = {"seed": seed, **ideal_metrics(ideal_response(B, A, settings), p.window)}
        row["nmp_zero_distance"] = nmp_zero_distance(B, truth.num)
        row.update(run_metrics({v: runs[seed][v] for v in p.variants}, p.window, p.encoder_period))
        rows.append(row)
        log.info("seed %s: %s", seed, row)
    per_seed = pd.DataFrame(rows)
    table = fidelity_table(per_seed, pd.read_csv(inp.targets))
    log.info("pass %d of %d", int(table["pass"].sum()), len(table))
    save_csv(snakemake.output.per_seed, per_seed)  # noqa: F821
    save_csv(snakemake.output.table, table)  # noqa: F821
