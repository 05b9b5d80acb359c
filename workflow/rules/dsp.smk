# On a drive's DSP: the adaptive inverse's arithmetic counted per sample and per seek
# (adaptive_inverse.dsp), and its RLS in float64 and float32, in both forms and both
# regressor units (the paper's final scheme, adaptive_lpf_reset).

DSP_TABLES = ["results/tables/dsp_cost.csv", "results/tables/dsp_precision.csv"]
# the main seed and the sweeps' seeds
DSP_SEEDS = [MAIN_SEED, *(s for s in SWEEP_SEEDS if s != MAIN_SEED)]


rule dsp:
    """The DSP cost table and the precision table (form x precision x regressor)."""
    input:
        src("dsp", "seeks", "plant", "rls", "estimators", "io"),
        loop=LOOP_FILE,
        model=model_file(),
    output:
        cost=DSP_TABLES[0],
        precision=DSP_TABLES[1],
    log:
        "results/logs/dsp.log",
    benchmark:
        "results/benchmarks/dsp.tsv"
    params:
        cfg=seek_params("adaptive_lpf_reset"),
        seeds=DSP_SEEDS,
        startup_seeks=config["sweeps"]["startup_seeks"],
    script:
        "../scripts/dsp.py"
