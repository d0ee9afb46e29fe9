#!/usr/bin/env bash
# Create the virtual environment .venv in the repository (if missing) and install the toolbox into it.
#   bash scripts/setup.sh          the toolbox and what it needs to run
#   bash scripts/setup.sh dev      also the test, docs and benchmark tools
# Torch: the CPU build is taken when this machine offers it (pip install torch==2.13.0 from local
# wheels); elsewhere the CPU wheel index is tried, and failing that pip's default torch.
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"
python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
pip=(.venv/bin/python -m pip --disable-pip-version-check -q)
stamp=".venv/.dmp-toolbox-installed${extras:+-$extras}"
fingerprint=$(cat pyproject.toml scripts/setup.sh | sha256sum | cut -d' ' -f1)
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$fingerprint" ]; then
  exit 0
fi
if ! .venv/bin/python -c "import torch" 2>/dev/null; then
  "${pip[@]}" install "torch==2.13.0" 2>/dev/null \
    || "${pip[@]}" install torch --index-url https://download.pytorch.org/whl/cpu 2>/dev/null \
    || echo "setup: no CPU build of torch found; pip will choose one" >&2
fi
if [ "$extras" = "dev" ]; then
  "${pip[@]}" install -e ".[dev]"
else
  "${pip[@]}" install -e .
fi
echo "$fingerprint" > "$stamp"
