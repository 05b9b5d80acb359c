# Input and params functions of the rules in sweeps.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def sweep_points(sweep):
    """The point files of one sweep, in the order of its values."""
    return [f"results/sweeps/{sweep}/{value_label(v)}.csv" for v in SWEEPS[sweep]["values"]]


def sweep_point_params(wildcards):
    """One point: the key set to this value, each variant's run parameters, the seeds."""
    study = SWEEPS[wildcards.sweep]
    values = {value_label(v): v for v in study["values"]}
    merged = override(config, study["key"], values[wildcards.value])
    return {
        "key": study["key"],
        "value": values[wildcards.value],
        "seeds": SWEEP_SEEDS,
        "runs": [
            study_params.seek_params(merged, v) for v in swept_variants(study["key"], VARIANTS)
        ],
    }


def sweep_point_files(wildcards):
    return sweep_points(wildcards.sweep)


def sweep_caption(wildcards):
    return _sweep_caption(SWEEPS[wildcards.sweep]["key"], wildcards.sweep)


def sweep_table_params(wildcards):
    study = SWEEPS[wildcards.sweep]
    return {
        "key": study["key"],
        "labels": [value_label(v) for v in study["values"]],
        "values": study["values"],
        "startup_seeks": config["sweeps"]["startup_seeks"],
        # what each point holds, checked when it is read (a truncated point is refused)
        "variants": swept_variants(study["key"], VARIANTS),
        "seeds": SWEEP_SEEDS,
        "n_seeks": config["seeks"]["n_seeks"],
    }
