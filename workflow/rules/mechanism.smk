# Why the fixed inverse degrades: the pivot friction's loop during the identification
# against the loop during the seeks, and one encoder period of noise-free seeks.

MECHANISM_TABLES = [
    "results/tables/pivot.csv",
    "results/tables/mechanism.csv",
    "results/tables/first_seek.csv",
]


rule mechanism:
    """The pivot's two loops, the noise-free fixed-inverse seeks (tables and Fig. S1) and
    seek 1 from the unity-gain start on four truths (the start-up as evidence)."""
    input:
        src("studies.mechanism", "stw.plant", "stw.seeks", "plots.figures", "stw.run_config", "io"),
        model=model_file(),
        loop=LOOP_FILE,
    output:
        pivot=MECHANISM_TABLES[0],
        errors=MECHANISM_TABLES[1],
        first_seek=MECHANISM_TABLES[2],
        pdf="results/figures/figS1_mechanism.pdf",
        png=figure_report("results/figures/figS1_mechanism.png"),
    log:
        "results/logs/mechanism.log",
    benchmark:
        "results/benchmarks/mechanism.tsv"
    params:
        caption=FIGURE["figS1_mechanism"].caption_for(config),
        plant=config["plant"],
        settings=settings_params(),
        identification_rms=config["identification"]["rms"],
        # seek 1's spread over noise (the start-up, Fig. 11): the fidelity seeds
        first_seek_seeds=config["fidelity"]["seeds"],
    script:
        "../scripts/mechanism.py"
