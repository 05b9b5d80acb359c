"""The package's layers, as the workflow's ``src()`` walks its imports
(``adaptive_inverse.config.workflow_env.module_imports``, lazy imports inside functions
included): each module imports only its own layer and those below it, the configuration
layer (what the DAG imports) loads no numerical library, and no module imports itself back
through others, so each can be read, tested and replaced from the bottom up."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import adaptive_inverse
from adaptive_inverse.config.workflow_env import module_imports, package_modules

PACKAGE = Path(adaptive_inverse.__file__).parent
MODULES = package_modules(PACKAGE)

#: bottom to top; a module may import its own layer and any lower one
LAYERS = ["errors", "io", "config", "method", "stw", "studies", "plots", "pipeline"]
#: what the configuration layer may import: the DAG builds without the numerical stack
CONFIG_MAY_IMPORT = {"errors", "config"}
NUMERICAL = ("numpy", "scipy", "control", "pandas", "matplotlib")


def layer(mod: str) -> str:
    return mod.split(".")[0]


def _graph():
    # a module naming itself (the text scan reads its docstring too) is no cycle
    return {m: set(module_imports(PACKAGE, m)) - {m} for m in MODULES}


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


def test_every_module_is_in_a_layer():
    assert {layer(m) for m in MODULES if m != "__main__"} == set(LAYERS)
    assert len(MODULES) > 45  # the walk found the subpackages


def test_every_module_imports_only_its_own_layer_or_lower_ones():
    graph = _graph()
    assert sum(map(len, graph.values())) > 120  # the scan found the imports (146 at the split)
    upward = [
        f"{m} -> {n}"
        for m, deps in graph.items()
        if m != "__main__"
        for n in deps
        if LAYERS.index(layer(n)) > LAYERS.index(layer(m))
    ]
    assert upward == []


def test_the_configuration_layer_imports_no_numerical_library():
    """What the DAG imports to name jobs and hash params: stdlib, yaml, itself, errors."""
    config = [m for m in MODULES if layer(m) == "config"]
    for m in config:
        assert {layer(n) for n in module_imports(PACKAGE, m)} <= CONFIG_MAY_IMPORT, m
        text = (PACKAGE / f"{m.replace('.', '/')}.py").read_text()
        found = re.findall(rf"^\s*(?:import|from)\s+({'|'.join(NUMERICAL)})\b", text, re.M)
        assert found == [], (m, found)
    code = (
        "import sys, importlib\n"
        f"for m in {config!r}: importlib.import_module('adaptive_inverse.' + m)\n"
        f"print(sorted(n for n in {NUMERICAL!r} if n in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_package_has_no_import_cycles():
    cycle = _cycle(_graph())
    assert cycle is None, " -> ".join(cycle)


def test_the_cycle_finder_finds_a_cycle_and_only_one():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set(), "c": {"a"}, "d": {"d"}}) == ["d", "d"]
    assert _cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


@pytest.mark.parametrize(
    "line, found",
    [
        ("from .b import x", {"low.b"}),
        ("from ..top import x", {"top"}),
        ("from ..high.c import x, y", {"high.c"}),
        ("from ..high import c, d as e", {"high.c", "high.d"}),
        ("from . import b", {"low.b"}),
        ("    from adaptive_inverse.high.c import x", {"high.c"}),
        ("from ...outside import x", set()),
    ],
)
def test_the_walker_resolves_imports_across_subpackages(tmp_path, line, found):
    for f in ("top.py", "low/__init__.py", "low/a.py", "low/b.py", "high/c.py", "high/d.py"):
        (tmp_path / f).parent.mkdir(exist_ok=True)
        (tmp_path / f).write_text("")
    (tmp_path / "low" / "a.py").write_text(line + "\n")
    assert module_imports(tmp_path, "low.a") == found


def test_every_exception_is_a_study_error_defined_in_errors():
    """One place for the package's exceptions, all under ``StudyError`` (a job logs their
    message and exits instead of printing a traceback); the modules re-export them by name."""
    import importlib
    import inspect

    from adaptive_inverse.errors import StudyError

    found = {}
    for m in MODULES:
        if m == "__main__":  # runs the CLI on import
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
    assert "method.inversion.InversionError" in found and "pipeline.validation.ConfigError" in found
