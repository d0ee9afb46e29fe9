"""How close the Panda's whiteboard wipes come to its joint limits (robots/panda/config.json).

Learns three skills (the bundled video's path, the first mode-1 and mode-2 demonstrations),
generalises them as ``demo capture`` and the whiteboard experiment do (the new areas of words) and
as the README's chain does (``--goal x=0.4 --amplitude y=1.2``), maps each path onto the robot
(``--robot``, default panda) with ``solve_ik`` and checks it in MuJoCo. Prints, per path, the
smallest distance of any joint to its position limits [rad] and the peak joint speed as a fraction
of the velocity limit, and, for a path too fast for the robot, the duration ``fit_limits`` needs.

    .venv/bin/python scripts/panda_board_placement.py              # --budget 40 --robot panda
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import toolbox as tb
from toolbox._resources import data_dir, data_file
from toolbox.exceptions import UnreachableError
from toolbox.experiments.shared.wipe_request import WipeRequest, generalize_request, wipe_request
from toolbox.experiments.whiteboard.task import DEFAULT_AREAS
from toolbox.robot import IKResult, Robot, Scene, check_trajectory, solve_ik
from toolbox.robot.timing import fit_limits

#: the README's chain: generalize --goal x=0.4 --amplitude y=1.2
README = WipeRequest(goal={"x": 0.4}, amplitude={"y": 1.2})


def paths(budget: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    truth = np.loadtxt(data_file("samples", "wipe_mode1_truth.csv"), delimiter=",", skiprows=1)
    video = tb.Demonstration(truth[:, 0], truth[:, 1:3], ["x", "y"])
    demos = data_dir("demonstrations")
    mode1 = tb.Demonstration.from_csv(demos / "whiteboard_mode1_1.csv")
    mode2 = tb.Demonstration.from_csv(demos / "whiteboard_mode2_1.csv")
    out = {}
    for name, mode, demo, request in (
        ("video, new area (demo capture)", 1, video, None),
        ("mode 1, new area", 1, mode1, None),
        ("mode 2, new area", 2, mode2, None),
        (
            "mode 1, x=0.4 y x1.2 (README)",
            1,
            mode1,
            WipeRequest(goal={"x": 0.4}, amplitude={"y": 1.2}),
        ),
    ):
        skill = tb.learn(demo, budget=budget, seed=0)
        req = wipe_request(mode, DEFAULT_AREAS[mode], demo) if request is None else request
        path, _ = generalize_request(skill, req)
        out[name] = (path.t, np.column_stack([path.Y, np.zeros(path.t.size)]))
    return out


def evaluate(robot: Robot, ik: IKResult, label: str) -> bool:
    """Print the joint limit margin, the peak joint speed and the MuJoCo verdict; True if passed."""
    t, q = ik.trajectory.t, ik.trajectory.q
    margin = np.minimum(q - robot.lower, robot.upper - q).min(axis=0)
    speed = (np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]).max(axis=0) / robot.velocity_limit
    report = check_trajectory(Scene(robot, "whiteboard"), ik.trajectory)
    print(
        f"  {label}: joint limit margin {margin.min():.3f} rad "
        f"({robot.joint_names[margin.argmin()]}), peak joint speed {speed.max():.2f} of its "
        f"limit ({robot.joint_names[speed.argmax()]}); MuJoCo {'PASS' if report.passed else 'FAIL'}"
    )
    return report.passed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="panda")
    ap.add_argument("--budget", type=int, default=40)
    args = ap.parse_args()
    start = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    robot = Robot.for_task(args.robot, "whiteboard")
    frame = robot.config.task_frame("whiteboard")
    print(f"{args.robot}: whiteboard at {frame.xyz} m, rpy {frame.rpy} rad, home {frame.home}")
    for name, (t, P) in paths(args.budget).items():
        peak = np.linalg.norm(np.diff(P, axis=0), axis=1).max() / np.diff(t).min()
        print(f"{name}: {t[-1]:.2f} s, peak tool speed {peak:.2f} m/s")
        try:
            passed = evaluate(robot, solve_ik(robot, t, P, task_frame="whiteboard"), "full speed")
        except UnreachableError as exc:
            print(f"  full speed: out of reach ({str(exc)[:100]}...)")
            passed = False
        if not passed:
            fitted = fit_limits(robot, t, P, task_frame="whiteboard")
            evaluate(robot, fitted.ik, f"fit_limits, {fitted.duration:.2f} s")
    print(f"started {start}, ended {time.strftime('%H:%M UTC', time.gmtime())}")


if __name__ == "__main__":
    main()
