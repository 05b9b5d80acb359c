"""The paper's closed-loop model, eq. (10), as printed in ``data/paper_model.json``.

Units: positions in tracks (1 track = 1 urad), time in samples of the
loop's sample time (the paper's is in ``data/paper_model.json``).  The polynomial
helpers it once held are in :mod:`adaptive_inverse.method.polynomials`.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from .loop import load_closed_loop

if TYPE_CHECKING:  # python-control is imported only where a TransferFunction is made
    import control

__all__ = ["DEFAULT_MODEL_FILE", "load_paper_model_data", "paper_model"]

#: eq. (10) as printed, with its sample time: the package's copy of ``data/paper_model.json``
#: (in a source checkout, a link to it).
DEFAULT_MODEL_FILE = Path(__file__).resolve().parents[1] / "data" / "paper_model.json"


def load_paper_model_data(path: str | Path = DEFAULT_MODEL_FILE) -> dict:
    """Read eq. (10) as printed from ``data/paper_model.json``.

    Parameters
    ----------
    path : path-like
        The JSON file (default :data:`DEFAULT_MODEL_FILE`).

    Returns
    -------
    dict
        The file's JSON object as read (``gain``, ``numerator_factors``,
        ``denominator_factors``, ``sample_time_s``, ...), unchecked: use
        :func:`~adaptive_inverse.stw.loop.load_closed_loop` for a checked loop.
    """
    with open(path) as fh:
        return json.load(fh)


def paper_model(
    normalise_dc: bool = False, path: str | Path = DEFAULT_MODEL_FILE
) -> control.TransferFunction:
    """The paper's weighted least-squares closed-loop model, eq. (10).

    Parameters
    ----------
    normalise_dc : bool
        ``False`` returns the model exactly as printed (DC gain 0.98379);
        ``True`` rescales the numerator so that ``H(1) = 1``, the paper's
        stated unity DC gain.  The DC-normalised model is the default truth
        loop (the synthetic STW, the ideal response); the printed one is kept
        for comparison tables.
    path : path-like
        The JSON file holding the printed factors and the sample time
        (default :data:`DEFAULT_MODEL_FILE`), read and checked by
        :func:`~adaptive_inverse.stw.loop.load_closed_loop`; its
        ``stated.dc_gain`` is not applied.

    Returns
    -------
    control.TransferFunction
        Discrete-time, with the file's sample time (Section III-A).
    """
    return load_closed_loop(path, normalise_dc=normalise_dc, honour_stated=False).tf()
