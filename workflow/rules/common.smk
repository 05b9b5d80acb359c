# What two or more rule files use (config sections for params, source dependencies for
# inputs (src), the per-seed files, and the report's figure items).  A helper of one rule
# file is in <that file>_helpers.smk, which the file includes (Snakemake's lint wants no
# function next to rules); the figures' and tables' metadata is adaptive_inverse.config.catalogue.
from pathlib import Path

from adaptive_inverse.config import params as study_params
from adaptive_inverse.config.catalogue import FIGURE, figure_number
from adaptive_inverse.config.version import version_info
from adaptive_inverse.config.workflow_env import SourceFiles
from adaptive_inverse.pipeline.report import scope_as_text
from adaptive_inverse.stw.loop import find_loop_file

PACKAGE = ROOT / "src" / "adaptive_inverse"
VARIANTS = list(config["seeks"]["variants"])
ADAPTIVE_VARIANTS = [v for v in VARIANTS if v != "nonadaptive"]
MAIN_SEED = int(config["seeks"]["seed"])
ID_SEED = int(config["identification"]["seed"])
FIDELITY_SEEDS = [int(s) for s in config["fidelity"]["seeds"]]
# the fidelity seeds identified and fitted by rule fidelity_models (the main seed's are rule
# identify's and fit_model's)
FIDELITY_ID_SEEDS = [s for s in FIDELITY_SEEDS if s != ID_SEED]
# the closed loop the synthetic STW is built on: an input of every rule that simulates it
# (a relative path: the working directory's file, else the one shipped with the workflow)
LOOP_FILE = find_loop_file(config["plant"]["model_file"], ROOT)
# the build the report's description names (workflow/report/workflow.rst, whose only context
# is the config): this workflow's version and git commit, read at every run.  No rule's params
# hold it (rule config_used writes study_config()), so a new commit alone reruns nothing.
BUILD_KEY = "_build"
if workflow.is_main_process:  # a job's own Snakemake writes no report: no git calls there
    config[BUILD_KEY] = version_info(ROOT)
# and what the study is on this loop (the Snakefile's SCOPE), for the same description
SCOPE_KEY = "_scope"
config[SCOPE_KEY] = scope_as_text(SCOPE.to_json())  # a user's loop name: text


def workflow_file(rel):
    """A file of the workflow itself (code, data, paper source) as the rules name it.

    Relative to the working directory when the workflow runs in its own
    directory, absolute when it runs as a module of another workflow."""
    path = ROOT / rel
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


wildcard_constraints:
    variant="|".join(ADAPTIVE_VARIANTS) or "none",
    anyvariant="|".join(VARIANTS),
    seed=r"\d+",
    iseed=r"\d+",


#: src("stw.seeks", "io"): the package source a rule's script runs, with all it imports
src = SourceFiles(PACKAGE, name=lambda path: workflow_file(path.relative_to(ROOT)))


def sections(*names):
    """Config sections as plain dicts, for params: (tracked by Snakemake)."""
    return study_params.sections(config, *names)


def seek_config():
    """The seek-run keys every run uses (not the variant list or the seed)."""
    return study_params.seek_config(config)


def model_orders():
    """The model orders n, m: of the fit and of the RLS estimate."""
    return study_params.model_orders(config)


def settings_params():
    """What the runs' SeekSettings read, for the steps that compute the ideal response."""
    return study_params.settings_params(config)


def seek_run(variant, seed=MAIN_SEED, iseed=ID_SEED):
    """A run's file.  The nonadaptive run's path names the identification (and
    fit) its fixed inverse comes from; the adaptive runs use the main fit (the structure
    monitor's reference, adaptive_safe's fallback), an input of their rule."""
    if variant == "nonadaptive":
        return f"results/seeks/nonadaptive/id{iseed}/seed{seed}.npz"
    return f"results/seeks/{variant}/seed{seed}.npz"


def fidelity_run(variant, seed):
    """A fidelity run: noise seed ``seed``; the nonadaptive one uses the fit of identification ``seed``."""
    if variant == "nonadaptive":
        return f"results/fidelity/nonadaptive/id{seed}_seed{seed}.npz"
    return f"results/fidelity/{variant}/seed{seed}.npz"


def fidelity_files():
    """Per fidelity seed, its fitted model and its run of every variant (the paths named above)."""
    return [
        {
            "seed": s,
            "model": model_file(s),
            "runs": {v: fidelity_run(v, s) for v in VARIANTS},
        }
        for s in FIDELITY_SEEDS
    ]


def model_file(seed=ID_SEED):
    return f"results/model/seed{seed}/fitted_model.json"


def seek_params(variant):
    """Everything that sets a run of ``variant`` apart from its seed and its files."""
    return study_params.seek_params(config, variant)


def figure_report(path):
    """A figure's PNG as a report item: in the paper's figures or the ones beyond the
    paper, labelled with its number and what it shows (from the catalogue)."""

    def item(wildcards):
        return FIGURE[Path(path.format(**dict(wildcards.items()))).stem]

    def labels(wildcards):
        return {
            "figure": figure_number(item(wildcards).stem, pad=True),
            "shows": item(wildcards).title,
        }

    return report(
        path,
        caption="../report/figure.rst",
        category=lambda wildcards: item(wildcards).category,
        labels=labels,
    )
