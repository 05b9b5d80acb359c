# Section III-A, eq. (10): weighted least-squares fit of the 7th-order closed loop.


rule fit_model:
    """Weighted least-squares (Sanathanan-Koerner) fit of the 7-pole, 5-zero model."""
    input:
        src("fitting", "io"),
        frf="results/identification/seed{iseed}/frf.npz",
        paper="data/paper_model.json",
    output:
        model="results/model/seed{iseed}/fitted_model.json",
        table="results/model/seed{iseed}/fitted_model.csv",
    params:
        fit=config["fit"],
    log:
        "results/logs/fit_model/seed{iseed}.log",
    benchmark:
        "results/benchmarks/fit_model/seed{iseed}.tsv"
    script:
        "../scripts/fit_model.py"


rule fitted_model_table:
    """The main fit next to eq. (10), as the study's table."""
    input:
        lambda wc: model_file().replace(".json", ".csv"),
    output:
        "results/tables/fitted_model.csv",
    log:
        "results/logs/fitted_model_table.log",
    benchmark:
        "results/benchmarks/fitted_model_table.tsv"
    shell:
        "cp {input} {output} 2> {log}"
