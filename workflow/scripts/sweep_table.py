"""Rule sweep_table: a sweep's table and figure (start-up and steady state per variant)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.plots.figures import fig_sweep, save_figure
from adaptive_inverse.studies.sweeps import read_point, sweep_summary

p = snakemake.params.sweep
with log_to(snakemake.log[0]):
    points = {
        label: read_point(path, p["variants"], p["seeds"], int(p["n_seeks"]))
        for label, path in zip(p["labels"], snakemake.input.points, strict=True)
    }
    table = sweep_summary(points, int(p["startup_seeks"]))
    save_csv(snakemake.output.table, table)
    fig = fig_sweep(
        table, p["key"], p["values"], int(p["startup_seeks"]), snakemake.wildcards.sweep
    )
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
