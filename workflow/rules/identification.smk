# Section III-A: pseudo-random sinusoidal injection at 100 tracks, 1 track apart.


include: "identification_helpers.smk"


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
