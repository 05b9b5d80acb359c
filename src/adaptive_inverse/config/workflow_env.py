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

__all__ = [
    "SourceFiles",
    "compile_workflow_src",
    "hash_params_without_pandas",
    "module_file",
    "module_imports",
    "package_modules",
    "text_imports",
    "use_workflow_src",
]

#: ``from .x import``, ``from ..sub.x import``, ``from . import x, y as z``,
#: ``from adaptive_inverse.sub.x import``, at any indentation (the package imports lazily
#: inside functions too)
_IMPORT = re.compile(
    r"^[ \t]*from[ \t]+(?:(\.+)([\w.]*)|adaptive_inverse((?:\.\w+)*))[ \t]+import[ \t]+\(?([^\n]*)",
    re.M,
)


def use_workflow_src(src: str) -> None:
    """Put ``src`` first on ``PYTHONPATH`` for the jobs this process starts.

    Parameters
    ----------
    src : str
        The workflow's ``src/`` directory. Changes ``os.environ["PYTHONPATH"]`` of this
        process: ``src``, then the entries it had, without empty ones and without ``src``
        again (calling it twice changes nothing). The running interpreter's ``sys.path``
        is not changed.
    """
    rest = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != src]
    os.environ["PYTHONPATH"] = os.pathsep.join([src, *rest])


def compile_workflow_src(package) -> bool:
    """Write the bytecode of the package's modules whose ``.pyc`` is missing or stale.

    Every job is a new Python process that imports the package from the workflow's ``src/``.
    Where ``PYTHONDONTWRITEBYTECODE`` is set (as on the project's machines), or in a fresh
    clone, no process writes the bytecode, so each job would compile every module it imports
    from source again (about 0.2 s of a simulating job's start-up).  The main process writes
    it once, before any job: what is current is only checked (a ``stat`` per module), and a
    directory that cannot be written (an installed, read-only copy) is left as it is.

    Parameters
    ----------
    package : str or Path
        The package's directory (``src/adaptive_inverse``).

    Returns
    -------
    bool
        Whether every module's bytecode is current now (False for a directory that does not
        exist).
    """
    import compileall

    if not os.path.isdir(package):
        return False
    try:
        return bool(compileall.compile_dir(str(package), quiet=2, workers=1))
    except OSError:
        return False


def hash_params_without_pandas(persistence) -> bool:
    """Make Snakemake serialise the rules' params without importing pandas for them.

    Snakemake compares each job's params with the ones it ran with, serialising every value;
    where pandas is installed, its serialiser imports pandas (0.3 s of every Snakemake start:
    a no-op rerun's DAG build) to hash a ``DataFrame``, ``Series`` or ``Index`` by content, and
    serialises anything else with its built-in serialiser.  This workflow's params are
    plain values from the config.  The replacement gives the built-in serialiser's string
    for every value that is not a pandas object (the same strings, so nothing recorded before
    reruns) and hands a pandas object to Snakemake's own pandas serialiser, which then
    imports pandas: the same result for every value, pandas imported only for a pandas param.

    Parameters
    ----------
    persistence : module
        ``snakemake.persistence``: each of its classes that defines the ``_serialize_param``
        property next to the two serialisers (``_serialize_param_builtin``,
        ``_serialize_param_pandas``) gets the replacement; another layout is left as it is.

    Returns
    -------
    bool
        Whether a class's serialiser was replaced (or already had been).
    """
    own = ("_serialize_param_builtin", "_serialize_param_pandas")
    done = False
    for cls in vars(persistence).values():
        if not isinstance(cls, type) or cls.__module__ != persistence.__name__:
            continue
        current = cls.__dict__.get("_serialize_param")
        if getattr(current, "fget", None) is _serializer:
            done = True
            continue
        if isinstance(current, property) and all(n in cls.__dict__ for n in own):
            cls._serialize_param = property(_serializer)
            done = True
    return done


def _is_pandas(value) -> bool:
    return type(value).__module__.partition(".")[0] == "pandas"


def _serializer(self):
    """``Persistence._serialize_param`` (a property returning the serialiser): the built-in
    one, or Snakemake's pandas one for a pandas object (see
    :func:`hash_params_without_pandas`)."""

    def serialize(value):
        if _is_pandas(value):
            return self._serialize_param_pandas(value)
        return self._serialize_param_builtin(value)

    return serialize


def module_file(package: Path, mod: str) -> Path:
    """The file of module ``mod``, dotted below the package (``"stw.seeks"``, ``"errors"``).

    Parameters
    ----------
    package : Path
        The package's directory (``src/adaptive_inverse``).
    mod : str
        The module, dotted below the package (``"stw.__init__"`` for a subpackage's
        ``__init__``).

    Returns
    -------
    Path
        ``package/stw/seeks.py``; whether it exists is not checked.
    """
    return package.joinpath(*mod.split(".")).with_suffix(".py")


