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
two functions, inside the functions that need them, and every other SciPy subpackage through
:func:`scipy_module` (a test checks that none does otherwise).

The same import also loads two of NumPy's tool packages no job uses, ``numpy.f2py`` (the Fortran
wrapper generator) and ``numpy.testing``: SciPy's array-API layer copies every public name of
``numpy`` into its NumPy namespace (``array_api_compat``'s ``clone_module``), and asking for
those names makes NumPy import them (about 0.19 s of a job's start-up).  They are left out of
the names NumPy lists (:data:`NUMPY_TOOLS`) while that layer is imported, and listed again
right after: ``numpy.testing`` and ``numpy.f2py`` import as before for whoever asks, and SciPy
reaches ``testing`` through its namespace only for CuPy and PyTorch arrays.
"""

from __future__ import annotations

import importlib
import sys
from contextlib import contextmanager

__all__ = [
    "NUMPY_TOOLS",
    "python_control",
    "scipy_module",
    "scipy_signal",
    "skip_scipy_docstring_notes",
]

#: NumPy's subpackages that SciPy's array-API layer would import only to copy their names.
NUMPY_TOOLS = ("f2py", "testing")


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
    array_api = sys.modules.get("scipy._lib._array_api")
    if array_api is None:  # the first SciPy import of this process (called on every import)
        try:
            with _numpy_tools_unlisted():
                array_api = importlib.import_module("scipy._lib._array_api")
        except ImportError:
            return False
    if getattr(array_api, "FunctionDoc", None) is _OwnDocstring:
        return True
    if not (hasattr(array_api, "FunctionDoc") and hasattr(array_api, "xp_capabilities")):
        return False
    array_api.FunctionDoc = _OwnDocstring
    return True


@contextmanager
def _numpy_tools_unlisted():
    """:data:`NUMPY_TOOLS` left out of ``numpy.__all__`` and ``dir(numpy)`` inside the block."""
    import numpy

    listed, listing = numpy.__all__, numpy.__dir__
    numpy.__all__ = [n for n in listed if n not in NUMPY_TOOLS]
    numpy.__dir__ = lambda: [n for n in listing() if n not in NUMPY_TOOLS]
    try:
        yield
    finally:
        numpy.__all__, numpy.__dir__ = listed, listing


def scipy_module(name: str):
    """``scipy.<name>`` (``"linalg"``, ``"optimize"``), imported after
    :func:`skip_scipy_docstring_notes`: whichever SciPy subpackage a job imports first, SciPy's
    array-API layer is imported as the module's docstring says.

    Parameters
    ----------
    name : str
        The subpackage, dotted below ``scipy``.

    Returns
    -------
    module
    """
    skip_scipy_docstring_notes()
    return importlib.import_module(f"scipy.{name}")


def scipy_signal():
    """``scipy.signal``, imported after :func:`skip_scipy_docstring_notes`."""
    return scipy_module("signal")


def python_control():
    """The ``control`` package, imported after :func:`skip_scipy_docstring_notes`."""
    skip_scipy_docstring_notes()
    return importlib.import_module("control")
