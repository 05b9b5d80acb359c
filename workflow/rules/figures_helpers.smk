# Input and params functions of the rules in figures.smk (kept apart: Snakemake's lint
# wants no function in a file of rules).


def figure_files(stem):
    return [f"results/figures/{stem}.pdf", f"results/figures/{stem}.png"]


def frf_file(seed=ID_SEED):
    return f"results/identification/seed{seed}/frf.npz"


def example_seeks(wildcards):
    """Fig. 5 highlights the configured individual seeks; the other figures none."""
    return config["figures"]["example_seeks"] if wildcards.stem.startswith("fig05") else []


def seek_figure_run(wildcards):
    """The main run drawn by a seek figure."""
    return seek_run(SEEK_FIGURES[wildcards.stem].variant)


def seek_figure_kind(wildcards):
    return SEEK_FIGURES[wildcards.stem].kind


def caption(wildcards):
    """A figure's caption from the catalogue, with the config's values filled in."""
    return FIGURE[wildcards.stem].caption_for(config)
