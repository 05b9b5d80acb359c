"""Rule mechanism: the pivot friction's two loops, noise-free fixed-inverse seeks (Fig. S1),
seek 1 from the unity-gain start on four truths."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import numpy as np
import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.plots.figures import fig_mechanism, save_figure
from adaptive_inverse.studies.mechanism import (
    error_table,
    first_seek_table,
    loop_ratio,
    noise_free_period,
    pivot_summary,
)
from adaptive_inverse.stw.plant import plant_from_config
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.seeks import ideal_settling_time

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    plant = plant_from_config(p.plant, snakemake.input.loop)
    settings = settings_from_params(p.settings)
    B, A = load_model(snakemake.input.model)
    rms = float(p.identification_rms)
    summary = pd.DataFrame(
        pivot_summary(plant, rms), columns=["quantity", "identification", "seeks", "unit"]
    )
    run = noise_free_period(plant, (B, A), settings, p.plant["encoder_period"])
    ideal = ideal_settling_time(B, A, settings)
    errors = pd.DataFrame(error_table(run, ideal))
    log.info("\n%s\n%s", summary.to_string(), errors.describe().to_string())
    save_csv(snakemake.output.pivot, summary)
    save_csv(snakemake.output.errors, errors)
    first = pd.DataFrame(first_seek_table(plant, settings, [int(x) for x in p.first_seek_seeds]))
    log.info("seek 1 from the unity-gain start:\n%s", first.to_string())
    save_csv(snakemake.output.first_seek, first)
    f = np.logspace(1, np.log10(0.45 / plant.sample_time), 400)
    fig = fig_mechanism(
        f,
        loop_ratio(plant, rms, f),
        run,
        settings.window,
        ideal,
    )
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
