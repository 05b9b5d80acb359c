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

``scipy.signal`` also imports ``scipy.stats`` (0.25-0.4 s more), for one name:
``_peak_finding`` takes ``scoreatpercentile`` for ``find_peaks_cwt``, which no job calls.  While
``scipy.signal`` is imported, ``scipy.stats`` is a stand-in (:data:`DEFERRED`) whose
``scoreatpercentile`` imports the real ``scipy.stats`` at its first call and hands it on; the
stand-in is removed right after, so ``import scipy.stats`` is SciPy's own for whoever asks.
If the import fails with the stand-in (a SciPy that takes more from ``scipy.stats`` at import),
it is retried as SciPy's own.
"""

from __future__ import annotations

import importlib
import sys
from contextlib import contextmanager
from functools import lru_cache

import numpy as np

__all__ = [
    "DEFERRED",
    "NUMPY_TOOLS",
    "lfilter",
    "python_control",
    "scipy_module",
    "scipy_signal",
    "skip_scipy_docstring_notes",
]

#: NumPy's subpackages that SciPy's array-API layer would import only to copy their names.
NUMPY_TOOLS = ("f2py", "testing")

#: What ``scipy.signal`` takes from ``scipy.stats`` at import (``scipy.signal._peak_finding``):
#: the stand-in's forwarders.
DEFERRED = ("scoreatpercentile",)


def _forwarder(name: str):
    """``scipy.stats.<name>``, imported at the first call."""

    def call(*args, **kwargs):
        return getattr(importlib.import_module("scipy.stats"), name)(*args, **kwargs)

    call.__name__ = call.__qualname__ = name
    call.__doc__ = f"``scipy.stats.{name}``, imported at the first call."
    return call


def _import_signal(name: str):
    """``scipy.<name>`` (``signal`` or below it) with ``scipy.stats`` deferred (the module's
    docstring says why), or as SciPy's own if that fails or ``scipy.stats`` is loaded."""
    if "scipy.stats" in sys.modules or "scipy.signal" in sys.modules:
        return importlib.import_module(f"scipy.{name}")
    import types

    stand_in = types.ModuleType("scipy.stats", "scipy.stats, deferred: only forwarders")
    for n in DEFERRED:
        setattr(stand_in, n, _forwarder(n))
    before = set(sys.modules)
    sys.modules["scipy.stats"] = stand_in
    try:
        module = importlib.import_module(f"scipy.{name}")
        # a module that kept the stand-in itself (``from scipy import stats``) would meet it
        # later: then the import is redone as SciPy's own
        kept = any(
            v is stand_in for m in set(sys.modules) - before for v in vars(sys.modules[m]).values()
        )
    except ImportError:
        kept = True
    finally:
        if sys.modules.get("scipy.stats") is stand_in:
            del sys.modules["scipy.stats"]
    if not kept:
        return module
    for m in set(sys.modules) - before:
        del sys.modules[m]
    return importlib.import_module(f"scipy.{name}")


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
    if name == "signal" or name.startswith("signal."):
        return _import_signal(name)
    return importlib.import_module(f"scipy.{name}")


def scipy_signal():
    """``scipy.signal``, imported after :func:`skip_scipy_docstring_notes`, ``scipy.stats``
    deferred."""
    return scipy_module("signal")


def python_control():
    """The ``control`` package, imported after :func:`skip_scipy_docstring_notes` and
    :func:`scipy_signal` (which it imports)."""
    scipy_signal()
    return importlib.import_module("control")


@lru_cache(maxsize=1)
def _linear_filter():
    """SciPy's filter routine behind ``lfilter`` (None if this SciPy has none)."""
    try:
        return getattr(scipy_module("signal._sigtools"), "_linear_filter", None)
    except ImportError:
        return None


def lfilter(b, a, x):
    """``scipy.signal.lfilter(b, a, x)`` of 1-D float arrays, no initial state: for a
    denominator of two or more coefficients SciPy's own filter routine, called as ``lfilter``
    calls it there (``scipy.signal._sigtools._linear_filter(b, a, x, -1)``) without the
    argument checks and array-API dispatch around it (about half of its 6 us per call, which
    ``adaptive_safe``'s prediction gate pays three times per drive and seek); anything else,
    or a SciPy without that routine, goes to ``lfilter`` itself.  The same values bit for bit
    (tested against ``lfilter``).

    Parameters
    ----------
    b, a : ndarray
        Numerator and denominator coefficients (powers of ``z^-1``).
    x : ndarray
        The signal.

    Returns
    -------
    ndarray
        The filtered signal.
    """
    routine = _linear_filter()
    plain = (
        routine is not None
        and type(b) is type(a) is type(x) is np.ndarray
        and b.ndim == a.ndim == x.ndim == 1
        and b.size > 0
        and a.size > 1
        and b.dtype == a.dtype == x.dtype == np.float64
    )
    if plain:
        return routine(b, a, x, -1)
    return scipy_signal().lfilter(b, a, x)
