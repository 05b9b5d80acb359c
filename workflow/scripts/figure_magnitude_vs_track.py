"""Rule figure_magnitude_vs_track: Fig. 3."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import FRF_MEMBERS, load_npz, log_to
from adaptive_inverse.plots.figures import fig3_magnitude_vs_track, save_figure
from adaptive_inverse.stw.identification import magnitude_vs_track

AT_HZ = tuple(snakemake.params.at_hz)  # the catalogue's, as its caption says
with log_to(snakemake.log[0]):
    frf = load_npz(snakemake.input.frf, finite=FRF_MEMBERS)
    mags = magnitude_vs_track(frf["freqs_hz"], frf["H"], AT_HZ)
    save_figure(
        fig3_magnitude_vs_track(frf["tracks"], mags, AT_HZ),
        [snakemake.output.pdf, snakemake.output.png],
    )
