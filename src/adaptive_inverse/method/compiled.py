"""Where the compiled kernels of :mod:`.blas_kernels` run: the process's choice.

They give numpy's bits (each is tested against the numpy code it replaces), so the choice sets
only the speed.  It is not free: a process pays numba's import and runtime start (about 0.5 s,
measured in a simulating job, whose own imports are already paid) the first time it runs one,
which is more than one 1000-seek run of a single drive saves.  So, by default, they run in a
process that already runs numba for something else (the fixed covariance's and the UD form's
RLS, the DSP table's fixed-point words, or every job of a local run, forked from the warm
worker that has loaded them: :mod:`adaptive_inverse.pipeline.warm`), and numpy runs elsewhere.

The environment variable :data:`ENV` sets it: ``auto`` (the default, as above), ``always``
(a long interactive session, a benchmark of the compiled path) or ``never``.  A caller's
explicit ``compiled=True`` / ``False`` overrides it.
"""

from __future__ import annotations

import os
import sys

__all__ = ["ENV", "CHOICES", "choice", "wanted"]

#: The environment variable that sets where the compiled kernels run.
ENV = "ADAPTIVE_INVERSE_COMPILED"
#: Its allowed values.
CHOICES = ("auto", "always", "never")


def choice() -> str:
    """The process's choice from :data:`ENV`.

    Returns
    -------
    str
        One of :data:`CHOICES` (``auto`` where :data:`ENV` is unset or empty).

    Raises
    ------
    ValueError
        If :data:`ENV` has a value other than :data:`CHOICES`.
    """
    value = os.environ.get(ENV, "auto").strip().lower() or "auto"
    if value not in CHOICES:
        raise ValueError(f"{ENV}={os.environ[ENV]!r}: allowed values are {', '.join(CHOICES)}")
    return value


def wanted(compiled: bool | None = None) -> bool:
    """Whether to run a compiled kernel now.

    Parameters
    ----------
    compiled : bool or None
        The caller's choice; None: the process's (:data:`ENV`).

    Returns
    -------
    bool
        ``compiled`` if given; else true for ``always``, false for ``never``, and for ``auto``
        whether numba is already imported in this process.

    Raises
    ------
    ValueError
        If :data:`ENV` has a value other than :data:`CHOICES`.
    """
    if compiled is not None:
        return bool(compiled)
    value = choice()
    if value == "auto":
        return "numba" in sys.modules
    return value == "always"
