"""Write the synthetic demonstration sets to data/demonstrations/ as CSV.

    .venv/bin/python scripts/make_demonstrations.py            # writes data/demonstrations/
    .venv/bin/python scripts/make_demonstrations.py -o DIR     # somewhere else

Files (header ``t,x,y`` or ``t,x,y,z``; seconds and metres, rounded to 1 us and 0.01 mm):

- ``whiteboard_mode1_{1..5}.csv``: ``toolbox.datasets.whiteboard_demo(1, i - 1)``
  (x across the board, discrete; y wiping up and down, rhythmic);
- ``whiteboard_mode2_{1..5}.csv``: ``whiteboard_demo(2, i - 1)`` (x wiping, y down the board);
- ``stacking_{1..8}.csv``: ``toolbox.datasets.stacking_demo(i - 1)`` (x, y, z all discrete);
- ``stacking_yaw_{1..8}.csv``: the same carries (the same x, y, z samples) with the box's
  orientation, header ``t,x,y,z,qw,qx,qy,qz``: the box turns about the table's vertical by
  :data:`YAW_TURNS_DEG` as it is carried (a minimum-jerk turn with the x, y reach), the hand tilts
  it by up to 1 degree while it is in the air, and the tracking adds 0.3 degree of noise per axis.

All at 30 Hz with 1 mm (and 0.3 degree) Gaussian noise and fixed seeds, so the files are
reproducible.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from toolbox.datasets import stacking_demo, whiteboard_demo
from toolbox.datasets.profiles import minimum_jerk
from toolbox.datasets.stacking import _LEAD, _LIFT, _MOVES, _REST
from toolbox.demonstration import Demonstration
from toolbox.dmp.quaternion import exp_map, multiply

OUT = Path(__file__).resolve().parents[1] / "data" / "demonstrations"


def _rounded(demo: Demonstration) -> Demonstration:
    """Round to 1 us and 0.01 mm: far below the 1 mm noise, and small files."""
    return Demonstration(np.round(demo.t, 6), np.round(demo.Y, 5), names=demo.names)


#: the box's yaw turn in each stacking_yaw demonstration [deg] (+: counter-clockwise from above)
YAW_TURNS_DEG = (40.0, -35.0, 60.0, -50.0, 30.0, -45.0, 55.0, -25.0)
TILT_DEG, NOISE_DEG = 1.0, 0.3  # the hand's tilt while the box is in the air; tracking noise


def stacking_yaw_demo(index: int) -> Demonstration:
    """Carry ``index`` (0-7) of ``stacking_demo`` with the box turning by ``YAW_TURNS_DEG[index]``.

    Returns:
        Columns ``x, y, z`` [m] (the samples of ``stacking_demo(index)``) and ``qw, qx, qy, qz``:
        the box's rotation from its orientation at the start, in the table frame (z up).
    """
    demo = stacking_demo(index)
    t, move = demo.t, _MOVES[index]
    reach_start = _REST + _LEAD
    land = reach_start + move.transport + _LEAD
    turn = np.radians(YAW_TURNS_DEG[index]) * minimum_jerk((t - reach_start) / move.transport)
    air = minimum_jerk((t - _REST) / _LIFT) * (1.0 - minimum_jerk((t - land + _LIFT) / _LIFT))
    rng = np.random.default_rng(3000 + index)
    periods, phases = rng.uniform(1.5, 3.0, 2), rng.uniform(0.0, 2.0 * np.pi, 2)
    tilt = np.radians(TILT_DEG) * air[:, None] * np.sin(2.0 * np.pi * t[:, None] / periods + phases)
    noise = rng.normal(0.0, np.radians(NOISE_DEG), (t.size, 3))
    yaw = exp_map(np.column_stack([np.zeros_like(t), np.zeros_like(t), turn]))
    hand = exp_map(np.column_stack([tilt, np.zeros_like(t)]))  # roll and pitch of the hand
    q = multiply(exp_map(noise), multiply(hand, yaw))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q *= np.sign(q[:, :1])  # scalar part >= 0 (every turn is within +-90 degrees)
    names = (*demo.names, "qw", "qx", "qy", "qz")
    return Demonstration(t, np.column_stack([demo.Y, q]), names=names)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", type=Path, default=OUT, help=f"folder (default {OUT})")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    written = []
    for mode in (1, 2):
        for index in range(5):
            path = args.out / f"whiteboard_mode{mode}_{index + 1}.csv"
            _rounded(whiteboard_demo(mode, index)).to_csv(path)
            written.append(path)
    for index in range(8):
        path = args.out / f"stacking_{index + 1}.csv"
        _rounded(stacking_demo(index)).to_csv(path)
        written.append(path)
    for index in range(8):
        path = args.out / f"stacking_yaw_{index + 1}.csv"
        demo = stacking_yaw_demo(index)
        # positions to 0.01 mm as the others; the quaternion to 1e-9 (1e-7 degree)
        Y = np.column_stack([np.round(demo.Y[:, :3], 5), np.round(demo.Y[:, 3:], 9)])
        Demonstration(np.round(demo.t, 6), Y, names=demo.names).to_csv(path)
        written.append(path)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
