"""The workflow's package compiled once by the main process (compile_workflow_src)."""

import importlib.util
import os

from adaptive_inverse.config.workflow_env import compile_workflow_src


def _pyc(module):
    return importlib.util.cache_from_source(str(module))


def test_stale_or_missing_bytecode_is_written_and_current_bytecode_left_alone(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    a, b = pkg / "a.py", pkg / "sub" / "b.py"
    a.write_text("X = 1\n")
    b.write_text("Y = 2\n")
    assert compile_workflow_src(pkg)
    assert os.path.exists(_pyc(a)) and os.path.exists(_pyc(b))
    before = os.stat(_pyc(a)).st_mtime_ns
    assert compile_workflow_src(pkg)  # current: only checked
    assert os.stat(_pyc(a)).st_mtime_ns == before
    a.write_text("X = 10\n")  # a source changed: its bytecode is written again
    os.utime(a, ns=(before + 2_000_000_000, before + 2_000_000_000))
    assert compile_workflow_src(pkg)
    assert os.stat(_pyc(a)).st_mtime_ns != before


def test_a_module_that_does_not_compile_is_reported_not_raised(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "bad.py").write_text("def (:\n")
    assert compile_workflow_src(pkg) is False


def test_a_missing_directory_is_reported_not_raised(tmp_path):
    assert compile_workflow_src(tmp_path / "nowhere") is False


def test_params_are_hashed_as_snakemake_hashes_them_without_importing_pandas(monkeypatch):
    """The replaced serialiser gives Snakemake's own strings for every plain value (so a run
    recorded before does not rerun) and hands a pandas object to Snakemake's pandas
    serialiser; pandas is imported only for one."""
    import subprocess
    import sys

    import pandas as pd
    import snakemake.persistence as persistence

    from adaptive_inverse.config.workflow_env import hash_params_without_pandas

    classes = [
        c
        for c in vars(persistence).values()
        if isinstance(c, type) and "_serialize_param" in c.__dict__
    ]
    assert classes  # Snakemake's layout is the one the replacement relies on
    originals = {c: c.__dict__["_serialize_param"] for c in classes}
    for c in classes:
        monkeypatch.setattr(c, "_serialize_param", originals[c])
    assert hash_params_without_pandas(persistence)
    assert hash_params_without_pandas(persistence)  # twice: unchanged
    for c in classes:
        # an instance without Snakemake's database (its abstract methods stubbed)
        stubs = {name: lambda *a, **k: None for name in getattr(c, "__abstractmethods__", ())}
        obj = object.__new__(type("Concrete", (c,), stubs))
        values = [
            {"a": [1, 2.5, "x"], "b": {"c": None, "d": (True, 3)}},
            [0.1, 1e-300, float("inf")],
            "text",
            7,
            None,
            pd.DataFrame({"x": [1, 2]}),
            pd.Series([1.5, 2.5]),
        ]
        for v in values:
            assert obj._serialize_param(v) == c._serialize_param_pandas(obj, v), v
    # in a fresh process: the DAG's params hashed without pandas being imported
    code = (
        "import sys, snakemake.persistence as p\n"
        "from adaptive_inverse.config.workflow_env import hash_params_without_pandas\n"
        "assert hash_params_without_pandas(p)\n"
        "cls = [c for c in vars(p).values() if isinstance(c, type)"
        " and '_serialize_param' in c.__dict__][0]\n"
        "stubs = {n: None for n in getattr(cls, '__abstractmethods__', ())}\n"
        "obj = object.__new__(type('Concrete', (cls,), stubs))\n"
        "s = obj._serialize_param({'corner_hz': 100.0, 'seeds': [1, 2]})\n"
        "print(s, 'pandas' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[-1] == "False", out.stdout


def test_another_snakemake_layout_is_left_alone():
    import types

    from adaptive_inverse.config.workflow_env import hash_params_without_pandas

    mod = types.ModuleType("fake_persistence")

    class Persistence:
        @property
        def _serialize_param(self):
            return repr

    Persistence.__module__ = mod.__name__
    mod.Persistence = Persistence
    assert not hash_params_without_pandas(mod)
    assert Persistence.__dict__["_serialize_param"].fget(None) is repr
