# Long runs: far more seeks than the paper's 1000, on the main noise seed; the
# adaptive variants as configured, and adaptive_lpf_reset with leakage.


include: "longrun_helpers.smk"


LONGRUN = config["longrun"]
LONGRUNS = [
    *LONGRUN["variants"],
    *(["adaptive_lpf_reset_leak"] if "adaptive_lpf_reset" in LONGRUN["variants"] else []),
]
LONGRUN_TABLE = "results/tables/longrun.csv"


wildcard_constraints:
    longrun="|".join(LONGRUNS),


rule longrun_run:
    """One long run (longrun.n_seeks seeks, main noise seed)."""
    input:
        src("stw.seeks", "stw.plant", "stw.run_config", "stw.run_files", "io"),
        loop=LOOP_FILE,
        model=model_file(),
    output:
        "results/longrun/{longrun}.npz",
    log:
        "results/logs/longrun/{longrun}.log",
    benchmark:
        "results/benchmarks/longrun/{longrun}.tsv"
    params:
        cfg=longrun_params,
    script:
        "../scripts/longrun_run.py"


rule longrun_table:
    """The long runs in blocks: table and figure (Fig. S6)."""
    input:
        src(
            "studies.fidelity",
            "plots.figures",
            "stw.seeks",
            "stw.run_config",
            "stw.run_files",
            "io",
        ),
        runs=expand("results/longrun/{longrun}.npz", longrun=LONGRUNS),
        model=model_file(),
    output:
        table=LONGRUN_TABLE,
        pdf="results/figures/figS6_longrun.pdf",
        png=figure_report("results/figures/figS6_longrun.png"),
    log:
        "results/logs/longrun/table.log",
    benchmark:
        "results/benchmarks/longrun/table.tsv"
    params:
        block=LONGRUN["block_seeks"],
        settings=settings_params(),
        period=config["plant"]["encoder_period"],
        caption=FIGURE["figS6_longrun"].caption_for(config),
    script:
        "../scripts/longrun_table.py"
