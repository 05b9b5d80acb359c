"""The package's import graph, as the workflow's ``src()`` walks it
(``adaptive_inverse.workflow_env.module_imports``, lazy imports inside functions included):
no module imports itself back through others, so each one can be read, tested and replaced
from the bottom up."""

from pathlib import Path

import adaptive_inverse
from adaptive_inverse.workflow_env import module_imports

PACKAGE = Path(adaptive_inverse.__file__).parent
MODULES = sorted(p.stem for p in PACKAGE.glob("*.py"))


def _graph():
    # a module naming itself (the text scan reads its docstring too) is no cycle
    return {m: (set(module_imports(PACKAGE, m)) & set(MODULES)) - {m} for m in MODULES}


def _cycle(graph):
    """One import cycle as a list of modules, or None (depth-first search)."""
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == "open":
                return stack[stack.index(n) :] + [n]
            if n not in state and (found := visit(n)):
                return found
        stack.pop()
        state[m] = "done"
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_the_package_has_no_import_cycles():
    cycle = _cycle(_graph())
    assert cycle is None, " -> ".join(cycle)


def test_the_cycle_finder_finds_a_cycle_and_only_one():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set(), "c": {"a"}, "d": {"d"}}) == ["d", "d"]
    assert _cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_every_exception_is_a_study_error_defined_in_errors():
    """One place for the package's exceptions, all under ``StudyError`` (a job logs their
    message and exits instead of printing a traceback); the modules re-export them by name."""
    import importlib
    import inspect

    from adaptive_inverse.errors import StudyError

    found = {}
    for m in MODULES:
        if m in ("__init__", "__main__"):  # __main__ runs the CLI on import
            continue
        module = importlib.import_module(f"adaptive_inverse.{m}")
        for name, obj in vars(module).items():
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                if obj.__module__.startswith("adaptive_inverse"):
                    found[f"{m}.{name}"] = obj
    assert found, "no exception found: the walk is broken"
    for where, cls in found.items():
        assert cls.__module__ == "adaptive_inverse.errors", (where, cls.__module__)
        assert issubclass(cls, StudyError), where
    assert "inversion.InversionError" in found and "validation.ConfigError" in found
