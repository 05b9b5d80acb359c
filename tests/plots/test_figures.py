"""The figures' style (``adaptive_inverse.plots``): applied per figure, never on import."""

import numpy as np


def test_importing_the_figures_changes_no_global_state():
    """The style is applied per figure (``rc_context``), not to matplotlib on import: a
    notebook that imports the figures keeps its own backend and rcParams."""
    import subprocess
    import sys

    code = (
        "import matplotlib as mpl; before = dict(mpl.rcParams); backend = mpl.get_backend()\n"
        "import adaptive_inverse.plots.figures, adaptive_inverse.plots.inverse_figures\n"
        "changed = [k for k, v in mpl.rcParams.items() if before[k] != v]\n"
        "print(changed, backend == mpl.get_backend())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[] True"


def test_a_figure_is_drawn_in_the_style():
    import matplotlib as mpl

    from adaptive_inverse.plots.figures import STYLE, fig_theta

    default = mpl.rcParams["font.size"]
    fig = fig_theta(np.zeros((3, 4)), 2)
    label = fig.axes[0].xaxis.label
    assert label.get_fontsize() == STYLE["font.size"] != default
    assert mpl.rcParams["font.size"] == default  # restored after the figure
