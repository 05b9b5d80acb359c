# The Snakemake report: the workflow's description (workflow/report/workflow.rst),
# the paper, every table as an HTML page and every figure, each with a category
# and labels (the paper's figure and table numbers) so a reader finds it in one click.
from adaptive_inverse.config.catalogue import TABLE as TABLES

# every table of results/tables the report shows (each made by its own rule)


include: "report_helpers.smk"


REPORT_TABLES = [f"results/report/tables/{stem}.html" for stem in TABLES]


rule report_table:
    """Every table of results/tables as an HTML page for the report, in one job: each page
    takes a fraction of a job's start-up."""
    input:
        src("pipeline.report"),
        tables=[f"results/tables/{stem}.csv" for stem in TABLES],
    output:
        [
            report(
                page,
                caption="../report/table.rst",
                category="2. Tables",
                labels=table_labels(stem),
            )
            for stem, page in zip(TABLES, REPORT_TABLES)
        ],
    log:
        "results/logs/report_table.log",
    benchmark:
        "results/benchmarks/report_table.tsv"
    localrule: True
    params:
        titles=[TABLES[stem].label for stem in TABLES],
        captions=[TABLES[stem].caption for stem in TABLES],
    script:
        "../scripts/report_table.py"
