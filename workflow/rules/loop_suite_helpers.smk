# Input and params functions of the rules in loop_suite.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def suite_loop_file(name):
    """A suite loop's model file: the entry's own, or the one built from its parameters."""
    entry = SUITE_LOOPS[name]
    if entry.built:
        return f"results/loop_suite/loops/{name}.json"
    return find_loop_file(entry.model_file, ROOT)


def suite_loop_params(wildcards):
    """What a built loop depends on: its entry's parameters, description and expectation."""
    entry = SUITE_LOOPS[wildcards.suite_loop]
    return {"build": entry.build, "description": entry.description, "expect": entry.expect}


def suite_run_inputs(wildcards):
    return {
        "code": src("pipeline.loop_suite", "pipeline.study", "io"),
        "loop": suite_loop_file(wildcards.suite_loop),
    }


def suite_run_params(wildcards):
    """What one loop's runs depend on: the run sections, the entry's fit keys, the seeds,
    the variants, the STW settings, the prefilter corners and the start-up length."""
    return {
        "base": sections(*SUITE_RUN_SECTIONS),
        "fit": SUITE_LOOPS[wildcards.suite_loop].fit,
        "seeds": SUITE["seeds"],
        "variants": SUITE["variants"],
        "stw_effects": [bool(on) for on in SUITE["stw_effects"]],
        "corners": list(SUITE_CORNERS.values()),
        "startup_seeks": config["sweeps"]["startup_seeks"],
    }
