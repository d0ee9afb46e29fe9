"""From a video to the robot
=========================

The whole pipeline, stage by stage, on the bundled sample: a synthetic video of an eraser wiping a
whiteboard (``data/samples/wipe_mode1.mp4``, made by ``scripts/make_sample_video.py`` from a known
path, so the capture can be checked against the truth). The eraser moves across the board
(``x``, discrete) while wiping up and down (``y``, rhythmic): the paper's mode 1. The script is
:download:`docs/tutorials/capture_to_robot.py <capture_to_robot.py>`. The same stages
as one call with a report folder are :func:`toolbox.experiments.run_capture`, on the command line
``dmp-toolbox demo capture -o DIR``.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1`` shrinks the optimisation budget)::

    .venv/bin/python docs/tutorials/capture_to_robot.py

It writes into ``out/tutorials/capture_to_robot/`` (or ``$DMP_TOOLBOX_OUT/capture_to_robot``) and
ends with assertions on its results; ``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.capture toolbox.analysis toolbox.learning toolbox.robot

# %% setup
import os
from pathlib import Path

import numpy as np

import toolbox as tb
from toolbox.capture import capture_video
from toolbox.experiments.capture_to_robot.sample import SAMPLES
from toolbox.robot import Robot, Scene, check_trajectory, coverage, solve_ik, write_joint_csv

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
BUDGET = 10 if SMOKE else 40
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "capture_to_robot"
OUT.mkdir(parents=True, exist_ok=True)

# %% capture
# Capture
# -------
#
# :func:`toolbox.capture.capture_video` detects the AprilTags in every frame, estimates the tool
# tag's pose from its printed size and the camera intrinsics, and expresses it in the frame of the
# reference tag on the board. The result is a
# :class:`~toolbox.demonstration.demonstration.Demonstration` at the video's 30 Hz, plus a report of
# the frames where the tag was missing and of the gaps filled. The board-plane columns ``x`` and
# ``y`` are what the robot has to reproduce.

# The camera looks at the board; a reference tag (id 1, 10 cm) stuck on it defines the task frame
# (x right, y up, z out of the board), and the tool tag (id 0, 8 cm) rides on the eraser.
captured = capture_video(
    SAMPLES / "wipe_mode1.mp4",
    SAMPLES / "wipe_camera.json",
    tag_size=0.08,
    reference_tag_id=1,
    reference_tag_size=0.1,
    reference_origin=(0.1, 0.08, 0.0),
)
print(f"{captured.n_frames} frames, tag missing in {len(captured.missing_frames)}")
demo = captured.demonstration.select(("x", "y"))  # the path in the board's plane
demo.to_csv(OUT / "demo.csv")

truth = np.loadtxt(SAMPLES / "wipe_mode1_truth.csv", delimiter=",", skiprows=1)
truth_xy = np.column_stack([np.interp(demo.t, truth[:, 0], truth[:, i]) for i in (1, 2)])
capture_rmse = np.sqrt(np.mean((demo.Y - truth_xy) ** 2, axis=0))
print("capture error against the truth, RMS [mm]:", np.round(1000 * capture_rmse, 2))

# %% learn
# Learn
# -----
#
# Nothing to set: ``learn`` smooths and resamples the recording, finds that ``x`` is discrete and
# ``y`` rhythmic, optimises :math:`(\alpha_z, nfs)` for each and verifies the choice.

skill = tb.learn(demo, budget=BUDGET, seed=0)
for d in skill.dimensions:
    print(f"{d.name}: {d.pattern:8s} alpha_z={d.alpha_z:7.3f} nfs={d.nfs:3d} verified={d.verified}")
skill.save(OUT / "wipe.json")

# %% generalize
# Generalise to a new area
# ------------------------
#
# The discrete dimension takes a new goal, the rhythmic one a new amplitude, both a new duration.

# A new area of words: the sweep across ends earlier (x goal 0.45 m instead of about 0.60 m), the
# wipe is smaller (80 % of the demonstrated amplitude) and slower (10 s instead of 8 s: the arm's
# position servos lag less behind a slower path). The eraser stays 2 mm pressed into the board
# (z = -2 mm in the board frame). 500 Hz is plenty for IK; MuJoCo interpolates to its 1 ms step.
X_GOAL, Y_FACTOR, DURATION, PRESS = 0.45, 0.8, 10.0, 0.002
new = skill.generalize(goal={"x": X_GOAL}, amplitude={"y": Y_FACTOR}, duration=DURATION)
plan = new.resample(500.0)
board_path = np.column_stack([plan.Y, np.full(plan.t.size, -PRESS)])
plan.to_csv(OUT / "plan.csv")

# %% ik
# Inverse kinematics
# ------------------
#
# :func:`toolbox.robot.solve_ik` maps the board-frame path to the UR5's joints (Pinocchio, damped
# least squares, warm-started along the path, within the joint position and velocity limits). The
# eraser's orientation is the whiteboard task frame's default: its face flat on the board.

robot = Robot.for_task("ur5", "whiteboard")
ik = solve_ik(robot, plan.t, board_path, task_frame="whiteboard")
write_joint_csv(ik.trajectory, OUT / "joints.csv")
print(f"IK: {plan.t.size} samples, largest residual {1000 * ik.position_error.max():.3f} mm")

# %% check
# Check in MuJoCo
# ---------------
#
# The same robot model, with the eraser and the whiteboard, tracks the joint trajectory with
# position actuators; the report says whether anything collided, whether a limit was violated and
# how far the tool strayed from the path.

report = check_trajectory(
    Scene(robot, "whiteboard"), ik.trajectory, target_positions=ik.target_positions
)
print(report.summary())

# %% coverage
# How much of the area was wiped
# ------------------------------
#
# The eraser's simulated path, back in the board frame, and the fraction of the new words area its
# face swept while touching the board (:func:`toolbox.robot.coverage`).

# Where did the eraser really go? MuJoCo's tool path, back in the board frame, and the fraction of
# the words area it swept while touching the board. The words area: from where the stroke is up to
# speed to the new goal across, the new wipe's extent up and down.
board = robot.task_frame("whiteboard")
on_board = (report.tool_positions - board.translation) @ board.rotation  # base -> board frame
tool_x = report.tool_rotations[:, :, 0] @ board.rotation  # the eraser's long axis, board frame
angles = np.arctan2(tool_x[:, 1], tool_x[:, 0])
y_plan = plan.Y[plan.t > 1.0, 1]
area = (plan.Y[0, 0] + 0.05, float(y_plan.min()), X_GOAL, float(y_plan.max()))
eraser = robot.tool.size[:2]  # the eraser face, 12 x 6 cm
covered = coverage(area, on_board, angles, eraser, touching=report.touching)
print(f"words area {np.round(area, 3)} m: {100 * covered:.1f} % wiped")

# %% results
# What the script checks
# ----------------------

patterns = {d.name: d.pattern for d in skill.dimensions}
assert np.all(capture_rmse < 0.005), capture_rmse  # the capture is within 5 mm RMS of the truth
assert patterns == {"x": "discrete", "y": "rhythmic"}, patterns
assert abs(plan.Y[-1, 0] - X_GOAL) < 0.005, plan.Y[-1, 0]  # the new goal, within 5 mm
assert ik.position_error.max() < 1e-3  # IK within 1 mm everywhere
assert report.passed, report.summary()  # MuJoCo: no collision, no limit violated, on the path
assert covered >= 0.95, covered  # the eraser wiped at least 95 % of the new words area
