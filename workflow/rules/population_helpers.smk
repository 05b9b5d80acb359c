# Input and params functions of the rules in population.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def population_chunk_inputs(wildcards):
    """The code and the loop; the nominal drive's fitted model for the nonadaptive runs."""
    inputs = {
        "code": src(
            "stw.batched", "studies.population", "stw.seeks", "stw.plant", "stw.run_config", "io"
        ),
        "loop": LOOP_FILE,
    }
    if wildcards.popvariant == "nonadaptive":
        inputs["model"] = model_file()
    return inputs


def population_chunk_params(wildcards):
    """What one chunk's drives depend on: the run's keys, the drive draws and noise seeds,
    its drives (not n_drives: more drives leave the full chunks as they are)."""
    first, stop = POP_CHUNK_BOUNDS[int(wildcards.chunk)]
    return {
        "run": study_params.seek_params(config, wildcards.popvariant),
        "population": {k: POP[k] for k in ("seed", "noise_seed", "spread")},
        "first": first,
        "stop": stop,
    }


def population_table_params():
    """The table's keys; the start-up is the sweeps' (sweeps.startup_seeks)."""
    return {
        **{k: POP[k] for k in ("n_drives", "variants", "tracks_per_surface")},
        "startup_seeks": config["sweeps"]["startup_seeks"],
    }
