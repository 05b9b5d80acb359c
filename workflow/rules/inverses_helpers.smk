# Input and params functions of the rules in inverses.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def sweep_of(key):
    """The name of the first sweep of ``key`` in sweeps.studies, or None."""
    return next((name for name, study in SWEEPS.items() if study["key"] == key), None)


def inverse_comparison_inputs(wildcards):
    """The fitted model and, where configured, the inverse.method and taylor_order sweeps."""
    inputs = {
        "code": src("plots.inverse_figures", "stw.seeks", "stw.run_config", "io"),
        "model": model_file(),
    }
    for name, key in (("method_sweep", "inverse.method"), ("order_sweep", "inverse.taylor_order")):
        sweep = sweep_of(key)
        if sweep is not None:
            inputs[name] = f"results/tables/sweeps/{sweep}.csv"
    return inputs
