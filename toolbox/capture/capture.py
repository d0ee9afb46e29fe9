"""capture_video: an AprilTag on the tool seen by a calibrated camera -> a Demonstration."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration import Demonstration
from .camera import CameraModel, load_camera
from .detection import Refinement, TagDetector
from .exceptions import CameraFileError, TagNotFoundError
from .gaps import Gap, bridge_gaps
from .options import DEFAULT_MAX_GAP_S, CaptureOptions
from .pose import PoseCandidates, quaternions_wxyz, resolve_flips, tag_pose_candidates
from .reference import ReferencePose, average_pose, to_task_frame
from .source import open_frames

__all__ = [
    "DEFAULT_MAX_GAP_S",
    "POSITION_NAMES",
    "QUATERNION_NAMES",
    "CaptureResult",
    "capture_video",
]

POSITION_NAMES = ("x", "y", "z")
QUATERNION_NAMES = ("qw", "qx", "qy", "qz")

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class CaptureResult:
    """What :func:`capture_video` found.

    Attributes:
        demonstration: the tool's path, columns x, y, z [m] (and qw, qx, qy, qz with
            ``orientation=True``), time from 0 at the first detection [s]. With
            ``long_gaps="split"`` the longest segment.
        segments: every segment between gaps longer than ``max_gap_s`` (one without such gaps).
        frame: ``"camera"`` (x right, y down, z forward) or ``"reference"`` (the reference tag's).
        n_frames: frames decoded.
        times: time stamp of every frame in the video [s], shape (n_frames,).
        detected: whether the tool tag was seen in each frame, shape (n_frames,).
        missing_frames: frames without the tool tag (including before its first and after its last
            detection, which are trimmed).
        filled_gaps: the gaps filled by the spline.
        long_gaps: the gaps longer than ``max_gap_s`` the path was split at.
        flips_resolved: frames where continuity chose the solver's second pose (see
            :func:`toolbox.capture.pose.resolve_flips`).
        reprojection_error: RMS corner reprojection error of the chosen pose per frame [px],
            NaN where the tag was not seen, shape (n_frames,).
        reference: the averaged reference tag pose, or ``None`` in the camera frame.
        start_time: video time of the demonstration's t = 0 [s].
        filled_samples: which samples of :attr:`demonstration` the spline filled (the tag was
            not seen there), shape (demonstration.n_samples,).
    """

    demonstration: Demonstration
    segments: tuple[Demonstration, ...]
    frame: Literal["camera", "reference"]
    n_frames: int
    times: NDArray[np.float64]
    detected: NDArray[np.bool_]
    missing_frames: tuple[int, ...]
    filled_gaps: tuple[Gap, ...]
    long_gaps: tuple[Gap, ...]
    flips_resolved: tuple[int, ...]
    reprojection_error: NDArray[np.float64]
    reference: ReferencePose | None
    start_time: float
    filled_samples: NDArray[np.bool_]

    def __post_init__(self) -> None:
        for arr in (self.times, self.detected, self.reprojection_error):
            arr.flags.writeable = False

    def summary(self) -> str:
        """One line for a log: frames, detections, filled gaps, flips."""
        seen = int(self.detected.sum())
        text = (
            f"{self.n_frames} frames, tag seen in {seen}, {len(self.missing_frames)} missing, "
            f"{len(self.filled_gaps)} gap(s) filled, {len(self.flips_resolved)} flip(s) resolved"
        )
        if self.long_gaps:
            text += f", split at {len(self.long_gaps)} long gap(s)"
        return text


def capture_video(
    video: str | os.PathLike[str],
    camera: CameraModel | str | os.PathLike[str],
    *,
    tag_size: float,
    tag_id: int = 0,
    reference_tag_id: int | None = None,
    reference_tag_size: float | None = None,
    reference_origin: ArrayLike = (0.0, 0.0, 0.0),
    fps: float | None = None,
    max_gap_s: float = DEFAULT_MAX_GAP_S,
    long_gaps: Literal["fail", "split"] = "fail",
    orientation: bool = False,
    refinement: Refinement = "apriltag",
    family: str = "36h11",
    progress: Progress | None = None,
) -> CaptureResult:
    """Track an AprilTag through a video and return its path as a demonstration.

    Args:
        video: a video file or a folder of images (see :func:`toolbox.capture.open_frames`).
        camera: the intrinsics, or a camera file for :func:`toolbox.capture.load_camera`.
        tag_size: edge of the tool tag's black square [m].
        tag_id: id of the tool tag.
        reference_tag_id: id of a fixed tag defining the task frame; ``None`` for the camera frame.
        reference_tag_size: its black square edge [m]; defaults to ``tag_size``.
        reference_origin: the task frame's origin in the reference tag's frame, shape (3,) [m].
        fps: frame rate [Hz]; needed for an image folder, overrides a video's time stamps.
        max_gap_s: longest gap (time between detections around it) filled by the spline [s];
            each filled gap is listed in a :class:`~toolbox.capture.gaps.GapFilledWarning` and
            its samples marked in :attr:`CaptureResult.filled_samples`.
        long_gaps: ``"fail"`` raises :class:`GapTooLongError` on a longer gap, ``"split"`` cuts the
            path into :attr:`CaptureResult.segments` there.
        orientation: add the tag's orientation as quaternion columns qw, qx, qy, qz.
        refinement: corner refinement (see :class:`toolbox.capture.TagDetector`).
        family: AprilTag family.
        progress: called as ``progress(frames_done, frames_expected)`` after each frame.

    Returns:
        The demonstration and what was found on the way (:class:`CaptureResult`).

    Raises:
        VideoReadError: the video or folder cannot be read.
        CameraFileError: bad camera file, or a calibration made for another image size.
        CaptureParameterError: a parameter out of range.
        TagNotFoundError: the tool (or reference) tag is in no frame, or in fewer than 2.
        GapTooLongError: a gap longer than ``max_gap_s`` with ``long_gaps="fail"``.

    Warns:
        GapFilledWarning: gaps up to ``max_gap_s`` were filled by the spline (listed).
    """
    opts = CaptureOptions(
        tag_size=tag_size,
        tag_id=tag_id,
        reference_tag_id=reference_tag_id,
        reference_tag_size=reference_tag_size,
        reference_origin=reference_origin,  # type: ignore[arg-type]
        max_gap_s=max_gap_s,
        long_gaps=long_gaps,
        orientation=bool(orientation),
    )
    tool_id, ref_id = opts.tag_id, opts.reference_tag_id
    cam = camera if isinstance(camera, CameraModel) else load_camera(camera)
    detector = TagDetector(family=family, refinement=refinement)
    source = open_frames(video, fps=fps)

    times: list[float] = []
    tool: list[PoseCandidates | None] = []
    ref: list[PoseCandidates | None] = []
    seen_ids: set[int] = set()
    for frame in source:
        if frame.number == 0:
            _check_image_size(cam, frame.image.shape)
        tags = detector.detect(frame.image)
        seen_ids.update(tags)
        times.append(frame.time)
        tool.append(
            None if tool_id not in tags else tag_pose_candidates(tags[tool_id], cam, opts.tag_size)
        )
        if ref_id is not None:
            ref.append(
                None
                if ref_id not in tags
                else tag_pose_candidates(
                    tags[ref_id], cam, opts.reference_tag_size or opts.tag_size
                )
            )
        if progress is not None:
            progress(frame.number + 1, max(source.n_frames, frame.number + 1))
    return _assemble(np.asarray(times), tool, ref if ref_id is not None else None, seen_ids, opts)


def _check_image_size(cam: CameraModel, shape: Sequence[int]) -> None:
    if cam.width is None or cam.height is None:
        return
    if (cam.width, cam.height) != (shape[1], shape[0]):
        raise CameraFileError(
            f"the camera was calibrated for {cam.width}x{cam.height} images, the video is "
            f"{shape[1]}x{shape[0]}; use the calibration of this resolution"
        )


def _chosen(
    cands: list[PoseCandidates | None],
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Choice per frame, rotations (T, 3, 3), translations (T, 3), errors (T,); NaN if unseen."""
    choice = resolve_flips(cands)
    n = len(cands)
    R = np.tile(np.eye(3), (n, 1, 1))
    p = np.full((n, 3), np.nan)
    err = np.full(n, np.nan)
    for k, c in enumerate(cands):
        if c is not None:
            R[k], p[k], err[k] = (
                c.rotations[choice[k]],
                c.translations[choice[k]],
                c.errors[choice[k]],
            )
    return choice, R, p, err


