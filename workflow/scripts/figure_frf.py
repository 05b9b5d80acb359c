"""Rule figure_frf: Fig. 2."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import FRF_MEMBERS, load_model, load_npz, log_to
from adaptive_inverse.plots.figures import fig2_frf, save_figure
from adaptive_inverse.stw.loop import load_closed_loop

with log_to(snakemake.log[0]):
    frf = load_npz(snakemake.input.frf, finite=FRF_MEMBERS)
    truth = load_closed_loop(snakemake.input.loop, normalise_dc=snakemake.params.normalise_dc)
    fig = fig2_frf(
        frf["freqs_hz"],
        frf["H"],
        *load_model(snakemake.input.model),
        truth.num,
        truth.den,
        dt=float(frf["dt"]),
        reference_label=f"true loop: {truth.name}",
    )
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
