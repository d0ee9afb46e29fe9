"""The pinhole camera model with lens distortion, and its files (JSON, OpenCV YAML/XML).

The model is OpenCV's: a point :math:`(X, Y, Z)` in the camera frame (x right, y down, z forward,
metres) maps to pixel :math:`u = f_x x'' + c_x`, :math:`v = f_y y'' + c_y` where
:math:`(x'', y'')` is :math:`(X/Z, Y/Z)` after the radial-tangential distortion
:math:`(k_1, k_2, p_1, p_2[, k_3, ...])`.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._files import atomic_write, check_input_file, loads_json, read_text
from .exceptions import CameraFileError

__all__ = ["CameraModel", "load_camera"]

#: Numbers of distortion coefficients OpenCV accepts.
DIST_LENGTHS = (0, 4, 5, 8, 12, 14)

#: Largest focal length, principal point or image size accepted [px].
MAX_PIXELS = 1e6

#: Camera files larger than this are refused [bytes].
MAX_CAMERA_FILE_BYTES = 1024**2


@dataclass(frozen=True)
class CameraModel:
    """Intrinsics of a calibrated camera.

    Args:
        fx: focal length along x [px], positive.
        fy: focal length along y [px], positive.
        cx: principal point x [px].
        cy: principal point y [px].
        dist: distortion coefficients ``(k1, k2, p1, p2[, k3[, k4, k5, k6[, ...]]])``: 0, 4, 5, 8,
            12 or 14 numbers (OpenCV's order); empty for an ideal pinhole.
        width: image width [px] the calibration belongs to, if known.
        height: image height [px], if known.

    Raises:
        CameraFileError: a value is not finite, a focal length is not positive, or ``dist`` has a
            length OpenCV does not accept.
    """

    fx: float
    fy: float
    cx: float
    cy: float
    dist: tuple[float, ...] = ()
    width: int | None = None
    height: int | None = None

    def __post_init__(self) -> None:
        for name in ("fx", "fy", "cx", "cy"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not abs(value) <= MAX_PIXELS  # NaN, inf and 10**400 too
            ):
                raise CameraFileError(
                    f"camera {name} must be a finite number of at most {MAX_PIXELS:g} px, "
                    f"got {value!r:.60}"
                )
            object.__setattr__(self, name, float(value))
        if self.fx <= 0 or self.fy <= 0:
            raise CameraFileError(f"focal lengths must be positive, got fx={self.fx}, fy={self.fy}")
        try:
            dist = tuple(float(d) for d in self.dist)
        except (TypeError, ValueError, OverflowError):
            raise CameraFileError(f"dist must be a list of numbers, got {self.dist!r}") from None
        if len(dist) not in DIST_LENGTHS or not all(math.isfinite(d) for d in dist):
            raise CameraFileError(
                f"dist must hold {', '.join(map(str, DIST_LENGTHS))} finite numbers "
                f"(k1, k2, p1, p2[, k3...]), got {list(self.dist)}"
            )
        object.__setattr__(self, "dist", dist)
        for name in ("width", "height"):
            value = getattr(self, name)
            if value is not None and (
                isinstance(value, bool) or not isinstance(value, int) or not 0 < value <= MAX_PIXELS
            ):
                raise CameraFileError(
                    f"camera {name} must be a positive integer of at most {MAX_PIXELS:g} px, "
                    f"got {value!r:.60}"
                )

    @property
    def matrix(self) -> NDArray[np.float64]:
        """The camera matrix K, shape (3, 3) [px]."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def dist_coeffs(self) -> NDArray[np.float64]:
        """Distortion coefficients as an array, shape (N,) with N in :data:`DIST_LENGTHS`."""
        return np.asarray(self.dist, dtype=float)

    def project(self, points: ArrayLike) -> NDArray[np.float64]:
        """Project points given in the camera frame.

        Args:
            points: shape (N, 3) [m], in front of the camera (z > 0).

        Returns:
            Pixel coordinates, shape (N, 2) [px].
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        img, _ = cv2.projectPoints(pts, np.zeros(3), np.zeros(3), self.matrix, self.dist_coeffs)
        return np.asarray(img, dtype=float).reshape(-1, 2)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form ``{"fx", "fy", "cx", "cy", "dist"[, "width", "height"]}``."""
        out: dict[str, Any] = {"fx": self.fx, "fy": self.fy, "cx": self.cx, "cy": self.cy}
        out["dist"] = list(self.dist)
        if self.width is not None and self.height is not None:
            out["width"], out["height"] = self.width, self.height
        return out

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the JSON camera file, atomically."""
        with atomic_write(path) as fh:
            json.dump(self.to_dict(), fh, indent=2)
            fh.write("\n")


def load_camera(path: str | os.PathLike[str]) -> CameraModel:
    """Read a camera file.

    Accepted: JSON ``{"fx": .., "fy": .., "cx": .., "cy": .., "dist": [k1, k2, p1, p2, k3]}``
    (optionally ``"width"``, ``"height"``), or OpenCV's calibration YAML/XML
    (``.yml``, ``.yaml``, ``.xml``) with ``camera_matrix`` and ``distortion_coefficients``
    (optionally ``image_width``, ``image_height``), as written by ``cv2.FileStorage``.

    Raises:
        CameraFileError: missing or unreadable file, unknown suffix, missing keys, bad values.
    """
    p = check_input_file(
        path, "camera file", max_bytes=MAX_CAMERA_FILE_BYTES, error=CameraFileError
    )
    suffix = p.suffix.lower()
    if suffix == ".json":
        return _load_json(p)
    if suffix in (".yml", ".yaml", ".xml"):
        return _load_opencv(p)
    raise CameraFileError(
        f"camera file {p}: unknown suffix {p.suffix!r}; accepted: .json, .yml, .yaml, .xml"
    )


def _load_json(p: Path) -> CameraModel:
    text = read_text(p, "camera file", max_bytes=MAX_CAMERA_FILE_BYTES, error=CameraFileError)
    data = loads_json(text, f"camera file {p}", error=CameraFileError)
    if not isinstance(data, dict):
        raise CameraFileError(f"camera file {p}: expected a JSON object with fx, fy, cx, cy, dist")
    missing = [k for k in ("fx", "fy", "cx", "cy") if k not in data]
    if missing:
        raise CameraFileError(f"camera file {p}: missing key(s) {missing}; need fx, fy, cx, cy")
    dist = data.get("dist", [])
    if not isinstance(dist, list):
        raise CameraFileError(f"camera file {p}: 'dist' must be a list of numbers")
    try:
        return CameraModel(
            fx=data["fx"],
            fy=data["fy"],
            cx=data["cx"],
            cy=data["cy"],
            dist=tuple(dist),
            width=data.get("width"),
            height=data.get("height"),
        )
    except CameraFileError as exc:
        raise CameraFileError(f"camera file {p}: {exc}") from None


def _matrix(node: Any, p: Path, key: str, max_entries: int) -> NDArray[np.float64] | None:
    """The matrix of an OpenCV node, its declared size checked before OpenCV allocates it."""
    if node.isNone():
        return None
    if not node.isMap():
        raise CameraFileError(
            f"camera file {p}: {key!r} must be an OpenCV matrix (rows, cols, data)"
        )
    rows, cols, data = node.getNode("rows"), node.getNode("cols"), node.getNode("data")
    if not (rows.isInt() and cols.isInt() and data.isSeq()):
        raise CameraFileError(f"camera file {p}: {key!r} needs integer rows, cols and a data list")
    n_rows, n_cols = int(rows.real()), int(cols.real())
    if not (0 < n_rows and 0 < n_cols and n_rows * n_cols <= max_entries):
        raise CameraFileError(
            f"camera file {p}: {key!r} declares {n_rows} x {n_cols}; at most {max_entries} "
            "entries are accepted"
        )
    if data.size() != n_rows * n_cols:
        raise CameraFileError(
            f"camera file {p}: {key!r} declares {n_rows} x {n_cols} but holds {data.size()} values"
        )
    mat = node.mat()
    return None if mat is None else np.asarray(mat, dtype=float)


def _integer(node: Any, p: Path, key: str) -> int | None:
    if node.isNone():
        return None
    value = node.real() if (node.isInt() or node.isReal()) else math.nan
    if not math.isfinite(value) or value != int(value) or not 0 < value <= 10**6:
        raise CameraFileError(f"camera file {p}: {key} must be a positive integer of pixels")
    return int(value)


def _load_opencv(p: Path) -> CameraModel:
    text = read_text(p, "camera file", max_bytes=MAX_CAMERA_FILE_BYTES, error=CameraFileError)
    try:
        fs = cv2.FileStorage(text, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY)
    except Exception as exc:  # cv2.error or SystemError from the parser
        raise CameraFileError(f"camera file {p}: not a readable OpenCV YAML/XML file") from exc
    try:
        if not fs.isOpened():
            raise CameraFileError(f"camera file {p}: not a readable OpenCV YAML/XML file")
        K = _matrix(fs.getNode("camera_matrix"), p, "camera_matrix", 9)
        if K is None or np.shape(K) != (3, 3):
            raise CameraFileError(f"camera file {p}: needs a 3x3 'camera_matrix'")
        D = _matrix(fs.getNode("distortion_coefficients"), p, "distortion_coefficients", 14)
        dist = () if D is None else tuple(map(float, D.ravel()))
        width = _integer(fs.getNode("image_width"), p, "image_width")
        height = _integer(fs.getNode("image_height"), p, "image_height")
    except cv2.error as exc:
        raise CameraFileError(
            f"camera file {p}: not a readable OpenCV YAML/XML file ({str(exc).strip()[:200]})"
        ) from None
    finally:
        fs.release()
    K = np.asarray(K, dtype=float)
    try:
        return CameraModel(
            fx=float(K[0, 0]),
            fy=float(K[1, 1]),
            cx=float(K[0, 2]),
            cy=float(K[1, 2]),
            dist=dist,
            width=width,
            height=height,
        )
    except CameraFileError as exc:
        raise CameraFileError(f"camera file {p}: {exc}") from None
