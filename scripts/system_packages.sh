#!/usr/bin/env bash
# Debian packages the paper build needs: pandoc (Markdown -> HTML with MathML,
# -> LaTeX) and xelatex with the fonts it uses.  Installs them when missing and
# running as root; otherwise says what to install.
set -euo pipefail
PACKAGES="pandoc texlive-xetex texlive-latex-recommended texlive-fonts-recommended lmodern"
if command -v pandoc >/dev/null && command -v xelatex >/dev/null \
   && kpsewhich pzdr.tfm >/dev/null 2>&1; then
  exit 0
fi
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $PACKAGES >/dev/null
else
  echo "The paper build needs: $PACKAGES (Debian/Ubuntu: sudo apt-get install $PACKAGES)" >&2
  exit 1
fi
