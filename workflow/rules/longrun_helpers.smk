# Input and params functions of the rules in longrun.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def longrun_params(wildcards):
    """A long run: its variant's sections, longrun.n_seeks, and the leak for the remedy run."""
    variant = wildcards.longrun.removesuffix("_leak")
    params = seek_params(variant)
    params["seeks"] = {**params["seeks"], "n_seeks": config["longrun"]["n_seeks"]}
    params["label"] = wildcards.longrun
    params["seed"] = MAIN_SEED
    if wildcards.longrun.endswith("_leak"):
        params["rls"] = {**params["rls"], "leak": config["longrun"]["leak"]}
    return params
