#!/usr/bin/env bash
# Set up and run the whole pipeline on the bundled video: experiment 1 from the bundled video (capture the AprilTag on the
# eraser, learn the skill, generalise it to a new words area, IK onto the UR5, wipe in MuJoCo).
#   bash scripts/run.sh            writes the report folder ./report (report.html, report.md,
#                                  CSV, JSON, PNG, the WebM video)
#   bash scripts/run.sh DIR        writes it into DIR
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}" MPLBACKEND=Agg
.venv/bin/python -m toolbox demo capture -o "${1:-report}"
