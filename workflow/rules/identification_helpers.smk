# Input and params functions of the rules in identification.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def identification_config():
    """The identification keys a run uses; the seed is the {iseed} wildcard."""
    return study_params.identification_params(config)
