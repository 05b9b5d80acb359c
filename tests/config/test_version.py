"""The package's version (one source) and the checkout's commit
(adaptive_inverse.config.version)."""

import os
import subprocess
import sys
import tomllib

import pytest
from snakemake_runs import ROOT

import adaptive_inverse
from adaptive_inverse.config import version
from adaptive_inverse.config.version import (
    describe,
    package_version,
    pyproject_version,
    version_info,
)

GIT = ["git", "-c", "user.name=t", "-c", "user.email=t@test.invalid", "-c", "commit.gpgsign=false"]


def _pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_the_version_is_pyprojects_in_a_checkout():
    assert package_version() == _pyproject()["version"]
    assert adaptive_inverse.__version__ == package_version()
    assert version_info(ROOT)["version"] == package_version()


def test_pyproject_version_reads_only_this_projects_file(tmp_path):
    assert pyproject_version(tmp_path) is None  # no file
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "other"\nversion = "9"\n')
    assert pyproject_version(tmp_path) is None  # another project's
    (tmp_path / "pyproject.toml").write_text("[project\n")
    assert pyproject_version(tmp_path) is None  # not TOML
    (tmp_path / "pyproject.toml").write_text(
        '[project]\nname = "adaptive-inverse"\nversion = "2.3.4"\n'
    )
    assert pyproject_version(tmp_path) == "2.3.4"


def test_outside_a_checkout_the_version_is_the_installed_metadata(tmp_path, monkeypatch):
    site = tmp_path / "site"
    dist = site / "adaptive_inverse-7.8.9.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: adaptive-inverse\nVersion: 7.8.9\n"
    )
    monkeypatch.setattr(version, "CHECKOUT", tmp_path / "no-checkout")
    monkeypatch.syspath_prepend(str(site))
    package_version.cache_clear()
    try:
        assert package_version() == "7.8.9"
    finally:
        monkeypatch.undo()
        package_version.cache_clear()
    assert package_version() == _pyproject()["version"]


def _repo(path):
    path.mkdir()
    subprocess.run([*GIT, "init", "-q"], cwd=path, check=True)
    (path / "a.txt").write_text("one\n")
    subprocess.run([*GIT, "add", "a.txt"], cwd=path, check=True)
    subprocess.run([*GIT, "commit", "-q", "-m", "one"], cwd=path, check=True)
    head = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=path, capture_output=True, text=True
    )
    return head.stdout.strip()


def test_version_info_names_the_commit_and_whether_tracked_files_changed(tmp_path):
    head = _repo(tmp_path / "repo")
    assert version_info(tmp_path / "repo") == {
        "version": package_version(),
        "commit": head,
        "dirty": False,
    }
    (tmp_path / "repo" / "new.txt").write_text("untracked\n")  # does not count
    assert version_info(tmp_path / "repo")["dirty"] is False
    (tmp_path / "repo" / "a.txt").write_text("two\n")
    assert version_info(tmp_path / "repo") == {
        "version": package_version(),
        "commit": head,
        "dirty": True,
    }


def test_version_info_without_git_or_outside_a_checkout(tmp_path, monkeypatch):
    _repo(tmp_path / "repo")
    inner = tmp_path / "repo" / "exported"  # a tree inside another repository is not one
    inner.mkdir()
    unknown = {"version": package_version(), "commit": "unknown", "dirty": False}
    assert version_info(inner) == unknown
    assert version_info(tmp_path / "nowhere") == unknown
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / ".git").write_text("gitdir: /nowhere\n")
    assert version_info(tmp_path / "broken") == unknown
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))  # no git on the machine
    assert version_info(tmp_path / "repo") == unknown


def test_version_info_of_this_checkout():
    info = version_info()
    assert set(info) == {"version", "commit", "dirty"}
    assert isinstance(info["dirty"], bool)
    if (ROOT / ".git").exists() and info["commit"] != "unknown":
        assert len(info["commit"]) >= 7 and int(info["commit"], 16) >= 0


@pytest.mark.parametrize(
    "info, text",
    [
        (
            {"version": "0.1.0", "commit": "5e57b22", "dirty": False},
            "adaptive-inverse 0.1.0 at commit 5e57b22",
        ),
        (
            {"version": "0.1.0", "commit": "5e57b22", "dirty": True},
            "adaptive-inverse 0.1.0 at commit 5e57b22 (uncommitted changes)",
        ),
        (
            {"version": "0.1.0", "commit": "unknown", "dirty": False},
            "adaptive-inverse 0.1.0 (commit unknown)",
        ),
    ],
)
def test_describe(info, text):
    assert describe(info) == text


def test_importing_a_submodule_reads_no_version():
    # the pipeline's steps import single submodules: the version (a file read, perhaps
    # importlib.metadata) is computed only when asked for
    code = (
        "import sys; import adaptive_inverse.method.settling; "
        "print('adaptive_inverse.config.version' in sys.modules)"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code],
        env=dict(os.environ, PYTHONPATH=str(ROOT / "src")),
        capture_output=True,
        text=True,
    )
    assert proc.stdout.strip() == "False", proc.stderr


def test_the_citation_and_the_changelog_name_the_version():
    import yaml

    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["cff-version"] == "1.2.0"
    assert citation["version"] == package_version()
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert "## [Unreleased]" in changelog
    assert f"## [{package_version()}]" in changelog
