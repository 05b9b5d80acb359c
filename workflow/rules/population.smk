# A population of drives (config population): every drive its own closed loop, each
# chunk of drives x variant one job simulating its drives at once (adaptive_inverse.stw.batched),
# then the per-drive table, its summary over the drives and Fig. S9.
from adaptive_inverse.studies.population import chunk_bounds


include: "population_helpers.smk"


POP = config["population"]
POP_VARIANTS = list(POP["variants"])
POP_CHUNK_BOUNDS = chunk_bounds(int(POP["n_drives"]), int(POP["chunk_drives"]))
POPULATION_CHUNKS = {
    v: [f"results/population/{v}/chunk{k}.npz" for k in range(len(POP_CHUNK_BOUNDS))]
    for v in POP_VARIANTS
}
POPULATION_TABLE = "results/tables/population.csv"
POPULATION_SUMMARY = "results/tables/population_summary.csv"


wildcard_constraints:
    popvariant="|".join(POP_VARIANTS) or "none",
    chunk=r"\d+",


rule population_chunk:
    """Drives of one chunk run as one variant, all at once."""
    input:
        unpack(population_chunk_inputs),
    output:
        "results/population/{popvariant}/chunk{chunk}.npz",
    log:
        "results/logs/population/{popvariant}/chunk{chunk}.log",
    benchmark:
        "results/benchmarks/population/{popvariant}/chunk{chunk}.tsv"
    params:
        chunk=population_chunk_params,
    script:
        "../scripts/population_chunk.py"


rule population_table:
    """The per-drive table, the summary over the drives and Fig. S9."""
    input:
        **POPULATION_CHUNKS,
        code=src("studies.population", "plots.figures", "method.structure", "io"),
        model=model_file(),
    output:
        table=POPULATION_TABLE,
        summary=POPULATION_SUMMARY,
        pdf="results/figures/figS9_population.pdf",
        png=figure_report("results/figures/figS9_population.png"),
    log:
        "results/logs/population/table.log",
    benchmark:
        "results/benchmarks/population/table.tsv"
    params:
        caption=FIGURE["figS9_population"].caption_for(config),
        population=population_table_params(),
    script:
        "../scripts/population_table.py"
