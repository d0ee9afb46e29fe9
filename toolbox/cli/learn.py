"""``dmp-toolbox learn DEMO.csv -o SKILL.json``: learn a skill from a demonstration file."""

from __future__ import annotations

import argparse
from typing import Any

from ..exceptions import InvalidParameterError
from ._common import check_output, progress_bar

__all__ = ["add_parser", "run"]

PLOT_FORMATS = ("png", "pdf", "svg")


def add_parser(subparsers: Any) -> None:
    """Register the ``learn`` sub-command."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "learn",
        help="learn a skill (pattern, DMP parameters, verification) from a demonstration CSV",
        description=(
            "Learn a skill from DEMO.csv (header t,<name>,...): per dimension pattern analysis, "
            "Bayesian optimisation of (alpha_z, nfs) and virtual generalisation (paper Alg. 1). "
            "Writes SKILL.json; prints one line per dimension."
        ),
    )
    p.add_argument("demo", metavar="DEMO.csv", help="the demonstration (t,<name>,... columns)")
    p.add_argument(
        "-o", "--output", metavar="SKILL.json", required=True, help="skill file to write"
    )
    p.add_argument(
        "--budget", type=int, default=40, help="BO evaluations per dimension (default 40)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument(
        "--plot", metavar="FIG.png", help="also draw demonstration, reproduction, generalisation"
    )
    p.add_argument(
        "--no-preprocess",
        action="store_true",
        help="learn on the samples as given (default: 5 Hz Butterworth, spline to 1 kHz)",
    )
    p.add_argument(
        "--jobs", type=int, default=None, help="worker processes (default: one per dimension)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Learn, then write the skill (and the figure) only if everything succeeded."""
    from ..demonstration import Demonstration
    from ..learning import learn

    out = check_output(args.output, "the skill", inputs=(args.demo,))
    plot = None
    if args.plot is not None:
        plot = check_output(args.plot, "the figure", inputs=(args.demo, out))
        if plot.suffix.lower().lstrip(".") not in PLOT_FORMATS:
            accepted = ", ".join("." + f for f in PLOT_FORMATS)
            raise InvalidParameterError(f"--plot {plot}: the suffix must be one of {accepted}")
    demo = Demonstration.from_csv(args.demo)
    with progress_bar(args.quiet, desc="learn", unit="eval") as progress:
        skill = learn(
            demo,
            budget=args.budget,
            seed=args.seed,
            preprocess=not args.no_preprocess,
            n_jobs=args.jobs,
            progress=progress,
        )
    image = None
    if plot is not None:  # rendered before anything is written: a failure leaves no file
        from ..plotting import figure_bytes, plot_skill

        image = figure_bytes(plot_skill(skill, demo), plot.suffix.lower().lstrip("."))
    skill.save(out)
    if image is not None and plot is not None:
        from .._files import atomic_write

        with atomic_write(plot, "wb") as fh:
            fh.write(image)
    print(skill.describe())
    return 0
