"""The README a newcomer follows: its first lines, its module table, its links to docs/, the
own-loop recipe and the command-line example, whose numbers are rerun so they cannot go stale.

Fast (no pipeline): the one subprocess is the README's small-study command line (~7 s).
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()

TITLE = "# Adaptive inverse control for settling performance — a reproducible study"
#: the project rule: the README starts with exactly these two commands for a fresh machine
COMMANDS = ["bash run.sh", ".venv/bin/python -m pytest"]


def section(title: str, level: int = 2) -> str:
    """The README's section ``title`` (a heading of ``level`` #'s), up to the next heading of
    the same or a higher level."""
    hashes = "#" * level
    m = re.search(
        rf"^{hashes} {re.escape(title)}\n(.*?)(?=^#{{1,{level}}} |\Z)", README, re.S | re.M
    )
    assert m, f"the README has no section '{hashes} {title}'"
    return m.group(1)


def marked_block(marker: str) -> str:
    """The fenced ``bash`` block right after the line ``<!-- marker -->``."""
    m = re.search(rf"^<!-- {marker} -->\n```bash\n(.*?)^```$", README, re.S | re.M)
    assert m, f"the README has no bash block on the line after <!-- {marker} -->"
    return m.group(1)


def test_starts_with_title_and_the_two_commands():
    lines = README.splitlines()
    assert lines[0] == TITLE
    assert lines[1] == ""
    assert lines[2] == "```bash"
    end = lines.index("```", 3)
    commands = [line.split("#")[0].strip() for line in lines[3:end]]
    assert commands == COMMANDS
    # the quick start follows at once, with its table of commands and times
    rest = [line for line in lines[end + 1 :] if line.strip()]
    assert rest[0] == "## Quick start"
    quick = section("Quick start")
    for command in ("bash run.sh", "--configfile .test/config/config.yaml", "pytest -m slurm"):
        assert f"`{command}" in quick or command in quick, command
    for where in ("results/figures", "results/tables", "results/paper", "results/report.html"):
        assert where in quick, where


def test_every_module_is_in_the_module_table():
    table = section("Modules", level=3)
    listed = set(re.findall(r"^\| `([\w./]+\.py)` \|", table, re.M))
    package = ROOT / "src" / "adaptive_inverse"
    modules = {p.relative_to(package).as_posix() for p in package.rglob("*.py")}
    assert modules - listed == set(), "modules missing from the README's module table"
    assert listed - modules == set(), "the README's module table lists modules that do not exist"


def test_every_docs_link_exists():
    links = re.findall(r"\]\((docs/[^)#\s]+)(?:#[^)]*)?\)", README)
    assert links, "the README links no docs/ file"
    missing = [link for link in links if not (ROOT / link).is_file()]
    assert missing == []
    # and every docs/ page is linked from the README
    pages = {f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")}
    assert pages - set(links) == set()


def test_own_loop_blocks():
    assert re.search(r"^## Your own loop$", README, re.M)
    headings = re.findall(r"^## (.+)$", README, re.M)
    assert headings.index("Your own loop") <= 2, "Your own loop should come early"
    recipe = marked_block("own-loop-recipe")
    full = marked_block("own-loop-full")
    assert (
        recipe.splitlines()[0] == ".venv/bin/python -m adaptive_inverse.stw.hdd_loop hdd_loop.json"
    )
    assert full.strip() == ".venv/bin/snakemake --cores all --configfile mine.yaml"
    # the recipe's config sets only the loop file and the fit orders
    printf = next(line for line in recipe.splitlines() if line.startswith("printf "))
    assert printf.endswith("> mine.yaml")
    yaml_text = shlex.split(printf)[1].encode().decode("unicode_escape")
    cfg = yaml.safe_load(yaml_text)
    assert cfg == {"plant": {"model_file": "hdd_loop.json"}, "fit": {"n_poles": 9, "n_zeros": 8}}


def _cli_example() -> tuple[str, str]:
    """The README's command-line example: the command (continuation lines joined) and the
    output shown under it."""
    m = re.search(
        r"^```\n\$ (\.venv/bin/python -m adaptive_inverse run .*?)\n(?!\s)(.*?)^```$",
        README,
        re.S | re.M,
    )
    assert m, "the README has no `$ .venv/bin/python -m adaptive_inverse run` example"
    return m.group(1).replace("\\\n", " "), m.group(2)


def test_cli_example_prints_what_the_readme_shows(tmp_path):
    command, shown = _cli_example()
    expected = re.findall(r"^(\w+): t_s mean ([\d.]+) over (\d+) seeks$", shown, re.M)
    assert len(expected) >= 2, "the example shows no `<variant>: t_s mean X over N seeks` line"
    argv = shlex.split(command)
    assert argv[0] == ".venv/bin/python" and argv[argv.index("--tables") + 1] == "out/"
    argv[0] = sys.executable
    argv[argv.index("--tables") + 1] = str(tmp_path / "out")
    proc = subprocess.run(
        argv,
        cwd=ROOT,
        env={"PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        timeout=600,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-4000:]
    printed = re.findall(r"^(\w+): t_s mean ([\d.]+) over (\d+) seeks$", out, re.M)
    assert printed == expected, f"update the README's example; the command prints:\n{out}"
    assert (tmp_path / "out" / "tables" / "settling_summary.csv").is_file()


def test_the_numbers_of_the_study_are_the_configs():
    """The README's description of the default study states the config's numbers."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    text = " ".join(section("What the pipeline does").split())
    assert f"{cfg['seeks']['n_seeks']} single-track seeks" in text
    assert f"over {len(cfg['fidelity']['seeds'])} noise seeds" in text
    assert f"population of {cfg['population']['n_drives']} drives" in text
    assert f"({cfg['plant']['encoder_period']}-track period)" in text


