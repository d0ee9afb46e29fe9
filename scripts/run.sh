#!/usr/bin/env bash
# Set up and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}" MPLBACKEND=Agg
.venv/bin/python examples/learn_and_plot.py "${@:-out/example}"
