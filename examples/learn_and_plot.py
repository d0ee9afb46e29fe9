"""Learn a discrete and a rhythmic DMP from generated demonstrations and plot them.

    .venv/bin/python examples/learn_and_plot.py OUT_DIR

Writes ``OUT_DIR/learn_and_plot.png``: each demonstration with its reproduction and one
generalisation (a new goal; a larger amplitude). Exits non-zero if a reproduction is off by more
than 1 % of the demonstrated range (RMSE).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import toolbox as tb
from toolbox._files import atomic_write
from toolbox.dmp import Rollout


def demonstrations() -> tuple[tb.Demonstration, tb.Demonstration]:
    """A reach with a bump (discrete) and a two-harmonic oscillation (rhythmic), at 1 kHz."""
    t = np.linspace(0.0, 2.0, 2001)
    u = t / t[-1]
    reach = (
        0.1
        + 0.4 * u**3 * (10 - 15 * u + 6 * u**2)
        + 0.05 * np.sin(2 * np.pi * u) * np.sin(np.pi * u)
    )
    wipe = 0.3 + 0.1 * np.sin(2 * np.pi * t / 0.5) + 0.03 * np.sin(4 * np.pi * t / 0.5 + 0.4)
    return tb.Demonstration(t, reach, ("x",)), tb.Demonstration(t, wipe, ("y",))


def main(out_dir: str) -> int:
    """Fit, plot, write the PNG into ``out_dir``; 0 on success, 1 if a reproduction is poor."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    reach, wipe = demonstrations()
    discrete = tb.DiscreteDMP(alpha_z=25.0, nfs=50).fit(reach.t, reach.Y, name="x")
    rhythmic = tb.RhythmicDMP(alpha_z=25.0, nfs=50).fit(wipe.t, wipe.Y, name="y")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), constrained_layout=True)
    errors = []
    for ax, demo, dmp, new, label in (
        (axes[0], reach, discrete, dmp_new_goal(discrete), "new goal 0.7"),
        (axes[1], wipe, rhythmic, rhythmic.rollout(amplitude=1.5), "amplitude x 1.5"),
    ):
        again = dmp.rollout()
        rmse = float(np.sqrt(np.mean((again.y - demo.Y[:, 0]) ** 2)) / np.ptp(demo.Y))
        errors.append(rmse)
        eps = tb.epsilon(dmp, demo.t, demo.Y[:, 0])
        ax.plot(demo.t, demo.Y[:, 0], "k", lw=3, alpha=0.3, label="demonstration")
        ax.plot(again.t, again.y, "C0", label=f"reproduction (RMSE {100 * rmse:.2f} % of range)")
        ax.plot(new.t, new.y, "C1--", label=label)
        ax.set_title(
            f"{type(dmp).__name__}(alpha_z={dmp.alpha_z:g}, nfs={dmp.nfs}), epsilon = {eps:.3g}"
        )
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{demo.names[0]} [m]")
        ax.legend(loc="best", fontsize=8)
    path = folder / "learn_and_plot.png"
    with atomic_write(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=120)
    plt.close(fig)
    print(f"period estimated: {rhythmic.period_:.4f} s (true 0.5 s)")
    d_pct, r_pct = 100 * errors[0], 100 * errors[1]
    print(f"reproduction RMSE: discrete {d_pct:.3f} %, rhythmic {r_pct:.3f} % of range")
    print(f"wrote {path}")
    if max(errors) > 0.01:
        print("error: a reproduction is off by more than 1 % of its range", file=sys.stderr)
        return 1
    return 0


def dmp_new_goal(dmp: tb.DiscreteDMP) -> Rollout:
    """The discrete model sent to a new goal."""
    return dmp.rollout(goal=0.7)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "out/example"))
