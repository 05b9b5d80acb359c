# What else was tried: the whole study under alternative settings.

SENSITIVITY_TABLE = "results/tables/sensitivity.csv"


rule sensitivity:
    """Each scenario of the config through identification, fit and the four variants."""
    input:
        src("fidelity", "fitting", "identification", "seeks", "io"),
        "data/paper_model.json",
    output:
        table=SENSITIVITY_TABLE,
    params:
        cfg=lambda wc: {
            **sections("plant", "identification", "fit", "trajectory", "inverse", "settling", "rls",
                       "prefilter", "covariance_reset", "sensitivity"),
            "seeks": seek_config(),
            "variants": VARIANTS,
        },
    log:
        "results/logs/sensitivity.log",
    benchmark:
        "results/benchmarks/sensitivity.tsv"
    script:
        "../scripts/sensitivity.py"
