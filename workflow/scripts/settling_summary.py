"""Rule settling_summary: the settling-time table of every variant, with the paper's values."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import load_model, log_to, save_csv
from adaptive_inverse.studies.tables import settling_summary
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.run_files import load_run

with log_to(snakemake.log[0]):
    runs = [load_run(path) for path in snakemake.input.runs]
    B, A = load_model(snakemake.input.model)
    # the paper reports eq. (10)'s settling times only (adaptive_inverse.pipeline.scope)
    paper = pd.read_csv(snakemake.input.paper) if snakemake.params.paper_loop else None
    settings = settings_from_params(snakemake.params.settings)
    summary, nmp = settling_summary(runs, B, A, settings, paper)
    save_csv(snakemake.output.summary, summary)
    save_csv(snakemake.output.nmp, nmp)
