r"""Unit quaternions: the algebra of the orientation DMPs, scalar first (w, x, y, z) as MuJoCo.

A rotation by the angle :math:`\theta` about the unit axis :math:`u` is
:math:`q = (\cos\frac\theta2, \sin\frac\theta2\, u)`; q and -q are the same rotation. The
exponential and logarithmic maps use the *rotation vector* :math:`\varphi = \theta u` [rad] (the
full angle, as :class:`scipy.spatial.transform.Rotation` does):

.. math:: \mathrm{Exp}(\varphi) = (\cos\tfrac{|\varphi|}2, \sin\tfrac{|\varphi|}2
   \tfrac{\varphi}{|\varphi|}), \qquad \mathrm{Log}(q) = \varphi \text{ with } |\varphi| \le \pi.

Products compose rotations as matrices do: ``multiply(p, q)`` rotates by q first, then by p. The
toolbox converts to Pinocchio's XYZQUAT (x, y, z, w) in one place only,
:mod:`toolbox.robot.transforms`.

The checks of user input live here too: :func:`as_quaternions` (samples), :func:`continuous`
(sign flips fixed, tracking flips refused) and :func:`as_rotation` (a goal or start).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from .quaternion_errors import (
    NotARotationError,
    OrientationFlipError,
    QuaternionError,
    QuaternionNormWarning,
)

__all__ = [
    "MAX_STEP_ANGLE",
    "NORM_REFUSE",
    "NORM_SILENT",
    "QUATERNION_NAMES",
    "angle_between",
    "as_quaternions",
    "as_rotation",
    "conjugate",
    "continuous",
    "exp_map",
    "log_map",
    "mean_rotation",
    "multiply",
    "quaternion_columns",
]

#: Column names of an orientation group, scalar first as MuJoCo.
QUATERNION_NAMES = ("qw", "qx", "qy", "qz")
#: Norms within this of 1 are normalised silently (values rounded in files or typed by hand) [-].
NORM_SILENT = 1e-3
#: Norms further than this from 1 are refused; in between they are normalised with a warning.
NORM_REFUSE = 0.1
#: Largest rotation between two consecutive samples accepted as motion [rad] (90 degrees); a
#: larger one, after sign flips are fixed, is a tracking flip.
MAX_STEP_ANGLE = 0.5 * math.pi


def multiply(p: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Hamilton product ``p q``, shapes (..., 4) broadcast; rotates by q, then by p."""
    a, b = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def conjugate(q: ArrayLike) -> NDArray[np.float64]:
    """The inverse rotation of unit quaternions (..., 4): ``(w, -x, -y, -z)``."""
    out = np.array(q, dtype=float)
    out[..., 1:] *= -1.0
    return out


