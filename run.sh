#!/usr/bin/env bash
# Set everything up (a Python environment from environment.lock: PyPI only, no
# root) and run the whole study with Snakemake, then write its report.  Extra
# arguments go to snakemake, e.g.  bash run.sh --configfile .test/config/config.yaml
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
bash scripts/setup_env.sh
# a missing or malformed --configfile gets one line naming the file (and the YAML line)
PYTHONPATH=src .venv/bin/python -m adaptive_inverse.pipeline.validation "$@"
.venv/bin/snakemake --cores all "$@"
.venv/bin/snakemake --report results/report.html "$@"
