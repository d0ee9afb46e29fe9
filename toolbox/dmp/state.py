"""The fitted state of a DMP as plain JSON-safe values, and back (for skill files)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError

__all__ = ["FLOAT_FIELDS", "STR_FIELDS", "check_state"]

#: Fitted attributes (without the trailing underscore) stored as floats, per pattern.
FLOAT_FIELDS: dict[str, tuple[str, ...]] = {
    "discrete": ("start", "goal", "duration", "range", "scale", "v0"),
    "rhythmic": ("period", "anchor", "amplitude", "start", "duration", "tau", "v0"),
}
#: Fitted attributes stored as strings, per pattern.
STR_FIELDS: dict[str, tuple[str, ...]] = {"discrete": ("scaling",), "rhythmic": ()}


def _float(state: dict[str, Any], key: str) -> float:
    value = state.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidParameterError(f"DMP state: {key!r} must be a finite number, got {value!r}")
    return float(value)


def check_state(state: Any, pattern: str, nfs: int) -> dict[str, Any]:
    """Validate a state dict made by ``state()``; return the fitted attributes to set.

    Raises:
        InvalidParameterError: not a dict, a missing or malformed field, or weights of the wrong
            length.
    """
    if not isinstance(state, dict):
        raise InvalidParameterError(f"DMP state must be a dict, got {type(state).__name__}")
    out: dict[str, Any] = {f"{k}_": _float(state, k) for k in FLOAT_FIELDS[pattern]}
    for key in STR_FIELDS[pattern]:
        if not isinstance(state.get(key), str):
            raise InvalidParameterError(f"DMP state: {key!r} must be a string")
        out[f"{key}_"] = state[key]
    if out.get("scaling_", "goal") not in ("goal", "range"):
        raise InvalidParameterError("DMP state: 'scaling' must be 'goal' or 'range'")
    for key, length in (("weights", nfs), ("t", None)):
        try:
            arr = np.array(state.get(key), dtype=float)  # a copy: the model owns it
        except (TypeError, ValueError):
            raise InvalidParameterError(f"DMP state: {key!r} must be a list of numbers") from None
        if arr.ndim != 1 or not np.all(np.isfinite(arr)) or (length and arr.size != length):
            want = f"{length} finite numbers" if length else "a 1-D list of finite numbers"
            raise InvalidParameterError(f"DMP state: {key!r} must be {want}")
        out[f"{key}_"] = arr
    if out["t_"].size < 2 or np.any(np.diff(out["t_"]) <= 0):
        raise InvalidParameterError("DMP state: 't' must increase strictly (>= 2 samples)")
    name = state.get("name", "y")
    if not isinstance(name, str) or not name:
        raise InvalidParameterError("DMP state: 'name' must be a non-empty string")
    out["name_"] = name
    return out
