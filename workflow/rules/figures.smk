# Every figure of the paper, numbered as in the paper (figS*: beyond the paper).

DIAGRAM_CAPTIONS = {
    "fig01_block_diagram": "Fig. 1. NMP dynamic inversion for settling time reduction.",
    "fig06_block_diagram": "Fig. 6. Indirect adaptive dynamic inversion.",
    "fig07_timing_diagram": "Fig. 7. Timing diagram: when phi(i, j) is measured (cached during "
    "the seek), when theta-hat(i, j) is computed (samples n..kf, after the seek) and when "
    "theta-hat_inv is updated (once, held over the next seek).",
}

# what each figure shows, in a few words: the report's label next to its number
FIGURE_TITLES = {
    "fig01_block_diagram": "NMP dynamic inversion (block diagram)",
    "fig02_frf": "identified frequency responses and the fitted model",
    "fig03_magnitude_vs_track": "closed-loop magnitude versus track",
    "fig04_settling_nonadaptive": "settling time, fixed inverse",
    "fig05_trajectories_nonadaptive": "output trajectories, fixed inverse",
    "fig06_block_diagram": "indirect adaptive dynamic inversion (block diagram)",
    "fig07_timing_diagram": "timing of measurement, estimation and inversion",
    "fig08_trajectories_adaptive_baseline": "output trajectories, baseline adaptive",
    "fig09_theta_adaptive_baseline": "parameter estimates, baseline adaptive",
    "fig10_trajectories_adaptive_lpf": "output trajectories, adaptive with prefilters",
    "fig11_settling_adaptive_lpf": "settling time, adaptive with prefilters",
    "fig12_theta_adaptive_lpf_reset": "parameter estimates, prefilters and covariance resetting",
    "fig13_settling_adaptive_lpf_reset": "settling time, prefilters and covariance resetting",
    "figS1_mechanism": "the mechanism: pivot friction in the identification and the seeks",
    "figS2_settling_adaptive_baseline": "settling time, baseline adaptive",
    "figS3_theta_adaptive_lpf": "parameter estimates, adaptive with prefilters",
    "figS4_trajectories_adaptive_lpf_reset": "output trajectories, prefilters and resetting",
    "figS5_identified_vs_true": "final RLS models against the true loop",
    "figS6_longrun": "long runs in blocks, with and without leakage",
    "figS7_inverse_comparison": "NMP inverses compared on the noise-free model",
    "figS8_nmp_tracking": "NMP zeros of the adaptive estimates, seek by seek",
    "figS9_population": "a population of drives: settling time and time saved",
    "figS10_loop_suite": "the loop suite: settling time of each variant on each loop",
}

