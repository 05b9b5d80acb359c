# The paper: paper/paper.md (a jupytext notebook) executed against results/,
# rendered to a self-contained HTML (MathML maths, figures embedded) and a PDF.


include: "paper_helpers.smk"


PAPER_INPUTS = {
    "source": workflow_file("paper/paper.md"),
    "figures": ALL_FIGURES,
    "tables": ALL_TABLES,
    "model": model_file(),
    "seeks": [f"results/seeks/{v}.csv" for v in VARIANTS],
}
PAPER_INPUTS["fidelity"] = FIDELITY_TABLE
PAPER_INPUTS["sensitivity"] = SENSITIVITY_TABLE
PAPER_INPUTS["longrun"] = [LONGRUN_TABLE, "results/figures/figS6_longrun.png"]
PAPER_INPUTS["inverses"] = [
    INVERSE_TABLE,
    "results/figures/figS7_inverse_comparison.png",
    NMP_TRACKING_TABLE,
    "results/figures/figS8_nmp_tracking.png",
]
PAPER_INPUTS["population"] = [
    POPULATION_TABLE,
    POPULATION_SUMMARY,
    "results/figures/figS9_population.png",
]
PAPER_INPUTS["mechanism"] = [*MECHANISM_TABLES, "results/figures/figS1_mechanism.png"]
PAPER_INPUTS["loop_suite"] = [
    LOOP_SUITE_TABLE,
    LOOP_SUITE_CHECK,
    "results/figures/figS10_loop_suite.png",
]
PAPER_INPUTS["dsp"] = DSP_TABLES
PAPER_INPUTS["sweeps"] = [*SWEEP_TABLES, *(f for f in SWEEP_FIGURES if f.endswith(".png"))]


CONFIG_USED = "results/config_used.json"
# the build's Lua filter, typst header, page metadata and HTML style sheet
PAPER_ASSETS = ["tables.lua", "header.typ", "meta.yaml", "paper.css"]
STUDY_SCOPE = "results/study_scope.json"


rule study_scope:
    """What the study is on this loop (adaptive_inverse.pipeline.scope): adapted to it, or stepped
    aside, each with the reason; the paper's "Scope" section prints it."""
    input:
        src("pipeline.scope"),
        loop=LOOP_FILE,
    output:
        STUDY_SCOPE,
    log:
        "results/logs/study_scope.log",
    benchmark:
        "results/benchmarks/study_scope.tsv"
    localrule: True
    params:
        scope=SCOPE.to_json(),
    run:
        from adaptive_inverse.io import save_json

        save_json(output[0], params.scope)
        Path(log[0]).write_text(f"wrote {output[0]}\n")


rule config_used:
    """The config of this results folder (with the schema's defaults), for the paper and
    for notebooks opened against results/."""
    input:
        src("io"),
    output:
        CONFIG_USED,
    log:
        "results/logs/config_used.log",
    benchmark:
        "results/benchmarks/config_used.tsv"
    localrule: True
    params:
        config=study_config(),
    run:
        from adaptive_inverse.io import save_json

        save_json(output[0], params.config)
        Path(log[0]).write_text(f"wrote {output[0]}\n")


rule paper:
    """Execute the paper notebook and render it to HTML and PDF."""
    input:
        **PAPER_INPUTS,
        code=src("pipeline.paper", "pipeline.claims", "stw.seeks", "stw.identification", "io"),
        # the version under the title is read from pyproject.toml; the commit is not an
        # input (adaptive_inverse.pipeline.paper: the paper names the commit it was built at)
        version=[workflow_file(f) for f in ["pyproject.toml"] if (ROOT / f).is_file()],
        assets=[workflow_file(f"paper/build/{f}") for f in PAPER_ASSETS],
        paper_model=workflow_file("data/paper_model.json"),
        loop=LOOP_FILE,
        paper_data=workflow_file("data/paper_reported.csv"),
        assumptions=workflow_file("data/assumptions.csv"),
        config=CONFIG_USED,
        scope=STUDY_SCOPE,
    output:
        html=report(
            "results/paper/paper.html",
            caption="../report/paper.rst",
            category="1. Paper",
            labels={"document": "the paper (HTML, maths as MathML)"},
        ),
        pdf=report(
            "results/paper/paper.pdf",
            caption="../report/paper.rst",
            category="1. Paper",
            labels={"document": "the paper (PDF)"},
        ),
        notebook="results/paper/paper.ipynb",
        # every claim of the paper, with the numbers it rests on (adaptive_inverse.pipeline.claims)
        claims="results/paper/claims.csv",
    log:
        "results/logs/paper.log",
    benchmark:
        "results/benchmarks/paper.tsv"
    script:
        "../scripts/paper.py"
