# The loop suite (config loop_suite): the study's seek runs on other closed loops, each with
# and without the paper drive's STW effects.  One job builds each loop from its physical
# parameters, one job per loop and prefilter corner runs every seed and variant without and
# with the STW effects, one job makes the table, adaptive_safe's check against the fixed
# inverse and Fig. S10.
from adaptive_inverse.pipeline.loop_suite import RUN_SECTIONS as SUITE_RUN_SECTIONS
from adaptive_inverse.pipeline.loop_suite import STW_NAMES, corner_label, selected_loops
from adaptive_inverse.stw.loop import find_loop_file


include: "loop_suite_helpers.smk"


SUITE = config["loop_suite"]
# the file's loops, checked before any job (a ConfigError naming loop_suite.file or .loops)
SUITE_FILE, SUITE_LOOPS, SUITE_NAMES = selected_loops(SUITE, ROOT)
SUITE_STW = [STW_NAMES[bool(on)] for on in SUITE["stw_effects"]]
SUITE_CORNERS = {corner_label(c): c for c in SUITE["corners"]}
LOOP_SUITE_TABLE = "results/tables/loop_suite.csv"
LOOP_SUITE_CHECK = "results/tables/loop_suite_check.csv"


wildcard_constraints:
    suite_loop="|".join(SUITE_NAMES) or "none",


rule loop_suite_loop:
    """One loop of the suite built from its physical parameters (data/loop_suite.yaml)."""
    input:
        src("pipeline.loop_suite", "stw.hdd_loop", "stw.loop"),
    output:
        "results/loop_suite/loops/{suite_loop}.json",
    log:
        "results/logs/loop_suite/loops/{suite_loop}.log",
    benchmark:
        "results/benchmarks/loop_suite/loops/{suite_loop}.tsv"
    params:
        entry=suite_loop_params,
    script:
        "../scripts/loop_suite_loop.py"


rule loop_suite_run:
    """Every seed and variant of the suite on one loop at every prefilter corner, without and
    with the STW effects: one batch of drives, one table per corner and STW setting (all of
    them read the same config, so one job reruns exactly when any would)."""
    input:
        unpack(suite_run_inputs),
    output:
        expand(
            "results/loop_suite/runs/{{suite_loop}}/{stw}/{corner}.csv",
            corner=SUITE_CORNERS,
            stw=SUITE_STW,
        ),
    log:
        "results/logs/loop_suite/runs/{suite_loop}.log",
    benchmark:
        "results/benchmarks/loop_suite/runs/{suite_loop}.tsv"
    params:
        cfg=suite_run_params,
    script:
        "../scripts/loop_suite_run.py"


rule loop_suite:
    """The loop suite's table, adaptive_safe's check against the fixed inverse, Fig. S10."""
    input:
        code=src("pipeline.loop_suite", "plots.figures", "io"),
        runs=expand(
            "results/loop_suite/runs/{suite_loop}/{stw}/{corner}.csv",
            suite_loop=SUITE_NAMES,
            stw=SUITE_STW,
            corner=SUITE_CORNERS,
        ),
        loops=[suite_loop_file(name) for name in SUITE_NAMES],
    output:
        table=LOOP_SUITE_TABLE,
        check=LOOP_SUITE_CHECK,
        pdf="results/figures/figS10_loop_suite.pdf",
        png=figure_report("results/figures/figS10_loop_suite.png"),
    log:
        "results/logs/loop_suite/table.log",
    benchmark:
        "results/benchmarks/loop_suite/table.tsv"
    params:
        caption=FIGURE["figS10_loop_suite"].caption_for(config),
        names=SUITE_NAMES,
        stw=SUITE_STW,
        corners=list(SUITE_CORNERS),
        seeds=SUITE["seeds"],
        variants=SUITE["variants"],
        descriptions=[SUITE_LOOPS[name].description for name in SUITE_NAMES],
        slack=SUITE["slack"],
        main_corner=next(iter(SUITE_CORNERS)),
    script:
        "../scripts/loop_suite_table.py"
