"""The fitted state of a quaternion DMP as plain JSON-safe values, checked on the way back."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from .state import _float

__all__ = ["check_orientation_state"]


def _array(state: dict[str, Any], key: str, shape: tuple[int, ...] | None) -> np.ndarray:
    try:
        arr = np.array(state.get(key), dtype=float)  # a copy: the model owns it
    except (TypeError, ValueError):
        raise InvalidParameterError(f"orientation DMP state: {key!r} must hold numbers") from None
    ok = bool(arr.ndim >= 1 and np.all(np.isfinite(arr)))
    if shape is not None:
        ok = ok and bool(arr.shape == shape)
    else:
        ok = ok and bool(arr.ndim == 1)
    if not ok:
        want = f"shape {shape}" if shape else "a 1-D list"
        raise InvalidParameterError(
            f"orientation DMP state: {key!r} must be finite numbers of {want}"
        )
    return arr


def check_orientation_state(
    state: Any, floats: tuple[str, ...], strings: tuple[str, ...], nfs: int
) -> dict[str, Any]:
    """Validate a state made by ``state()``; return the fitted attributes to set.

    Raises:
        InvalidParameterError: not a dict, a missing or malformed field, quaternions that are not
            of unit norm, or weights that are not (nfs, 3).
    """
    if not isinstance(state, dict):
        raise InvalidParameterError(
            f"orientation DMP state must be a dict, got {type(state).__name__}"
        )
    out: dict[str, Any] = {f"{k}_": _float(state, k) for k in floats}
    for key in strings:
        if not isinstance(state.get(key), str):
            raise InvalidParameterError(f"orientation DMP state: {key!r} must be a string")
        out[f"{key}_"] = state[key]
    if out.get("scaling_", "goal") not in ("goal", "range"):
        raise InvalidParameterError("orientation DMP state: 'scaling' must be 'goal' or 'range'")
    for key in ("goal", "start"):
        q = _array(state, key, (4,))
        if abs(float(np.linalg.norm(q)) - 1.0) > 1e-6:
            raise InvalidParameterError(f"orientation DMP state: {key!r} must be a unit quaternion")
        out[f"{key}_"] = q
    out["z0_"] = _array(state, "z0", (3,))
    out["weights_"] = _array(state, "weights", (nfs, 3))
    t = _array(state, "t", None)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise InvalidParameterError("orientation DMP state: 't' must increase strictly (>= 2)")
    out["t_"] = t
    return out
