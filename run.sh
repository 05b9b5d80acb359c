#!/usr/bin/env bash
# Set everything up (Python environment from environment.lock, Debian packages
# for the paper) and run the whole study with Snakemake.  Extra arguments go to
# snakemake, e.g.  bash run.sh --configfile .test/config/config.yaml
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
bash scripts/setup_env.sh
bash scripts/system_packages.sh
.venv/bin/snakemake --cores all "$@"
.venv/bin/snakemake --report results/report.html "$@"
