# Parameter sweeps (config sweeps.studies): one key over a list of values, each value one
# job running the variants that read the key on the sweep seeds, then one table and one
# figure per sweep.  A changed value reruns only its own point and what summarises it.
from adaptive_inverse.config.catalogue import sweep_caption as _sweep_caption
from adaptive_inverse.studies.sweeps import override, swept_variants, value_label

SWEEPS = {study["name"]: study for study in config["sweeps"]["studies"]}
SWEEP_SEEDS = [int(s) for s in config["sweeps"]["seeds"]]
SWEEP_TABLES = [f"results/tables/sweeps/{name}.csv" for name in SWEEPS]
SWEEP_FIGURES = [f for name in SWEEPS for f in figure_files(f"sweeps/{name}")]


def sweep_points(sweep):
    """The point files of one sweep, in the order of its values."""
    return [f"results/sweeps/{sweep}/{value_label(v)}.csv" for v in SWEEPS[sweep]["values"]]


def sweep_point_params(wildcards):
    """One point: the key set to this value, each variant's run parameters, the seeds."""
    study = SWEEPS[wildcards.sweep]
    values = {value_label(v): v for v in study["values"]}
    merged = override(config, study["key"], values[wildcards.value])
    return {
        "key": study["key"],
        "value": values[wildcards.value],
        "seeds": SWEEP_SEEDS,
        "runs": [
            study_params.seek_params(merged, v) for v in swept_variants(study["key"], VARIANTS)
        ],
    }


def sweep_point_files(wildcards):
    return sweep_points(wildcards.sweep)


def sweep_caption(wildcards):
    return _sweep_caption(SWEEPS[wildcards.sweep]["key"], wildcards.sweep)


def sweep_table_params(wildcards):
    study = SWEEPS[wildcards.sweep]
    return {
        "key": study["key"],
        "labels": [value_label(v) for v in study["values"]],
        "values": study["values"],
        "startup_seeks": config["sweeps"]["startup_seeks"],
        # what each point holds, checked when it is read (a truncated point is refused)
        "variants": swept_variants(study["key"], VARIANTS),
        "seeds": SWEEP_SEEDS,
        "n_seeks": config["seeks"]["n_seeks"],
    }


wildcard_constraints:
    sweep="|".join(SWEEPS) or "none",
    value=r"[A-Za-z0-9_.\-]+",


rule sweep_point:
    """One value of one sweep: the variants that read the key, on every sweep seed."""
    input:
        src("stw.seeks", "stw.plant", "studies.sweeps", "io"),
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