def _assemble(
    t_all: NDArray[np.float64],
    tool: list[PoseCandidates | None],
    ref: list[PoseCandidates | None] | None,
    seen_ids: set[int],
    opts: CaptureOptions,
) -> CaptureResult:
    tool_id, ref_id, max_gap_s = opts.tag_id, opts.reference_tag_id, opts.max_gap_s
    n = len(tool)
    detected = np.array([c is not None for c in tool], dtype=bool)
    if detected.sum() < 2:
        where = "any" if not detected.any() else "more than one"
        raise TagNotFoundError(
            f"tag id {tool_id} was not seen in {where} of the {n} frame(s); "
            f"ids seen: {sorted(seen_ids) or 'none'} (is the tag size, id and family right?)",
            tool_id,
            seen_ids,
        )
    choice, R, p, err = _chosen(tool)
    reference = None
    if ref is not None and ref_id is not None:
        ref_seen = np.array([c is not None for c in ref], dtype=bool)
        if not ref_seen.any():
            raise TagNotFoundError(
                f"reference tag id {ref_id} was not seen in any of the {n} frame(s); "
                f"ids seen: {sorted(seen_ids)}",
                ref_id,
                seen_ids,
            )
        _, R_ref, p_ref, _ = _chosen(ref)
        reference = average_pose(R_ref[ref_seen], p_ref[ref_seen])
        R[detected], p[detected] = to_task_frame(reference, R[detected], p[detected], opts.origin)
    values = p
    names: tuple[str, ...] = POSITION_NAMES
    if opts.orientation:
        q = np.full((n, 4), np.nan)
        q[detected] = quaternions_wxyz(R[detected])
        values = np.hstack([p, q])
        names = POSITION_NAMES + QUATERNION_NAMES
    bridged = bridge_gaps(t_all, values, detected, max_gap_s, split=opts.long_gaps == "split")
    t0 = float(t_all[detected][0])
    parts: list[Demonstration] = []
    masks: list[NDArray[np.bool_]] = []
    for a, b, seg, filled in bridged.parts:
        if opts.orientation:
            seg[:, 3:] /= np.linalg.norm(seg[:, 3:], axis=1, keepdims=True)
        parts.append(Demonstration(t_all[a:b] - t0, seg, names))
        masks.append(filled)
    if not parts:
        raise TagNotFoundError(
            f"tag id {tool_id}: no stretch of 2 or more detections between gaps longer than "
            f"{max_gap_s:g} s",
            tool_id,
            seen_ids,
        )
    k_longest = max(range(len(parts)), key=lambda k: parts[k].n_samples)
    filled_samples = masks[k_longest]
    filled_samples.flags.writeable = False
    return CaptureResult(
        demonstration=parts[k_longest],
        segments=tuple(parts),
        frame="camera" if reference is None else "reference",
        n_frames=n,
        times=t_all,
        detected=detected,
        missing_frames=tuple(int(k) for k in np.flatnonzero(~detected)),
        filled_gaps=tuple(bridged.filled_gaps),
        long_gaps=tuple(bridged.long_gaps),
        flips_resolved=tuple(int(k) for k in np.flatnonzero(choice == 1)),
        reprojection_error=err,
        reference=reference,
        start_time=t0,
        filled_samples=filled_samples,
    )
