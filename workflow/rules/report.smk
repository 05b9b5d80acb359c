# The Snakemake report: the workflow's description (workflow/report/workflow.rst),
# the paper, every table as an HTML page and every figure, each with a category
# and labels (the paper's figure and table numbers) so a reader finds it in one click.
from adaptive_inverse.config.catalogue import TABLE as TABLES

# every table of results/tables the report shows (each made by its own rule)


include: "report_helpers.smk"


REPORT_TABLES = [f"results/report/tables/{stem}.html" for stem in TABLES]


wildcard_constraints:
    table="|".join(TABLES),


rule report_table:
    """One table of results/tables as an HTML page for the report."""
    input:
        src("pipeline.report"),
        table="results/tables/{table}.csv",
    output:
        report(
            "results/report/tables/{table}.html",
            caption="../report/table.rst",
            category="2. Tables",
            labels=table_labels,
        ),
    log:
        "results/logs/report_table/{table}.log",
    benchmark:
        "results/benchmarks/report_table/{table}.tsv"
    localrule: True
    params:
        title=table_title,
        caption=table_caption,
    script:
        "../scripts/report_table.py"
