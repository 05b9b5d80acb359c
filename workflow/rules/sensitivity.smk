# What else was tried: the whole study under alternative settings.

SENSITIVITY_TABLE = "results/tables/sensitivity.csv"


rule sensitivity:
    """Each scenario of the config through identification, fit and the four variants."""
    input:
        src("fidelity", "fitting", "identification", "seeks", "io"),
        loop=LOOP_FILE,
    output:
        table=SENSITIVITY_TABLE,
    params:
        cfg=scenario_params,
    log:
        "results/logs/sensitivity.log",
    benchmark:
        "results/benchmarks/sensitivity.tsv"
    script:
        "../scripts/sensitivity.py"
