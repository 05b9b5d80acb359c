# Shared helpers: config sections for params, source dependencies for inputs,
# and the one place that names every per-seed file.
from functools import lru_cache
from pathlib import Path

from adaptive_inverse.config import params as study_params
from adaptive_inverse.stw.loop import find_loop_file
from adaptive_inverse.pipeline.loop_suite import RUN_SECTIONS as SUITE_RUN_SECTIONS
from adaptive_inverse.pipeline.loop_suite import STW_NAMES, corner_label, selected_loops
from adaptive_inverse.studies.population import chunk_bounds
from adaptive_inverse.pipeline.report import scope_as_text
from adaptive_inverse.pipeline.validation import BASE_SCENARIOS
from adaptive_inverse.config.workflow_env import module_file, module_imports
from adaptive_inverse.studies.sweeps import override, swept_variants, value_label
from adaptive_inverse.config.variants import VARIANT_SECTIONS
from adaptive_inverse.config.version import version_info

PACKAGE = ROOT / "src" / "adaptive_inverse"
VARIANTS = list(config["seeks"]["variants"])
ADAPTIVE_VARIANTS = [v for v in VARIANTS if v != "nonadaptive"]
MAIN_SEED = int(config["seeks"]["seed"])
ID_SEED = int(config["identification"]["seed"])
FIDELITY_SEEDS = [int(s) for s in config["fidelity"]["seeds"]]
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


def study_config():
    """The config without the records for the report (BUILD_KEY, SCOPE_KEY): what the
    results depend on."""
    return {key: value for key, value in config.items() if key not in (BUILD_KEY, SCOPE_KEY)}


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


@lru_cache(maxsize=None)
def _module_imports(mod):
    """adaptive_inverse modules imported by one module."""
    return module_imports(PACKAGE, mod)


def src(*mods):
    """Source files of the given package modules and everything they import.

    Declared as a rule's inputs, so a code change reruns exactly the rules
    whose scripts use that code.  The schema is read by ``defaults``.
    """
    return list(_src(tuple(sorted(mods))))


@lru_cache(maxsize=None)
def _src(mods):
    unknown = [m for m in mods if not module_file(PACKAGE, m).is_file()]
    if unknown:
        raise WorkflowError(f"src(): no module {unknown} in {PACKAGE} (dotted: 'stw.seeks')")
    todo, seen = list(mods) + ["__init__"], set()
    while todo:
        mod = todo.pop()
        if mod in seen:
            continue
        seen.add(mod)
        todo.extend(_module_imports(mod))
        if "." in mod:  # importing it runs its subpackage's __init__
            todo.append(mod.rsplit(".", 1)[0] + ".__init__")
    package = PACKAGE.relative_to(ROOT)
    files = [workflow_file(module_file(package, m)) for m in seen]
    if "config.defaults" in seen:
        files.append(workflow_file(package / "schemas" / "config.schema.yaml"))
    return tuple(sorted(files))


def figure_files(stem):
    return [f"results/figures/{stem}.pdf", f"results/figures/{stem}.png"]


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


def main_run(wildcards):
    """The main run (main noise seed, main identification) of ``{anyvariant}``."""
    return seek_run(wildcards.anyvariant)


def frf_file(seed=ID_SEED):
    return f"results/identification/seed{seed}/frf.npz"


def model_file(seed=ID_SEED):
    return f"results/model/seed{seed}/fitted_model.json"


def identification_config():
    """The identification keys a run uses; the seed is the {iseed} wildcard."""
    return study_params.identification_params(config)


def seek_params(variant):
    """Everything that sets a run of ``variant`` apart from its seed and its files."""
    return study_params.seek_params(config, variant)


def seed_wildcard(wildcards):
    return [int(wildcards.seed)]


def adaptive_seek_params(wildcards):
    return seek_params(wildcards.variant)


def example_seeks(wildcards):
    """Fig. 5 highlights the configured individual seeks; the other figures none."""
    return config["figures"]["example_seeks"] if wildcards.stem.startswith("fig05") else []


def seek_figure_run(wildcards):
    """The main run drawn by a seek figure."""
    return seek_run(SEEK_FIGURES[wildcards.stem][1])


def seek_figure_kind(wildcards):
    return SEEK_FIGURES[wildcards.stem][0]


def seek_figure_caption(wildcards):
    return SEEK_FIGURES[wildcards.stem][2]


def diagram_caption(wildcards):
    return DIAGRAM_CAPTIONS[wildcards.diagram]


