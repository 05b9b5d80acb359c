# What else was tried: the whole study under alternative settings.  Each
# scenario changes a few plant or rls keys; its identification and fit are one
# job for all scenarios (they depend on the plant keys only), its seek runs one
# job per variant (an rls or prefilter change reruns only the variants that use
# it), and one job turns the runs into the table.
from adaptive_inverse.config.variants import VARIANT_SECTIONS
from adaptive_inverse.pipeline.validation import BASE_SCENARIOS


def scenario_section(scenario, section):
    """A config section with a sensitivity scenario's overrides."""
    return study_params.scenario_section(config, scenario, section)


def sensitivity_fit_params(wildcards):
    """What the scenario fits depend on: each scenario's plant, the identification and the fit."""
    return {
        "plants": [scenario_section(sc, "plant") for sc in SCENARIOS],
        "identifications": [scenario_section(sc, "identification") for sc in SCENARIOS],
        "names": [sc["name"] for sc in SCENARIOS],
        **sections("fit"),
    }


def sensitivity_runs(variant):
    """The run files of one variant over every scenario and sensitivity seed."""
    return [
        f"results/sensitivity/{variant}/scenario{k}_seed{s}.npz"
        for k in range(len(SCENARIOS))
        for s in SENSITIVITY_SEEDS
    ]


def sensitivity_run_inputs(wildcards):
    # every run reads its scenario's fit: the fixed inverse, the structure monitor's reference
    return {
        "code": src("stw.seeks", "stw.plant", "io"),
        "loop": LOOP_FILE,
        "fits": "results/sensitivity/fits.json",
    }


def sensitivity_run_params(wildcards):
    """Per scenario, the sections the variant's runs use (with the scenario's overrides)."""
    variant = wildcards.anyvariant
    used = ("plant", *VARIANT_SECTIONS[variant])
    return {
        "variant": variant,
        "seeds": SENSITIVITY_SEEDS,
        "scenarios": [{sec: scenario_section(sc, sec) for sec in used} for sc in SCENARIOS],
        "sections": sections("trajectory", "inverse", "settling", *VARIANT_SECTIONS[variant]),
        "seeks": seek_config(),
        "fit": model_orders(),
    }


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
        src("studies.fidelity", "stw.seeks", "stw.loop", "config.params", "io"),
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
