# Section III-A: pseudo-random sinusoidal injection at 100 tracks, 1 track apart.


include: "identification_helpers.smk"


rule identify:
    """Identify the closed-loop frequency response of the synthetic STW at every track (the
    main seed; the fidelity seeds' are rule fidelity_models')."""
    input:
        src("pipeline.models", "stw.plant", "io"),
        loop=LOOP_FILE,
    output:
        "results/identification/seed{iseed}/frf.npz",
    log:
        "results/logs/identify/seed{iseed}.log",
    benchmark:
        "results/benchmarks/identify/seed{iseed}.tsv"
    wildcard_constraints:
        iseed=str(ID_SEED),
    params:
        plant=config["plant"],
        identification=identification_config(),
    script:
        "../scripts/identify.py"
