"""Rule population_table: the per-drive table, its summary over the drives and Fig. S9."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import numpy as np
import pandas as pd

from adaptive_inverse.io import load_model, load_npz, log_to, save_csv
from adaptive_inverse.method.structure import Structure
from adaptive_inverse.plots.figures import fig_population, save_figure
from adaptive_inverse.studies.population import (
    DRIVE_COLUMNS,
    drive_statistics,
    population_summary,
    population_table,
)

p = snakemake.params.population
variants = list(p["variants"])
with log_to(snakemake.log[0]) as log:
    need = [
        *DRIVE_COLUMNS,
        *("sample_time", "settling", "censored", "n_nmp", "inverse_failed", "run_failed"),
    ]
    # the structure monitor's reference: the nominal drive's fit (every drive's fixed inverse)
    reference_nmp = Structure.of(*load_model(snakemake.input.model)).n_nmp
    chunks = {
        v: [load_npz(f, require=need, finite=["settling"]) for f in snakemake.input[v]]
        for v in variants
    }
    stats, failures, drives = {}, {}, None
    for v in variants:
        got = {k: np.concatenate([c[k] for c in chunks[v]]) for k in need if k != "sample_time"}
        this = pd.DataFrame({c: got[c] for c in DRIVE_COLUMNS})
        if drives is None:
            drives = this
        elif not this.equals(drives):
            raise ValueError(f"{v}: its chunks hold other drives than {variants[0]}'s")
        stats[v] = drive_statistics(
            got["settling"], got["censored"], int(p["startup_seeks"]), got["n_nmp"], reference_nmp
        )
        failures[v] = got["inverse_failed"].sum(axis=1)
        flagged = int(got["run_failed"].sum())
        if flagged:
            log.warning("%s: %d drive(s) could not invert > 5 %% of their estimates", v, flagged)
    times = {float(c["sample_time"]) for cs in chunks.values() for c in cs}
    if len(times) != 1:
        raise ValueError(f"the chunks disagree on the sample time: {sorted(times)}")
    sample_time = times.pop()
    table = population_table(drives, stats, failures, sample_time, int(p["tracks_per_surface"]))
    summary = population_summary(table, variants, int(p["tracks_per_surface"]))
    save_csv(snakemake.output.table, table)
    save_csv(snakemake.output.summary, summary)
    log.info("\n%s", summary.to_string())
    fig = fig_population(table, variants, int(p["tracks_per_surface"]), int(p["startup_seeks"]))
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
