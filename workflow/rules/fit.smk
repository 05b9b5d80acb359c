# Section III-A, eq. (10): weighted least-squares fit of the closed loop
# (fit.n_poles poles, fit.n_zeros zeros; the paper: 7 and 5).


rule fit_model:
    """Weighted least-squares (Sanathanan-Koerner) fit of the closed-loop model."""
    input:
        src("stw.fitting", "stw.loop", "io"),
        frf="results/identification/seed{iseed}/frf.npz",
        loop=LOOP_FILE,
    output:
        model="results/model/seed{iseed}/fitted_model.json",
        table="results/model/seed{iseed}/fitted_model.csv",
    log:
        "results/logs/fit_model/seed{iseed}.log",
    benchmark:
        "results/benchmarks/fit_model/seed{iseed}.tsv"
    params:
        fit=config["fit"],
        normalise_dc=config["plant"]["normalise_dc"],
    script:
        "../scripts/fit_model.py"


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
