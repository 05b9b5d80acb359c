#!/usr/bin/env bash
# Set everything up from environment.lock and run the whole study.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
bash scripts/setup_env.sh
.venv/bin/python scripts/demo.py "$@"
