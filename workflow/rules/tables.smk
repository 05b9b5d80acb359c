# Tables: settling-time summary of every variant against the paper's numbers.

ALL_TABLES = [
    "results/tables/settling_summary.csv",
    "results/tables/nmp_zeros.csv",
    "results/tables/fitted_model.csv",
]


rule settling_summary:
    """One row per variant: t_s mean, std, median, max, censored, with the paper's values."""
    input:
        src("seeks", "settling", "io"),
        runs=[seek_run(v) for v in VARIANTS],
        model=model_file(),
        paper="data/paper_reported.csv",
    output:
        summary="results/tables/settling_summary.csv",
        nmp="results/tables/nmp_zeros.csv",
    params:
        variants=VARIANTS,
        window=config["settling"]["window"],
        seeks=seek_config(),
        trajectory=config["trajectory"],
        inverse=config["inverse"],
        fit=model_orders(),
    log:
        "results/logs/settling_summary.log",
    benchmark:
        "results/benchmarks/settling_summary.tsv"
    script:
        "../scripts/settling_summary.py"
