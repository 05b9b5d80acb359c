# The NMP inverses compared: the paper's Taylor inverse (m_T = 0..3) against ZPETC, ZMETC
# and NPZ-ignore, on the noise-free fitted model and, through the inverse.method and
# inverse.taylor_order sweeps (sweeps.smk), in the fixed and adaptive seek runs.


include: "inverses_helpers.smk"


INVERSE_TABLE = "results/tables/inverse_comparison.csv"
NMP_TRACKING_TABLE = "results/tables/nmp_tracking.csv"


rule inverse_comparison:
    """Noise-free metrics of every inverse, with the sweeps' seek-run results: table, Fig. S7."""
    input:
        unpack(inverse_comparison_inputs),
    output:
        table=INVERSE_TABLE,
        pdf="results/figures/figS7_inverse_comparison.pdf",
        png=figure_report("results/figures/figS7_inverse_comparison.png"),
    log:
        "results/logs/inverse_comparison.log",
    benchmark:
        "results/benchmarks/inverse_comparison.tsv"
    params:
        caption=FIGURE["figS7_inverse_comparison"].caption_for(config),
        settings=settings_params(),
    script:
        "../scripts/inverse_comparison.py"


rule nmp_tracking:
    """The NMP zeros of every adaptive estimate, seek by seek, against the true loop's."""
    input:
        src("studies.fidelity", "plots.figures", "stw.loop", "stw.run_files", "io"),
        runs=[seek_run(v) for v in ADAPTIVE_VARIANTS],
        loop=LOOP_FILE,
    output:
        table=NMP_TRACKING_TABLE,
        pdf="results/figures/figS8_nmp_tracking.pdf",
        png=figure_report("results/figures/figS8_nmp_tracking.png"),
    log:
        "results/logs/nmp_tracking.log",
    benchmark:
        "results/benchmarks/nmp_tracking.tsv"
    params:
        caption=FIGURE["figS8_nmp_tracking"].caption_for(config),
        normalise_dc=config["plant"]["normalise_dc"],
    script:
        "../scripts/nmp_tracking.py"
