# Input and params functions of the rules in sensitivity.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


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
        "code": src("stw.many", "stw.plant", "stw.run_config", "stw.run_files", "io"),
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