# figure stem -> (kind, variant, caption); the paper's number where it has one
SEEK_FIGURES = {
    "fig04_settling_nonadaptive": (
        "settling",
        "nonadaptive",
        "Fig. 4. Settling time over the single-track seeks with the fixed inverse of the fitted "
        f"model (d = {config['trajectory']['d']}): synthetic STW and ideal simulation.",
    ),
    "fig05_trajectories_nonadaptive": (
        "trajectories",
        "nonadaptive",
        "Fig. 5. Simulated and synthetic-STW output trajectories with the fixed inverse: ideal "
        "response, average over all seeks and the individual seeks named in the config.",
    ),
    "fig08_trajectories_adaptive_baseline": (
        "trajectories",
        "adaptive_baseline",
        "Fig. 8. Output trajectories of all seeks with the baseline adaptive inverse (no prefilter).",
    ),
    "fig09_theta_adaptive_baseline": (
        "theta",
        "adaptive_baseline",
        "Fig. 9. Parameter estimates at the end of each seek, baseline adaptive inversion.",
    ),
    "fig10_trajectories_adaptive_lpf": (
        "trajectories",
        "adaptive_lpf",
        "Fig. 10. Output trajectories with the adaptive inverse and low-pass prefilters "
        f"({config['prefilter']['corner_hz']:g} Hz).",
    ),
    "fig11_settling_adaptive_lpf": (
        "settling",
        "adaptive_lpf",
        "Fig. 11. Settling time over the seeks, adaptive inversion with low-frequency weighting.",
    ),
    "fig12_theta_adaptive_lpf_reset": (
        "theta",
        "adaptive_lpf_reset",
        "Fig. 12. Parameter estimates, adaptive inversion with prefilters and covariance resetting.",
    ),
    "fig13_settling_adaptive_lpf_reset": (
        "settling",
        "adaptive_lpf_reset",
        "Fig. 13. Settling time over the seeks, adaptive inversion with prefilters and covariance resetting.",
    ),
    "figS2_settling_adaptive_baseline": (
        "settling",
        "adaptive_baseline",
        "Fig. S2 (not in the paper). Settling time over the seeks, baseline adaptive inversion.",
    ),
    "figS3_theta_adaptive_lpf": (
        "theta",
        "adaptive_lpf",
        "Fig. S3 (not in the paper). Parameter estimates, adaptive inversion with prefilters, no reset.",
    ),
    "figS4_trajectories_adaptive_lpf_reset": (
        "trajectories",
        "adaptive_lpf_reset",
        "Fig. S4 (not in the paper). Output trajectories with prefilters and covariance resetting.",
    ),
}
SEEK_FIGURES = {stem: spec for stem, spec in SEEK_FIGURES.items() if spec[1] in VARIANTS}

OTHER_FIGURES = [
    "fig01_block_diagram",
    "fig06_block_diagram",
    "fig07_timing_diagram",
    "fig02_frf",
    "fig03_magnitude_vs_track",
]
if "adaptive_baseline" in VARIANTS:
    OTHER_FIGURES.append("figS5_identified_vs_true")
ALL_FIGURES = [f for stem in [*OTHER_FIGURES, *SEEK_FIGURES] for f in figure_files(stem)]


wildcard_constraints:
    stem="|".join(SEEK_FIGURES) or "none",
    diagram="|".join(DIAGRAM_CAPTIONS),


rule block_diagram:
    """Fig. 1, Fig. 6 and Fig. 7, drawn from code (Fig. 7 with the model order and k_f)."""
    input:
        src("plots.figures", "io"),
    output:
        pdf="results/figures/{diagram}.pdf",
        png=figure_report("results/figures/{diagram}.png"),
    log:
        "results/logs/figures/{diagram}.log",
    benchmark:
        "results/benchmarks/figures/{diagram}.tsv"
    params:
        caption=diagram_caption,
        sizes=diagram_sizes,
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
        caption="Fig. 2. Identified frequency responses of the synthetic STW closed loop at every "
        "track (grey), the weighted least-squares model fit, and the true loop it is built on "
        "(plant.model_file; by default the paper's eq. 10).",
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
        caption="Fig. 3. Closed-loop frequency magnitude, mean removed, at 100, 1000 and 3000 Hz "
        "over the identified tracks: the encoder's "
        f"{config['plant']['encoder_period']:g}-track period.",
    script:
        "../scripts/figure_magnitude_vs_track.py"


rule seek_figure:
    """Settling time, trajectories or parameter estimates of one variant's run."""
    input:
        src("plots.figures", "stw.seeks", "io"),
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
        caption=seek_figure_caption,
        example_seeks=example_seeks,
        settings=settings_params(),
    script:
        "../scripts/seek_figure.py"


rule figure_identified_vs_true:
    """Fig. S5 (diagnostic): final RLS models of the adaptive variants vs the true loop."""
    input:
        src("plots.figures", "stw.seeks", "stw.plant", "io"),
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
        caption="Fig. S5 (diagnostic, not in the paper). Frequency response of each adaptive "
        "variant's final RLS model against the true closed loop at the last seek's track.",
        plant=config["plant"],
    script:
        "../scripts/figure_identified_vs_true.py"
