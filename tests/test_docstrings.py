"""The public API is documented: every module says what it exports (``__all__``), and every
exported function and class documents each of its parameters in a numpydoc ``Parameters``
section (python-control's ``docstrings_test.py`` checks its package the same way)."""

import importlib
import inspect
from pathlib import Path

import pytest

import adaptive_inverse
from adaptive_inverse.config.workflow_env import package_modules

PACKAGE = Path(adaptive_inverse.__file__).parent
#: every module but the command that runs on import
MODULES = [m for m in package_modules(PACKAGE) if m != "__main__"]


def documented_parameters(doc: str) -> set[str]:
    """The names a numpydoc ``Parameters`` (or ``Attributes``, ``Other Parameters``) section
    lists: ``name : type``, ``a, b : type`` or a bare ``name`` at the section's indentation."""
    names = set()
    lines = inspect.cleandoc(doc or "").splitlines()
    i = 0
    while i < len(lines):
        if lines[i].strip() in ("Parameters", "Attributes", "Other Parameters") and (
            i + 1 < len(lines) and set(lines[i + 1].strip()) == {"-"}
        ):
            i += 2
            while i < len(lines) and not (
                i + 1 < len(lines) and lines[i + 1].strip() and set(lines[i + 1].strip()) == {"-"}
            ):
                line = lines[i]
                if line and not line[0].isspace():
                    head = line.split(" : ")[0].rstrip(":").strip()
                    for name in head.split(","):
                        names.add(name.strip().lstrip("*"))
                i += 1
            continue
        i += 1
    return names


def _signature_parameters(obj) -> list[str]:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [
        p.name
        for p in sig.parameters.values()
        if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]


def test_the_section_parser_reads_numpydoc():
    doc = """Summary.

    Parameters
    ----------
    a : int
        The a.
    b, c : float
        Two more.
    *rest
        Ignored.
    flag

    Returns
    -------
    x : int
    """
    assert documented_parameters(doc) == {"a", "b", "c", "rest", "flag"}
    assert documented_parameters("No sections.") == set()


@pytest.mark.parametrize("mod", MODULES)
def test_every_module_declares_what_it_exports(mod):
    module = importlib.import_module(f"adaptive_inverse.{mod}")
    exported = getattr(module, "__all__", None)
    assert isinstance(exported, (list, tuple)), f"{mod}: no __all__"
    assert len(exported) == len(set(exported)), f"{mod}: a name twice in __all__"
    missing = [n for n in exported if not hasattr(module, n)]
    assert missing == [], f"{mod}: __all__ names what it does not define"


@pytest.mark.parametrize("mod", MODULES)
def test_every_exported_name_documents_its_parameters(mod):
    module = importlib.import_module(f"adaptive_inverse.{mod}")
    problems = []
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue  # a constant
        if getattr(obj, "__module__", None) != module.__name__:
            continue  # re-exported: documented where it is defined
        doc = obj.__doc__ if inspect.isfunction(obj) else inspect.getdoc(obj)
        if inspect.isclass(obj) and obj.__doc__ is None:
            doc = None
        if not doc or not doc.strip():
            problems.append(f"{name}: no docstring")
            continue
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            continue  # an exception's parameter is its message
        wanted = _signature_parameters(obj)
        undocumented = [p for p in wanted if p not in documented_parameters(doc)]
        if undocumented:
            problems.append(f"{name}: parameters {undocumented} not in its Parameters section")
    assert problems == [], f"{mod}:\n  " + "\n  ".join(problems)
