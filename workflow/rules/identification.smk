# Section III-A: pseudo-random sinusoidal injection at 100 tracks, 1 track apart.


def identification_config():
    """The identification keys a run uses; the seed is the {iseed} wildcard."""
    return study_params.identification_params(config)


rule identify:
    """Identify the closed-loop frequency response of the synthetic STW at every track."""
    input:
        src("stw.identification", "stw.plant", "io"),
        loop=LOOP_FILE,
    output:
        "results/identification/seed{iseed}/frf.npz",
    log:
        "results/logs/identify/seed{iseed}.log",
    benchmark:
        "results/benchmarks/identify/seed{iseed}.tsv"
    params:
        plant=config["plant"],
        identification=identification_config(),
    script:
        "../scripts/identify.py"
