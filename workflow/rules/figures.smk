# Every figure of the paper, numbered as in the paper (figS*: beyond the paper).
from adaptive_inverse.config.catalogue import FIG3_AT_HZ, FIGURE, FIGURES, seek_figures


include: "figures_helpers.smk"


SEEK_FIGURES = seek_figures(VARIANTS)


DIAGRAMS = [f.stem for f in FIGURES if f.kind == "diagram"]


OTHER_FIGURES = [
    *DIAGRAMS,
    "fig02_frf",
    "fig03_magnitude_vs_track",
]
if "adaptive_baseline" in VARIANTS:
    OTHER_FIGURES.append("figS5_identified_vs_true")
ALL_FIGURES = [f for stem in [*OTHER_FIGURES, *SEEK_FIGURES] for f in figure_files(stem)]


wildcard_constraints:
    stem="|".join(SEEK_FIGURES) or "none",


rule block_diagram:
    """Fig. 1, Fig. 6 and Fig. 7, drawn from code (Fig. 7 with the model order and k_f), in one
    job: each takes less than the job's start-up."""
    input:
        src("plots.figures", "io"),
    output:
        pdfs=[f"results/figures/{d}.pdf" for d in DIAGRAMS],
        pngs=[figure_report(f"results/figures/{d}.png") for d in DIAGRAMS],
    log:
        "results/logs/figures/block_diagrams.log",
    benchmark:
        "results/benchmarks/figures/block_diagrams.tsv"
    params:
        diagrams=DIAGRAMS,
        captions={d: FIGURE[d].caption_for(config) for d in DIAGRAMS},
        sizes={"n": config["fit"]["n_poles"], "kf": config["seeks"]["kf"]},
    script:
        "../scripts/block_diagram.py"


rule figure_frf:
    """Fig. 2: FRFs of all tracks with the fitted model (and eq. 10)."""
    input:
        src("plots.figures", "stw.identification", "stw.loop", "io"),
        frf=frf_file(),
        model=model_file(),
        loop=LOOP_FILE,
    output:
        pdf="results/figures/fig02_frf.pdf",
        png=figure_report("results/figures/fig02_frf.png"),
    log:
        "results/logs/figures/fig02_frf.log",
    benchmark:
        "results/benchmarks/figures/fig02_frf.tsv"
    params:
        caption=FIGURE["fig02_frf"].caption_for(config),
        normalise_dc=config["plant"]["normalise_dc"],
    script:
        "../scripts/figure_frf.py"


rule figure_magnitude_vs_track:
    """Fig. 3: |H| at the figure's frequencies versus track, mean removed."""
    input:
        src("plots.figures", "stw.identification", "io"),
        frf=frf_file(),
    output:
        pdf="results/figures/fig03_magnitude_vs_track.pdf",
        png=figure_report("results/figures/fig03_magnitude_vs_track.png"),
    log:
        "results/logs/figures/fig03_magnitude_vs_track.log",
    benchmark:
        "results/benchmarks/figures/fig03_magnitude_vs_track.tsv"
    params:
        caption=FIGURE["fig03_magnitude_vs_track"].caption_for(config),
        at_hz=FIG3_AT_HZ,
    script:
        "../scripts/figure_magnitude_vs_track.py"


rule seek_figure:
    """Settling time, trajectories or parameter estimates of one variant's run."""
    input:
        src("plots.figures", "stw.seeks", "stw.run_config", "stw.run_files", "io"),
        run=seek_figure_run,
        model=model_file(),
    output:
        pdf="results/figures/{stem}.pdf",
        png=figure_report("results/figures/{stem}.png"),
    log:
        "results/logs/figures/{stem}.log",
    benchmark:
        "results/benchmarks/figures/{stem}.tsv"
    params:
        kind=seek_figure_kind,
        caption=caption,
        example_seeks=example_seeks,
        settings=settings_params(),
    script:
        "../scripts/seek_figure.py"


rule figure_identified_vs_true:
    """Fig. S5 (diagnostic): final RLS models of the adaptive variants vs the true loop."""
    input:
        src("plots.figures", "stw.seeks", "stw.plant", "stw.identification", "stw.run_files", "io"),
        runs=[seek_run(v) for v in ADAPTIVE_VARIANTS],
        loop=LOOP_FILE,
    output:
        pdf="results/figures/figS5_identified_vs_true.pdf",
        png=figure_report("results/figures/figS5_identified_vs_true.png"),
    log:
        "results/logs/figures/figS5_identified_vs_true.log",
    benchmark:
        "results/benchmarks/figures/figS5_identified_vs_true.tsv"
    params:
        caption=FIGURE["figS5_identified_vs_true"].caption_for(config),
        plant=config["plant"],
    script:
        "../scripts/figure_identified_vs_true.py"
