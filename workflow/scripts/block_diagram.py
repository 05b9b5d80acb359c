"""Rule block_diagram: Fig. 1, Fig. 6 and Fig. 7 drawn from code, one job."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.plots import figures
from adaptive_inverse.plots.figures import save_figure

with log_to(snakemake.log[0]):
    p = snakemake.params
    draw = {
        "fig01_block_diagram": figures.fig1_block_diagram,
        "fig06_block_diagram": figures.fig6_block_diagram,
        "fig07_timing_diagram": lambda: figures.fig7_timing_diagram(p.sizes["n"], p.sizes["kf"]),
    }
    for stem, pdf, png in zip(
        p.diagrams, snakemake.output.pdfs, snakemake.output.pngs, strict=True
    ):
        save_figure(draw[stem](), [pdf, png])
