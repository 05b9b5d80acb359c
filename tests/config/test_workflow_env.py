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
