"""From a CSV file to a skill
==========================

The whole method through the Python API, on a two-dimensional recording: ``x`` reaches across
(discrete), ``y`` wipes up and down (rhythmic). The script is
:download:`docs/tutorials/from_csv.py <from_csv.py>`; it writes its files into
``out/tutorials/from_csv/``.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1`` shrinks the optimisation budget)::

    .venv/bin/python docs/tutorials/from_csv.py

It writes into ``out/tutorials/from_csv/`` (or ``$DMP_TOOLBOX_OUT/from_csv``) and ends with
assertions on its results; ``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.dmp toolbox.analysis toolbox.learning toolbox.skill

# %% setup
import os
from pathlib import Path

import numpy as np

import toolbox as tb

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
BUDGET = 10 if SMOKE else 40
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "from_csv"
OUT.mkdir(parents=True, exist_ok=True)

# %% record
# A recording
# -----------
#
# A CSV with a header row ``t,<name>,<name>...``: time in seconds, then one column per dimension, in
# metres. Here the script makes one the way a 30 Hz camera would see the motion, with millimetre
# noise, and writes it with :meth:`toolbox.demonstration.demonstration.Demonstration.to_csv`; with
# your own file, start at the next step.

# A recording as a camera would give it: 30 Hz, millimetre noise. x reaches from 0.10 m to 0.50 m
# (a minimum-jerk point-to-point motion: discrete); y wipes up and down around 0.30 m with a period
# of 1.5 s (rhythmic), starting from rest, 5.3 times: a rhythmic demonstration must show at least 4
# whole cycles (a person demonstrating a rhythmic skill repeats it; a single stroke that wiggles
# shows up to three), so wipe at least 5 times.
rng = np.random.default_rng(0)
t = np.arange(0.0, 8.0, 1.0 / 30.0)
u = t / t[-1]
x = 0.10 + 0.40 * (10 * u**3 - 15 * u**4 + 6 * u**5)
ramp = np.minimum(t / 0.75, 1.0)
y = 0.30 + 0.08 * ramp * np.sin(2 * np.pi * t / 1.5)
Y = np.column_stack([x, y]) + rng.normal(0.0, 0.001, size=(t.size, 2))
tb.Demonstration(t, Y, names=("x", "y")).to_csv(OUT / "wipe.csv")
print((OUT / "wipe.csv").read_text().splitlines()[:3])

# %% load
# Load it
# -------
#
# :meth:`~toolbox.demonstration.demonstration.Demonstration.from_csv` validates the file (a
# malformed one raises a :class:`~toolbox.exceptions.ToolboxError` that says what is wrong) and
# returns a :class:`~toolbox.demonstration.demonstration.Demonstration` with ``t`` of shape
# ``(T,)`` and ``Y`` of shape ``(T, D)``.

# The file has a header row ``t,x,y``: time in seconds, one column per dimension.
demo = tb.Demonstration.from_csv(OUT / "wipe.csv")
print(demo.names, demo.t.shape, demo.Y.shape)

# %% preprocess
# The paper's preprocessing
# -------------------------
#
# A camera at 30 Hz is too coarse and too noisy for the accelerations of Eq. 12, so the paper
# smooths with a second-order zero-phase Butterworth filter and resamples with a spline to 1 kHz.
# Both return new demonstrations; ``learn`` applies them by default.

# The paper's preprocessing: a 2nd-order zero-phase Butterworth filter, then a spline to 1 kHz.
# ``learn`` does this by default; here we do it by hand to look at one dimension on its own.
smooth = demo.smooth(cutoff_hz=5.0).resample(1000.0)
print(f"{demo.t.size} samples at 30 Hz -> {smooth.t.size} samples at 1 kHz")

# %% pattern
# Discrete or rhythmic
# --------------------
#
# ``analyze_pattern`` runs the paper's two tests on one dimension (is every value reached again away
# from its own neighbourhood? are the maxima alike, and the minima?) and returns the label with its
# evidence.

# Pattern analysis (Algorithm 1, lines 1-12) on each dimension: repeat test and extremum analysis.
for i, name in enumerate(smooth.names):
    pa = tb.analyze_pattern(smooth.t, smooth.Y[:, i])
    print(f"{name}: {pa.pattern}, period {pa.period}")

# %% dmp
# One DMP by hand
# ---------------
#
# The models follow scikit-learn: parameters in the constructor, ``fit(t, y)`` returns the model and
# sets ``weights_``; ``rollout`` integrates it, optionally towards a new goal, start, amplitude or
# duration, and returns a ``Rollout`` (``t``, ``y``, ``yd``, ``ydd``; ``to_demonstration()`` makes
# it a recording). ``epsilon`` is the paper's cost (:doc:`../notation`).

# One DMP by hand: a discrete DMP of x with the textbook alpha_z = 25 and 50 basis functions, and
# its cost epsilon (Eq. 9-12). ``learn`` chooses alpha_z and nfs for you.
x1k = smooth.Y[:, 0]
dmp = tb.DiscreteDMP(alpha_z=25.0, nfs=50).fit(smooth.t, x1k)
rep = dmp.rollout()
eps = tb.epsilon(dmp, smooth.t, x1k)
rmse_hand = float(np.sqrt(np.mean((rep.y - x1k) ** 2)))
print(f"hand-set DMP of x: epsilon {float(eps):.4g}, RMSE {1000 * rmse_hand:.2f} mm")

# %% learn
# Learn the skill
# ---------------
#
# ``learn`` is Algorithm 1 on every dimension: the pattern, a Bayesian optimisation of ``(alpha_z,
# nfs)`` with BoTorch (``budget`` evaluations of epsilon), then the virtual generalisation that
# verifies the pattern (Eq. 13). Nothing is set by hand.

# Algorithm 1 on every dimension: pattern, Bayesian optimisation of (alpha_z, nfs), verification by
# virtual generalisation. Same seed, same skill.
skill = tb.learn(demo, budget=BUDGET, seed=0)
for d in skill.dimensions:
    print(
        f"{d.name}: {d.pattern:8s} alpha_z={d.alpha_z:7.3f} nfs={d.nfs:3d} "
        f"verified={d.verified} similarity={d.similarity}"
    )

# %% reproduce
# Reproduce and generalise
# ------------------------
#
# ``generalize`` takes new goals (discrete dimensions), amplitude factors (rhythmic dimensions) and
# a new duration, keyed by dimension name, and returns a new demonstration on one time base.
#
# What to expect: in one run here (``DMP_TOOLBOX_SMOKE=1``) the reproduction was within 0.56 mm
# RMS for ``x`` and 5.6 mm for ``y``. Most of the rhythmic error sits in the first strokes: a
# rhythmic DMP is a limit cycle and does not reproduce the ramp-in from rest.

# The skill lives on the preprocessed time base (1 kHz); compare it with the recording there.
reproduction = skill.reproduce()
recorded = np.column_stack([np.interp(reproduction.t, demo.t, col) for col in demo.Y.T])
rmse = np.sqrt(np.mean((reproduction.Y - recorded) ** 2, axis=0))
print("reproduction RMSE [mm]:", np.round(1000 * rmse, 2))

# %% generalize
# A new goal for the discrete x (0.40 m instead of 0.50 m), a larger wipe for the rhythmic y, and a
# slower execution (10 s instead of 8 s).
new = skill.generalize(goal={"x": 0.40}, amplitude={"y": 1.5}, duration=10.0)
new.to_csv(OUT / "generalized.csv")
span_demo = np.ptp(demo.Y[demo.t > 1.0, 1])
span_new = np.ptp(new.Y[new.t > 1.0, 1])
print(f"x ends at {new.Y[-1, 0]:.4f} m; y swing {span_demo:.3f} m -> {span_new:.3f} m")

# %% save
# Save and load
# -------------
#
# A skill file is JSON with a ``schema_version``; loading never executes anything from the file.

skill.save(OUT / "wipe.json")
again = tb.load_skill(OUT / "wipe.json")
same = again.reproduce()

# %% check
# What the script checks
# ----------------------
#
# Every tutorial ends with assertions; these are the ones ``tests/test_tutorials.py`` holds this one
# to:

patterns = {d.name: d.pattern for d in skill.dimensions}
assert patterns == {"x": "discrete", "y": "rhythmic"}, patterns
assert rmse_hand < 0.01 * np.ptp(x1k), rmse_hand  # nfs = 50 reproduces within 1% of the range
assert np.all(rmse < 0.05 * np.ptp(demo.Y, axis=0)), rmse  # within 5% of each range
assert abs(new.t[-1] - new.t[0] - 10.0) < 0.05, new.t[-1]
assert abs(new.Y[-1, 0] - 0.40) < 0.005, new.Y[-1, 0]  # the new goal, within 5 mm
assert 1.3 < span_new / span_demo < 1.7, span_new / span_demo  # amplitude factor 1.5
assert np.allclose(same.Y, reproduction.Y, atol=1e-9)  # the saved skill is the same skill
