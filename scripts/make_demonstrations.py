"""Write the synthetic demonstration sets to data/demonstrations/ as CSV.

    .venv/bin/python scripts/make_demonstrations.py            # writes data/demonstrations/
    .venv/bin/python scripts/make_demonstrations.py -o DIR     # somewhere else

Files (header ``t,x,y`` or ``t,x,y,z``; seconds and metres, rounded to 1 us and 0.01 mm):

- ``whiteboard_mode1_{1..5}.csv``: ``toolbox.datasets.whiteboard_demo(1, i - 1)``
  (x across the board, discrete; y wiping up and down, rhythmic);
- ``whiteboard_mode2_{1..5}.csv``: ``whiteboard_demo(2, i - 1)`` (x wiping, y down the board);
- ``stacking_{1..8}.csv``: ``toolbox.datasets.stacking_demo(i - 1)`` (x, y, z all discrete).

All at 30 Hz with 1 mm Gaussian noise and the default (fixed) seeds, so the files are reproducible.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from toolbox.datasets import stacking_demo, whiteboard_demo
from toolbox.demonstration import Demonstration

OUT = Path(__file__).resolve().parents[1] / "data" / "demonstrations"


def _rounded(demo: Demonstration) -> Demonstration:
    """Round to 1 us and 0.01 mm: far below the 1 mm noise, and small files."""
    return Demonstration(np.round(demo.t, 6), np.round(demo.Y, 5), names=demo.names)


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
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
