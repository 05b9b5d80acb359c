"""Every rule declares the package code its script runs: each ``adaptive_inverse`` module a
script imports is among the rule's inputs (``src()``), so a change to it reruns the rule."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from adaptive_inverse.config.workflow_env import module_file, text_imports

ROOT = Path(__file__).resolve().parents[2]
# a rule at the top level or inside an ``if`` (a rule the config may leave out)
SCRIPT = re.compile(
    r"^( *)rule (\w+):.*?^\1    script:\n\1        \"\.\./scripts/(\w+\.py)\"", re.M | re.S
)


def _rule_scripts() -> dict[str, str]:
    found = {}
    for smk in (ROOT / "workflow" / "rules").glob("*.smk"):
        for block in re.split(r"\n(?= *rule )", smk.read_text()):
            m = SCRIPT.search(block)
            if m:
                found[m.group(2)] = m.group(3)
    return found


#: Imported by every script but setting no output's content: the warm worker's client, which
#: only moves the job into another process (the same bytes: tests/pipeline/test_warm.py), so
#: a change to it reruns nothing.
NOT_CONTENT = {"src/adaptive_inverse/pipeline/warm.py"}


def _script_modules(script: str) -> set[str]:
    """The package files a script imports, by the scan ``src()`` uses."""
    package = ROOT / "src" / "adaptive_inverse"
    text = (ROOT / "workflow" / "scripts" / script).read_text()
    return {
        module_file(package, m).relative_to(ROOT).as_posix() for m in text_imports(package, text)
    }


@pytest.fixture(scope="module")
def rule_inputs() -> dict[str, set[str]]:
    """Every rule's inputs in the full default DAG (a dry run, ``-F``)."""
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-F", "--nolock", "--cores", "1"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    inputs: dict[str, set[str]] = {}
    rule = None
    for line in out.splitlines():
        if m := re.match(r"^(?:local)?rule (\w+):", line):
            rule = m.group(1)
        elif rule and line.startswith("    input: "):
            inputs.setdefault(rule, set()).update(line[len("    input: ") :].split(", "))
    return inputs


def test_every_scripts_package_imports_are_its_rules_inputs(rule_inputs):
    scripts = _rule_scripts()
    assert len(scripts) > 25
    missing = {}
    for rule, script in scripts.items():
        if rule not in rule_inputs:
            continue  # not in the default DAG
        lacking = _script_modules(script) - rule_inputs[rule] - NOT_CONTENT
        if lacking:
            missing[rule] = sorted(lacking)
    assert missing == {}
    assert len(set(scripts) & set(rule_inputs)) > 25
