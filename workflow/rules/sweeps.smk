# Parameter sweeps (config sweeps.studies): one key over a list of values, each value one
# job running the variants that read the key on the sweep seeds, then one table and one
# figure per sweep.  A changed value reruns only its own point and what summarises it.
from adaptive_inverse.config.catalogue import sweep_caption as _sweep_caption
from adaptive_inverse.studies.sweeps import override, swept_variants, value_label


include: "sweeps_helpers.smk"


SWEEPS = {study["name"]: study for study in config["sweeps"]["studies"]}
SWEEP_SEEDS = [int(s) for s in config["sweeps"]["seeds"]]
SWEEP_TABLES = [f"results/tables/sweeps/{name}.csv" for name in SWEEPS]
SWEEP_FIGURES = [f for name in SWEEPS for f in figure_files(f"sweeps/{name}")]


wildcard_constraints:
    sweep="|".join(SWEEPS) or "none",
    value=r"[A-Za-z0-9_.\-]+",


rule sweep_point:
    """One value of one sweep: the variants that read the key, on every sweep seed."""
    input:
        src("stw.many", "stw.plant", "studies.sweeps", "stw.run_config", "io"),
        loop=LOOP_FILE,
        model=model_file(),  # the fixed inverse, the monitor's reference: the main fit
    output:
        "results/sweeps/{sweep}/{value}.csv",
    log:
        "results/logs/sweeps/{sweep}/{value}.log",
    benchmark:
        "results/benchmarks/sweeps/{sweep}/{value}.tsv"
    params:
        point=sweep_point_params,
    script:
        "../scripts/sweep_point.py"


rule sweep_table:
    """A sweep's table and figure: t_s against the value, start-up and steady state."""
    input:
        src("studies.sweeps", "plots.figures", "io"),
        points=sweep_point_files,
    output:
        table="results/tables/sweeps/{sweep}.csv",
        pdf="results/figures/sweeps/{sweep}.pdf",
        png=report(
            "results/figures/sweeps/{sweep}.png",
            caption="../report/figure.rst",
            category="5. Sweeps",
            labels={"sweep": "{sweep}"},
        ),
    log:
        "results/logs/sweeps/{sweep}/table.log",
    benchmark:
        "results/benchmarks/sweeps/{sweep}/table.tsv"
    params:
        sweep=sweep_table_params,
        caption=sweep_caption,
    script:
        "../scripts/sweep_table.py"
