"""Rule dsp: the adaptive inverse's cost per sample and per seek, and the precision table."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_json, load_model, log_to, save_csv
from adaptive_inverse.method.inversion import split_zeros
from adaptive_inverse.studies.dsp import budget, cost_table

cfg = snakemake.params.cfg
with log_to(snakemake.log[0]) as log:
    B, A = load_model(snakemake.input.model)
    dt = float(load_json(snakemake.input.model)["dt"])
    m_n = int(split_zeros(B)[3].size)  # NMP zeros of the fitted model: the inverse's shape
    n, m = int(cfg["fit"]["n_poles"]), int(cfg["fit"]["n_zeros"])
    kf = int(cfg["seeks"]["kf"])
    pieces = cost_table(
        n,
        m,
        kf,
        int(cfg["prefilter"]["order"]),
        m_n,
        int(cfg["inverse"]["taylor_order"]),
        forgetting=float(cfg["rls"]["forgetting"]) != 1.0,
        n_d=len(cfg["online_d"]["d_values"]),
    )
    cost = pd.DataFrame(budget(pieces, dt, kf))
    log.info("\n%s", cost.drop(columns="note").to_string())
    save_csv(snakemake.output.cost, cost)
    precision = pd.concat([pd.read_csv(f) for f in snakemake.input.precision], ignore_index=True)
    save_csv(snakemake.output.precision, precision)
