# Input and params functions of the rules in report.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def table_labels(stem):
    """The report's columns for a table: its name (the paper's table number where it has
    one) and its file."""
    return {"table": TABLES[stem].label, "file": f"{stem}.csv"}
