"""``dmp-toolbox capture VIDEO --camera CAM.json --tag-size 0.08 -o DEMO.csv``: video -> demo."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..capture.options import DEFAULT_MAX_GAP_S
from ..exceptions import FileFormatError, InvalidParameterError
from ._common import check_output, progress_bar

__all__ = ["add_parser", "run", "selected_columns"]


def add_parser(subparsers: Any) -> None:
    """Register the ``capture`` sub-command."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "capture",
        help="track an AprilTag through a video and write its path as a demonstration CSV",
        description=(
            "Track the AprilTag 36h11 on the tool through VIDEO (a video file or a folder of "
            "images with --fps) and write its position (x, y, z [m], t [s] from the first "
            "detection) to DEMO.csv (or .npz). Positions are in the camera frame (x right, y down, "
            "z forward), or in the frame of a fixed reference tag (x right, y up, z out of it) "
            "with --reference-tag-id. Gaps up to --max-gap are filled by a cubic spline and listed."
        ),
    )
    p.add_argument("video", metavar="VIDEO", help="video file (MJPG/AVI, MP4, ...) or image folder")
    p.add_argument(
        "--camera", metavar="CAM.json", required=True, help="camera file (JSON or OpenCV YAML/XML)"
    )
    p.add_argument(
        "--tag-size", type=float, required=True, help="edge of the tool tag's black square [m]"
    )
    p.add_argument("--tag-id", type=int, default=0, help="id of the tool tag (default 0)")
    p.add_argument("--reference-tag-id", type=int, default=None, help="id of a fixed reference tag")
    p.add_argument(
        "--reference-tag-size", type=float, default=None, help="its black square edge [m]"
    )
    p.add_argument(
        "--reference-origin",
        type=float,
        nargs=3,
        metavar=("X", "Y", "Z"),
        default=(0.0, 0.0, 0.0),
        help="origin of the task frame in the reference tag's frame [m] (default 0 0 0)",
    )
    p.add_argument("--fps", type=float, default=None, help="frame rate [Hz] (needed for a folder)")
    p.add_argument(
        "--max-gap",
        type=float,
        default=DEFAULT_MAX_GAP_S,
        help=(
            f"longest gap filled by the spline [s] (default {DEFAULT_MAX_GAP_S:g}); the filled "
            "samples are listed in OUT.filled.csv (columns t, filled: 1 where filled)"
        ),
    )
    p.add_argument(
        "--split",
        action="store_true",
        help="split at longer gaps and write the longest part (default: fail)",
    )
    p.add_argument(
        "--orientation", action="store_true", help="also write the quaternion qw, qx, qy, qz"
    )
    p.add_argument(
        "--columns",
        nargs="+",
        metavar="NAME",
        default=None,
        help="write only these of x y z, e.g. '--columns x y' for a path on the board; "
        "with --orientation the quaternion qw qx qy qz is always written too (a rotation "
        "needs all four)",
    )
    p.add_argument("-o", "--output", metavar="DEMO.csv", required=True, help="file to write")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(run=run)


def _check_output(path: str, inputs: tuple[str, ...]) -> Path:
    out = check_output(path, inputs=inputs)
    if out.suffix.lower() not in (".csv", ".npz"):
        raise FileFormatError(f"cannot write {out}: the output must end in .csv or .npz")
    return out


def filled_path(out: Path) -> Path:
    """The side file that marks the filled samples of the capture written to ``out``."""
    return out.with_name(out.stem + ".filled.csv")


def write_filled(path: Path, t: Any, filled: Any) -> None:
    """Write ``t,filled`` rows (1 where the spline filled the sample, 0 where the tag was seen)."""
    from .._files import atomic_write

    with atomic_write(path) as fh:
        fh.write("# samples filled by the spline where the tag was not seen (1) or seen (0)\n")
        fh.write("t,filled\n")
        for tk, fk in zip(t, filled, strict=True):
            fh.write(f"{float(tk)!r},{int(fk)}\n")


def selected_columns(columns: list[str] | None, *, orientation: bool) -> tuple[str, ...] | None:
    """The columns ``capture`` writes for ``--columns`` (``None``: all of them).

    With ``--orientation`` the quaternion qw, qx, qy, qz is written whether or not it is listed:
    the orientation is one rotation, and a part of the quaternion is not one.

    Args:
        columns: the names given to ``--columns``, or ``None``.
        orientation: ``--orientation`` was given.

    Returns:
        The listed position columns in the order given, then qw, qx, qy, qz with ``orientation``;
        ``None`` when ``columns`` is ``None``.

    Raises:
        InvalidParameterError: a name that is not x, y, z (or qw..qz with ``orientation``), or a
            name listed twice.
    """
    if not columns:
        return None
    quaternion = ("qw", "qx", "qy", "qz") if orientation else ()
    valid = ("x", "y", "z", *quaternion)
    wrong = [c for c in columns if c not in valid]
    if wrong or len(set(columns)) != len(columns):
        raise InvalidParameterError(
            f"--columns {' '.join(columns)}: give distinct names from {' '.join(valid)}"
        )
    return (*(c for c in columns if c not in quaternion), *quaternion)


def run(args: argparse.Namespace) -> int:
    """Capture, then write the demonstration only if everything succeeded."""
    from ..capture import capture_video, load_camera

    out = _check_output(args.output, (args.video, args.camera))
    columns = selected_columns(args.columns, orientation=args.orientation)
    camera = load_camera(args.camera)
    with progress_bar(args.quiet, desc="capture", unit="frame") as progress:
        result = capture_video(
            args.video,
            camera,
            tag_size=args.tag_size,
            tag_id=args.tag_id,
            reference_tag_id=args.reference_tag_id,
            reference_tag_size=args.reference_tag_size,
            reference_origin=tuple(args.reference_origin),
            fps=args.fps,
            max_gap_s=args.max_gap,
            long_gaps="split" if args.split else "fail",
            orientation=args.orientation,
            progress=progress,
        )
    demo = result.demonstration
    if columns is not None:
        demo = demo.select(columns)
    side = filled_path(out)
    if out.suffix.lower() == ".npz":
        demo.to_npz(out)
    else:
        demo.to_csv(out)
    if result.filled_samples.any():
        write_filled(side, demo.t, result.filled_samples)
    elif side.exists():
        side.unlink()  # a stale list from an earlier capture to the same file
    if not args.quiet:
        print(f"{out}: {demo.n_samples} samples, {demo.duration:.3g} s; {result.summary()}")
        if result.filled_gaps:
            listed = ", ".join(f"{g.start}-{g.stop - 1}" for g in result.filled_gaps)
            print(f"filled gaps (frames): {listed}")
        if result.reference is not None and result.reference.spread > 0.005:
            print(
                f"warning: the reference tag moved by {1000 * result.reference.spread:.1f} mm RMS; "
                "was the camera fixed?",
                file=sys.stderr,
            )
    return 0
