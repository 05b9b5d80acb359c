# Tables: settling-time summary of every variant against the paper's numbers.

ALL_TABLES = [
    "results/tables/settling_summary.csv",
    "results/tables/nmp_zeros.csv",
    "results/tables/fitted_model.csv",
]


rule settling_summary:
    """One row per variant: t_s mean, std, median, max, censored, with the paper's values."""
    input:
        src("studies.tables", "stw.run_config", "stw.run_files", "io"),
        runs=[seek_run(v) for v in VARIANTS],
        model=model_file(),
        paper=workflow_file("data/paper_reported.csv"),
    output:
        summary="results/tables/settling_summary.csv",
        nmp="results/tables/nmp_zeros.csv",
    log:
        "results/logs/settling_summary.log",
    benchmark:
        "results/benchmarks/settling_summary.tsv"
    params:
        settings=settings_params(),
        paper_loop=SCOPE.paper_loop,
    script:
        "../scripts/settling_summary.py"
