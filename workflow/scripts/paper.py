"""Rule paper: execute paper/paper.md against results/ and render HTML + PDF."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from pathlib import Path

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.paper import build_paper

with log_to(snakemake.log[0]) as log:
    out = snakemake.output
    results = Path(snakemake.input.config).parent  # results/config_used.json -> results
    assets = Path(snakemake.input.assets[0]).parent
    build_paper(
        snakemake.input.source,
        results,
        out.html,
        out.pdf,
        out.notebook,
        assets,
        claims_out=out.claims,
    )
    log.info("paper built from %s", results)
