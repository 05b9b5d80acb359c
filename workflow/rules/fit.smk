# Section III-A, eq. (10): weighted least-squares fit of the 7th-order closed loop.


rule fit_model:
    """Weighted least-squares (Sanathanan-Koerner) fit of the 7-pole, 5-zero model."""
    input:
        src("fitting", "io"),
        frf="results/identification/frf.npz",
        paper="data/paper_model.json",
    output:
        model="results/model/fitted_model.json",
        table="results/tables/fitted_model.csv",
    params:
        fit=config["fit"],
    log:
        "results/logs/fit_model.log",
    benchmark:
        "results/benchmarks/fit_model.tsv"
    script:
        "../scripts/fit_model.py"
