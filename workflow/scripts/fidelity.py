"""Rule fidelity: the paper's behaviours over the fidelity seeds, against their bands."""
import numpy as np
import pandas as pd

from adaptive_inverse.fidelity import (PAPER_NMP_ZERO, fidelity_table, ideal_metrics, run_metrics,
                                       upper_nmp_zero)
from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.seeks import ideal_response, load_run, settings_from_config

p = snakemake.params  # noqa: F821
inp = snakemake.input  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    settings = settings_from_config(p.seeks, p.trajectory, p.inverse, {"window": p.window})
    # expand() order: variant outer, seed inner
    runs = dict(zip([(v, s) for v in p.variants for s in p.seeds], inp.runs))
    rows = []
    for seed, model_path in zip(p.seeds, inp.models):
        B, A = load_model(model_path)
        row = {"seed": seed, **ideal_metrics(ideal_response(B, A, settings), p.window)}
        z = upper_nmp_zero(B)
        row["nmp_zero_distance"] = abs(z - PAPER_NMP_ZERO) if z is not None else np.nan
        row.update(run_metrics({v: load_run(runs[(v, seed)]) for v in p.variants}, p.window))
        rows.append(row)
        log.info("seed %s: %s", seed, row)
    per_seed = pd.DataFrame(rows)
    table = fidelity_table(per_seed, pd.read_csv(inp.targets))
    log.info("pass %d of %d", int(table["pass"].sum()), len(table))
    save_csv(snakemake.output.per_seed, per_seed)  # noqa: F821
    save_csv(snakemake.output.table, table)  # noqa: F821
