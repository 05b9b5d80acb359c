#!/usr/bin/env bash
# Create a venv from a pinned, hashed lock (idempotent; recreated when the lock changes).
# Usage: bash scripts/setup_env.sh [--notebook | --cluster] [VENV_DIR]
#   (default)   environment.lock (the pipeline, tests, lint)      -> .venv
#   --notebook  environment-notebook.lock (the same pins + JupyterLab) -> .venv-notebook
#   --cluster   environment-cluster.lock (the same pins + the SLURM executor) -> .venv-cluster
# JupyterLab is kept out of the pipeline's venv: its jsonschema format checkers
# (rfc3987-syntax) add about 1.2 s to every snakemake start.  So is the SLURM executor
# plugin: Snakemake imports every installed plugin at every start, the jobs' own included;
# this one imports pandas and runs `scontrol show config` (0.15 s more per start with a
# SLURM controller answering, about 9 s where the SLURM client is installed but none is).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
lock="$here/environment.lock"
default_venv="$here/.venv"
if [ "${1:-}" = "--notebook" ]; then
  lock="$here/environment-notebook.lock"
  default_venv="$here/.venv-notebook"
  shift
elif [ "${1:-}" = "--cluster" ]; then
  lock="$here/environment-cluster.lock"
  default_venv="$here/.venv-cluster"
  shift
fi
venv="${1:-$default_venv}"
py="${PYTHON:-python3}"
stamp="$venv/.lock-sha256"
want="$(sha256sum "$lock" | cut -d' ' -f1)"
site_pth() {
  # the package from this checkout's src/ (for the API in this venv); the pipeline's
  # jobs import the workflow's own src/ through PYTHONPATH, set by the Snakefile
  site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  echo "$here/src" > "$site/adaptive_inverse_src.pth"
}
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  site_pth   # rewritten every time: a moved checkout or another clone sharing the venv
  exit 0
fi
"$py" -c 'import sys; assert sys.version_info >= (3, 11), "Python >= 3.11 is needed (snakemake 9)"'
# --clear: exactly the lock's packages, none left over from an older lock
"$py" -m venv --clear "$venv"
# PYTHONDONTWRITEBYTECODE may be set on the machine; compile bytecode at install
# time anyway, or every Snakemake job pays for recompiling its imports.
env -u PYTHONDONTWRITEBYTECODE "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
  --require-hashes --no-deps -r "$lock" \
  2> >(grep -v "is ignored: it is neither a file nor a directory" >&2)
site_pth
echo "$want" > "$stamp"
