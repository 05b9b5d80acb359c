# Sections III-B, IV, V: 1000 consecutive single-track seeks per variant.
# One job runs every noise seed of an adaptive variant (the main one and the
# fidelity seeds: they share every parameter, so they rerun together anyway);
# the nonadaptive runs are split by the fit they use.


include: "seeks_helpers.smk"


rule seek_runs:
    """All runs of one adaptive variant: the main noise seed and the fidelity seeds (each
    with its identification's fit: the structure monitor's reference, adaptive_safe's
    fallback)."""
    input:
        src("stw.many", "stw.plant", "stw.run_config", "stw.run_files", "io"),
        loop=LOOP_FILE,
        models=[model_file(), *[model_file(s) for s in FIDELITY_SEEDS]],
    output:
        seek_run("{variant}"),
        [fidelity_run("{variant}", s) for s in FIDELITY_SEEDS],
    log:
        "results/logs/seek_runs/{variant}.log",
    benchmark:
        "results/benchmarks/seek_runs/{variant}.tsv"
    params:
        cfg=adaptive_seek_params,
        seeds=[MAIN_SEED, *FIDELITY_SEEDS],
    script:
        "../scripts/seek_run.py"


rule seek_run_nonadaptive:
    """The main run with the fixed inverse of the model fitted to identification {iseed}."""
    input:
        src("stw.many", "stw.plant", "stw.run_config", "stw.run_files", "io"),
        loop=LOOP_FILE,
        models="results/model/seed{iseed}/fitted_model.json",
    output:
        "results/seeks/nonadaptive/id{iseed}/seed{seed}.npz",
    log:
        "results/logs/seek_run/nonadaptive_id{iseed}_seed{seed}.log",
    benchmark:
        "results/benchmarks/seek_run/nonadaptive_id{iseed}_seed{seed}.tsv"
    params:
        cfg=seek_params("nonadaptive"),
        seeds=seed_wildcard,
    script:
        "../scripts/seek_run.py"


rule fidelity_runs_nonadaptive:
    """The fidelity seeds' nonadaptive runs, each with the fit of its own identification."""
    input:
        src("stw.many", "stw.plant", "stw.run_config", "stw.run_files", "io"),
        loop=LOOP_FILE,
        models=[model_file(s) for s in FIDELITY_SEEDS],
    output:
        [fidelity_run("nonadaptive", s) for s in FIDELITY_SEEDS],
    log:
        "results/logs/seek_runs/nonadaptive_fidelity.log",
    benchmark:
        "results/benchmarks/seek_runs/nonadaptive_fidelity.tsv"
    params:
        cfg=seek_params("nonadaptive"),
        seeds=FIDELITY_SEEDS,
    script:
        "../scripts/seek_run.py"


rule seek_table:
    """Per-seek results of the main run of a variant as CSV."""
    input:
        src("stw.seeks", "stw.run_files", "io"),
        run=main_run,
    output:
        "results/seeks/{anyvariant}.csv",
    log:
        "results/logs/seek_table/{anyvariant}.log",
    benchmark:
        "results/benchmarks/seek_table/{anyvariant}.tsv"
    script:
        "../scripts/seek_table.py"
