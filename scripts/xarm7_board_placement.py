"""Where the xArm7's whiteboard goes, and the home its IK keeps to (robots/xarm7/config.json).

A 7-joint arm reaches each point of the board in a one-parameter family of configurations (its
self-motion); ``solve_ik`` keeps it near the task frame's home within that family (the null-space
posture term). So a placement is a board pose *and* a home. For each board distance and height
(upright board, the UR5's axes, centred left-right), this script solves the board centre from
``--starts`` random IK starts, takes each distinct solution at least 0.5 rad from every joint
limit as a home, and maps onto the arm the paths of ``panda_board_placement.py`` (the bundled
video's, the mode-1 and mode-2 demonstrations' new areas, the README's ``--goal x=0.4 --amplitude
y=1.2``) plus two wiping strokes at the demonstrations' speed. A home is scored by the highest
joint speed any of these paths needs, as a fraction of the velocity limit, at full speed.

The best placement is then checked on paths it was not chosen on (``--check`` random wipes of
6-8 s anywhere on the board, strokes of 5-10 cm every 0.9-1.5 s) and, path by path at full speed,
in MuJoCo. Prints the config lines to use.

    .venv/bin/python scripts/xarm7_board_placement.py      # --budget 40 --starts 40, ~3 min
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from panda_board_placement import evaluate, paths

from toolbox.exceptions import UnreachableError
from toolbox.robot import Robot, solve_ik

#: the board centre (task frame) [m], solved from every IK start
CENTRE = np.array([[0.3, 0.225, 0.0], [0.3, 0.225, 0.0]])
#: closest a home may come to a joint limit [rad]
HOME_MARGIN = 0.5


def place(robot: Robot, xyz: tuple[float, float, float], home: np.ndarray | None) -> None:
    """Move the robot's whiteboard task frame to ``xyz`` [m] with the IK home ``home`` [rad]."""
    config = robot.config
    frame = dataclasses.replace(
        config.task_frames["whiteboard"],
        xyz=xyz,
        home=None if home is None else tuple(float(v) for v in home),
    )
    robot.config = dataclasses.replace(
        config, task_frames={**config.task_frames, "whiteboard": frame}
    )


def wrapped(q: np.ndarray, robot: Robot) -> np.ndarray:
    """The same configuration with each joint turned by whole turns towards 0, within limits."""
    out = q.copy()
    for j in range(q.size):
        turned = q[j] - 2 * np.pi * np.round(q[j] / (2 * np.pi))
        if robot.lower[j] <= turned <= robot.upper[j]:
            out[j] = turned
    return out


