"""The MuJoCo demonstrations of online execution, with the figures of docs/online_execution.rst.

    .venv/bin/python bench/online_mujoco.py

Closed loop (toolbox.experiments.online): a carry whose target box is moved mid-carry, a wipe
whose words area moves mid-wipe, and a wipe around an obstacle on the board with gains chosen by
the optimiser for a 30 mm clearance. DMPs are fitted with fixed (alpha_z, nfs) to the bundled
demonstrations (no search), so the run takes about a minute.
"""

from toolbox.datasets import stacking_demo, whiteboard_demo
from toolbox.dmp import DiscreteDMP, RhythmicDMP
from toolbox.execution import SphereObstacle
from toolbox.experiments.online import moved_area_wipe, moved_target_carry, obstacle_on_board
from toolbox.experiments.shared.board_geometry import WordsArea
from toolbox.robot import Robot, Scene

A = WordsArea(0.15, 0.15, 0.40, 0.30)
B = WordsArea(0.20, 0.10, 0.50, 0.30)


def line(run) -> str:
    return (
        f"velocity jump ratio {run.velocity_jump_ratio:.6f}, largest step "
        f"{run.largest_position_step * 1e3:.3f} mm, tracking {run.tracking_error * 1e3:.3f} mm, "
        f"{run.t.size} steps of {run.dt * 1e3:g} ms"
    )


demo = stacking_demo(0, noise_m=0.0)
ms = [DiscreteDMP(20.0, 30).fit(demo.t, demo.column(n), name=n) for n in "xyz"]
table = Scene(Robot.for_task("ur5", "table"), "table")
r = moved_target_carry(ms, table, target=(0.10, 0.12), moved=(0.04, 0.16))
print(f"carry: goal error {r.goal_error * 1e3:.4f} mm, box on box {r.box_error * 1e3:.2f} mm")
print("      ", line(r.run))
wd = whiteboard_demo(1, 0, noise_m=0.0)
wm = [
    DiscreteDMP(20.0, 40).fit(wd.t, wd.column("x"), name="x"),
    RhythmicDMP(20.0, 40).fit(wd.t, wd.column("y"), name="y"),
]
board = Scene(Robot.for_task("ur5", "whiteboard"), "whiteboard")
w = moved_area_wipe(wm, wd, board, first=A, second=B)
print(f"wipe: goal error {w.goal_error * 1e3:.4f} mm")
print("      ", line(w.run))
obstacle = SphereObstacle((0.30, 0.31, 0.0), 0.01)
o = obstacle_on_board(wm, wd, board, area=A, obstacle=obstacle, clearance=0.03, budget=12)
print(
    f"obstacle: gains {o.gains}, clearance asked 30 mm, without avoidance "
    f"{o.without * 1e3:.2f} mm, planned {o.planned * 1e3:.2f} mm, MuJoCo tool "
    f"{o.measured * 1e3:.2f} mm"
)
print("      ", line(o.run))
