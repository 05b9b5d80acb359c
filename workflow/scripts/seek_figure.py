"""Rule seek_figure: settling time, trajectories or theta of one variant (Figs. 4, 5, 8-13)."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import load_json, load_model, log_to
from adaptive_inverse.plots import figures
from adaptive_inverse.plots.figures import save_figure
from adaptive_inverse.stw.run_config import settings_from_params
from adaptive_inverse.stw.run_files import load_run
from adaptive_inverse.stw.seeks import ideal_response, ideal_settling_time

p = snakemake.params
with log_to(snakemake.log[0]):
    run = load_run(snakemake.input.run)
    settings = settings_from_params(p.settings)
    B, A = load_model(snakemake.input.model)
    dt = float(load_json(snakemake.input.model)["dt"])
    # no title in the image: the paper's and the report's captions name the figure
    if p.kind == "settling":
        ideal_ts = ideal_settling_time(B, A, settings)
        fig = figures.fig_settling_vs_seek(run.settling, run.censored, ideal=ideal_ts)
    elif p.kind == "trajectories":
        ideal = ideal_response(B, A, settings)
        highlight = {s: run.y[s - 1] for s in p.example_seeks if s <= run.y.shape[0]}
        fig = figures.fig_trajectories(run.y, ideal, settings.window, highlight=highlight, dt=dt)
    else:  # theta: no model response, so no scipy.signal to import
        fig = figures.fig_theta(run.theta, run.meta["n"])
    save_figure(fig, [snakemake.output.pdf, snakemake.output.png])
