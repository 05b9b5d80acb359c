# Input and params functions of the rules in seeks.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def main_run(wildcards):
    """The main run (main noise seed, main identification) of ``{anyvariant}``."""
    return seek_run(wildcards.anyvariant)


def seed_wildcard(wildcards):
    return [int(wildcards.seed)]


def adaptive_seek_params(wildcards):
    return seek_params(wildcards.variant)
