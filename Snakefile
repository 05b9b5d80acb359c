# Adaptive inverse control for settling performance (Rigney, Pao & Lawrence, ACC 2009):
# the whole study, from the synthetic servo track writer to the paper.
#
#   snakemake --cores all                 # everything
#   snakemake --cores all --configfile .test/config/config.yaml   # small test study
import os
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("9.0")
# the workflow's own directory: this file's, also when the workflow runs as a module
# of another one (workflow.basedir is then the calling workflow's)
ROOT = Path(str(workflow.current_basedir))
if not (ROOT / "src" / "adaptive_inverse").is_dir():
    # e.g. a module declared with github(...): the jobs import src/ from disk
    raise WorkflowError(
        f"the workflow's own src/ is not on disk under {workflow.current_basedir}: use it as a "
        "module from a local clone (module ...: snakefile: 'path/to/clone/Snakefile')"
    )
# the workflow's own package, for the DAG and (through PYTHONPATH, which comes
# before any installed copy) for every job's script
SRC = str(ROOT / "src")
sys.path.insert(0, SRC)
from adaptive_inverse.config.workflow_env import (  # noqa: E402
    compile_workflow_src,
    hash_params_without_pandas,
    use_workflow_src,
)
import snakemake.persistence  # noqa: E402

use_workflow_src(SRC)
if workflow.is_main_process:  # the jobs import src/ compiled, not from source each time
    compile_workflow_src(ROOT / "src" / "adaptive_inverse")
# the params are hashed without importing pandas (0.3 s of every start) unless one is pandas's
hash_params_without_pandas(snakemake.persistence)
from adaptive_inverse.pipeline.validation import (  # noqa: E402
    check_configfiles,
    check_consistency,
    check_environment,
    check_results,
    check_schema,
    load_loop,
    remember_truth_verdicts,
)
from adaptive_inverse.pipeline.scope import resolve  # noqa: E402
from adaptive_inverse.config.defaults import canonical_order  # noqa: E402
from adaptive_inverse.pipeline import warm  # noqa: E402

SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


# every problem at once, each named by its key with the allowed range; then defaults
check_configfiles(workflow.configfiles)  # a key given twice, which YAML resolves silently
check_environment()  # ADAPTIVE_INVERSE_COMPILED, which the jobs read; ADAPTIVE_INVERSE_WARM
check_schema(config, SCHEMA)
validate(config, str(SCHEMA), set_default=True)
# the closed loop (plant.model_file), checked; its sample time bounds every frequency
LOOP = load_loop(config, ROOT)
# the study on this loop: the paper's calibrated add-ons on eq. (10), a generic STW on
# another loop (plant.calibration); what was adapted and what stepped aside, for the paper
_resolved, SCOPE = resolve(config, LOOP)
# in the schema's key order, whatever order the config files gave: restating a default
# changes no rule's params
_resolved = canonical_order(_resolved)
config.clear()
config.update(_resolved)
if workflow.is_main_process:
    # the checks that involve several keys (every scenario's truth loop: about 3 s cold,
    # each distinct plant's verdict kept in .snakemake/ for the next DAG build), and
    # intermediates damaged behind Snakemake's back (e.g. truncated, mtime restored); a
    # job's own Snakemake (a cluster job, a run: step) has the config the main process checked
    remember_truth_verdicts(Path(".snakemake") / "adaptive_inverse" / "truth_verdicts.json")
    check_consistency(config, LOOP)
    check_results(Path("results"))
    # the warm worker (adaptive_inverse.pipeline.warm) is this run's own, started below
    os.environ.pop(warm.ENV_ADDRESS, None)

WARM_WORKER = {}


# A local run's jobs fork from one warm worker that has imported what they import
# (adaptive_inverse.pipeline.warm; ADAPTIVE_INVERSE_WARM=never turns it off); a cluster's
# jobs run on their own nodes as before.  Each job gives the same bytes either way.
onstart:
    if workflow.local_exec and not workflow.touch:
        WARM_WORKER["handle"] = warm.start(
            ROOT / "workflow" / "scripts",
            Path(".snakemake") / "adaptive_inverse" / "warm_worker.log",
        )


onsuccess:
    warm.stop(WARM_WORKER.pop("handle", None))


onerror:
    warm.stop(WARM_WORKER.pop("handle", None))


include: "workflow/rules/common.smk"
include: "workflow/rules/identification.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/seeks.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/fidelity.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/longrun.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/inverses.smk"
include: "workflow/rules/mechanism.smk"
include: "workflow/rules/population.smk"
include: "workflow/rules/loop_suite.smk"
include: "workflow/rules/dsp.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/report.smk"


# (the per-seed runs, fits and identifications are inputs of the tables below)
rule all:
    default_target: True
    input:
        rules.paper.output.html,
        rules.paper.output.pdf,
        rules.paper.output.claims,
        ALL_FIGURES,
        ALL_TABLES,
        FIDELITY_TABLE,
        SENSITIVITY_TABLE,
        LONGRUN_TABLE,
        SWEEP_TABLES,
        INVERSE_TABLE,
        NMP_TRACKING_TABLE,
        MECHANISM_TABLES,
        POPULATION_TABLE,
        LOOP_SUITE_TABLE,
        DSP_TABLES,
        REPORT_TABLES,
        expand("results/seeks/{variant}.csv", variant=VARIANTS),
