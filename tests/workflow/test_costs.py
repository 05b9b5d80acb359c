"""docs/costs.md's measured block is what the benchmarks recorded (no number typed by hand)."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _write_costs():
    spec = importlib.util.spec_from_file_location(
        "write_costs", ROOT / "benchmarks" / "write_costs.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_measured_block_of_the_costs_doc_is_current():
    assert _write_costs().main(["--check"]) == 0, "run: python benchmarks/write_costs.py"


def test_the_block_shows_every_recorded_run_and_judges_the_latest(tmp_path):
    wc = _write_costs()
    run = {"commit": "abc1234", "cpus": 2, "date": "2026-12-18"}
    (tmp_path / "bench_seeks.json").write_text(
        json.dumps(
            {
                "benchmark": "bench_seeks",
                "runs": [
                    {**run, "values": {"ratio": 3.3, "fast_s_per_1000": 0.36}},
                    {**run, "commit": "def5678", "values": {"ratio": 5.5, "fast_s_per_1000": 0.2}},
                ],
            }
        )
    )
    text = wc.block(tmp_path)
    row = next(line for line in text.splitlines() if "reference / fast" in line)
    assert "3.30x (abc1234, 2 cores); 5.50x (def5678, 2 cores)" in row
    assert row.endswith("| >= 5 | yes |")
    assert "not measured (`bench_pipeline.py --record`)" in text


def test_a_records_own_change_does_not_make_the_next_run_dirty(tmp_path):
    """bench_pipeline's three runs one after the other: the first appends to the tracked
    record file; the next must still be labelled with the clean commit, while any other
    uncommitted change to a tracked file labels it ``+dirty``."""
    import subprocess

    spec = importlib.util.spec_from_file_location("record", ROOT / "benchmarks" / "record.py")
    record = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(record)
    repo = tmp_path / "repo"
    (repo / "benchmarks" / "measured").mkdir(parents=True)
    (repo / "benchmarks" / "measured" / "bench.json").write_text("{}\n")
    (repo / "code.py").write_text("x = 1\n")

    def git(*args):
        subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)

    git("init", "-q")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "init")
    clean = record.commit(repo)
    assert clean != "unknown" and not clean.endswith("+dirty")
    (repo / "benchmarks" / "measured" / "bench.json").write_text('{"runs": [1]}\n')
    assert record.commit(repo) == clean
    (repo / "code.py").write_text("x = 2\n")
    assert record.commit(repo) == clean + "+dirty"
