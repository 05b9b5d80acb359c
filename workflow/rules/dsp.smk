# On a drive's DSP: the adaptive inverse's arithmetic counted per sample and per seek
# (adaptive_inverse.studies.dsp), and its RLS and stored inverse in float64, float32 and fixed point,
# in every form and both regressor units (the paper's final scheme, adaptive_lpf_reset).

DSP_TABLES = [
    "results/tables/dsp_cost.csv",
    "results/tables/dsp_precision.csv",
    "results/tables/dsp_extensions.csv",
]
# the main seed and the sweeps' seeds
DSP_SEEDS = [MAIN_SEED, *(s for s in SWEEP_SEEDS if s != MAIN_SEED)]
DSP_REGRESSORS = ["absolute", "relative"]
# Table D4's variants (adaptive_inverse.studies.dsp.EXTENSION_VARIANTS)
DSP_EXTENSIONS = ["adaptive_lpf_reset", "adaptive_fixed_covariance", "adaptive_online_d"]


rule dsp_precision:
    """Form x precision for one regressor unit (one job per unit: the runs are independent)."""
    input:
        src(
            "studies.dsp",
            "method.fixed_point",
            "stw.seeks",
            "stw.plant",
            "method.rls",
            "method.estimators",
            "io",
        ),
        loop=LOOP_FILE,
        model=model_file(),
    output:
        "results/dsp/precision_{regressor}.csv",
    log:
        "results/logs/dsp_precision_{regressor}.log",
    benchmark:
        "results/benchmarks/dsp_precision_{regressor}.tsv"
    wildcard_constraints:
        regressor="|".join(DSP_REGRESSORS),
    params:
        cfg=seek_params("adaptive_lpf_reset"),
        seeds=DSP_SEEDS,
        startup_seeks=config["sweeps"]["startup_seeks"],
    script:
        "../scripts/dsp_precision.py"


rule dsp:
    """The DSP cost table, and the precision table of both regressor units."""
    input:
        src("studies.dsp", "method.inversion", "io"),
        model=model_file(),
        precision=expand(rules.dsp_precision.output, regressor=DSP_REGRESSORS),
    output:
        cost=DSP_TABLES[0],
        precision=DSP_TABLES[1],
    log:
        "results/logs/dsp.log",
    benchmark:
        "results/benchmarks/dsp.tsv"
    params:
        cfg=seek_params("adaptive_online_d"),
    script:
        "../scripts/dsp.py"


rule dsp_extensions:
    """Table D4: the paper's final scheme and its two extensions (fixed covariance, on-line d)
    on the loop, with their per-seek cycles."""
    input:
        src("studies.dsp", "stw.seeks", "method.inversion", "io"),
        loop=LOOP_FILE,
        model=model_file(),
    output:
        "results/tables/dsp_extensions.csv",
    log:
        "results/logs/dsp_extensions.log",
    benchmark:
        "results/benchmarks/dsp_extensions.tsv"
    params:
        cfgs={v: seek_params(v) for v in DSP_EXTENSIONS},
        seeds=DSP_SEEDS,
        startup_seeks=config["sweeps"]["startup_seeks"],
    script:
        "../scripts/dsp_extensions.py"
