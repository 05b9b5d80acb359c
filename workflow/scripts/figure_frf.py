"""Rule figure_frf: Fig. 2."""
from adaptive_inverse.figures import fig2_frf
from adaptive_inverse.io import load_model, load_npz, log_to, save_figure
from adaptive_inverse.model import paper_model, tf_polys

with log_to(snakemake.log[0]):  # noqa: F821
    frf = load_npz(snakemake.input.frf)  # noqa: F821
    fig = fig2_frf(frf["freqs_hz"], frf["H"], *load_model(snakemake.input.model),  # noqa: F821
                   *tf_polys(paper_model(path=snakemake.input.paper)))  # noqa: F821
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])  # noqa: F821
