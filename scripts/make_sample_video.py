"""Make the bundled sample: a video of a whiteboard-wiping demonstration with a known path.

    .venv/bin/python scripts/make_sample_video.py            # writes data/samples/

The scene, in the task frame of the reference tag (x right, y up on the board, z out of it; origin
at the lower-left corner of the working area):

- a whiteboard with handwritten words, lit unevenly; the reference tag (AprilTag 36h11 id 1, 10 cm
  black square) is stuck on the board with its centre at REFERENCE_AT, below-left of the working
  area;
- an eraser (16 x 11 cm, 3 cm thick) carrying the tool tag (id 0, 8 cm) on its top face, moved along
  ``toolbox.datasets.whiteboard_demo(1, 0, noise_m=0.0)`` (mode 1: x across the board, y wiping up
  and down); the ink under the eraser is wiped off as it passes;
- a 640 x 480 camera (fx = fy = 600 px, no distortion) about 1 m in front of the board, looking at
  the working area slightly from above and from the left.

Frames are rendered with 4 x 4 supersampling, 3 sub-exposures (motion blur over 11 ms), a 0.6 px
defocus blur and Gaussian sensor noise (2 grey levels), then MPEG-4 encoded (mp4v). Writes
``wipe_mode1.mp4``, ``wipe_camera.json`` and ``wipe_mode1_truth.csv`` (t, x, y, z of the tool tag's
centre in the task frame [s, m]). Deterministic (seeded).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

from toolbox.capture import CameraModel
from toolbox.capture.synthetic import Texture, render, tag_texture, write_video
from toolbox.datasets import whiteboard_demo
from toolbox.demonstration import Demonstration

OUT = Path(__file__).resolve().parents[1] / "data" / "samples"
CAMERA = CameraModel(600.0, 600.0, 320.0, 240.0, dist=(0.0,) * 5, width=640, height=480)
FPS = 30.0
TOOL_SIZE, REFERENCE_SIZE = 0.08, 0.10
REFERENCE_AT = np.array([-0.10, -0.08, 0.0])  # reference tag centre in the task frame [m]
ERASER = (0.16, 0.11, 0.03)  # width, height, thickness [m]
BOARD = (-0.35, 1.05, -0.30, 0.80)  # x0, x1, y0, y1 of the board in the task frame [m]
PX_PER_M = 1000  # board texture resolution
SEED = 7


def wipe_path() -> Demonstration:
    """The demonstrated path (x, y) [m] in the task frame at 30 Hz: mode 1, the first of five."""
    return whiteboard_demo(1, 0, noise_m=0.0)


def look_at(eye: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Camera pose: rotation task->camera and the task origin in the camera frame."""
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 1.0, 0.0])  # camera x: right, with task y up
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])  # rows: camera axes in task coordinates
    return R, -R @ eye


