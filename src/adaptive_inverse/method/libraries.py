"""``scipy.signal`` and python-control, imported without SciPy's docstring rewriting.

Every simulating job of the workflow imports ``scipy.signal`` (filters, ``tf2ss``), and
every job that makes a ``TransferFunction`` imports python-control, which imports it too.
SciPy 1.17 decorates each of its array-API functions with ``xp_capabilities``, which parses
the function's docstring (numpydoc's ``FunctionDoc``) at import to append a table of the
array backends it supports.  That parse is about 0.33 s of the 0.83 s ``import scipy.signal``
takes on the project's machines (``benchmarks/bench_startup.py`` measures a job's start-up),
paid once per job process, ~120 times per run of the default study; no job reads those
docstrings.

:func:`scipy_signal` and :func:`python_control` import the libraries with that one step
skipped: the decorator still runs (it registers the function's capabilities for SciPy's own
test suite) and the function keeps its own docstring, without the appended table.  The
functions themselves are untouched.  If SciPy's private layout differs from the one this was
measured on (``scipy._lib._array_api.FunctionDoc``), nothing is changed and the import is
SciPy's own.  Modules of this package import ``scipy.signal`` and ``control`` through these
two functions, inside the functions that need them (a test checks that none does otherwise).
"""

from __future__ import annotations

import importlib

__all__ = ["python_control", "scipy_signal", "skip_scipy_docstring_notes"]


class _OwnDocstring:
    """Stands in for numpydoc's ``FunctionDoc`` in ``xp_capabilities``: its ``Notes`` take any
    appended note and drop it, and its text is a signature line (which the decorator strips)
    followed by the function's own docstring."""

    def __init__(self, f):
        self._doc = getattr(f, "__doc__", None) or ""

    def __getitem__(self, section: str) -> list:
        return []

    def __str__(self) -> str:
        return "\n" + self._doc


def skip_scipy_docstring_notes() -> bool:
    """Make SciPy's ``xp_capabilities`` keep docstrings as they are (the module's docstring
    says why); idempotent.

    Returns
    -------
    bool
        Whether SciPy's layout was the one expected (so that the step is skipped from now on).
    """
    try:
        array_api = importlib.import_module("scipy._lib._array_api")
    except ImportError:
        return False
    if getattr(array_api, "FunctionDoc", None) is _OwnDocstring:
        return True
    if not (hasattr(array_api, "FunctionDoc") and hasattr(array_api, "xp_capabilities")):
        return False
    array_api.FunctionDoc = _OwnDocstring
    return True


def scipy_signal():
    """``scipy.signal``, imported after :func:`skip_scipy_docstring_notes`."""
    skip_scipy_docstring_notes()
    return importlib.import_module("scipy.signal")


def python_control():
    """The ``control`` package, imported after :func:`skip_scipy_docstring_notes`."""
    skip_scipy_docstring_notes()
    return importlib.import_module("control")
