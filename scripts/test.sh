#!/usr/bin/env bash
# Set up (with the dev tools) and run every check: ruff, mypy, the test suite, the docs build and
# the check that the built docs load nothing from the network.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh dev
export MUJOCO_GL="${MUJOCO_GL:-egl}" MPLBACKEND=Agg DMP_TOOLBOX_SMOKE=1
.venv/bin/ruff check --no-cache .
.venv/bin/ruff format --check --no-cache .
.venv/bin/mypy
.venv/bin/python -m pytest -n 2 -q "$@"
if [ -f docs/conf.py ]; then
  .venv/bin/python -m sphinx -W --keep-going -q -b html docs docs/_build/html
  .venv/bin/python scripts/check_docs_offline.py docs/_build/html
fi
