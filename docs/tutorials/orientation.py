"""The tool's orientation: one quaternion DMP, from a video to a flat eraser on the UR5
======================================================================================

A tool has a pose, not only a position: the eraser must stay flat on the board while the hand
turns it a little. ``capture --orientation`` writes the tag's orientation as a unit quaternion in
four columns ``qw, qx, qy, qz`` (scalar first, as MuJoCo), and ``learn`` treats them as **one
orientation group**, learned by one quaternion DMP (:class:`toolbox.dmp.DiscreteQuaternionDMP` or
:class:`toolbox.dmp.RhythmicQuaternionDMP`), never as four scalars. This tutorial captures the
bundled video of an eraser wiping a whiteboard with its orientation, shows why the four columns
must not be analysed one by one, learns the skill, turns the eraser to a new anchor orientation,
and wipes on the UR5 in MuJoCo with the learned orientation, checking that the eraser stays flat
on the board (within 5 degrees of its normal). The script is
:download:`docs/tutorials/orientation.py <orientation.py>`.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1`` shrinks the optimisation budget)::

    .venv/bin/python docs/tutorials/orientation.py

It writes into ``out/tutorials/orientation/`` (or ``$DMP_TOOLBOX_OUT/orientation``) and ends with
assertions on its results; ``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.capture toolbox.analysis.orientation toolbox.learning toolbox.robot

# %% setup
import math
import os
import warnings
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

import toolbox as tb
from toolbox.capture import capture_video
from toolbox.dmp.quaternion import angle_between
from toolbox.exceptions import PatternAmbiguityWarning
from toolbox.experiments.capture_to_robot import sample as capture_to_robot_sample
from toolbox.learning.preprocessing import Preprocessing, preprocess
from toolbox.robot import Robot, Scene, check_trajectory, solve_ik
from toolbox.robot.transforms import matrix_from_rpy, quaternion_matrices

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
BUDGET = 8 if SMOKE else 40
SAMPLES = capture_to_robot_sample.SAMPLES  # the sample video that ships with the package
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "orientation"
OUT.mkdir(parents=True, exist_ok=True)

# %% capture
# Capture
# -------
#
# As in the capture tutorial, with ``orientation=True`` (the CLI's ``--orientation``): the tool
# tag's orientation in the board frame (x right, y up, z out of the board) as qw, qx, qy, qz.
captured = capture_video(
    SAMPLES / "wipe_mode1.mp4",
    SAMPLES / "wipe_camera.json",
    tag_size=0.08,
    reference_tag_id=1,
    reference_tag_size=0.1,
    reference_origin=(0.1, 0.08, 0.0),
    orientation=True,
)
demo = captured.demonstration.select(("x", "y", "qw", "qx", "qy", "qz"))
demo.to_csv(OUT / "demo.csv")
q = demo.Y[:, 2:]
print(f"{demo.n_samples} samples; |q| - 1 within {np.abs(np.linalg.norm(q, axis=1) - 1).max():.1e}")

# %% four scalars or one orientation
# Four scalars or one orientation
# -------------------------------
#
# The four components of a quaternion are not four motions: a small turn moves ``qw`` by its
# square, and which of ``qx, qy, qz`` moves depends on the axis. The hand turns the eraser by
# about +-4 degrees in the board's plane while wiping (0.3 Hz in the sample). Analysed one column
# at a time the quaternion tells different stories; :func:`toolbox.analyze_orientation` analyses
# the orientation as a whole, on the log map relative to its mean rotation (three angles, turned
# to their principal directions), with the paper's repeat test and extremum analysis on each and
# a noise floor that keeps the camera's poorly observed tilt out of the call.
#
# The sample's turn goes back and forth 2.3 times in 7.7 s: it repeats, and its extrema are
# alike, but a rhythmic demonstration must show at least 4 whole cycles (a person demonstrating a
# rhythmic skill repeats it; a single stroke that wiggles shows up to three), so the analysis calls
# it discrete and warns, telling how many repetitions to demonstrate or how to give the pattern.
with warnings.catch_warnings():
    warnings.simplefilter("ignore", tb.ToolboxWarning)
    columns = {n: tb.analyze_pattern(demo.t, demo.column(n)) for n in demo.names[2:]}
    whole = tb.analyze_orientation(demo.t, q)
for name, pa in columns.items():
    print(f"column {name}: {pa.pattern}: {pa.reason}")
turn = whole.analyses[0]  # the first principal angle: the turn the eraser mostly makes
print(f"as an orientation: {whole.pattern}: {whole.reason}")
print("principal angles, peak-to-peak [deg]:", np.round(np.degrees(whole.ranges), 1))

# %% learn
# Learn
# -----
#
# ``learn`` fixes sign flips between samples (q and -q are the same rotation), refuses a tracking
# flip (a turn of more than 90 degrees between two samples), smooths and resamples, and runs
# Algorithm 1 on the orientation as on a position: pattern, Bayesian optimisation of
# (alpha_z, nfs) on epsilon for orientation (angle, angular velocity and angular acceleration
# errors, weighted like Eq. 9, with its exact CasADi derivative for the polish), and virtual
# generalisation to new goal orientations (rhythmic: new amplitudes). The result is
# ``skill.orientation``; ``skill.reproduce()`` returns the quaternion columns after the others,
# unit norm to rounding (the DMP forms each sample with the exponential map).
#
# The turn is rhythmic (the hand wobbles the eraser while it wipes), shown 2.3 times only: its
# pattern is given with ``patterns={"q": "rhythmic"}`` (x and y are analysed; on the command
# line ``--pattern q=rhythmic``). The virtual generalisation analyses each generalised turn
# again; they show the demonstration's 2.3 turns, and since the pattern was given, the paper's
# two tests alone judge them (values recur, extrema alike): the orientation is verified.
with warnings.catch_warnings():
    warnings.simplefilter("ignore", PatternAmbiguityWarning)  # said above
    skill = tb.learn(demo, budget=BUDGET, seed=0, patterns={"q": "rhythmic"})
print(skill.describe())
o = skill.orientation
# How closely does the quaternion DMP reproduce what it learned from? learn() smoothed the
# recording (the paper's 2nd-order Butterworth, zero phase) and resampled it to 1 kHz; do the
# same with the learned settings and compare the angles. Against the raw recording the figure
# is larger: the tag's tilt is poorly observed by the camera (a degree or two of noise).
smoothed, _ = preprocess(demo, Preprocessing(**{**skill.preprocessing, "applied_cutoff_hz": None}))
q_smooth = smoothed.Y[:, 2:] / np.linalg.norm(smoothed.Y[:, 2:], axis=1, keepdims=True)
q_rep = skill.reproduce().Y[:, 2:]
rms = math.degrees(float(np.sqrt(np.mean(angle_between(q_rep, q_smooth) ** 2))))
raw_on_grid = np.column_stack([np.interp(smoothed.t, demo.t, q[:, i]) for i in range(4)])
raw_on_grid /= np.linalg.norm(raw_on_grid, axis=1, keepdims=True)
rms_raw = math.degrees(float(np.sqrt(np.mean(angle_between(q_rep, raw_on_grid) ** 2))))
print(
    f"reproduction: {rms:.2f} degrees RMS from the smoothed demonstration, "
    f"{rms_raw:.2f} from the raw recording"
)
skill.save(OUT / "wipe_with_orientation.json")

# %% generalize
# Generalise
# ----------
#
# ``goal={"q": (w, x, y, z)}`` gives the orientation's new goal (for a rhythmic orientation its
# new anchor: the oscillation goes on about it); ``amplitude={"q": a}`` scales a rhythmic
# orientation's angular amplitude; on the command line, ``dmp-toolbox generalize --goal
# q=W,X,Y,Z``.

# A new anchor orientation: the eraser held turned by 20 degrees about the board's normal (the
# wobble goes on about it). ``goal={"q": (w, x, y, z)}``; the columns come back as unit
# quaternions.
turned = Rotation.from_euler("z", 20, degrees=True) * Rotation.from_quat(o.goal, scalar_first=True)
goal_q = turned.as_quat(scalar_first=True)
new = skill.generalize(goal={"x": 0.45, "q": tuple(goal_q)}, amplitude={"y": 0.8}, duration=10.0)
norm_error = float(np.abs(np.linalg.norm(new.Y[:, 2:], axis=1) - 1.0).max())
mean_new = Rotation.from_quat(new.Y[:, 2:], scalar_first=True).mean().as_quat(scalar_first=True)
anchor_error = math.degrees(float(angle_between(mean_new, goal_q)))
print(
    f"new anchor: mean orientation {anchor_error:.2f} deg from it; |q| - 1 within {norm_error:.1e}"
)

# %% robot
# On the robot
# ------------
#
# ``dmp-toolbox to-joints`` reads the quaternion columns the same way as below
# (``--orientation-tolerance`` sets the accepted orientation residual of the full-pose IK), and
# :func:`toolbox.robot.check_trajectory` reports the tool's orientation against the IK target and
# its tilt from the board's normal.

# On the UR5 the eraser rests flat on the board with the task frame's tool orientation
# (``tool_rpy`` of the robot config). The quaternion columns are the tool's rotation from that
# rest orientation, in the board frame (what ``dmp-toolbox to-joints`` reads too):
# R_tool(t) = R(q(t)) R_rest. A tag lying flat on the eraser (q near 1, 0, 0, 0) keeps the eraser
# flat; its turns about the board's normal turn the eraser in the board's plane. Then full-pose
# IK and MuJoCo, which reports how far the tool turned from the IK target and from the board's
# normal.
robot = Robot.for_task("ur5", "whiteboard")
rest = matrix_from_rpy(robot.config.task_frame("whiteboard").tool_rpy)
plan = new.resample(250.0)
rotations = quaternion_matrices(plan.Y[:, 2:]) @ rest
path = np.column_stack([plan.Y[:, :2], np.full(plan.t.size, -0.002)])  # 2 mm pressed in
ik = solve_ik(robot, plan.t, path, rotations, task_frame="whiteboard")
print(
    f"IK residual max {1e3 * ik.position_error.max():.3f} mm, {ik.orientation_error.max():.2e} rad"
)
report = check_trajectory(
    Scene(robot, "whiteboard"),
    ik.trajectory,
    target_positions=ik.target_positions,
    target_rotations=ik.target_rotations,
)
print(report.summary())

# %% results
# Results
# -------
assert whole.pattern == turn.pattern == "discrete" and whole.ambiguous  # 2 whole cycles ...
assert not turn.enough_cycles and turn.repeat_test and turn.extremum_test  # ... alike ones
assert turn.cycle_period is not None and abs(turn.cycle_period - 1 / 0.3) < 0.2  # at 0.3 Hz
assert o is not None and o.pattern == "rhythmic", skill.describe()
assert o.verification.verified, skill.describe()  # the given pattern, judged by the two tests
assert {d.name: d.pattern for d in skill.dimensions} == {"x": "discrete", "y": "rhythmic"}
assert rms <= 1.0, rms  # the orientation reproduced within 1 degree RMS
assert norm_error <= 1e-9  # unit quaternions everywhere
assert ik.orientation_error.max() <= 0.01  # full-pose IK within 0.01 rad
assert anchor_error <= 1.0, anchor_error  # the wobble goes on about the new anchor
assert report.passed, report.summary()
assert math.degrees(report.tool_tilt) <= 5.0, report.tool_tilt  # the eraser stays flat
