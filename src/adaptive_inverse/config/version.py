"""The package's version (one source) and the git commit of the workflow checkout.

``adaptive_inverse.__version__`` is :func:`package_version`: the ``version`` of the
checkout's ``pyproject.toml`` when this package runs from a checkout (its ``src/``), else
the installed distribution's metadata (a wheel).  The checkout comes first because the
code running is the checkout's, whatever copy may also be installed: the pipeline's jobs
import the workflow's own ``src/`` ahead of any installed ``adaptive-inverse``.

:func:`version_info` adds the checkout's git commit for the paper and the report, and
:func:`describe` writes that record as one line; neither needs git to be installed (the
commit is then ``"unknown"``, as it is outside a checkout).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tomllib
from functools import cache
from pathlib import Path

__all__ = [
    "CHECKOUT",
    "DISTRIBUTION",
    "describe",
    "package_version",
    "pyproject_version",
    "version_info",
]

DISTRIBUTION = "adaptive-inverse"
#: the repository this file lies in when it runs from a checkout (src/adaptive_inverse/..)
CHECKOUT = Path(__file__).resolve().parents[3]
#: git's variables that would point it at another repository than the one asked about
_GIT_VARIABLES = ("GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE", "GIT_CEILING_DIRECTORIES")


def pyproject_version(root: str | Path) -> str | None:
    """``project.version`` of ``root/pyproject.toml`` if it is this project's, else None.

    Parameters
    ----------
    root : str or Path
        The directory whose ``pyproject.toml`` is read.

    Returns
    -------
    str or None
        The version string; None if the file is missing or unreadable, is not valid TOML,
        has no ``[project]`` table, names another project than :data:`DISTRIBUTION`, or
        its ``version`` is not a string (e.g. declared ``dynamic``).
    """
    try:
        project = tomllib.loads((Path(root) / "pyproject.toml").read_text())["project"]
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, KeyError, TypeError):
        return None
    if project.get("name") != DISTRIBUTION or not isinstance(project.get("version"), str):
        return None
    return project["version"]


@cache
def package_version() -> str:
    """The version of the running code: the checkout's ``pyproject.toml``, else the
    installed metadata, else ``0+unknown`` (neither, e.g. a bare copy of ``src/``).

    Computed once per process (cached).

    Returns
    -------
    str
        :func:`pyproject_version` of :data:`CHECKOUT` if it is this project's checkout,
        else the installed :data:`DISTRIBUTION`'s version, else ``"0+unknown"``.
    """
    found = pyproject_version(CHECKOUT)
    if found is not None:
        return found
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        return "0+unknown"


def _git(root: Path, *args: str) -> str | None:
    """``git -C root ARGS``'s output, or None (no git, not a repository, an error)."""
    git = shutil.which("git")
    if git is None:
        return None
    env = {k: v for k, v in os.environ.items() if k not in _GIT_VARIABLES}
    try:
        proc = subprocess.run(
            [git, "-C", str(root), *args],
            capture_output=True,
            text=True,
            env=env,
            timeout=30,
            stdin=subprocess.DEVNULL,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout if proc.returncode == 0 else None


def version_info(root: str | Path | None = None) -> dict:
    """``{"version": ..., "commit": short sha or "unknown", "dirty": bool}`` of the
    workflow checkout ``root`` (default: the one this package runs from).

    ``commit`` is ``"unknown"`` where ``root`` is no git checkout of its own (a wheel, an
    exported tree: a repository around it does not count) or git is not installed;
    ``dirty`` is True when tracked files differ from that commit (untracked files do not
    count, as with ``git describe --dirty``), False when it cannot be known.

    Parameters
    ----------
    root : str, Path or None
        The workflow checkout; None: :data:`CHECKOUT`. Only a ``root`` with a ``.git`` of
        its own (a directory, or the file of a worktree or submodule) is asked; git runs
        without the ``GIT_DIR``-like variables that would point it elsewhere.

    Returns
    -------
    dict
        ``version`` (:func:`package_version`, whatever ``root`` is), ``commit`` (str) and
        ``dirty`` (bool).
    """
    root = CHECKOUT if root is None else Path(root)
    info = {"version": package_version(), "commit": "unknown", "dirty": False}
    if not (root / ".git").exists():  # a directory, or a file (worktree, submodule)
        return info
    head = _git(root, "rev-parse", "--short", "HEAD")
    if not head or not head.strip():
        return info
    status = _git(root, "status", "--porcelain", "--untracked-files=no")
    info["commit"] = head.strip()
    info["dirty"] = bool(status and status.strip())
    return info


def describe(info: dict) -> str:
    """A :func:`version_info` record as text: ``"adaptive-inverse 0.1.0 at commit 5e57b22"``,
    ``" (uncommitted changes)"`` after it when dirty, ``"adaptive-inverse 0.1.0 (commit
    unknown)"`` without a commit.

    Parameters
    ----------
    info : dict
        A :func:`version_info` record: ``version``, and optionally ``commit`` (absent:
        ``"unknown"``) and ``dirty`` (absent: False).

    Returns
    -------
    str
        The one line.
    """
    text = f"{DISTRIBUTION} {info['version']}"
    if info.get("commit", "unknown") == "unknown":
        return text + " (commit unknown)"
    text += f" at commit {info['commit']}"
    return text + " (uncommitted changes)" if info.get("dirty") else text
