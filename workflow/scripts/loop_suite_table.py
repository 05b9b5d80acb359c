"""Rule loop_suite: the suite's table, adaptive_safe's check against the fixed inverse, Fig. S10."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.pipeline.loop_suite import (
    SuiteLoop,
    loop_structure,
    read_suite_run,
    safe_against_fixed,
    suite_table,
)
from adaptive_inverse.plots.figures import fig_loop_suite, save_figure
from adaptive_inverse.stw.loop import load_closed_loop

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    loops, structures = [], {}
    for name, description, path in zip(p.names, p.descriptions, snakemake.input.loops, strict=True):
        loops.append(SuiteLoop(name=name, description=description, why="", expect={}))
        closed = load_closed_loop(path)
        structures[name] = {**loop_structure(closed.num, closed.den), "dt_us": closed.dt * 1e6}
    # the runs in the rule's expand order: loop-major, then STW setting, then corner
    keys = [(n, stw, c) for n in p.names for stw in p.stw for c in p.corners]
    frames = [
        read_suite_run(f, *key, p.seeds, p.variants)
        for f, key in zip(snakemake.input.runs, keys, strict=True)
    ]
    rows = pd.concat(frames, ignore_index=True)
    table = suite_table(rows.to_dict("records"), loops, structures)
    check = safe_against_fixed(table, float(p.slack))
    save_csv(snakemake.output.table, table)
    save_csv(snakemake.output.check, check)
    if len(check):
        for corner, g in check.groupby("corner", sort=False):
            log.info(
                "corner %s: adaptive_safe holds on %d of %d loop settings",
                corner,
                int(g.holds.sum()),
                len(g),
            )
    main = table[table.corner == p.main_corner]  # Fig. S10: the suite's main corner
    save_figure(fig_loop_suite(main), [snakemake.output.pdf, snakemake.output.png])
