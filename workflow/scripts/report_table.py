"""Rule report_table: one result table as an HTML page for the Snakemake report."""

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.report import write_table_html

with log_to(snakemake.log[0]):
    p = snakemake.params
    write_table_html(snakemake.input.table, snakemake.output[0], p.title, p.caption)
