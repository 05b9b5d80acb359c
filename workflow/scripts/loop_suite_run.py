"""Rule loop_suite_run: every seed and variant of the suite on one loop at every prefilter
corner, without and with the STW effects (one batch), one table per corner and STW setting."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.pipeline.loop_suite import STW_NAMES, SuiteLoop, corner_label, run_loop

p = snakemake.params.cfg
name = snakemake.wildcards.suite_loop
with log_to(snakemake.log[0]) as log:
    loop = SuiteLoop(name=name, description=name, why="", expect={}, fit=p["fit"])
    rows = run_loop(
        p["base"],
        loop,
        snakemake.input.loop,
        p["stw_effects"],
        p["seeds"],
        p["variants"],
        int(p["startup_seeks"]),
        log=log.info,
        corner=p["corners"],
    )
    # the outputs in the rule's order (its expand: corner, then STW setting), each table of
    # its own rows only (its columns' types its own)
    cases = [(corner_label(c), STW_NAMES[on]) for c in p["corners"] for on in p["stw_effects"]]
    for (corner, stw), path in zip(cases, snakemake.output, strict=True):
        save_csv(
            path,
            pd.DataFrame([r for r in rows if r["corner"] == corner and r["stw_effects"] == stw]),
        )
