# Section III-A, eq. (10): weighted least-squares fit of the closed loop
# (fit.n_poles poles, fit.n_zeros zeros; the paper: 7 and 5).


rule fit_model:
    """Weighted least-squares (Sanathanan-Koerner) fit of the closed-loop model (the main
    seed; the fidelity seeds' are rule fidelity_models')."""
    input:
        src("pipeline.models", "io"),
        frf="results/identification/seed{iseed}/frf.npz",
        loop=LOOP_FILE,
    output:
        model="results/model/seed{iseed}/fitted_model.json",
        table="results/model/seed{iseed}/fitted_model.csv",
    log:
        "results/logs/fit_model/seed{iseed}.log",
    benchmark:
        "results/benchmarks/fit_model/seed{iseed}.tsv"
    wildcard_constraints:
        iseed=str(ID_SEED),
    params:
        fit=config["fit"],
        normalise_dc=config["plant"]["normalise_dc"],
    script:
        "../scripts/fit_model.py"


if FIDELITY_ID_SEEDS:

    rule fidelity_models:
        """The identification and fit of every fidelity seed in one job: each takes less than
        a job's start-up, and all read the same sections (a changed identification or fit
        key reruns every seed's either way)."""
        input:
            src("pipeline.models", "stw.plant", "io"),
            loop=LOOP_FILE,
        output:
            frfs=[f"results/identification/seed{s}/frf.npz" for s in FIDELITY_ID_SEEDS],
            models=[model_file(s) for s in FIDELITY_ID_SEEDS],
            tables=[model_file(s).replace(".json", ".csv") for s in FIDELITY_ID_SEEDS],
        log:
            "results/logs/fidelity_models.log",
        benchmark:
            "results/benchmarks/fidelity_models.tsv"
        params:
            seeds=FIDELITY_ID_SEEDS,
            plant=config["plant"],
            identification=identification_config(),
            fit=config["fit"],
            normalise_dc=config["plant"]["normalise_dc"],
        script:
            "../scripts/fidelity_models.py"


rule fitted_model_table:
    """The main fit next to eq. (10), as the study's table."""
    input:
        model_file().replace(".json", ".csv"),
    output:
        "results/tables/fitted_model.csv",
    log:
        "results/logs/fitted_model_table.log",
    benchmark:
        "results/benchmarks/fitted_model_table.tsv"
    shell:
        "cp {input} {output} 2> {log}"
