# Sections III-B, IV, V: 1000 consecutive single-track seeks per variant.


rule seek_run:
    """Run the seeks of one variant with one noise seed on the synthetic STW."""
    input:
        unpack(seek_inputs),
    output:
        "results/seeks/{variant}/seed{seed}.npz",
    params:
        cfg=seek_params,
    log:
        "results/logs/seek_run/{variant}_seed{seed}.log",
    benchmark:
        "results/benchmarks/seek_run/{variant}_seed{seed}.tsv"
    script:
        "../scripts/seek_run.py"


rule seek_table:
    """Per-seek results of the main run of a variant as CSV."""
    input:
        src("seeks", "io"),
        run=seek_run("{variant}"),
    output:
        "results/seeks/{variant}.csv",
    log:
        "results/logs/seek_table/{variant}.log",
    benchmark:
        "results/benchmarks/seek_table/{variant}.tsv"
    script:
        "../scripts/seek_table.py"
