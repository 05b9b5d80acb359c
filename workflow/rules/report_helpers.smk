# Input and params functions of the rules in report.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def table_title(wildcards):
    """A report table's name: the paper's table number where it has one."""
    return TABLES[wildcards.table].label


def table_caption(wildcards):
    return TABLES[wildcards.table].caption


def table_labels(wildcards):
    """The report's columns for a table: its name and its file."""
    return {"table": table_title(wildcards), "file": f"{wildcards.table}.csv"}
