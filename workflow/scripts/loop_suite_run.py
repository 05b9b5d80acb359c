"""Rule loop_suite_run: every seed and variant of the suite on one loop and one prefilter
corner, without and with the STW effects (one batch), one table per STW setting."""

import pandas as pd

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.pipeline.loop_suite import STW_NAMES, SuiteLoop, run_loop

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
        corner=p["corner"],
    )
    # the outputs in the order of the settings (the rule's expand over the same list), each
    # table of its own rows only (its columns' types its own)
    for on, path in zip(p["stw_effects"], snakemake.output, strict=True):
        save_csv(path, pd.DataFrame([r for r in rows if r["stw_effects"] == STW_NAMES[on]]))
