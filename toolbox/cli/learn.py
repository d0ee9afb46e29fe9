"""``dmp-toolbox learn DEMO.csv -o SKILL.json``: learn a skill from a demonstration file."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..exceptions import InvalidParameterError
from ._common import check_output, progress_bar

__all__ = ["add_parser", "bound_warnings", "dimension_line", "parse_patterns", "run", "summary"]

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
        "--alpha-max",
        type=float,
        default=50.0,
        metavar="A",
        help="upper bound of the alpha_z search [1/s] (default the paper's 50)",
    )
    p.add_argument(
        "--alpha-min",
        type=float,
        default=0.01,
        metavar="A",
        help="lower bound of the alpha_z search [1/s] (default the paper's 0.01; a discrete "
        "dimension that ends where it started is searched from 13.3, so that a new goal moves "
        "its end)",
    )
    p.add_argument(
        "--nfs-max",
        type=int,
        default=200,
        metavar="N",
        help="most basis functions the search tries (default the paper's 200)",
    )
    p.add_argument(
        "--nfs-min",
        type=int,
        default=2,
        metavar="N",
        help="fewest basis functions the search tries (default the paper's 2)",
    )
    p.add_argument(
        "--objective",
        choices=("paper", "parsimonious"),
        default="paper",
        help=(
            "what the search minimises: 'paper' the least epsilon (Eq. 9); 'parsimonious' the "
            "fewest basis functions whose epsilon is within a tolerance of the least "
            "(default paper)"
        ),
    )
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
    p.add_argument(
        "--pattern",
        action="append",
        default=[],
        metavar="NAME=PATTERN",
        help="give a dimension's pattern instead of the analysis' call: discrete or rhythmic "
        "(q=... for the orientation); repeat for several, e.g. --pattern y=rhythmic",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def parse_patterns(items: list[str]) -> dict[str, str]:
    """``--pattern NAME=PATTERN`` items as ``learn``'s ``patterns`` mapping.

    Raises:
        InvalidParameterError: an item that is not ``NAME=discrete`` or ``NAME=rhythmic``, or a
            name given twice.
    """
    out: dict[str, str] = {}
    for item in items:
        name, sep, pattern = item.partition("=")
        name, pattern = name.strip(), pattern.strip()
        if not sep or not name or pattern not in ("discrete", "rhythmic"):
            raise InvalidParameterError(
                f"--pattern {item!r}: expected NAME=discrete or NAME=rhythmic, e.g. "
                "--pattern y=rhythmic"
            )
        if name in out:
            raise InvalidParameterError(f"--pattern gives {name!r} twice")
        out[name] = pattern
    return out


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
    if not 2 <= args.nfs_min <= args.nfs_max:
        raise InvalidParameterError(
            f"--nfs-min and --nfs-max must be integers with 2 <= --nfs-min <= --nfs-max, got "
            f"{args.nfs_min} and {args.nfs_max}"
        )
    if not 0.0 < args.alpha_min < args.alpha_max < float("inf"):
        raise InvalidParameterError(
            f"--alpha-min and --alpha-max must be numbers with 0 < --alpha-min < --alpha-max, "
            f"got {args.alpha_min:g} and {args.alpha_max:g}"
        )
    patterns = parse_patterns(args.pattern)
    demo = Demonstration.from_csv(args.demo)
    with progress_bar(args.quiet, desc="learn", unit="eval") as progress:
        skill = learn(
            demo,
            patterns=patterns or None,
            budget=args.budget,
            seed=args.seed,
            preprocess=not args.no_preprocess,
            n_jobs=args.jobs,
            objective=args.objective,
            alpha_bounds=(args.alpha_min, args.alpha_max),
            nfs_bounds=(args.nfs_min, args.nfs_max),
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
    print(summary(skill, args.demo, out))
    for line in bound_warnings(skill):
        print(f"warning: {line}", file=sys.stderr)
    return 0


def summary(skill: Any, source: str, out: Any) -> str:
    """The labelled lines ``learn`` prints: one per dimension, then what the numbers mean."""
    from ..learning.verification import DEFAULT_THRESHOLD

    n = int(skill.t.size)
    rate = (n - 1) / skill.duration if skill.duration > 0 else float("nan")
    lines = [
        f"learned {len(skill.dimensions)} dimension(s) from {source} -> {out} "
        f"({n} samples, {skill.duration:.3g} s at {rate:.0f} Hz after preprocessing)"
    ]
    width = max(len(d.name) for d in skill.dimensions)
    lines += ["  " + dimension_line(d, n, width) for d in skill.dimensions]
    lines.append(
        "  epsilon (Eq. 9): sum over the samples of |position error| + |velocity error| + "
        "|acceleration error| of the fit, in the columns' unit, per s and per s^2 (m, m/s, m/s^2 "
        "for metres); r (Eq. 13): similarity of the virtual generalisation, verified when "
        f"|1 - r| < {DEFAULT_THRESHOLD:g}"
    )
    return "\n".join(lines)


def dimension_line(d: Any, n_samples: int, width: int = 0) -> str:
    """One learned dimension, labelled: ``x  pattern=discrete  alpha_z=2.29  nfs=200 ...``.

    Args:
        d: the :class:`~toolbox.skill.DimensionSkill`.
        n_samples: samples of the grid epsilon was summed over (for epsilon per sample).
        width: the name's column width.
    """
    period = f"  period={d.period:.3g} s" if d.period is not None else ""
    return (
        f"{d.name:<{width}}  pattern={d.pattern:<8}  alpha_z={d.alpha_z:<7.3g}  "
        f"nfs={d.nfs:<3d}{period}  epsilon={d.cost:.4g} ({d.cost / n_samples:.3g} per sample)  "
        f"r={d.similarity:.4f}  {'verified' if d.verified else 'NOT verified'}"
    )


def bound_warnings(skill: Any) -> list[str]:
    """A line per optimum that sits on the edge of the search box (alpha_z, nfs), with the flag.

    The box is the one the skill was learned with (its settings; the paper's alpha_z in
    [0.01, 50], nfs in [2, 200] by default). An optimum on its edge may lie beyond it.
    """
    a_lo, a_hi = (float(v) for v in skill.settings.get("alpha_bounds", (0.01, 50.0)))
    n_lo, n_hi = (int(v) for v in skill.settings.get("nfs_bounds", (2, 200)))
    flags = {
        "alpha_z upper": f"--alpha-max (now {a_hi:g})",
        "alpha_z lower": f"--alpha-min (now {a_lo:g})",
        "nfs upper": f"--nfs-max (now {n_hi})",
        "nfs lower": f"--nfs-min (now {n_lo})",
    }
    out = []
    for d in skill.dimensions:
        edges, widen = [], []
        if d.alpha_z >= a_hi * 0.98 or d.alpha_z <= a_lo * 1.02:
            side = "upper" if d.alpha_z >= a_hi * 0.98 else "lower"
            edges.append(f"alpha_z={d.alpha_z:.3g} is on the {side} bound of [{a_lo:g}, {a_hi:g}]")
            widen.append(flags[f"alpha_z {side}"])
        if d.nfs >= n_hi - 2 or (d.nfs <= n_lo and n_lo > 2):
            side = "upper" if d.nfs >= n_hi - 2 else "lower"
            edges.append(f"nfs={d.nfs} is on the {side} bound of [{n_lo}, {n_hi}]")
            widen.append(flags[f"nfs {side}"])
        if edges:
            out.append(
                f"{d.name}: {' and '.join(edges)}: the best fit may lie beyond the search box; "
                f"widen it with {' and '.join(widen)}, or keep the fit if its epsilon and the "
                "reproduction are good enough (--plot FIG.png shows them)"
            )
    return out
