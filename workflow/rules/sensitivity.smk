# What else was tried: the whole study under alternative settings.  Each
# scenario changes a few plant or rls keys; its identification and fit are one
# job for all scenarios (they depend on the plant keys only), its seek runs one
# job per variant (an rls or prefilter change reruns only the variants that use
# it), and one job turns the runs into the table.
from adaptive_inverse.config.variants import VARIANT_SECTIONS
from adaptive_inverse.pipeline.validation import BASE_SCENARIOS


include: "sensitivity_helpers.smk"


SENSITIVITY_TABLE = "results/tables/sensitivity.csv"
# the first row is the config itself: the calibrated STW on the paper's calibration
BASE_SCENARIO = BASE_SCENARIOS[0] if SCOPE.calibration == "paper" else BASE_SCENARIOS[1]
SCENARIOS = [{"name": BASE_SCENARIO}, *config["sensitivity"]["scenarios"]]
SENSITIVITY_SEEDS = [int(s) for s in config["sensitivity"]["seeds"]]


rule sensitivity_fits:
    """Identification and fit of every scenario's plant."""
    input:
        src("studies.fidelity", "stw.fitting", "stw.identification", "stw.plant", "io"),
        loop=LOOP_FILE,
    output:
        "results/sensitivity/fits.json",
    log:
        "results/logs/sensitivity/fits.log",
    benchmark:
        "results/benchmarks/sensitivity/fits.tsv"
    params:
        cfg=sensitivity_fit_params,
    script:
        "../scripts/sensitivity_fits.py"


rule sensitivity_runs:
    """Every scenario's seek runs of one variant (the sensitivity seeds)."""
    input:
        unpack(sensitivity_run_inputs),
    output:
        sensitivity_runs("{anyvariant}"),
    log:
        "results/logs/sensitivity/{anyvariant}.log",
    benchmark:
        "results/benchmarks/sensitivity/{anyvariant}.tsv"
    params:
        cfg=sensitivity_run_params,
    script:
        "../scripts/sensitivity_runs.py"


rule sensitivity:
    """The sensitivity table: the paper's behaviours under each scenario, means over the seeds."""
    input:
        src(
            "studies.fidelity",
            "stw.seeks",
            "stw.loop",
            "config.params",
            "stw.run_config",
            "stw.run_files",
            "io",
        ),
        fits="results/sensitivity/fits.json",
        runs=[run for v in VARIANTS for run in sensitivity_runs(v)],
        loop=LOOP_FILE,
    output:
        table=SENSITIVITY_TABLE,
    log:
        "results/logs/sensitivity/table.log",
    benchmark:
        "results/benchmarks/sensitivity/table.tsv"
    params:
        scenarios=SCENARIOS,
        seeds=SENSITIVITY_SEEDS,
        variants=VARIANTS,
        window=config["settling"]["window"],
        periods=[{**config["plant"], **sc.get("plant", {})}["encoder_period"] for sc in SCENARIOS],
        settings=settings_params(),
        normalise_dc=config["plant"]["normalise_dc"],
        startup_seeks=config["sweeps"]["startup_seeks"],
    script:
        "../scripts/sensitivity.py"
