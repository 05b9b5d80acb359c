"""Rule settling_summary: the settling-time table of every variant, with the paper's values."""
import numpy as np
import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.seeks import ideal_response, load_run, settings_from_config
from adaptive_inverse.settling import settling_time, summarise

p = snakemake.params  # noqa: F821
with log_to(snakemake.log[0]):  # noqa: F821
    paper = pd.read_csv(snakemake.input.paper)  # noqa: F821

    def reported(quantity, variant):
        hit = paper[(paper.quantity == quantity) & (paper.variant == variant)]
        return float(hit.value.iloc[0]) if len(hit) else np.nan

    settings = settings_from_config(p.seeks, p.trajectory, p.inverse, {"window": p.window}, p.fit)
    ideal_ts = int(settling_time(ideal_response(*load_model(snakemake.input.model), settings),  # noqa: F821
                                 1.0, p.window).samples)
    rows, nmp_rows = [], []
    for path in snakemake.input.runs:  # noqa: F821
        run = load_run(path)
        row = {"variant": run.variant, **summarise(run.settling, run.censored),
               "ideal_simulated": ideal_ts,
               "paper_mean": reported("settling_mean", run.variant),
               "paper_std": reported("settling_std", run.variant),
               "paper_max": reported("settling_max", run.variant)}
        rows.append(row)
        counts = pd.Series(run.n_nmp).value_counts().sort_index()
        nmp_rows += [{"variant": run.variant, "nmp_zeros": int(k), "seeks": int(v)}
                     for k, v in counts.items()]
    table = pd.DataFrame(rows)
    base = table.set_index("variant")
    if "nonadaptive" in base.index:
        table["mean_reduction_percent"] = 100 * (1 - table["mean"] / base.loc["nonadaptive", "mean"])
        table["std_reduction_percent"] = 100 * (1 - table["std"] / base.loc["nonadaptive", "std"])
    save_csv(snakemake.output.summary, table)  # noqa: F821
    save_csv(snakemake.output.nmp, pd.DataFrame(nmp_rows))  # noqa: F821
