"""Wrong patterns
==============

Why the pattern matters (the paper's Sec. IV-A, Fig. 10-12): learn a whiteboard demonstration with
the opposite pattern forced on each dimension, and the skill still reproduces the demonstration,
but it cannot do the task in a new situation. The script is
:download:`docs/tutorials/wrong_patterns.py <wrong_patterns.py>`; the same study is
``dmp-toolbox demo wrong-pattern -o DIR`` on the command line.

Run it from the repository root (``DMP_TOOLBOX_SMOKE=1`` shrinks the budgets)::

    .venv/bin/python docs/tutorials/wrong_patterns.py

It writes the study's report folder into ``out/tutorials/wrong_patterns/`` (or
``$DMP_TOOLBOX_OUT/wrong_patterns``) and ends with assertions on its results;
``tests/test_tutorials.py`` runs it.
"""

# tutorial-requires: toolbox.experiments toolbox.learning toolbox.robot

# %% setup
import os
from pathlib import Path

from toolbox.experiments import ExperimentSettings, run_wrong_patterns

SMOKE = os.environ.get("DMP_TOOLBOX_SMOKE") == "1"
BUDGET = 8 if SMOKE else 40  # evaluations of the search per dimension
SETTINGS = ExperimentSettings(budget=BUDGET, seed=0, render=not SMOKE)
OUT = Path(os.environ.get("DMP_TOOLBOX_OUT", "out/tutorials")) / "wrong_patterns"
OUT.parent.mkdir(parents=True, exist_ok=True)  # the experiment writes OUT itself

# %% run
# The study
# ---------
#
# :func:`toolbox.experiments.run_wrong_patterns` learns the first demonstration of each mode with
# the right and with the wrong patterns and sends both skills the same request to wipe the same new
# words area; each skill reads the request with its own patterns (an amplitude means nothing to a
# dimension learned as discrete, and is left out with a note in the report).

# The study: both modes, right and wrong patterns, the same words area for both, in MuJoCo.
result = run_wrong_patterns(OUT, SETTINGS)

# %% force
# Forcing a pattern
# -----------------
#
# ``learn(..., patterns={...})`` skips the analysis for the dimensions named. The verification
# (:mod:`toolbox.learning.verification`) still runs: the forced models are rolled out to new goals
# or amplitudes, and the re-analysis of those generalisations does not keep the forced pattern, so
# neither dimension is verified. (Eq. 13 alone would verify them: see :doc:`../design`.)

# The wrong skill of mode 1 was learned as
#     learn(demo, patterns={"x": "rhythmic", "y": "discrete"})
# ``patterns`` forces the pattern of the dimensions it names instead of analysing them. In mode 1
# x moves across (discrete) and y wipes (rhythmic); here they are swapped.
forced = result.cases[1].wrong_skill
for d in forced.dimensions:
    print(f"{d.name}: forced {d.pattern:8s} verified={d.verified}")

# %% compare
# Right against wrong
# -------------------

mm = 1000.0
for mode, case in result.cases.items():
    print(f"mode {mode}, wrong patterns: {case.row()['wrong patterns']}")
    print(
        f"  reproduction RMS [mm]: right {mm * max(case.reproduction_right.values()):.1f}, "
        f"wrong {mm * max(case.reproduction_wrong.values()):.1f}"
    )
    print(
        f"  wrong generalisation off the right one, RMS [mm]: x {mm * case.deviation['x']:.0f}, "
        f"y {mm * case.deviation['y']:.0f}"
    )
    print(
        f"  words area wiped: right {100 * case.right.coverage:.1f} %, "
        f"wrong {100 * case.wrong.coverage:.1f} %"
    )
    print(
        f"  path off the words area: right {100 * case.right.run.off_area:.0f} %, "
        f"wrong {100 * case.wrong.run.off_area:.0f} % of the samples"
    )
    print(f"  MuJoCo: right {case.right.run.verdict()}; wrong {case.wrong.run.verdict()}")

# %% results
# What one run here printed (smoke setting, budget 8, seed 0): the wrong-pattern skills reproduce
# the demonstration *better* than the right ones (1.0 and 1.2 mm RMS against 18 and 26 mm: a
# discrete model follows the ramp-in from rest and the drift exactly, a rhythmic model is a limit
# cycle), yet their generalisations run 0.1 to 0.35 m RMS away from the right ones. Most of their
# samples leave the words area (83 % in mode 1, 59 % in mode 2), and the UR5 cannot follow them: the
# IK finds 1508 of 1926 samples (mode 1) and 518 of 2001 (mode 2) out of reach within the joint
# velocity limits, so the runs are not simulated and their wiped fraction counts as 0 %, against
# 100 % for the right patterns in MuJoCo. Planned on the board alone, the wrong paths would sweep
# over the whole words area, but mostly outside it.
#
# .. figure:: /tutorials/figures/wrong_patterns_mode1_task.png
#    :width: 80%
#    :alt: the right-pattern path inside the words area, the wrong-pattern one sweeping the board
#
#    Mode 1, from the smoke run above: the right-pattern skill's eraser path in MuJoCo (orange)
#    stays in the words area and wipes it; the wrong-pattern generalisation (green: ``x`` rhythmic,
#    ``y`` discrete) sweeps from the bottom of the board to the top and could not be run.
#
# What the script checks
# ----------------------

assert {d.name: d.pattern for d in forced.dimensions} == {"x": "rhythmic", "y": "discrete"}
assert not any(d.verified for d in forced.dimensions)  # verification rejects both wrong patterns
assert set(result.cases) == {1, 2}
for case in result.cases.values():
    # (1) the wrong model still repeats the demonstration...
    assert max(case.reproduction_wrong.values()) < 0.02, case.reproduction_wrong
    # (4) ...but the task fails: at least 10 points less of the words area wiped
    assert case.worse, (case.right.coverage, case.wrong.coverage)
assert result.passed
