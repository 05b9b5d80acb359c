# Why the fixed inverse degrades: the pivot friction's loop during the identification
# against the loop during the seeks, and one encoder period of noise-free seeks.

MECHANISM_TABLES = ["results/tables/pivot.csv", "results/tables/mechanism.csv"]


rule mechanism:
    """The pivot's two loops and the noise-free fixed-inverse seeks: tables and Fig. S9."""
    input:
        src("mechanism", "plant", "seeks", "figures", "io"),
        model=model_file(),
        loop=LOOP_FILE,
    output:
        pivot=MECHANISM_TABLES[0],
        errors=MECHANISM_TABLES[1],
        pdf="results/figures/figS9_mechanism.pdf",
        png=figure_report("results/figures/figS9_mechanism.png"),
    log:
        "results/logs/mechanism.log",
    benchmark:
        "results/benchmarks/mechanism.tsv"
    params:
        plant=config["plant"],
        settings=settings_params(),
        identification_rms=config["identification"]["rms"],
    script:
        "../scripts/mechanism.py"