def exp_map(phi: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternions (..., 4) of rotation vectors (..., 3) [rad]; norm 1 to rounding."""
    v = np.asarray(phi, dtype=float)
    flat = Rotation.from_rotvec(v.reshape(-1, 3)).as_quat(scalar_first=True)
    return flat.reshape((*v.shape[:-1], 4))


def log_map(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation vectors (..., 3) [rad], angle in [0, pi], of unit quaternions (..., 4)."""
    a = np.asarray(q, dtype=float)
    flat = Rotation.from_quat(a.reshape(-1, 4), scalar_first=True).as_rotvec()
    return flat.reshape((*a.shape[:-1], 3))


def angle_between(p: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Rotation angle from q to p [rad], in [0, pi], shapes (..., 4) broadcast -> (...)."""
    rel = multiply(p, conjugate(q))
    vec = np.linalg.norm(rel[..., 1:], axis=-1)
    return 2.0 * np.arctan2(vec, np.abs(rel[..., 0]))


def mean_rotation(q: ArrayLike) -> NDArray[np.float64]:
    """The chordal L2 mean rotation of unit quaternions (T, 4) (``Rotation.mean``): (4,)."""
    mean = Rotation.from_quat(np.asarray(q, dtype=float), scalar_first=True).mean()
    out = mean.as_quat(scalar_first=True)
    return np.asarray(out if out[0] >= 0 else -out, dtype=float)


def _normalised(q: NDArray[np.float64], what: str) -> NDArray[np.float64]:
    """Rows of q divided by their norm; refuses norms far from 1, warns when not close."""
    norms = np.atleast_1d(np.linalg.norm(q, axis=-1))
    off = np.abs(norms - 1.0)
    worst = int(np.argmax(off))
    if not norms[worst] > 0 or off[worst] > NORM_REFUSE:
        where = f" (sample {worst})" if q.ndim == 2 else ""
        kind = "unit quaternions" if q.ndim == 2 else "a unit quaternion"
        raise QuaternionError(
            f"{what} must be {kind} (w, x, y, z): norm {norms[worst]:.4g}{where} is "
            f"more than {NORM_REFUSE:g} from 1; accepted are norms within {NORM_REFUSE:g} of 1 "
            "(they are normalised)"
        )
    if off[worst] > NORM_SILENT:
        warnings.warn(
            f"{what}: quaternion norms up to {off[worst]:.2g} from 1 were normalised",
            QuaternionNormWarning,
            stacklevel=3,
        )
    return q / norms.reshape(*q.shape[:-1], 1)


def as_quaternions(q: ArrayLike, n_samples: int | None = None) -> NDArray[np.float64]:
    """Checked unit quaternion samples: shape (T, 4), finite, normalised.

    Args:
        q: samples (w, x, y, z), shape (T, 4).
        n_samples: the expected T (the time base's length), if known.

    Returns:
        A new (T, 4) float array of unit norm (to rounding). Sign flips are left as they are
        (see :func:`continuous`).

    Raises:
        QuaternionError: not (T, 4), NaN or infinite values, or a norm more than
            :data:`NORM_REFUSE` from 1.

    Warns:
        QuaternionNormWarning: some norms were more than :data:`NORM_SILENT` from 1.
    """
    try:
        arr = np.array(q, dtype=float)
    except (TypeError, ValueError):
        raise QuaternionError("quaternions must be an array of numbers of shape (T, 4)") from None
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise QuaternionError(
            f"quaternions must have shape (T, 4), columns (qw, qx, qy, qz); got {arr.shape}"
        )
    if n_samples is not None and arr.shape[0] != n_samples:
        raise QuaternionError(
            f"{arr.shape[0]} quaternion samples for a time base of {n_samples} samples"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        row, col = (int(v) for v in np.argwhere(bad)[0])
        name = ("qw", "qx", "qy", "qz")[col]
        raise QuaternionError(
            f"quaternion sample {row} has a missing or non-finite {name} ({arr[row, col]}); "
            "every sample needs four finite components (fill gaps before learning)"
        )
    return _normalised(arr, "orientation samples")


def continuous(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit quaternions (T, 4) with sign flips fixed: each sample on the side of the previous one.

    q and -q are the same rotation, so trackers may switch between them; after this, consecutive
    samples have a non-negative dot product and the first sample has ``w >= 0``.

    Raises:
        OrientationFlipError: two consecutive samples differ by more than :data:`MAX_STEP_ANGLE`
            even after the sign is fixed (a pose ambiguity of the tracker, not a motion).
    """
    out = np.array(q, dtype=float)
    if out[0, 0] < 0:
        out[0] *= -1.0
    dots = np.einsum("ij,ij->i", out[1:], out[:-1])
    # flip every sample whose sign differs from the previous one's: cumulative parity
    parity = np.cumprod(np.where(dots < 0, -1.0, 1.0))
    out[1:] *= parity[:, None]
    steps = 2.0 * np.arccos(np.clip(np.abs(dots), 0.0, 1.0))
    if steps.size and steps.max() > MAX_STEP_ANGLE:
        k = int(np.argmax(steps))
        raise OrientationFlipError(
            f"the orientation turns by {math.degrees(steps[k]):.0f} degrees between samples {k} "
            f"and {k + 1}: no tool turns that fast, it is a flip of the tracker (not a sign flip, "
            f"which is fixed); accepted are turns up to {math.degrees(MAX_STEP_ANGLE):.0f} "
            "degrees per sample. Remove or re-capture the flipped samples.",
            sample=k + 1,
            angle=float(steps[k]),
        )
    return out


def as_rotation(value: Any, what: str = "goal") -> NDArray[np.float64]:
    """A goal or start orientation: four finite numbers (w, x, y, z) of about unit norm.

    Returns:
        The normalised quaternion, shape (4,), with ``w >= 0``.

    Raises:
        NotARotationError: not four finite numbers, or a norm more than :data:`NORM_REFUSE`
            from 1.

    Warns:
        QuaternionNormWarning: the norm was more than :data:`NORM_SILENT` from 1.
    """
    try:
        arr = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if arr.size != 4 or not np.all(np.isfinite(arr)):
        raise NotARotationError(
            f"the {what} orientation must be a unit quaternion, four finite numbers "
            f"(w, x, y, z); got {value!r}"
        )
    try:
        out = _normalised(arr, f"the {what} orientation")
    except QuaternionError as exc:
        raise NotARotationError(str(exc)) from None
    return out if out[0] >= 0 else -out


def quaternion_columns(names: Sequence[str]) -> tuple[int, int, int, int] | None:
    """Indices of the columns qw, qx, qy, qz in ``names``, or None if there are none of them.

    Raises:
        QuaternionError: only some of the four are there (an orientation needs all four).
    """
    found = [n for n in QUATERNION_NAMES if n in names]
    if not found:
        return None
    if len(found) < 4:
        missing = [n for n in QUATERNION_NAMES if n not in names]
        raise QuaternionError(
            f"the orientation needs all four columns qw, qx, qy, qz (a unit quaternion, scalar "
            f"first); found {', '.join(found)} but not {', '.join(missing)}"
        )
    i = list(names).index
    return i("qw"), i("qx"), i("qy"), i("qz")
