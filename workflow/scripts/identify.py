"""Rule identify: multisine injection at every track of the synthetic STW (the main seed)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.models import identify
from adaptive_inverse.stw.plant import plant_from_config

with log_to(snakemake.log[0]) as log:
    log.info("closed loop %s", snakemake.input.loop)
    plant = plant_from_config(snakemake.params.plant, snakemake.input.loop)
    identify(
        plant, snakemake.params.identification, int(snakemake.wildcards.iseed), snakemake.output[0]
    )
