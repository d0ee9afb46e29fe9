"""Clean the whiteboard
====================

The paper's first experiment (Sec. III-A, Table II): a person wipes a whiteboard in two ways,
five times each, and the robot learns every demonstration with nothing set by hand, then wipes a
new area of words. Beside the paper's Table II, one skill per mode is learned from all its
demonstrations together, with their spread. The paper's recordings are not public; the project's
synthetic set (``toolbox.datasets.whiteboard_demo``) behaves like them: 30 Hz, millimetre noise,
strokes that start from rest, period jitter and amplitude drift of a few percent. The script is
:download:`docs/tutorials/whiteboard.py <whiteboard.py>`; the same experiment is
``dmp-toolbox demo whiteboard -o DIR`` on the command line.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1``: two demonstrations per mode, small
budgets)::

    .venv/bin/python docs/tutorials/whiteboard.py

It writes the experiment's report folder into ``out/tutorials/whiteboard/`` (or
``$DMP_TOOLBOX_OUT/whiteboard``) and ends with assertions on its results;
``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.experiments toolbox.learning toolbox.robot

# %% setup
import os
from pathlib import Path

import numpy as np

from toolbox.experiments import (
    DEFAULT_AREAS,
    MIN_COVERAGE,
    MODES,
    ExperimentSettings,
    run_whiteboard,
    whiteboard_demonstration,
)

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
# the full run: five demonstrations per mode, budget 40; quick: two per mode (the fewest one skill
# from several can be learned from), budget 8, no frames
SETTINGS = (
    ExperimentSettings(budget=8, demonstrations=2, render=False) if SMOKE else ExperimentSettings()
)
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "whiteboard"
OUT.parent.mkdir(parents=True, exist_ok=True)  # the experiment writes OUT itself

# %% demonstrations
# The demonstrations
# ------------------
#
# In mode 1 the eraser moves across the board (``x``, discrete) while wiping up and down (``y``,
# rhythmic); in mode 2 it wipes left and right (``x``, rhythmic) while moving down (``y``,
# discrete). Each dimension is analysed on its own, so each demonstration holds one discrete and one
# rhythmic dimension.

# Mode 1: x moves across the board (discrete) while y wipes up and down (rhythmic). Mode 2: x wipes
# left and right (rhythmic) while y moves down the board (discrete). Five of each, 30 Hz, with
# millimetre noise, period jitter and a ramp-in from rest, like a camera recording.
for mode in (1, 2):
    demo = whiteboard_demonstration(mode, 0)
    print(
        f"mode {mode}: {MODES[mode]}, {demo.t.size} samples over {demo.duration:.1f} s, "
        f"x {np.ptp(demo.Y[:, 0]):.3f} m, y {np.ptp(demo.Y[:, 1]):.3f} m peak to peak"
    )

# %% areas
# The new areas of words
# ----------------------

# Where the robot must wipe: a new area of words for each mode, elsewhere on the board and of
# another size than the demonstrations.
for mode, area in DEFAULT_AREAS.items():
    print(f"mode {mode}: words area {area.rectangle} m")

# %% run
# Run the experiment
# ------------------
#
# :func:`toolbox.experiments.run_whiteboard` learns every demonstration
# (:func:`toolbox.learning.learn`), generalises the first skill of each mode to its words area (the
# discrete dimension's start and goal to the area's edges; the rhythmic dimension's anchor to the
# area's centre and its amplitude to the area's extent), maps it onto the UR5 with inverse
# kinematics and runs it in MuJoCo with the eraser pressed on the board; every other learned skill
# is sent to its mode's words area too (``all_runs``, the report's ``coverage_all`` table). It
# also learns one skill per mode from all that mode's demonstrations (``tb.learn([...])``, the
# ``several`` table). It writes a report folder: ``report.html`` (and ``report.md``) with Table II,
# the table of the skills from several demonstrations, the plots and the video of each run, the
# skills, the joint trajectories (CSV and ROS-style JSON) and ``results.json``.

# Learn every demonstration (pattern, BO of alpha_z and nfs, verification), tabulate Table II,
# generalise the first skill of each mode to its words area, IK onto the UR5, run in MuJoCo and
# measure the wiped fraction of the area. The report folder is written only if the run succeeds.
result = run_whiteboard(OUT, SETTINGS)

# %% table
# Table II
# --------

# Table II in long form: one row per learned dimension.
for row in result.rows:
    print(
        f"mode {row['mode']} demo {row['demonstration']} {row['dimension']}: "
        f"expected {row['expected']:8s} learned {row['pattern']:8s} "
        f"alpha_z={row['alpha_z']:7.3f} nfs={row['nfs']:3d} verified={row['verified']}"
    )
print(f"patterns right: {result.patterns_right} of {result.n_dimensions}")

# %% several
# One skill per mode from all its demonstrations
# ----------------------------------------------
#
# The report's table beside Table II: each mode's demonstrations learned together as one skill.
# Per dimension it gives the pattern voted by the recordings (and how many voted for it),
# alpha_z, nfs, epsilon summed over the recordings, whether the skill is verified, and the
# success criterion: the reproduction's RMS distance to the mean (aligned) recording is smaller
# than the mean RMS distance between two recordings. The last column leaves out the first period
# of a rhythmic dimension: a rhythmic DMP oscillates with one amplitude from the start, while the
# recordings ramp in from rest. The report's ``modeN_several.png`` draws each skill with its band
# (mean plus or minus two standard deviations of the member DMPs, one per recording).

for mode, joint in result.several.items():
    for row in joint.rows:
        print(
            f"mode {mode} {row['dimension']}: {row['pattern']} (votes {row['votes']}), "
            f"alpha_z={row['alpha_z']:.3f} nfs={row['nfs']}, "
            f"RMS to the mean recording {row['rms to mean [mm]']:.1f} mm, "
            f"between recordings {row['rms between [mm]']:.1f} mm, closer: {row['closer']}"
        )

# %% robot
# On the robot
# ------------

for mode, outcome in result.outcomes.items():
    wiped = 100 * outcome.coverage
    print(f"mode {mode}: {wiped:.1f} % of the words area wiped; {outcome.run.verdict()}")
# Every learned skill, not only the first of each mode, is sent to its mode's words area as well:
for run in result.all_runs:
    print(run)
print("report:", sorted(p.name for p in OUT.iterdir()))

# %% results
# .. figure:: /tutorials/figures/whiteboard_mode1_board.png
#    :width: 80%
#    :alt: the demonstration, the planned path and the eraser's path in MuJoCo on the board
#
#    Mode 1 on the board, from one smoke run of this script (one demonstration per mode, budget 8,
#    seed 0): the demonstration (grey), the words area (dashed; blue where the eraser wiped it) and
#    the eraser's path in MuJoCo, touching the board, over the planned path.
#
# What the script checks
# ----------------------
#
# The experiment's success criteria: every dimension's pattern right (20 of 20, as in the paper),
# MuJoCo's verdict a pass and at least 95 % of each words area wiped; and the mode-1 skill from
# all its demonstrations closer to their mean than they are to each other.

assert result.n_dimensions == (8 if SMOKE else 20), result.n_dimensions
assert result.patterns_right == result.n_dimensions  # the paper: 20 of 20
assert set(result.outcomes) == {1, 2}
assert all(o.run.passed for o in result.outcomes.values())  # MuJoCo's verdict
assert all(o.coverage >= MIN_COVERAGE for o in result.outcomes.values()), result.coverages
assert len(result.all_runs) == len(result.skills)  # every skill was sent to the board
assert [r["pattern"] for r in result.several[1].rows] == ["discrete", "rhythmic"]
assert result.several[1].closer, result.several[1].rows  # nearer their mean than each other
assert (OUT / "report.md").exists() and (OUT / "report.html").exists()