def diagram_sizes(wildcards):
    """The timing diagram (Fig. 7) is drawn with the model order and k_f; the others need nothing."""
    if wildcards.diagram == "fig07_timing_diagram":
        return {"n": config["fit"]["n_poles"], "kf": config["seeks"]["kf"]}
    return {}


def scenario_section(scenario, section):
    """A config section with a sensitivity scenario's overrides."""
    return {**config[section], **scenario.get(section, {})}


def sensitivity_fit_params(wildcards):
    """What the scenario fits depend on: each scenario's plant, the identification and the fit."""
    return {
        "plants": [scenario_section(sc, "plant") for sc in SCENARIOS],
        "identifications": [scenario_section(sc, "identification") for sc in SCENARIOS],
        "names": [sc["name"] for sc in SCENARIOS],
        **sections("fit"),
    }


def sensitivity_runs(variant):
    """The run files of one variant over every scenario and sensitivity seed."""
    return [
        f"results/sensitivity/{variant}/scenario{k}_seed{s}.npz"
        for k in range(len(SCENARIOS))
        for s in SENSITIVITY_SEEDS
    ]


def sensitivity_run_inputs(wildcards):
    # every run reads its scenario's fit: the fixed inverse, the structure monitor's reference
    return {
        "code": src("stw.seeks", "stw.plant", "io"),
        "loop": LOOP_FILE,
        "fits": "results/sensitivity/fits.json",
    }


def sensitivity_run_params(wildcards):
    """Per scenario, the sections the variant's runs use (with the scenario's overrides)."""
    variant = wildcards.anyvariant
    used = ("plant", *VARIANT_SECTIONS[variant])
    return {
        "variant": variant,
        "seeds": SENSITIVITY_SEEDS,
        "scenarios": [{sec: scenario_section(sc, sec) for sec in used} for sc in SCENARIOS],
        "sections": sections("trajectory", "inverse", "settling", *VARIANT_SECTIONS[variant]),
        "seeks": seek_config(),
        "fit": model_orders(),
    }


def longrun_params(wildcards):
    """A long run: its variant's sections, longrun.n_seeks, and the leak for the remedy run."""
    variant = wildcards.longrun.removesuffix("_leak")
    params = seek_params(variant)
    params["seeks"] = {**params["seeks"], "n_seeks": config["longrun"]["n_seeks"]}
    params["label"] = wildcards.longrun
    params["seed"] = MAIN_SEED
    if wildcards.longrun.endswith("_leak"):
        params["rls"] = {**params["rls"], "leak": config["longrun"]["leak"]}
    return params


def table_title(wildcards):
    """A report table's name: the paper's table number where it has one."""
    return TABLES[wildcards.table][0]


def table_caption(wildcards):
    return TABLES[wildcards.table][1]


def table_labels(wildcards):
    """The report's columns for a table: its name and its file."""
    return {"table": table_title(wildcards), "file": f"{wildcards.table}.csv"}


def figure_number(stem):
    """``fig04_settling_nonadaptive`` -> ``Fig. 4``; ``figS2_...`` -> ``Fig. S 2``.

    One-digit numbers are padded with a figure space (U+2007), so that the
    report, which sorts labels as text, lists Fig. 1 to 9 before Fig. 10."""
    number = stem.split("_")[0].removeprefix("fig")
    space = "\u2007"
    if number.isdigit():
        number = number.lstrip("0").rjust(2, space)
    elif number.startswith("S") and number[1:].isdigit():
        number = f"S{number[1:].rjust(2, space)}"  # S1 to S9 before S10
    return f"Fig. {number}"


def figure_report(path):
    """A figure's PNG as a report item: in the paper's figures or the ones beyond the
    paper, labelled with its number and what it shows (FIGURE_TITLES)."""

    def stem(wildcards):
        return Path(path.format(**dict(wildcards.items()))).stem

    def category(wildcards):
        in_paper = not stem(wildcards).startswith("figS")
        return "3. Figures of the paper" if in_paper else "4. Figures beyond the paper"

    def labels(wildcards):
        return {
            "figure": figure_number(stem(wildcards)),
            "shows": FIGURE_TITLES[stem(wildcards)],
        }

    return report(path, caption="../report/figure.rst", category=category, labels=labels)


# Parameter sweeps (workflow/rules/sweeps.smk)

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
    study = SWEEPS[wildcards.sweep]
    return (
        f"Sweep of {study['key']} ({wildcards.sweep}): mean settling time over the sweep seeds "
        "(bars: the spread over the seeds), start-up and steady state, per variant."
    )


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


