"""Rule report_table: every result table as an HTML page for the Snakemake report."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.report import write_table_html

with log_to(snakemake.log[0]):
    p = snakemake.params
    for table, page, title, caption in zip(
        snakemake.input.tables, snakemake.output, p.titles, p.captions, strict=True
    ):
        write_table_html(table, page, title, caption)
