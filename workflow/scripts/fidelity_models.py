"""Rule fidelity_models: the identification and fit of every fidelity seed, one job."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.models import fit_model, identify
from adaptive_inverse.stw.plant import plant_from_config

p = snakemake.params
with log_to(snakemake.log[0]) as log:
    log.info("closed loop %s", snakemake.input.loop)
    plant = plant_from_config(p.plant, snakemake.input.loop)
    for seed, frf, model, table in zip(
        p.seeds,
        snakemake.output.frfs,
        snakemake.output.models,
        snakemake.output.tables,
        strict=True,
    ):
        identify(plant, p.identification, int(seed), frf)
        fit_model(frf, snakemake.input.loop, p.fit, p.normalise_dc, int(seed), model, table)
