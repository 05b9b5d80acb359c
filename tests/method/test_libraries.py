"""``scipy.signal`` and python-control through :mod:`adaptive_inverse.method.libraries`: the
same functions, their own docstrings, no appended array-API table, and no module of the
package importing either library another way."""

import inspect
import json
import re
import subprocess
import sys
import types
from pathlib import Path

import adaptive_inverse
from adaptive_inverse.method import libraries

PACKAGE = Path(adaptive_inverse.__file__).parent

_PROBE = """
import inspect, json, sys
{setup}
import numpy as np
from scipy._lib import _array_api
b, a = signal.butter(4, 0.2)
y = signal.lfilter(b, a, np.arange(16.0))
print(json.dumps({{
    "y": y.tolist(), "b": b.tolist(), "a": a.tolist(),
    "doc": inspect.getdoc(signal.lfilter),
    "own": type(_array_api.FunctionDoc).__name__ == "type"
           and _array_api.FunctionDoc.__name__ == "_OwnDocstring",
    "control": "control" in sys.modules,
}}))
"""


def _probe(setup: str) -> dict:
    code = _PROBE.format(setup=setup)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_scipy_signal_is_scipys_own_with_its_docstrings_minus_the_table():
    plain = _probe("from scipy import signal")
    ours = _probe(
        "from adaptive_inverse.method.libraries import scipy_signal\nsignal = scipy_signal()"
    )
    assert ours["own"] and not plain["own"]
    for key in ("y", "b", "a"):  # the same functions: the same numbers, bit for bit
        assert ours[key] == plain[key]
    table = "**Array API Standard Support**"
    assert table in plain["doc"] and table not in ours["doc"]
    # the same docstring otherwise (numpydoc re-renders the plain one: compare its parts)
    assert ours["doc"].splitlines()[0] == plain["doc"].splitlines()[0]
    for section in ("Parameters\n----------", "Returns\n-------", "Notes\n-----", "Examples"):
        assert section in plain["doc"] and section in ours["doc"], section


def test_python_control_comes_through_the_same_step():
    ours = _probe(
        "from adaptive_inverse.method.libraries import python_control, scipy_signal\n"
        "control = python_control()\nsignal = scipy_signal()"
    )
    assert ours["own"] and ours["control"]
    assert "**Array API Standard Support**" not in ours["doc"]


def test_another_scipy_layout_is_left_alone(monkeypatch):
    """A SciPy without the private names (another release) is imported as it is."""
    fake = types.ModuleType("scipy._lib._array_api")
    monkeypatch.setitem(sys.modules, "scipy._lib._array_api", fake)
    assert libraries.skip_scipy_docstring_notes() is False
    assert not hasattr(fake, "FunctionDoc")
    fake.FunctionDoc, fake.xp_capabilities = object, object
    assert libraries.skip_scipy_docstring_notes() is True
    assert fake.FunctionDoc is libraries._OwnDocstring
    assert libraries.skip_scipy_docstring_notes() is True  # idempotent


def test_the_stand_in_keeps_a_docstring_through_the_decorators_steps():
    def f():
        """Summary.

        Notes
        -----
        Text.
        """

    doc = libraries._OwnDocstring(f)
    doc["Notes"].append("a table")
    # xp_capabilities: ``str(doc).split("\\n", 1)[1].lstrip(" \\n")`` removes the signature
    assert str(doc).split("\n", 1)[1].lstrip(" \n") == f.__doc__.lstrip(" \n")
    assert str(libraries._OwnDocstring(len)).split("\n", 1)[1] == len.__doc__
    assert str(libraries._OwnDocstring(object())) == "\n" + object.__doc__
    assert str(libraries._OwnDocstring(types.SimpleNamespace(__doc__=None))) == "\n"


#: a line that imports scipy.signal or python-control
_DIRECT = re.compile(
    r"^\s*(?:from\s+scipy\b|import\s+scipy\b|import\s+control\b|from\s+control\b)", re.M
)