# The NMP inverses compared (workflow/rules/inverses.smk)
INVERSE_TABLE = "results/tables/inverse_comparison.csv"
NMP_TRACKING_TABLE = "results/tables/nmp_tracking.csv"


def sweep_of(key):
    """The name of the first sweep of ``key`` in sweeps.studies, or None."""
    return next((name for name, study in SWEEPS.items() if study["key"] == key), None)


def inverse_comparison_inputs(wildcards):
    """The fitted model and, where configured, the inverse.method and taylor_order sweeps."""
    inputs = {"code": src("plots.inverse_figures", "io"), "model": model_file()}
    for name, key in (("method_sweep", "inverse.method"), ("order_sweep", "inverse.taylor_order")):
        sweep = sweep_of(key)
        if sweep is not None:
            inputs[name] = f"results/tables/sweeps/{sweep}.csv"
    return inputs


# A population of drives (workflow/rules/population.smk)

POP = config["population"]
POP_VARIANTS = list(POP["variants"])
POP_CHUNK_BOUNDS = chunk_bounds(int(POP["n_drives"]), int(POP["chunk_drives"]))
POPULATION_CHUNKS = {
    v: [f"results/population/{v}/chunk{k}.npz" for k in range(len(POP_CHUNK_BOUNDS))]
    for v in POP_VARIANTS
}
POPULATION_TABLE = "results/tables/population.csv"
POPULATION_SUMMARY = "results/tables/population_summary.csv"


def population_chunk_inputs(wildcards):
    """The code and the loop; the nominal drive's fitted model for the nonadaptive runs."""
    inputs = {
        "code": src("stw.batched", "studies.population", "stw.seeks", "stw.plant", "io"),
        "loop": LOOP_FILE,
    }
    if wildcards.popvariant == "nonadaptive":
        inputs["model"] = model_file()
    return inputs


def population_chunk_params(wildcards):
    """What one chunk's drives depend on: the run's keys, the drive draws and noise seeds,
    its drives (not n_drives: more drives leave the full chunks as they are)."""
    first, stop = POP_CHUNK_BOUNDS[int(wildcards.chunk)]
    return {
        "run": study_params.seek_params(config, wildcards.popvariant),
        "population": {k: POP[k] for k in ("seed", "noise_seed", "spread")},
        "first": first,
        "stop": stop,
    }


def population_table_params():
    """The table's keys; the start-up is the sweeps' (sweeps.startup_seeks)."""
    return {
        **{k: POP[k] for k in ("n_drives", "variants", "tracks_per_surface")},
        "startup_seeks": config["sweeps"]["startup_seeks"],
    }


# The loop suite (workflow/rules/loop_suite.smk)

SUITE = config["loop_suite"]
# the file's loops, checked before any job (a ConfigError naming loop_suite.file or .loops)
SUITE_FILE, SUITE_LOOPS, SUITE_NAMES = selected_loops(SUITE, ROOT)
SUITE_STW = [STW_NAMES[bool(on)] for on in SUITE["stw_effects"]]
SUITE_CORNERS = {corner_label(c): c for c in SUITE["corners"]}
LOOP_SUITE_TABLE = "results/tables/loop_suite.csv"
LOOP_SUITE_CHECK = "results/tables/loop_suite_check.csv"


def suite_loop_file(name):
    """A suite loop's model file: the entry's own, or the one built from its parameters."""
    entry = SUITE_LOOPS[name]
    if entry.built:
        return f"results/loop_suite/loops/{name}.json"
    return find_loop_file(entry.model_file, ROOT)


def suite_loop_params(wildcards):
    """What a built loop depends on: its entry's parameters, description and expectation."""
    entry = SUITE_LOOPS[wildcards.suite_loop]
    return {"build": entry.build, "description": entry.description, "expect": entry.expect}


def suite_run_inputs(wildcards):
    return {
        "code": src("pipeline.loop_suite", "pipeline.study", "io"),
        "loop": suite_loop_file(wildcards.suite_loop),
    }


def suite_run_params(wildcards):
    """What one loop's runs depend on: the run sections, the entry's fit keys, the seeds,
    the variants, the STW setting, the prefilter corner and the start-up length."""
    return {
        "base": sections(*SUITE_RUN_SECTIONS),
        "fit": SUITE_LOOPS[wildcards.suite_loop].fit,
        "seeds": SUITE["seeds"],
        "variants": SUITE["variants"],
        "stw_effects": wildcards.stw == STW_NAMES[True],
        "corner": SUITE_CORNERS[wildcards.corner],
        "startup_seeks": config["sweeps"]["startup_seeks"],
    }
