"""The environment of the pipeline's jobs: they import this workflow's own package, and
each rule declares the package's source its script uses (:func:`module_imports`).

The Snakefile calls :func:`use_workflow_src` with its ``src/``: it is put
first on ``PYTHONPATH``, which every job's interpreter searches before any
installed copy (a ``.pth`` of another checkout, a wheel), so a moved
checkout, a second clone sharing a venv or a deployed module runs its own code.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

#: ``from .x import``, ``from . import x, y as z``, ``from adaptive_inverse.x import``, at any
#: indentation (the package imports lazily inside functions too)
_IMPORT = re.compile(
    r"^[ \t]*from[ \t]+(?:\.(\w*)|adaptive_inverse\.(\w+))[ \t]+import[ \t]+\(?([^\n]*)",
    re.M,
)


def use_workflow_src(src: str) -> None:
    """Put ``src`` first on ``PYTHONPATH`` for the jobs this process starts."""
    rest = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != src]
    os.environ["PYTHONPATH"] = os.pathsep.join([src, *rest])


def module_imports(package: Path, mod: str) -> set[str]:
    """The package's modules that ``package/mod.py`` imports (relative or absolute), by a
    text scan: 50x faster than ``ast`` on this package, for every DAG build.  A match
    inside a string only adds a dependency (a conservative rerun), never drops one; names
    of ``from . import (...)`` continued on later lines are not seen (the package writes
    them on one line; a test compares the scan with ``ast`` on every module)."""
    found = set()
    for relative, absolute, names in _IMPORT.findall((package / f"{mod}.py").read_text()):
        if relative or absolute:
            found.add(relative or absolute)
        else:  # from . import a, b as c
            found.update(n.strip(" ()").split()[0] for n in names.split(",") if n.strip(" ()"))
    return {m for m in found if (package / f"{m}.py").is_file()}
