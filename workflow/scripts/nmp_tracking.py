"""Rule nmp_tracking: the adaptive estimates' NMP zeros, seek by seek (table, Fig. S8)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

import pandas as pd

from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.method.polynomials import nmp_zeros
from adaptive_inverse.plots.figures import fig_nmp_tracking, save_figure
from adaptive_inverse.studies.fidelity import nmp_tracking, nmp_tracking_summary
from adaptive_inverse.stw.loop import load_closed_loop
from adaptive_inverse.stw.run_files import load_run

with log_to(snakemake.log[0]) as log:
    truth = load_closed_loop(snakemake.input.loop, normalise_dc=snakemake.params.normalise_dc)
    true_count = int(nmp_zeros(truth.num).size)
    runs = [load_run(path) for path in snakemake.input.runs]
    tracks = {run.variant: nmp_tracking(run, truth.num) for run in runs}
    table = pd.DataFrame(nmp_tracking_summary(tracks, true_count))
    log.info("\n%s", table.to_string())
    save_csv(snakemake.output.table, table)
    save_figure(fig_nmp_tracking(tracks, true_count), [snakemake.output.pdf, snakemake.output.png])