def test_the_job_count_is_the_default_studys():
    """The quick start's job count is what Snakemake plans for the default study."""
    shown = re.search(r"whole default study from clean \((\d+) jobs\)", README)
    assert shown, "the quick start names the default study's job count"
    env = {"PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-F", "--nolock", "--cores", "1"],
        cwd=ROOT,
        env={**env, "PYTHONPATH": str(ROOT / "src")},
        capture_output=True,
        text=True,
        timeout=300,
    )
    planned = re.search(r"^total\s+(\d+)$", proc.stdout, re.M)
    assert planned, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert int(shown.group(1)) == int(planned.group(1))


def test_every_assumption_is_listed_and_measured_by_the_default_study():
    """``data/assumptions.csv`` (the paper's Table A): each row in the README, its keys in the
    schema, and its measurement a scenario or sweep value the default config runs."""
    import pandas as pd

    from adaptive_inverse.config.defaults import schema

    props = schema()["properties"]
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    scenarios = {s["name"] for s in cfg["sensitivity"]["scenarios"]}
    sweeps = {s["name"]: [str(v) for v in s["values"]] for s in cfg["sweeps"]["studies"]}
    table = pd.read_csv(ROOT / "data" / "assumptions.csv")
    assert len(table) >= 10 and table.assumption.is_unique
    for row in table.itertuples():
        assert f"* {row.assumption} (`{row.keys}`)" in README, row.assumption
        for key in (k.strip() for k in row.keys.split(",")):
            section, name = key.split(".")
            assert name in props[section]["properties"], key
        kind, what = (x.strip() for x in row.measured_by.split(":", 1))
        if kind == "scenario":
            assert what in scenarios, what
        else:
            assert kind == "sweep", row.measured_by
            name, value = (x.strip() for x in what.split("="))
            assert value in sweeps[name], row.measured_by


def test_the_loop_suite_is_the_size_the_readme_says():
    """The README's "eq. (10) and seven loops built from physical parameters": the suite file."""
    from adaptive_inverse.pipeline.loop_suite import load_suite

    words = ["one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
    shown = re.search(r"on eq\. \(10\) and\s+(\w+) loops built from physical parameters", README)
    assert shown, "the README says how many loops the suite has"
    loops = load_suite(ROOT / "data" / "loop_suite.yaml")
    built = [lp for lp in loops if lp.model_file is None]
    assert words.index(shown.group(1)) + 1 == len(built) == len(loops) - 1
