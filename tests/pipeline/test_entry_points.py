"""Every command-line entry point: ``--help`` prints its usage and exits 0 (writing
nothing), ``--version``, and the console script ``adaptive-inverse`` of an installed wheel."""

import ast
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from snakemake_runs import ROOT, install_wheel

from adaptive_inverse.config.version import package_version

PACKAGE = ROOT / "src" / "adaptive_inverse"
ENV = dict(os.environ, PYTHONPATH=str(ROOT / "src"), MPLBACKEND="Agg")


def _has_main_block(path: Path) -> bool:
    """Does the file end in ``if __name__ == "__main__":`` (a command)?"""
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.If) and "__main__" in ast.unparse(node.test):
            return True
    return False


#: python -m adaptive_inverse.<module>, and the package itself (__main__.py)
MODULES = ["adaptive_inverse"] + [
    "adaptive_inverse." + p.relative_to(PACKAGE).with_suffix("").as_posix().replace("/", ".")
    for p in sorted(PACKAGE.rglob("*.py"))
    if _has_main_block(p)
]
#: the repository's scripts and benchmarks
SCRIPTS = [
    str(p.relative_to(ROOT))
    for folder in ("scripts", "benchmarks")
    for p in sorted((ROOT / folder).glob("*.py"))
    if _has_main_block(p)
]
#: entry points whose --help is not yet argparse's (none)
PENDING = {}


def _help(cmd, cwd):
    return subprocess.run(
        [*cmd, "--help"], cwd=cwd, env=ENV, capture_output=True, text=True, timeout=120
    )


def test_every_command_is_found():
    assert {
        "adaptive_inverse.pipeline.cli",
        "adaptive_inverse.config.config_docs",
        "adaptive_inverse.stw.hdd_loop",
        "adaptive_inverse.pipeline.validation",
    } <= set(MODULES)
    assert {"scripts/slurm_local.py", "scripts/deploy_module.py"} <= set(SCRIPTS)


@pytest.mark.parametrize(
    "module", [pytest.param(m, marks=PENDING[m]) if m in PENDING else m for m in MODULES]
)
def test_module_help_prints_usage_and_writes_nothing(module, tmp_path):
    proc = _help([sys.executable, "-m", module], tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.startswith("usage: "), proc.stdout[:500]
    assert list(tmp_path.iterdir()) == []  # e.g. no file named --help


@pytest.mark.parametrize("script", SCRIPTS)
def test_script_help_prints_usage_and_writes_nothing(script, tmp_path):
    proc = _help([sys.executable, str(ROOT / script)], tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.startswith("usage: "), proc.stdout[:500]
    assert list(tmp_path.iterdir()) == []


def test_version_option(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "adaptive_inverse", "--version"],
        cwd=tmp_path,
        env=ENV,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == f"adaptive-inverse {package_version()}\n"


def test_config_docs_still_writes_and_checks(tmp_path):
    from adaptive_inverse.config.config_docs import main, render

    out = tmp_path / "README.md"
    assert main([str(out), "--check"]) == 1  # missing
    assert main([str(out)]) == 0 and out.read_text() == render()
    assert main(["--check", str(out)]) == 0


def test_the_console_script_is_declared():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"adaptive-inverse": "adaptive_inverse.pipeline.cli:main"}


@pytest.mark.slow
def test_the_installed_console_script_reports_the_wheels_version(tmp_path):
    """Installed from a wheel, away from any checkout: the version is the metadata's
    (the copy's pyproject.toml says another version than the repository's, to tell)."""
    src = tmp_path / "checkout"
    shutil.copytree(ROOT / "src", src / "src", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("README.md", "LICENSE"):
        shutil.copy2(ROOT / name, src / name)
    built = f"{package_version()}.post999"
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert f'version = "{package_version()}"' in pyproject
    (src / "pyproject.toml").write_text(
        pyproject.replace(f'version = "{package_version()}"', f'version = "{built}"', 1)
    )
    site = install_wheel(src, tmp_path)
    env = dict(os.environ, PYTHONPATH=str(site))
    script = site / "bin" / "adaptive-inverse"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    proc = subprocess.run(
        [str(script), "--version"], cwd=elsewhere, env=env, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout == f"adaptive-inverse {built}\n"
    usage = subprocess.run(
        [str(script), "run", "--help"], cwd=elsewhere, env=env, capture_output=True, text=True
    )
    assert usage.returncode == 0 and usage.stdout.startswith("usage: adaptive-inverse run")


def test_the_rules_code_inputs_scan_finds_every_import_ast_finds():
    """``workflow_env.module_imports`` (the DAG's text scan for ``src()``) against ``ast``
    on every module of the package: nothing dropped (a rule would not rerun on a change
    of code it uses)."""
    import ast
    from pathlib import Path

    import adaptive_inverse
    from adaptive_inverse.config.workflow_env import module_file, module_imports, package_modules

    package = Path(adaptive_inverse.__file__).parent
    checked = 0
    for mod in package_modules(package):
        here = mod.split(".")[:-1]
        found = set()
        for node in ast.walk(ast.parse(module_file(package, mod).read_text())):
            if not isinstance(node, ast.ImportFrom):
                continue
            if node.level:
                base = here[: len(here) - (node.level - 1)]
            elif (node.module or "").startswith("adaptive_inverse"):
                base = []
            else:
                continue
            parts = [*base, *[p for p in (node.module or "").split(".") if p]]
            if not node.level:
                parts = parts[1:]  # drop "adaptive_inverse"
            target = ".".join(parts)
            if target and module_file(package, target).is_file():
                found.add(target)
            else:
                found.update(".".join([*parts, a.name]) for a in node.names)
        found = {m for m in found if module_file(package, m).is_file()}
        assert found <= module_imports(package, mod), mod
        checked += bool(found)
    assert checked > 30  # the walk saw the package's imports
