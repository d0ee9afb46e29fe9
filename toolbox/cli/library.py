"""``dmp-toolbox library learn DIR -o LIBRARY``: one skill per recording, on Dask workers.

``DIR`` holds ``<name>.csv`` / ``<name>.npz`` recordings; each becomes ``LIBRARY/<name>.json``,
written as soon as it is learned. ``--workers N`` starts N single-threaded worker processes on this
machine (default: one per CPU; 0: learn in this process), ``--scheduler ADDRESS`` uses a running
Dask cluster instead, ``--resume`` keeps the skills already in LIBRARY and learns the rest. A
recording that fails is reported on stderr and the others go on (exit code 1 if any failed).
``dmp-toolbox library recognize DEMO.csv LIBRARY`` ranks the library's skills for a recording.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..exceptions import InvalidParameterError
from ._common import progress_bar

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Register the ``library`` sub-command and its ``learn`` and ``recognize`` actions."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "library",
        help="learn a library of skills from a folder of recordings; recognise a recording",
        description="Learn a folder of recordings into a library of skills (on Dask workers), "
        "or rank a library's skills for a new recording (Eq. 13).",
    )
    actions = p.add_subparsers(dest="action", metavar="ACTION")
    learn = actions.add_parser(
        "learn",
        help="one skill per recording of DIR, written to LIBRARY",
        description="Learn every <name>.csv / <name>.npz of DIR (one skill each, paper Alg. 1) "
        "into LIBRARY/<name>.json, on Dask workers.",
    )
    learn.add_argument("dir", metavar="DIR", help="folder of <name>.csv / <name>.npz recordings")
    learn.add_argument("-o", "--output", metavar="LIBRARY", required=True, help="library folder")
    learn.add_argument(
        "--scheduler", metavar="ADDRESS", default=None, help="a running Dask scheduler"
    )
    learn.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes on this machine (default: one per CPU; 0: in this process)",
    )
    learn.add_argument(
        "--resume", action="store_true", help="keep the skills already in LIBRARY, learn the rest"
    )
    learn.add_argument("--budget", type=int, default=40, help="BO evaluations per dimension")
    learn.add_argument("--seed", type=int, default=0, help="seed of every search (default 0)")
    learn.add_argument("--quiet", action="store_true", help="no progress bar")
    learn.set_defaults(run=run_learn)
    rec = actions.add_parser(
        "recognize", help="rank LIBRARY's skills for a recording (Eq. 13 on the weights)"
    )
    rec.add_argument("demo", metavar="DEMO.csv", help="the recording to recognise")
    rec.add_argument("library", metavar="LIBRARY", help="the library folder")
    rec.set_defaults(run=run_recognize)
    p.set_defaults(run=lambda _args: _missing_action(p))


def _missing_action(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 0


def run(args: argparse.Namespace) -> int:
    """Dispatch to the action (kept for the sub-command protocol)."""
    return int(args.run(args))


def run_learn(args: argparse.Namespace) -> int:
    """Learn the folder; print what was learned, skipped and failed."""
    from ..library_batch import learn_library, recordings_in

    if args.scheduler is not None and args.workers is not None:
        raise InvalidParameterError("give --workers or --scheduler, not both")
    recordings = recordings_in(args.dir)
    with progress_bar(args.quiet, desc="library", unit="recording") as progress:
        result = learn_library(
            recordings,
            args.output,
            client=args.scheduler,
            workers=args.workers,
            resume=args.resume,
            budget=args.budget,
            seed=args.seed,
            progress=progress,
        )
    for name, why in result.failed.items():
        print(f"dmp-toolbox library learn: {name}: not learned: {why}", file=sys.stderr)
    print(
        f"{len(result.learned)} skills learned, {len(result.skipped)} already in the library, "
        f"{len(result.failed)} failed, in {result.seconds:.1f} s -> {result.library.folder}"
    )
    return 1 if result.failed else 0


def run_recognize(args: argparse.Namespace) -> int:
    """Print the library's skills ranked by similarity to the recording."""
    from ..demonstration import Demonstration
    from ..library import SkillLibrary

    matches = SkillLibrary(args.library).recognize(Demonstration.from_csv(args.demo))
    if not matches:
        raise InvalidParameterError(
            f"no skill of {args.library} has the recording's columns to compare with"
        )
    for m in matches:
        print(f"{m.name}: r = {m.similarity:.4f}")
    return 0
