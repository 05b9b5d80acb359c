"""Rule dsp_extensions: the final scheme, the fixed covariance and the on-line choice of d on
the loop (Table D4), with their per-seek cycles on the reference DSP."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_json, load_model, log_to, save_csv
from adaptive_inverse.studies.dsp import budget, extension_pieces, extension_table

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    model = load_model(snakemake.input.model)
    dt = float(load_json(snakemake.input.model)["dt"])
    cycles = {}
    for name, cfg in p.cfgs.items():
        pieces = extension_pieces(cfg, model)
        cycles[name] = sum(r["cycles"] for r in budget(pieces, dt, int(cfg["seeks"]["kf"])))
        log.info("%s: %s per seek: %d cycles", name, [x.piece for x in pieces], cycles[name])
    rows = extension_table(
        p.cfgs, snakemake.input.loop, model, p.seeds, int(p.startup_seeks), cycles
    )
    table = pd.DataFrame(rows)
    log.info("\n%s", table.to_string())
    save_csv(snakemake.output[0], table)
