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

#: Environment variable naming the file the paper build wants the ledger in
#: (:func:`adaptive_inverse.pipeline.paper.execute_notebook` sets it).
LEDGER_ENV = "PAPER_CLAIMS"

COLUMNS = ["claim", "kind", "holds", "printed", "evidence"]


@dataclass(frozen=True)
class Claim:
    """One sentence's claim: ``claim``, its name (unique in a build), ``kind`` (``asserted`` or
    ``generated``), whether it ``holds``, the words ``printed`` and the ``evidence`` it
    rests on (``name=value`` pairs, as the results give them)."""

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
    (numbers to 6 digits; a pair is a value and what it changed to)."""
    return "; ".join(f"{key}={_number(value)}" for key, value in evidence.items())


class Claims:
    """The ledger of one paper build's claims (see the module docstring)."""

    def __init__(self):
        self.made: list[Claim] = []

    def _record(self, name, kind, holds, printed, evidence) -> Claim:
        if any(c.claim == name for c in self.made):
            raise ValueError(f"claim {name!r} is made twice: give each sentence its own name")
        claim = Claim(name, kind, bool(holds), str(printed), evidence_text(evidence))
        self.made.append(claim)
        return claim

    def check(self, name: str, holds, text: str, **evidence) -> str:
        """``text`` if ``holds``; else :class:`ClaimFailed` (the build stops, naming ``name``)."""
        claim = self._record(name, "asserted", holds, text, evidence)
        if not claim.holds:
            raise ClaimFailed(claim)
        return text

    def either(self, name: str, holds, if_true: str, if_false: str, **evidence) -> str:
        """``if_true`` if ``holds``, else ``if_false``: the wording the results choose."""
        text = if_true if holds else if_false
        self._record(name, "generated", holds, text, evidence)
        return text

    def frame(self):
        import pandas as pd

        return pd.DataFrame([vars(c) for c in self.made], columns=COLUMNS)

    def write(self, path=None) -> Path | None:
        """The ledger as CSV at ``path`` (default: ``$PAPER_CLAIMS``; nothing if neither)."""
        from ..io import save_csv

        path = path or os.environ.get(LEDGER_ENV)
        if not path:
            return None
        save_csv(path, self.frame())
        return Path(path)
