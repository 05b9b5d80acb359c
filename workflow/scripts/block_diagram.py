"""Rule block_diagram: Fig. 1 and Fig. 6 drawn from code."""
from adaptive_inverse import figures
from adaptive_inverse.io import log_to, save_figure

with log_to(snakemake.log[0]):  # noqa: F821
    draw = {"fig01_block_diagram": figures.fig1_block_diagram,
            "fig06_block_diagram": figures.fig6_block_diagram}[snakemake.wildcards.diagram]  # noqa: F821
    save_figure(draw(), [snakemake.output.pdf, snakemake.output.png])  # noqa: F821
