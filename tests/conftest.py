import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
os.environ.setdefault("MPLBACKEND", "Agg")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def study(tmp_path_factory):
    """The small study (.test/config/config.yaml) run end to end in a scratch copy of the
    workflow, once per session: the end-to-end tests read it, copy it before changing it."""
    from snakemake_runs import TEST_CONFIG, copy_tree, snakemake

    work = copy_tree(tmp_path_factory.mktemp("study"))
    snakemake(work, "--configfile", TEST_CONFIG)
    return work