def test_no_module_imports_scipy_or_control_around_the_helper():
    """Outside ``if TYPE_CHECKING:`` blocks (annotations only, never run)."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            if not _DIRECT.match(line):
                continue
            before = [ln for ln in lines[:i] if ln.strip()]
            if before and before[-1].strip().startswith("if TYPE_CHECKING"):
                continue
            found.append(f"{path.relative_to(PACKAGE)}:{i + 1}: {line.strip()}")
    assert found == []
    # the scan sees the helper's callers (it would miss them if the pattern were wrong)
    callers = [p for p in PACKAGE.rglob("*.py") if "scipy_signal()" in p.read_text()]
    assert len(callers) >= 4
    linalg = [p for p in PACKAGE.rglob("*.py") if 'scipy_module("linalg' in p.read_text()]
    assert len(linalg) >= 4
    # every import the helpers make (SciPy's array-API layer, a subpackage, scipy.signal with
    # scipy.stats deferred and its retry, the deferred name's, control)
    assert inspect.getsource(libraries).count("importlib.import_module") == 7


_TOOLS_PROBE = """
import json, sys
from adaptive_inverse.method import rls  # SciPy's first import: scipy.linalg, at module level
from adaptive_inverse.method.libraries import scipy_signal
signal = scipy_signal()
import numpy
loaded = [f"numpy.{t}" in sys.modules for t in ("f2py", "testing")]
listed = [t in numpy.__all__ and t in dir(numpy) for t in ("f2py", "testing")]
import numpy.testing
numpy.testing.assert_array_equal(signal.lfilter([1.0], [1.0], [1.0, 2.0]), [1.0, 2.0])
print(json.dumps({"loaded": loaded, "listed": listed, "f2py": hasattr(numpy.f2py, "run_main")}))
"""


def test_the_import_leaves_numpy_s_tools_unloaded_and_still_listed():
    out = subprocess.run(
        [sys.executable, "-c", _TOOLS_PROBE], capture_output=True, text=True, check=True
    )
    got = json.loads(out.stdout)
    assert got["loaded"] == [False, False]  # SciPy's array-API layer did not import them
    assert got["listed"] == [True, True]  # numpy lists them again after it
    assert got["f2py"]  # and they import for whoever asks


def test_numpy_lists_its_tools_again_when_the_import_fails(monkeypatch):
    import numpy

    listed = list(numpy.__all__)

    def fail(name):
        assert "testing" not in numpy.__all__ and "testing" not in dir(numpy)
        raise ImportError(name)

    # as in a process where SciPy is not imported yet (the suite has imported it before)
    monkeypatch.delitem(sys.modules, "scipy._lib._array_api", raising=False)
    monkeypatch.setattr(libraries.importlib, "import_module", fail)
    assert libraries.skip_scipy_docstring_notes() is False
    assert numpy.__all__ == listed and "testing" in dir(numpy)


_STATS_PROBE = """
import json, sys
from adaptive_inverse.method.libraries import scipy_signal
signal = scipy_signal()
deferred = "scipy.stats" not in sys.modules
from scipy.signal import _peak_finding
q = _peak_finding.scoreatpercentile([1.0, 2.0, 3.0, 4.0], 50)  # the real one, at first call
loaded = "scipy.stats" in sys.modules
import scipy.stats
print(json.dumps({"deferred": deferred, "q": q, "loaded": loaded,
                  "real": hasattr(scipy.stats, "norm"),
                  "same": bool(_peak_finding.scoreatpercentile([5.0, 1.0], 0) == 1.0)}))
"""


def test_scipy_signal_defers_scipy_stats_until_its_one_name_is_called():
    out = subprocess.run(
        [sys.executable, "-c", _STATS_PROBE], capture_output=True, text=True, check=True
    )
    got = json.loads(out.stdout)
    assert got["deferred"]  # scipy.signal imported without scipy.stats
    assert got["q"] == 2.5 and got["loaded"] and got["real"] and got["same"]


def test_a_module_that_keeps_the_stand_in_makes_the_import_scipys_own(monkeypatch):
    """A SciPy whose scipy.signal binds ``scipy.stats`` itself at import (``from scipy import
    stats``) would keep the stand-in: the modules that import loaded are dropped and the
    import is redone as SciPy's own."""
    monkeypatch.delitem(sys.modules, "scipy.signal", raising=False)
    monkeypatch.delitem(sys.modules, "scipy.stats", raising=False)
    calls = []

    def fake_import(name):
        calls.append(name)
        if len(calls) == 1:  # the first try: a module keeps what scipy.stats is now
            user = types.ModuleType("scipy._keeps_stats")
            user.stats = sys.modules["scipy.stats"]
            sys.modules["scipy._keeps_stats"] = user
            return user
        return "SciPy's own"

    monkeypatch.setattr(libraries.importlib, "import_module", fake_import)
    assert libraries._import_signal("signal") == "SciPy's own"
    assert calls == ["scipy.signal", "scipy.signal"]
    assert "scipy._keeps_stats" not in sys.modules and "scipy.stats" not in sys.modules


def test_lfilter_is_scipys_lfilter_bit_for_bit():
    """The prediction gate's filter: SciPy's routine as lfilter calls it, the same values for
    every filter (a leading denominator coefficient other than 1 included), and lfilter itself
    for what it does not take (a one-coefficient denominator, integers, 2-D)."""
    import numpy as np

    from adaptive_inverse.method.libraries import lfilter, scipy_signal

    signal = scipy_signal()
    rng = np.random.default_rng(4)
    for _ in range(300):
        b = rng.standard_normal(rng.integers(1, 12))
        a = np.concatenate(
            ([rng.choice([1.0, 0.7, -2.5])], 0.2 * rng.standard_normal(rng.integers(0, 11)))
        )
        x = rng.standard_normal(rng.integers(1, 400))
        np.testing.assert_array_equal(lfilter(b, a, x), signal.lfilter(b, a, x))
    x2 = rng.standard_normal((3, 50))
    np.testing.assert_array_equal(lfilter(b, a, x2), signal.lfilter(b, a, x2))
    np.testing.assert_array_equal(
        lfilter(np.ones(2), np.ones(1), x), signal.lfilter(np.ones(2), np.ones(1), x)
    )
