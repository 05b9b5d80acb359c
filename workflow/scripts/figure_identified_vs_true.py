"""Rule figure_identified_vs_true: Fig. S5, final RLS models vs the true closed loop."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import numpy as np

from adaptive_inverse.config.variants import VARIANT_LABELS
from adaptive_inverse.io import log_to
from adaptive_inverse.method.polynomials import freqresp, theta_to_polys
from adaptive_inverse.plots.figures import fig_identified_vs_true, save_figure
from adaptive_inverse.stw.identification import BAND_HIGH_NYQUIST_FRACTION
from adaptive_inverse.stw.plant import plant_from_config
from adaptive_inverse.stw.run_files import load_run

with log_to(snakemake.log[0]):
    plant = plant_from_config(snakemake.params.plant, snakemake.input.loop).seeking()
    dt = plant.sample_time
    f = np.logspace(1, np.log10(BAND_HIGH_NYQUIST_FRACTION * 0.5 / dt), 600)
    runs = [load_run(path) for path in snakemake.input.runs]
    track = int(runs[0].track[-1])
    (num, den), _ = plant.closed_loop_polys(float(plant.seek_gain(track)))
    models = {
        VARIANT_LABELS[r.variant]: freqresp(
            *theta_to_polys(r.theta[-1], r.meta["n"], r.meta["m"]), f, dt
        )
        for r in runs
    }
    fig = fig_identified_vs_true(
        f,
        freqresp(num, den, f, dt),
        models,
        f"the true loop at track {track}",  # the caption names the figure
    )
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
