# Input and params functions of the rules in paper.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def study_config():
    """The config without the records for the report (BUILD_KEY, SCOPE_KEY): what the
    results depend on."""
    return {key: value for key, value in config.items() if key not in (BUILD_KEY, SCOPE_KEY)}
