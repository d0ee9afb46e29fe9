"""Tutorial: what a wrong pattern does (the paper's Sec. IV-A, Fig. 10-12).

The first whiteboard demonstration of each mode is learned twice, with the patterns the analysis
finds and with the opposite pattern forced on each dimension, and both skills are asked to wipe the
same new area of words on the UR5 in MuJoCo. Run it from the repository root
(``DMP_TOOLBOX_SMOKE=1`` shrinks the budgets)::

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
# The study: both modes, right and wrong patterns, the same words area for both, in MuJoCo.
result = run_wrong_patterns(OUT, SETTINGS)

# %% force
# The wrong skill of mode 1 was learned as
#     learn(demo, patterns={"x": "rhythmic", "y": "discrete"})
# ``patterns`` forces the pattern of the dimensions it names instead of analysing them. In mode 1
# x moves across (discrete) and y wipes (rhythmic); here they are swapped.
forced = result.cases[1].wrong_skill
for d in forced.dimensions:
    print(f"{d.name}: forced {d.pattern:8s} verified={d.verified}")

# %% compare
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
assert {d.name: d.pattern for d in forced.dimensions} == {"x": "rhythmic", "y": "discrete"}
assert not any(d.verified for d in forced.dimensions)  # verification rejects both wrong patterns
assert set(result.cases) == {1, 2}
for case in result.cases.values():
    # (1) the wrong model still repeats the demonstration...
    assert max(case.reproduction_wrong.values()) < 0.02, case.reproduction_wrong
    # (4) ...but the task fails: at least 10 points less of the words area wiped
    assert case.worse, (case.right.coverage, case.wrong.coverage)
assert result.passed
