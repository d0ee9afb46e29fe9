"""Stack boxes
===========

The paper's second experiment (Sec. III-B, Table III): a person moves one box onto another eight
times, from different start and goal positions; the robot learns every demonstration and then
stacks four boxes in a given order from new positions. Every dimension is point-to-point, so the
pattern analysis must call all 24 of them discrete, including ``z``, which lifts and lowers and so
rises and falls like half an oscillation. Beside the paper's Table III, one stacking skill is
learned from all the carries together, with their spread. The script is
:download:`docs/tutorials/stacking.py <stacking.py>`; the same experiment is
``dmp-toolbox demo stack -o DIR`` on the command line.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1``: four demonstrations, small budgets)::

    .venv/bin/python docs/tutorials/stacking.py

It writes the experiment's report folder into ``out/tutorials/stacking/`` (or
``$DMP_TOOLBOX_OUT/stacking``) and ends with assertions on its results;
``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.experiments toolbox.learning toolbox.robot

# %% setup
import os
from pathlib import Path

import numpy as np

from toolbox.experiments import (
    DEFAULT_ORDER,
    DEFAULT_POSITIONS,
    ExperimentSettings,
    run_stacking,
    stacking_demonstration,
)

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
# the full run: eight demonstrations, budget 40; quick: four, budget 8, no frames
SETTINGS = (
    ExperimentSettings(budget=8, demonstrations=4, render=False) if SMOKE else ExperimentSettings()
)
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "stacking"
OUT.parent.mkdir(parents=True, exist_ok=True)  # the experiment writes OUT itself

# %% demonstrations
# A demonstration
# ---------------

# A demonstration is the box centre's path in the table frame (z up from the table top): lifted,
# carried and lowered onto another box. Every dimension is point-to-point, even z, which rises and
# falls: discrete, although it returns near where it started.
demo = stacking_demonstration(0)
start, goal = demo.Y[0], demo.Y[-1]
print(f"{demo.names}: {demo.t.size} samples over {demo.duration:.1f} s")
print(f"from {np.round(start, 3)} to {np.round(goal, 3)} m, lifted {np.ptp(demo.Y[:, 2]):.3f} m")

# %% task
# The task
# --------

# The new task: four boxes at new places, stacked bottom-up in this order.
for box, xy in DEFAULT_POSITIONS.items():
    print(f"{box} at {xy} m")
print("stack, bottom up:", " < ".join(DEFAULT_ORDER))

# %% run
# Run the experiment
# ------------------
#
# :func:`toolbox.experiments.run_stacking` learns the demonstrations, picks for each box the skill
# whose demonstrated move is most like the box's own (``toolbox.experiments.stacking.plan``),
# generalises it to the box's start and its place on the stack, chains the carries into one path
# for the UR5 with its gripper, and runs it in MuJoCo, where grasping and releasing a box is a weld
# switched on and off. It also learns one stacking skill from all the carries together
# (``tb.learn([...])``). It writes a report folder with Table III, the table of that skill, the
# plots and the joint trajectory.

# Learn the demonstrations (Table III), then carry each box with the skill whose demonstrated move
# is most like its own, generalised to the box's start and its place on the stack; grasp and
# release are a weld switched on and off in MuJoCo.
result = run_stacking(OUT, SETTINGS)

# %% table
# Table III
# ---------

for row in result.rows:
    print(
        f"demo {row['demonstration']} {row['dimension']}: {row['pattern']:8s} "
        f"alpha_z={row['alpha_z']:7.3f} nfs={row['nfs']:3d} verified={row['verified']}"
    )
print(f"discrete: {result.discrete} of {len(result.rows)} dimensions")

# %% several
# One stacking skill from all the carries
# ---------------------------------------
#
# The report's table beside Table III: per dimension, the pattern voted by the recordings (and how
# many voted for it), alpha_z, nfs, epsilon summed over the recordings, whether the skill is
# verified, and the success criterion: the reproduction's RMS distance to the mean recording (the
# carries time-normalised to their mean duration) is smaller than the mean RMS distance between
# two recordings. The carries start and end at different places, so they are far apart; the
# skill's band (``several.png`` in the report) shows that spread. The stack itself is built with
# the per-demonstration skills.

assert result.several is not None
for row in result.several.rows:
    print(
        f"{row['dimension']}: {row['pattern']} (votes {row['votes']}), alpha_z="
        f"{row['alpha_z']:.3f} nfs={row['nfs']}, RMS to the mean recording "
        f"{row['rms to mean [mm]']:.1f} mm, between recordings {row['rms between [mm]']:.1f} mm"
    )

# %% robot
# On the robot
# ------------

for move in result.plan.moves:
    print(f"{move.box}: skill of demonstration {move.skill}, {np.round(move.goal, 3)} m")
for box, (horizontal, vertical) in result.errors.items():
    print(
        f"{box} ends {1000 * horizontal:.1f} mm off its place, {1000 * vertical:.1f} mm in height"
    )
print(result.report.summary() if result.report is not None else result.failure)

# %% results
# .. figure:: /tutorials/figures/stacking_paths.png
#    :width: 100%
#    :alt: top view and heights of the three carried boxes' paths
#
#    The carried boxes' paths, from one smoke run of this script (four demonstrations, budget 8,
#    seed 0): top view with the final boxes and their targets, and the height of each box centre
#    over its move (the bottom box, ``box_2``, stays where it is).
#
# What the script checks
# ----------------------
#
# The experiment's success criteria: all dimensions discrete (24 of 24), MuJoCo's verdict a pass
# with no collision, and every box within 1 cm horizontally and 5 mm vertically of its place in the
# stack; and the one skill from all carries closer to their mean than they are to each other.

assert len(result.rows) == 3 * (4 if SMOKE else 8), len(result.rows)
assert result.discrete == len(result.rows)  # the paper: 24 of 24 discrete
assert result.report is not None and result.report.passed, result.failure  # MuJoCo's verdict
assert not result.report.collisions
assert result.stacked, result.errors  # every box within 1 cm / 5 mm of its place
assert result.several.closer, result.several.rows  # nearer the mean recording than each other
assert (OUT / "report.md").exists() and (OUT / "report.html").exists()
