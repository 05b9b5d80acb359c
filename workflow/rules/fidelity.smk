# The paper's behaviours as metrics, each the mean over several noise seeds
# (seek noise and identification noise), checked against its acceptance band.

FIDELITY_TABLE = "results/tables/fidelity.csv"


rule fidelity:
    """Fidelity table: every behaviour of the paper over the fidelity seeds."""
    input:
        src("studies.fidelity", "stw.seeks", "stw.loop", "stw.run_config", "stw.run_files", "io"),
        # each fidelity seed: its own identification, fit and seek noise
        runs=[run for seed in fidelity_files() for run in seed["runs"].values()],
        models=[seed["model"] for seed in fidelity_files()],
        targets=workflow_file("data/fidelity_targets.csv"),
        loop=LOOP_FILE,
    output:
        table=FIDELITY_TABLE,
        per_seed="results/tables/fidelity_per_seed.csv",
    log:
        "results/logs/fidelity.log",
    benchmark:
        "results/benchmarks/fidelity.tsv"
    params:
        files=fidelity_files(),
        variants=VARIANTS,
        settings=settings_params(),
        normalise_dc=config["plant"]["normalise_dc"],
        encoder_period=config["plant"]["encoder_period"],
        startup_seeks=config["sweeps"]["startup_seeks"],
        not_applicable=SCOPE.stepped_aside("fidelity"),
    script:
        "../scripts/fidelity.py"
