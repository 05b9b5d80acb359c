"""Rule population_chunk: one chunk of the population's drives run as one variant, batched."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import time

from adaptive_inverse.io import load_model, log_to, save_npz
from adaptive_inverse.studies.population import DRIVE_COLUMNS, simulate_chunk
from adaptive_inverse.stw.run_config import run_setup_from_config

p = snakemake.params.chunk
with log_to(snakemake.log[0]) as log:
    plant, settings, variant = run_setup_from_config(p["run"], snakemake.input.loop)
    model = None if variant.adaptive else load_model(snakemake.input.model)
    t0 = time.perf_counter()
    drives, run = simulate_chunk(
        plant, p["population"], variant, settings, p["first"], p["stop"], model=model
    )
    seconds = time.perf_counter() - t0
    log.info(
        "%s: drives %d-%d, %d seeks each, in %.2f s (%.0f drive-seeks/s); mean t_s %.3f; "
        "%d drive(s) flagged for failed inversions",
        variant.name,
        p["first"],
        p["stop"] - 1,
        settings.n_seeks,
        seconds,
        run.settling.size / seconds,
        run.settling.mean(),
        int(run.run_failed.sum()),
    )
    save_npz(
        snakemake.output[0],
        **{c: drives[c].to_numpy() for c in DRIVE_COLUMNS},
        sample_time=plant.sample_time,
        settling=run.settling,
        censored=run.censored,
        n_nmp=run.n_nmp,
        inverse_failed=run.inverse_failed,
        run_failed=run.run_failed,
    )
