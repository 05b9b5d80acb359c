"""Claims as checks: every sentence of the paper that states a result is made through a
:class:`Claims` ledger, so that a result which makes the sentence false fails the build with
the claim named.

A sentence is one of two kinds:

* :meth:`Claims.check` -- an *asserted* claim: the sentence is printed only if its condition
  holds on ``results/``; if not, :class:`ClaimFailed` stops the paper build, naming the claim,
  the numbers it rests on and the sentence it would have printed.  For a reading of the results
  that has no honest other wording (the mechanism the paper gives, a calibration argument).
* :meth:`Claims.either` -- a *generated* claim: the condition picks between two wordings, each
  true of the results that choose it (``"improves"`` / ``"degrades"``).

Every claim is recorded with its numbers; the build writes the ledger to
``results/paper/claims.csv`` (:meth:`Claims.write`), one row per claim: its name, its kind, whether
it held, the words printed and the evidence.  A reader checks a sentence there without rerunning
anything.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ..errors import ClaimFailed

__all__ = ["COLUMNS", "LEDGER_ENV", "Claim", "ClaimFailed", "Claims", "evidence_text"]

#: Environment variable naming the file the paper build wants the ledger in
#: (:func:`adaptive_inverse.pipeline.paper.execute_notebook` sets it).
LEDGER_ENV = "PAPER_CLAIMS"

#: The ledger's columns, in order (the fields of :class:`Claim`).
COLUMNS = ["claim", "kind", "holds", "printed", "evidence"]


@dataclass(frozen=True)
class Claim:
    """One sentence's claim: one row of the ledger (:data:`COLUMNS`).

    Attributes
    ----------
    claim : str
        The claim's name (unique in a build).
    kind : str
        ``asserted`` (made by :meth:`Claims.check`) or ``generated`` (by :meth:`Claims.either`).
    holds : bool
        Whether its condition held on the results.
    printed : str
        The words printed (for a failed asserted claim: the words it would have printed).
    evidence : str
        The numbers it rests on, as ``name=value`` pairs separated by ``"; "``
        (:func:`evidence_text`).
    """

    claim: str
    kind: str
    holds: bool
    printed: str
    evidence: str


def _number(value) -> str:
    if isinstance(value, tuple | list):  # (the study's value, the alternative's)
        return " -> ".join(_number(v) for v in value)
    try:
        return f"{float(value):.6g}"
    except (TypeError, ValueError):
        return str(value)


def evidence_text(evidence: dict) -> str:
    """``{"a": 1.23456789, "b": "x", "c": (1, 2)}`` -> ``"a=1.23457; b=x; c=1 -> 2"``
    (numbers to 6 digits; a pair is a value and what it changed to).

    Parameters
    ----------
    evidence : dict
        Name -> value, in the order to print.  A value that converts to float is printed
        with 6 significant digits (``:.6g``), any other as ``str``; a tuple or list (the
        study's value and the alternative's) as its items joined by ``" -> "``.

    Returns
    -------
    str
        The ``name=value`` pairs joined by ``"; "`` (empty for no evidence).
    """
    return "; ".join(f"{key}={_number(value)}" for key, value in evidence.items())


class Claims:
    """The ledger of one paper build's claims (see the module docstring).

    It takes no parameters; the claims made so far are in ``made``.

    Attributes
    ----------
    made : list of Claim
        The claims made, in the order they were made.
    """

    def __init__(self):
        self.made: list[Claim] = []

    def _record(self, name, kind, holds, printed, evidence) -> Claim:
        if any(c.claim == name for c in self.made):
            raise ValueError(f"claim {name!r} is made twice: give each sentence its own name")
        claim = Claim(name, kind, bool(holds), str(printed), evidence_text(evidence))
        self.made.append(claim)
        return claim

    def check(self, name: str, holds, text: str, **evidence) -> str:
        """``text`` if ``holds``; else :class:`ClaimFailed` (the build stops, naming ``name``).

        Parameters
        ----------
        name : str
            The claim's name, unique in the ledger.
        holds
            The claim's condition (truthy or not; recorded as ``bool(holds)``).
        text : str
            The sentence printed when it holds.
        **evidence
            The numbers the claim rests on (:func:`evidence_text`).

        Returns
        -------
        str
            ``text``.

        Raises
        ------
        ClaimFailed
            When ``holds`` is false (the claim is recorded first).
        ValueError
            When a claim named ``name`` was already made.
        """
        claim = self._record(name, "asserted", holds, text, evidence)
        if not claim.holds:
            raise ClaimFailed(claim)
        return text

    def either(self, name: str, holds, if_true: str, if_false: str, **evidence) -> str:
        """``if_true`` if ``holds``, else ``if_false``: the wording the results choose.

        Parameters
        ----------
        name : str
            The claim's name, unique in the ledger.
        holds
            The condition that picks the wording (recorded as ``bool(holds)``).
        if_true, if_false : str
            The wording printed when ``holds`` is true, and when it is false.
        **evidence
            The numbers the claim rests on (:func:`evidence_text`).

        Returns
        -------
        str
            The wording chosen.

        Raises
        ------
        ValueError
            When a claim named ``name`` was already made.
        """
        text = if_true if holds else if_false
        self._record(name, "generated", holds, text, evidence)
        return text

    def frame(self):
        """The claims made as a pandas DataFrame, one row per claim, columns :data:`COLUMNS`."""
        import pandas as pd

        return pd.DataFrame([vars(c) for c in self.made], columns=COLUMNS)

    def write(self, path=None) -> Path | None:
        """The ledger as CSV at ``path`` (default: ``$PAPER_CLAIMS``; nothing if neither).

        Parameters
        ----------
        path : str or Path, optional
            The CSV file to write (:func:`adaptive_inverse.io.save_csv`); when not given (or
            empty), the file named by the environment variable :data:`LEDGER_ENV`.

        Returns
        -------
        Path or None
            The file written, or None when neither ``path`` nor ``$PAPER_CLAIMS`` is set.
        """
        from ..io import save_csv

        path = path or os.environ.get(LEDGER_ENV)
        if not path:
            return None
        save_csv(path, self.frame())
        return Path(path)
