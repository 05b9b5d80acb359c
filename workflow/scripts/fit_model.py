"""Rule fit_model: weighted least-squares fit of the closed-loop model (eq. 10), the main seed."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.models import fit_model

with log_to(snakemake.log[0]):
    fit_model(
        snakemake.input.frf,
        snakemake.input.loop,
        snakemake.params.fit,
        snakemake.params.normalise_dc,
        int(snakemake.wildcards.iseed),
        snakemake.output.model,
        snakemake.output.table,
    )
