"""Deployment with snakedeploy, as the Snakemake workflow catalog describes it, offline.

A git repository made of this working tree (tracked and new files) stands in for a
clone of the project, tagged at the package's version.  The real ``snakedeploy
deploy-workflow CLONE DEST --tag TAG`` deploys it; ``scripts/deploy_module.py`` points the
module at the clone (snakedeploy's declaration for a local clone names no file that
exists, see the test below); then the deployed directory runs as it is: a dry run of the
whole study and a real run of one figure, whose job imports the clone's ``src/``.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from snakemake_runs import ROOT

pytestmark = pytest.mark.slow

BIN = Path(sys.executable).parent
#: a user's shell: no PYTHONPATH pointing at a checkout, no git variables of the test run
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONPATH" and not k.startswith("GIT_")} | {
    "MPLBACKEND": "Agg"
}
GIT = ["git", "-c", "user.name=deploy test", "-c", "user.email=deploy@test.invalid"]
GIT += ["-c", "commit.gpgsign=false", "-c", "tag.gpgsign=false", "-c", "core.hooksPath=/dev/null"]


def _run(cmd, cwd, check=True, **kw):
    proc = subprocess.run(
        [str(c) for c in cmd], cwd=cwd, env=ENV, capture_output=True, text=True, **kw
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"{cmd} failed:\n{(proc.stdout + proc.stderr)[-6000:]}")
    return proc


def _tag():
    from adaptive_inverse.config.version import package_version

    return f"v{package_version()}"


def _worktree_files():
    """This working tree's files as a clone would hold them once committed: tracked and
    new (not ignored) files that exist."""
    out = _run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], ROOT)
    return [p for p in out.stdout.split("\0") if p and (ROOT / p).is_file()]


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A git repository of this working tree, committed and tagged (named as the project)."""
    repo = tmp_path_factory.mktemp("clone") / "adaptive-inverse"
    for name in _worktree_files():
        (repo / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, repo / name)
    _run([*GIT, "init", "-q", "-b", "main"], repo)
    _run([*GIT, "add", "-A"], repo)
    _run([*GIT, "commit", "-q", "-m", "the working tree under test"], repo)
    _run([*GIT, "tag", _tag()], repo)
    return repo


@pytest.fixture(scope="module")
def deployed(clone, tmp_path_factory):
    """``snakedeploy deploy-workflow CLONE DEST --tag TAG``, as the catalog's usage says."""
    dest = tmp_path_factory.mktemp("deployed") / "my-study"
    proc = _run(
        [BIN / "snakedeploy", "deploy-workflow", clone, dest, "--tag", _tag()], clone.parent
    )
    return dest, proc.stdout + proc.stderr


def test_snakedeploy_finds_the_catalog_layout_and_copies_the_config(clone, deployed):
    dest, log = deployed
    # workflow/Snakefile found where the catalog and snakedeploy look (no fallback warning)
    assert "not found in traditional path" not in log, log
    assert (dest / "config" / "config.yaml").read_bytes() == (
        clone / "config" / "config.yaml"
    ).read_bytes()
    assert (dest / "config" / "README.md").is_file()
    assert (dest / "LICENSE").read_bytes() == (clone / "LICENSE").read_bytes()
    text = (dest / "workflow" / "Snakefile").read_text()
    assert "module adaptive_inverse:" in text and "use rule * from adaptive_inverse" in text
    assert 'configfile: "config/config.yaml"' in text
    assert not (dest / "src").exists() and not (dest / "data").exists()


def test_snakedeploys_own_declaration_from_a_local_clone_names_no_file(deployed, tmp_path):
    """Why scripts/deploy_module.py exists: snakedeploy's Local provider writes the
    clone-relative "workflow/Snakefile", which Snakemake resolves next to the deployed
    Snakefile.  If this fails, snakedeploy writes a declaration that runs: the step can go."""
    dest, _ = deployed
    raw = tmp_path / "raw"
    shutil.copytree(dest, raw)
    assert '        "workflow/Snakefile"\n' in (raw / "workflow" / "Snakefile").read_text()
    proc = _run([BIN / "snakemake", "--dry-run"], raw, check=False)
    assert proc.returncode != 0
    assert str(raw / "workflow" / "workflow" / "Snakefile") in proc.stdout + proc.stderr


