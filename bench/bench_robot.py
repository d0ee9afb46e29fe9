"""Benchmark of the robot step: IK over 10,000 samples and the MuJoCo check of 10 s at 1 kHz.

Side by side, in one run:
- IK: toolbox.robot.solve_ik (damped least squares, warm start) against pin-pink (one QP per sample
  with a FrameTask, configuration and velocity limits; solver daqp), on the same whiteboard stroke.
- MuJoCo: check_trajectory (recording, contact classification) against a bare mj_step loop on the
  same model and controls (the lower bound).

Run: .venv/bin/python bench/bench_robot.py [--samples 10000] [--repeats 3] [--pink-samples 2000]
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco
import numpy as np

from toolbox.robot import Robot, Scene, check_trajectory, solve_ik


def stroke(n: int, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """A wiping path on the whiteboard (m, whiteboard frame), 2 mm into the board."""
    t = np.linspace(0.0, duration, n)
    x = 0.3 + 0.2 * np.sin(2 * np.pi * t / 5.0)
    y = 0.225 + 0.12 * np.sin(2 * np.pi * t / 2.0)
    return t, np.column_stack([x, y, np.full_like(t, -0.002)])


CPU: list[float] = []  # CPU time of the last best() call's fastest run [s]


def best(fn, repeats: int) -> tuple[float, object]:
    """Fastest wall-clock time of ``repeats`` runs (and its CPU time in ``CPU[-1]``)."""
    times, cpus, out = [], [], None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    CPU.append(cpus[int(np.argmin(times))])
    return min(times), out


def pink_ik(
    robot: Robot, t: np.ndarray, P: np.ndarray, R: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    import pink
    import pinocchio as pin
    from pink.limits import ConfigurationLimit, VelocityLimit

    model, data = robot.model, robot.model.createData()
    q = robot.start_configuration("whiteboard")
    task = pink.FrameTask(robot.tcp_frame, position_cost=1.0, orientation_cost=1.0)
    limits = [ConfigurationLimit(model), VelocityLimit(model)]
    Q, err = np.empty((t.size, robot.nq)), np.empty(t.size)
    config = pink.Configuration(model, data, q)
    for k in range(t.size):
        task.set_target(pin.SE3(R[k], P[k]))
        dt = t[k] - t[k - 1] if k else t[1] - t[0]
        for _ in range(300 if k == 0 else 1):  # converge on the first sample, then one step
            v = pink.solve_ik(config, [task], dt, solver="daqp", limits=limits, safety_break=False)
            config.integrate_inplace(v, dt)
        Q[k] = config.q
        err[k] = np.linalg.norm(
            config.get_transform_frame_to_world(robot.tcp_frame).translation - P[k]
        )
    return Q, err


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--pink-samples", type=int, default=2_000)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at start")

    robot = Robot.for_task("ur5", "whiteboard")
    t, P = stroke(args.samples, duration=10.0)
    t_ik, res = best(lambda: solve_ik(robot, t, P, task_frame="whiteboard"), args.repeats)
    print(f"\nIK, {t.size} samples (10 s at 1 kHz), UR5 with eraser:")
    print(
        f"  toolbox DLS : {t_ik:.3f} s wall, {CPU[-1]:.3f} s CPU "
        f"({1e6 * t_ik / t.size:.1f} us/sample, "
        f"{res.iterations[1:].mean():.2f} updates/sample, max residual "
        f"{res.position_error.max() * 1e3:.4f} mm / {res.orientation_error.max():.1e} rad)"
    )
    n = min(args.pink_samples, t.size)
    tp, Pp = stroke(n, duration=10.0 * n / t.size)
    resp = solve_ik(robot, tp, Pp, task_frame="whiteboard")
    t_pink, (_, err) = best(
        lambda: pink_ik(robot, tp, resp.target_positions, resp.target_rotations), 1
    )
    per_pink = t_pink / n
    print(
        f"  pink QP     : {per_pink * 1e6:.1f} us/sample on {n} samples (one daqp QP per sample), "
        f"max position error {err[1:].max() * 1e3:.4f} mm"
    )
    print(f"  ratio pink / toolbox per sample: {per_pink / (t_ik / t.size):.1f}x")

    scene = Scene(robot, "whiteboard")
    traj = res.trajectory
    t_chk, rep = best(
        lambda: check_trajectory(scene, traj, target_positions=res.target_positions), args.repeats
    )
    rate = 1 / scene.model.opt.timestep
    print(f"\nMuJoCo check, {traj.duration:.1f} s at {rate:.0f} Hz ({rep.t.size} steps):")
    print(
        f"  check_trajectory : {t_chk:.3f} s wall = {traj.duration / t_chk:.1f}x real time, "
        f"{CPU[-1]:.3f} s CPU = {traj.duration / CPU[-1]:.1f}x "
        f"(verdict {'PASS' if rep.passed else 'FAIL'}, tracking {rep.tracking_error:.1e} rad, "
        f"path {rep.path_error * 1e3:.2f} mm, touching {100 * rep.touching.mean():.1f}%)"
    )
    ctrl = rep.q_command + (scene.kv / scene.kp) * np.gradient(rep.q_command, rep.t, axis=0)

    def bare() -> None:
        scene.reset(traj.q[0])
        m, d, ai = scene.model, scene.data, scene.actuator_index
        for k in range(ctrl.shape[0]):
            d.ctrl[ai] = ctrl[k]
            mujoco.mj_step(m, d)

    t_bare, _ = best(bare, args.repeats)
    print(
        f"  bare mj_step loop: {t_bare:.3f} s wall = {traj.duration / t_bare:.1f}x real time, "
        f"{CPU[-1]:.3f} s CPU"
    )
    print(f"  ratio check / bare: {t_chk / t_bare:.2f}x")
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
