# Shared helpers: config sections for params, source dependencies for inputs.
import ast
from pathlib import Path

from adaptive_inverse.variants import VARIANT_SECTIONS

PACKAGE = Path(workflow.basedir) / "src" / "adaptive_inverse"
VARIANTS = list(config["seeks"]["variants"])
MAIN_SEED = int(config["seeks"]["seed"])
ID_SEED = int(config["identification"]["seed"])
SEEK_KEYS = ("n_seeks", "kf", "tail_seeks")


wildcard_constraints:
    variant="|".join(VARIANTS),
    seed=r"\d+",
    iseed=r"\d+",


def sections(*names):
    """Config sections as plain dicts, for params: (tracked by Snakemake)."""
    return {name: dict(config[name]) for name in names}


def seek_config():
    """The seek-run keys every run uses (not the variant list or the seed)."""
    return {key: config["seeks"][key] for key in SEEK_KEYS}


def _module_imports(mod):
    """adaptive_inverse modules imported by one module (relative imports)."""
    tree = ast.parse((PACKAGE / f"{mod}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                found.add(node.module.split(".")[0])
            else:
                found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("adaptive_inverse."):
            found.add(node.module.split(".")[1])
    return found


def src(*mods):
    """Source files of the given package modules and everything they import.

    Declared as a rule's inputs, so a code change reruns exactly the rules
    whose scripts use that code.
    """
    todo, seen = list(mods) + ["__init__"], set()
    while todo:
        mod = todo.pop()
        if mod in seen:
            continue
        seen.add(mod)
        todo.extend(_module_imports(mod))
    return sorted(str(PACKAGE.relative_to(workflow.basedir) / f"{m}.py") for m in seen)


def figure_files(stem):
    return [f"results/figures/{stem}.pdf", f"results/figures/{stem}.png"]


def seek_run(variant, seed=MAIN_SEED):
    return f"results/seeks/{variant}/seed{seed}.npz"


def frf_file(seed=ID_SEED):
    return f"results/identification/seed{seed}/frf.npz"


def model_file(seed=ID_SEED):
    return f"results/model/seed{seed}/fitted_model.json"


def identification_config():
    """The identification keys a run uses; the seed is the {iseed} wildcard."""
    return {k: v for k, v in config["identification"].items() if k != "seed"}


def seek_inputs(wildcards):
    inputs = {"code": src("seeks", "io"), "paper": "data/paper_model.json"}
    if wildcards.variant == "nonadaptive":
        # the fixed inverse comes from the pipeline's own fitted model, as in the paper
        inputs["model"] = model_file()
    return inputs


def seek_params(wildcards):
    return {
        **sections("plant", "trajectory", "inverse", "settling", *VARIANT_SECTIONS[wildcards.variant]),
        "seeks": seek_config(),
    }