def homes(robot: Robot, starts: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Distinct IK solutions of the board centre, each HOME_MARGIN from every joint limit."""
    found: list[np.ndarray] = []
    lo, hi = np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi)
    for _ in range(starts):
        start = rng.uniform(lo, hi)
        try:
            ik = solve_ik(
                robot, [0.0, 1.0], CENTRE, task_frame="whiteboard",
                q_start=start, posture=start, first_iterations=3000,
            )  # fmt: skip
        except UnreachableError:
            continue
        q = wrapped(ik.trajectory.q[0], robot)
        if np.minimum(q - robot.lower, robot.upper - q).min() < HOME_MARGIN:
            continue
        if all(np.abs(q - other).max() > 0.1 for other in found):
            found.append(q)
    return found


def peak_speed(
    robot: Robot, home: np.ndarray, tracks: list[tuple[np.ndarray, np.ndarray]], stop: float
) -> tuple[float, float]:
    """Highest joint speed / velocity limit over the paths at full speed, and the smallest joint
    limit margin [rad]; (inf, 0) if a path is out of reach. Stops early above ``stop``."""
    worst, margin = 0.0, np.inf
    for t, P in tracks:
        try:  # slowed 100x, so that no velocity limit clips the geometric path
            q = solve_ik(robot, 100 * t, P, task_frame="whiteboard", q_start=home).trajectory.q
        except UnreachableError:
            return np.inf, 0.0
        speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None] / robot.velocity_limit
        worst = max(worst, float(speed.max()))
        margin = min(margin, float(np.minimum(q - robot.lower, robot.upper - q).min()))
        if worst > stop:
            break
    return worst, margin


def strokes(duration: float = 7.2, rate: float = 250.0) -> list[tuple[np.ndarray, np.ndarray]]:
    """Two wiping paths at the demonstrations' speed: strokes of 1.2 s, +-8 cm, across the area."""
    t = np.arange(round(duration * rate) + 1) / rate
    sweep, stroke = 0.3 * t / duration, 0.08 * np.sin(2 * np.pi * t / 1.2)
    z = np.zeros_like(t)
    return [
        (t, np.column_stack([0.22 + sweep, 0.32 + stroke, z])),
        (t, np.column_stack([0.22 + stroke, 0.38 - sweep, z])),
    ]


def random_wipes(count: int, rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    """Wipes anywhere on the board: 6-8 s, strokes of 5-10 cm every 0.9-1.5 s, at 250 Hz."""
    out = []
    for _ in range(count):
        duration = rng.uniform(6.0, 8.0)
        t = np.arange(round(duration * 250.0) + 1) / 250.0
        period, amplitude, span = (
            rng.uniform(0.9, 1.5),
            rng.uniform(0.05, 0.1),
            rng.uniform(0.15, 0.35),
        )
        sweep = span * (0.5 - 0.5 * np.cos(np.pi * t / duration))
        stroke = amplitude * np.sin(2 * np.pi * t / period) * np.minimum(1.0, t / 0.5)
        if rng.integers(2):  # mode 1: strokes up and down, sweeping right
            x0, y0 = rng.uniform(0.05, 0.55 - span), rng.uniform(0.05 + amplitude, 0.40 - amplitude)
            x, y = x0 + sweep, y0 + stroke
        else:  # mode 2: strokes left and right, sweeping down
            x0, y0 = rng.uniform(0.05 + amplitude, 0.55 - amplitude), rng.uniform(0.05 + span, 0.40)
            x, y = x0 + stroke, y0 - sweep
        out.append((t, np.column_stack([x, y, np.zeros_like(t)])))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, default=40, help="learn() budget of the paths' skills")
    ap.add_argument("--starts", type=int, default=40, help="random IK starts per placement")
    ap.add_argument("--distances", type=float, nargs="+", default=[0.45, 0.5, 0.55, 0.6, 0.65])
    ap.add_argument("--heights", type=float, nargs="+", default=[0.1, 0.2])
    ap.add_argument("--check", type=int, default=30, help="random wipes of the final check")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    start = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    rng = np.random.default_rng(args.seed)
    robot = Robot.for_task("xarm7", "whiteboard")
    frame = robot.config.task_frame("whiteboard")
    named = paths(args.budget)
    tracks = [(t[::4], P[::4]) for t, P in named.values()] + strokes()  # 250 Hz
    print(f"xarm7 now: whiteboard at {frame.xyz} m, home {frame.home}")
    now = peak_speed(robot, robot.start_configuration("whiteboard"), tracks, np.inf)
    print(f"  peak joint speed {now[0]:.2f} of its limit, joint limit margin {now[1]:.3f} rad")
    best: tuple[float, float, tuple[float, float, float], np.ndarray] | None = None
    y = float(frame.xyz[1])
    for distance in args.distances:
        for height in args.heights:
            xyz = (distance, y, height)
            place(robot, xyz, None)
            scored = []
            for home in homes(robot, args.starts, rng):
                place(robot, xyz, home)
                speed, margin = peak_speed(robot, home, tracks, stop=1.0)
                if margin >= HOME_MARGIN:
                    scored.append((speed, margin, home))
            scored.sort(key=lambda s: s[0])
            if not scored:
                print(f"board at {xyz}: no home keeps every path in reach, {HOME_MARGIN} rad in")
                continue
            speed, margin, home = scored[0]
            print(
                f"board at {xyz}: {len(scored)} homes; best peak joint speed {speed:.2f} of its "
                f"limit, margin {margin:.3f} rad, home {np.round(home, 4).tolist()}"
            )
            if best is None or speed < best[0]:
                best = (speed, margin, xyz, home)
    if best is None:
        raise SystemExit("no placement found")
    speed, margin, xyz, home = best
    place(robot, xyz, home)
    print(f'chosen: "xyz": {list(xyz)}, "home": {np.round(home, 4).tolist()}')
    check = peak_speed(robot, home, random_wipes(args.check, rng), np.inf)
    print(
        f"  {args.check} random wipes (not searched on): peak joint speed {check[0]:.2f} of its "
        f"limit, joint limit margin {check[1]:.3f} rad"
    )
    for name, (t, P) in named.items():
        print(f"{name}: {t[-1]:.2f} s")
        evaluate(robot, solve_ik(robot, t, P, task_frame="whiteboard"), "full speed")
    print(f"started {start}, ended {time.strftime('%H:%M UTC', time.gmtime())}")


if __name__ == "__main__":
    main()