def board_texture(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The clean board (BGR float) and its ink layer (alpha, BGR colour per pixel)."""
    x0, x1, y0, y1 = BOARD
    w, h = round((x1 - x0) * PX_PER_M), round((y1 - y0) * PX_PER_M)
    yy, xx = np.mgrid[0:h, 0:w] / max(w, h)
    light = 236 + 14 * np.exp(-((xx - 0.35) ** 2 + (yy - 0.3) ** 2) / 0.15) - 8 * yy
    streaks = cv2.GaussianBlur(rng.normal(0, 6, (h, w)).astype(np.float32), (0, 0), 12)
    board = np.repeat((light + streaks)[..., None], 3, axis=2).astype(np.float32)
    board[..., 0] += 3  # a cool white
    frame = 40  # aluminium frame [px]
    board[:frame], board[-frame:], board[:, :frame], board[:, -frame:] = 170, 170, 170, 170
    ink8 = np.zeros((h, w), np.uint8)
    words = [
        ("Fourier", (0.05, 0.42)),
        ("DMP  tau y' = v", (0.02, 0.28)),
        ("alpha_z / 4", (0.25, 0.12)),
    ]
    for text, (tx, ty) in words:
        org = (round((tx - x0) * PX_PER_M), round((y1 - ty) * PX_PER_M))
        cv2.putText(ink8, text, org, cv2.FONT_HERSHEY_SCRIPT_SIMPLEX, 2.4, 255, 9, cv2.LINE_AA)
    return board, ink8.astype(np.float32) / 255


def eraser_textures() -> tuple[Texture, Texture]:
    """Top face (blue plastic with the tool tag in a white square) and the grey felt below."""
    w, h, _ = ERASER
    px = 1000  # texture pixels per metre
    top = np.full((round(h * px), round(w * px), 3), (150, 70, 30), np.uint8)
    tag = tag_texture(0, TOOL_SIZE, margin=0.125, cell_px=10, color=True)
    side = round(tag.width * px)
    patch = cv2.resize(tag.image, (side, side), interpolation=cv2.INTER_AREA)
    r0, c0 = (top.shape[0] - side) // 2, (top.shape[1] - side) // 2
    top[r0 : r0 + side, c0 : c0 + side] = patch
    felt = np.full((8, 8, 3), (95, 95, 100), np.uint8)
    return Texture(top, w, h), Texture(felt, w + 0.004, h + 0.004)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help=f"output folder (default {OUT})")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(SEED)
    path = wipe_path()
    t, xy = path.t - path.t[0], path.Y
    n = t.size
    height = ERASER[2]
    wobble = np.radians(4.0) * np.sin(
        2 * np.pi * 0.3 * t + 0.5
    )  # the hand turns the eraser a little
    centre = np.array([xy[:, 0].mean(), xy[:, 1].mean() - 0.05, 0.0])
    R_cam, t_cam = look_at(centre + np.array([-0.12, 0.22, 1.0]), centre)  # task -> camera
    board, ink = board_texture(rng)
    x0, x1, y0, y1 = BOARD
    board_pose = (R_cam, R_cam @ np.array([(x0 + x1) / 2, (y0 + y1) / 2, 0.0]) + t_cam)
    ref_pose = (R_cam, R_cam @ REFERENCE_AT + t_cam)
    reference = tag_texture(1, REFERENCE_SIZE, margin=0.15, cell_px=12, color=True)
    top, felt = eraser_textures()
    ink_colour = np.array([140, 60, 20], np.float32)  # dark blue marker (BGR)
    footprint = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.array(ERASER[:2]) / 2

    def rotation(angle: float) -> np.ndarray:
        c, s = np.cos(angle), np.sin(angle)
        return R_cam @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])

    def frames():
        for k in range(n):
            # wipe the ink under the eraser (in board texture pixels)
            rot2 = rotation(wobble[k])
            corners = footprint @ np.array(
                [[np.cos(wobble[k]), np.sin(wobble[k])], [-np.sin(wobble[k]), np.cos(wobble[k])]]
            )
            u = (corners[:, 0] + xy[k, 0] - x0) * PX_PER_M
            v = (y1 - corners[:, 1] - xy[k, 1]) * PX_PER_M
            cv2.fillConvexPoly(ink, np.round(np.column_stack([u, v])).astype(np.int32), 0.0)
            tex = board * (1 - ink[..., None]) + ink_colour * ink[..., None]
            canvas = np.zeros((480, 640, 3), np.float32)
            render(
                canvas,
                CAMERA,
                Texture(np.clip(tex, 0, 255).astype(np.uint8), x1 - x0, y1 - y0),
                *board_pose,
                supersample=2,
            )
            render(canvas, CAMERA, reference, *ref_pose)
            # 3 sub-exposures over 11 ms around the frame time: motion blur
            shots = []
            for dt in (-1 / 180, 0.0, 1 / 180):
                tk = np.clip(t[k] + dt, t[0], t[-1])
                pk = np.array([np.interp(tk, t, xy[:, 0]), np.interp(tk, t, xy[:, 1])])
                shot = canvas.copy()
                render(shot, CAMERA, felt, rot2, R_cam @ [*pk, 0.002] + t_cam)
                render(shot, CAMERA, top, rot2, R_cam @ [*pk, height] + t_cam)
                shots.append(shot)
            image = cv2.GaussianBlur(np.mean(shots, axis=0), (0, 0), 0.6)
            image += rng.normal(0.0, 2.0, image.shape).astype(np.float32)
            yield np.clip(np.rint(image), 0, 255).astype(np.uint8)

    video = args.out / "wipe_mode1.mp4"
    count = write_video(video, frames(), FPS, fourcc="mp4v")
    CAMERA.save(args.out / "wipe_camera.json")
    truth = Demonstration(t, np.column_stack([xy, np.full(n, height)]), ("x", "y", "z"))
    truth.to_csv(args.out / "wipe_mode1_truth.csv")
    print(f"{video}: {count} frames, {video.stat().st_size / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
