# Sections III-B, IV, V: 1000 consecutive single-track seeks per variant.


rule seek_run:
    """Run the seeks of one adaptive variant with one noise seed on the synthetic STW."""
    input:
        src("seeks", "plant", "io"),
        loop=LOOP_FILE,
    output:
        "results/seeks/{variant}/seed{seed}.npz",
    params:
        cfg=adaptive_seek_params,
    log:
        "results/logs/seek_run/{variant}_seed{seed}.log",
    benchmark:
        "results/benchmarks/seek_run/{variant}_seed{seed}.tsv"
    script:
        "../scripts/seek_run.py"


rule seek_run_nonadaptive:
    """Run the seeks with the fixed inverse of the model fitted to identification {iseed}."""
    input:
        src("seeks", "plant", "io"),
        loop=LOOP_FILE,
        model="results/model/seed{iseed}/fitted_model.json",
    output:
        "results/seeks/nonadaptive/id{iseed}/seed{seed}.npz",
    params:
        cfg=seek_params("nonadaptive"),
    log:
        "results/logs/seek_run/nonadaptive_id{iseed}_seed{seed}.log",
    benchmark:
        "results/benchmarks/seek_run/nonadaptive_id{iseed}_seed{seed}.tsv"
    script:
        "../scripts/seek_run.py"


rule seek_table:
    """Per-seek results of the main run of a variant as CSV."""
    input:
        src("seeks", "io"),
        run=main_run,
    output:
        "results/seeks/{anyvariant}.csv",
    log:
        "results/logs/seek_table/{anyvariant}.log",
    benchmark:
        "results/benchmarks/seek_table/{anyvariant}.tsv"
    script:
        "../scripts/seek_table.py"
