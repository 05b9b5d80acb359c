"""Rule loop_suite_run: every seed and variant of the suite on one loop, one STW setting, one
prefilter corner."""

import pandas as pd

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.pipeline.loop_suite import SuiteLoop, run_loop

p = snakemake.params.cfg
name = snakemake.wildcards.suite_loop
with log_to(snakemake.log[0]) as log:
    loop = SuiteLoop(name=name, description=name, why="", expect={}, fit=p["fit"])
    rows = run_loop(
        p["base"],
        loop,
        snakemake.input.loop,
        bool(p["stw_effects"]),
        p["seeds"],
        p["variants"],
        int(p["startup_seeks"]),
        log=log.info,
        corner=p["corner"],
    )
    save_csv(snakemake.output[0], pd.DataFrame(rows))