def package_modules(package: Path) -> list[str]:
    """Every module of the package, dotted below it (``__init__`` files left out).

    Parameters
    ----------
    package : Path
        The package's directory (``src/adaptive_inverse``); searched recursively for
        ``*.py`` files.

    Returns
    -------
    list of str
        The modules sorted, e.g. ``["__main__", "config.catalogue", ..., "stw.seeks"]``.
    """
    return sorted(
        f.relative_to(package).with_suffix("").as_posix().replace("/", ".")
        for f in package.rglob("*.py")
        if f.name != "__init__.py"
    )


def module_imports(package: Path, mod: str) -> set[str]:
    """The package's modules that module ``mod`` (dotted below ``package``: ``"stw.seeks"``)
    imports, relative (``.x``, ``..sub.x``, ``from ..sub import x``) or absolute, as dotted
    names below the package, by a text scan: 50x faster than ``ast`` on this package, for
    every DAG build.  A match inside a string only adds a dependency (a conservative rerun),
    never drops one; names of ``from . import (...)`` continued on later lines are not seen
    (the package writes them on one line; a test compares the scan with ``ast`` on every
    module).

    Parameters
    ----------
    package : Path
        The package's directory (``src/adaptive_inverse``).
    mod : str
        The module whose source is scanned, dotted below ``package``.

    Returns
    -------
    set of str
        The imported modules that are files of the package, dotted below it; an import
        of a subpackage (its ``__init__``), of a name that is not a module, or from
        above the package is left out.
    """
    return text_imports(package, module_file(package, mod).read_text(), mod.split(".")[:-1])


def text_imports(package: Path, text: str, here=()) -> set[str]:
    """The package's modules that Python source ``text`` imports (the scan of
    :func:`module_imports`), for a module of the package or a file outside it (a rule's
    script: absolute imports only).

    Parameters
    ----------
    package : Path
        The package's directory (``src/adaptive_inverse``).
    text : str
        The source.
    here : sequence of str
        The subpackage the source is in, as parts below the package (``["stw"]``); empty for
        a top-level module or a file outside the package (a relative import from above the
        package is left out).

    Returns
    -------
    set of str
        The imported modules that are files of the package, dotted below it.
    """
    here = list(here)
    found = set()
    for dots, relative, absolute, names in _IMPORT.findall(text):
        if dots:
            up = len(dots) - 1
            if up > len(here):
                continue  # above the package
            base = here[: len(here) - up] + [p for p in relative.split(".") if p]
        else:
            base = [p for p in absolute.split(".") if p]
        target = ".".join(base)
        if target and module_file(package, target).is_file():
            found.add(target)
        else:  # from <package> import a, b as c: a, b may be modules
            for n in names.split(","):
                name = n.strip(" ()").split()[0] if n.strip(" ()") else ""
                if name:
                    candidate = ".".join([*base, name])
                    if module_file(package, candidate).is_file():
                        found.add(candidate)
    return found


class SourceFiles:
    """The rules' ``src()``: the source files of package modules and of all they import.

    Declared as a rule's inputs, so a code change reruns exactly the rules whose scripts
    use that code.  The schema is an input wherever :mod:`.defaults` (which reads it) is.

    Parameters
    ----------
    package : Path
        The package's directory (``src/adaptive_inverse``).
    name : callable
        How a rule names a file (a path relative to the working directory, or absolute when
        the workflow runs as a module of another).
    """

    def __init__(self, package: Path, name=str):
        self.package = Path(package)
        self.name = name
        self._imports: dict[str, set[str]] = {}
        self._files: dict[tuple, list[str]] = {}

    def __call__(self, *mods: str) -> list[str]:
        """The files of modules ``mods`` (dotted below the package: ``"stw.seeks"``).

        Raises
        ------
        ValueError
            If a module is not in the package.
        """
        key = tuple(sorted(mods))
        if key not in self._files:
            self._files[key] = self._walk(key)
        return list(self._files[key])

    def _walk(self, mods) -> list[str]:
        unknown = [m for m in mods if not module_file(self.package, m).is_file()]
        if unknown:
            raise ValueError(f"src(): no module {unknown} in {self.package} (dotted: 'stw.seeks')")
        todo, seen = [*mods, "__init__"], set()
        while todo:
            mod = todo.pop()
            if mod in seen:
                continue
            seen.add(mod)
            if mod not in self._imports:
                self._imports[mod] = module_imports(self.package, mod)
            todo.extend(self._imports[mod])
            if "." in mod:  # importing it runs its subpackage's __init__
                todo.append(mod.rsplit(".", 1)[0] + ".__init__")
        files = [module_file(self.package, m) for m in seen]
        if "config.defaults" in seen:
            files.append(self.package / "schemas" / "config.schema.yaml")
        return sorted(self.name(f) for f in files)