def test_the_deployment_runs_once_pointed_at_the_clone(clone, deployed):
    dest, _ = deployed
    script = clone / "scripts" / "deploy_module.py"
    proc = _run([sys.executable, script, dest, "--tag", _tag()], dest.parent)
    snakefile = clone / "workflow" / "Snakefile"
    assert str(snakefile) in proc.stdout
    text = (dest / "workflow" / "Snakefile").read_text()
    assert f"        {json.dumps(str(snakefile))}\n" in text
    again = _run([sys.executable, script, dest], dest.parent)  # idempotent
    assert (dest / "workflow" / "Snakefile").read_text() == text, again.stdout
    # the whole study plans from the deployed directory (the default config, as deployed)
    dry = _run([BIN / "snakemake", "--dry-run", "--cores", "2"], dest)
    out = dry.stdout + dry.stderr
    # workflow/Snakefile's default target (rule study: rule all's inputs) is the default
    for rule in ("identify", "fit_model", "seek_runs", "paper", "study"):
        assert f"rule {rule}:" in out or f"localrule {rule}:" in out, rule
    # one real job: a script that imports the clone's package (the figure of Fig. 1)
    target = "results/figures/fig01_block_diagram.png"
    _run([BIN / "snakemake", "--cores", "1", target], dest)
    assert (dest / target).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (clone / "results").exists(), "the results belong to the deployment"


def test_deploy_module_refuses_a_clone_not_at_the_tag(clone, tmp_path):
    dest = tmp_path / "dest"
    (dest / "workflow").mkdir(parents=True)
    (dest / "workflow" / "Snakefile").write_text('module m:\n    snakefile:\n        "x"\n')
    script = clone / "scripts" / "deploy_module.py"
    proc = _run([sys.executable, script, dest, "--tag", "v999"], tmp_path, check=False)
    assert proc.returncode == 2 and "has no tag v999" in proc.stderr
    (clone / "README.md").write_text((clone / "README.md").read_text() + "\nchanged\n")
    try:
        proc = _run([sys.executable, script, dest, "--tag", _tag()], tmp_path, check=False)
    finally:
        _run(["git", "checkout", "-q", "--", "README.md"], clone)
    assert proc.returncode == 2 and "uncommitted changes" in proc.stderr
    assert (dest / "workflow" / "Snakefile").read_text().endswith('"x"\n')  # untouched


def test_point_at_replaces_only_the_module_declaration(tmp_path):
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        from deploy_module import DeployError, point_at
    finally:
        sys.path.remove(str(ROOT / "scripts"))
    template = (
        'configfile: "config/config.yaml"\n\n\nmodule adaptive_inverse:\n    snakefile: \n'
        "        {}\n    config:\n        config\n\n\nuse rule * from adaptive_inverse\n"
    )
    target = tmp_path / 'a "quoted" dir' / "workflow" / "Snakefile"
    want = template.format(json.dumps(str(target)))
    for declaration in (
        '"workflow/Snakefile"',
        'github("owner/adaptive-inverse", path="workflow/Snakefile", tag="v0.1.0")',
        json.dumps(str(target)),
    ):
        assert point_at(template.format(declaration), target) == want
    with pytest.raises(DeployError, match="found 0"):
        point_at('configfile: "config/config.yaml"\n', target)
    with pytest.raises(DeployError, match="found 2"):
        point_at(template.format('"a"') + template.format('"b"'), target)


def test_the_catalog_metadata_declares_what_the_workflow_does():
    """.snakemake-workflow-catalog.yml: the catalog's keys only, and a deployment method
    claimed only if the rules use it (none: the environment is the PyPI lock)."""
    import yaml

    usage = yaml.safe_load((ROOT / ".snakemake-workflow-catalog.yml").read_text())["usage"]
    assert set(usage) <= {"mandatory-flags", "software-stack-deployment", "report"}
    methods = usage["software-stack-deployment"]
    assert set(methods) <= {"conda", "apptainer", "apptainer+conda"}
    rules = "\n".join(
        p.read_text() for p in [ROOT / "Snakefile", *(ROOT / "workflow").rglob("*.smk")]
    )
    uses_conda = "\n        conda:" in rules or "\n    conda:" in rules
    uses_container = "container:" in rules
    assert methods.get("conda", False) == uses_conda
    assert methods.get("apptainer", False) == uses_container
    assert methods.get("apptainer+conda", False) == (uses_conda and uses_container)
    assert "environment.lock" in usage["mandatory-flags"]["desc"]
    # the catalog's layout for standardized usage
    assert (ROOT / "workflow" / "Snakefile").is_file()
    assert (ROOT / "config" / "README.md").is_file()
    assert all(p.suffix == ".smk" for p in (ROOT / "workflow" / "rules").iterdir())
