"""Rule seek_table: per-seek results of a variant's main run as CSV."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.stw.run_files import load_run, seek_table

with log_to(snakemake.log[0]):
    save_csv(snakemake.output[0], seek_table(load_run(snakemake.input.run)))
