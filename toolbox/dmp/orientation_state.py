"""The fitted state of a quaternion DMP as JSON-safe values, every field checked on the way back.

As :mod:`toolbox.dmp.state` does for the position DMPs: the stored fields are declared once
(:data:`ORIENTATION_FIELDS`, with their bounds), derived numbers (the discrete scale, the rhythmic
tau) are recomputed, never stored, and every number is range-checked so that a hostile or
corrupted state cannot make a rollout allocate without bound or overflow.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from .state import (
    MAX_ALPHA_Z,
    MAX_DURATION,
    MAX_NFS,
    MAX_POSITION,
    MIN_DURATION,
    Field,
    check_time,
    check_weights,
)

__all__ = ["ORIENTATION_FIELDS", "check_orientation_state", "quaternion_dmp_from_state"]

#: Largest angle stored (ranges, amplitudes) [rad].
MAX_ANGLE = 4.0 * math.pi
#: The fitted scalar attributes of each pattern (besides goal, start, z0, weights and t).
ORIENTATION_FIELDS: dict[str, tuple[Field, ...]] = {
    "discrete": (
        Field("duration", lo=MIN_DURATION, hi=MAX_DURATION),
        Field("range", lo=0.0, hi=MAX_ANGLE, open_lo=True),
        Field("scaling", choices=("goal", "range")),
    ),
    "rhythmic": (
        Field("period", lo=MIN_DURATION, hi=MAX_DURATION),
        Field("amplitude", lo=0.0, hi=MAX_ANGLE, open_lo=True),
        Field("duration", lo=MIN_DURATION, hi=MAX_DURATION),
    ),
}
#: Keys of a state besides the scalar fields.
COMMON = ("pattern", "alpha_z", "nfs", "substeps", "goal", "start", "z0", "weights", "t")


def _array(value: Any, key: str, shape: tuple[int, ...]) -> NDArray[np.float64]:
    where = f"orientation DMP state: {key!r}"
    try:
        arr = np.array(value, dtype=np.float64)  # a copy: the model owns it
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameterError(f"{where} must hold numbers") from None
    if arr.shape != shape or not np.all(np.isfinite(arr)):
        raise InvalidParameterError(f"{where} must be finite numbers of shape {shape}")
    return arr


def check_orientation_state(state: Any, pattern: str, nfs: int, alpha_z: float) -> dict[str, Any]:
    """Validate a state made by ``state()``; return the fitted attributes to set.

    Raises:
        InvalidParameterError: not a dict, an unknown, missing or out-of-range field,
            quaternions that are not of unit norm, or weights that are not (nfs, 3).
    """
    if not isinstance(state, dict):
        raise InvalidParameterError(
            f"orientation DMP state must be a dict, got {type(state).__name__}"
        )
    if state.get("pattern", pattern) != pattern:
        raise InvalidParameterError(
            f"orientation DMP state is {state['pattern']!r:.30}; this model is {pattern!r}"
        )
    fields = ORIENTATION_FIELDS[pattern]
    known = {f.name for f in fields} | set(COMMON)
    extra = sorted(str(k) for k in set(state) - known)
    if extra:
        raise InvalidParameterError(
            f"orientation DMP state has unknown keys {extra}; accepted: {sorted(known)}"
        )
    missing = sorted(k for k in (*(f.name for f in fields), "goal", "start") if k not in state)
    if missing:
        raise InvalidParameterError(f"orientation DMP state lacks the keys {missing}")
    if "nfs" in state and state["nfs"] != nfs:
        raise InvalidParameterError(
            f"orientation DMP state: 'nfs' is {state['nfs']!r:.30}; the model has {nfs}"
        )
    out: dict[str, Any] = {f"{f.name}_": f.check(state[f.name]) for f in fields}
    for key in ("goal", "start"):
        q = _array(state.get(key), key, (4,))
        if abs(float(np.linalg.norm(q)) - 1.0) > 1e-6:
            raise InvalidParameterError(f"orientation DMP state: {key!r} must be a unit quaternion")
        out[f"{key}_"] = q / np.linalg.norm(q)
    z0 = _array(state.get("z0"), "z0", (3,))
    w = _array(state.get("weights"), "weights", (nfs, 3))
    if np.any(np.abs(z0) > MAX_POSITION):
        raise InvalidParameterError(
            f"orientation DMP state: 'z0' must lie within +-{MAX_POSITION:g}"
        )
    check_weights(w, pattern, alpha_z, "orientation DMP state: 'weights'")
    out["z0_"], out["weights_"] = z0, w
    if "t" not in state:
        raise InvalidParameterError("orientation DMP state lacks the key 't' (the time base)")
    out["t_"] = check_time(state["t"], "orientation DMP state: 't'")
    return out


def quaternion_dmp_from_state(state: Any, t: Any = None) -> Any:
    """The fitted quaternion DMP of a state that names its ``pattern``, ``alpha_z`` and ``nfs``.

    Args:
        state: the dict made by :meth:`~toolbox.dmp.DiscreteQuaternionDMP.state`.
        t: the time base (T,) [s], if the state does not hold it (a skill file stores it once).

    Raises:
        InvalidParameterError: an unknown pattern, bad parameters or a bad field.
    """
    from .discrete_quaternion import DiscreteQuaternionDMP
    from .rhythmic_quaternion import RhythmicQuaternionDMP

    if not isinstance(state, dict):
        raise InvalidParameterError(
            f"orientation DMP state must be a dict, got {type(state).__name__}"
        )
    classes = {"discrete": DiscreteQuaternionDMP, "rhythmic": RhythmicQuaternionDMP}
    cls = classes.get(state.get("pattern"))  # type: ignore[arg-type]
    if cls is None:
        raise InvalidParameterError(
            f"orientation DMP state: 'pattern' must be one of {sorted(classes)}, "
            f"got {state.get('pattern')!r:.30}"
        )
    for key, lo, hi in (("alpha_z", 0.0, MAX_ALPHA_Z), ("nfs", 1, MAX_NFS)):
        v = state.get(key)
        bad = isinstance(v, bool) or not isinstance(v, int | float) or not lo < v <= hi
        if bad or (key == "nfs" and not isinstance(v, int)):
            kind = "an integer" if key == "nfs" else "a number"
            raise InvalidParameterError(
                f"orientation DMP state: {key!r} must be {kind} in ({lo:g}, {hi:g}], got {v!r:.30}"
            )
    sub = state.get("substeps")
    if sub is not None and (
        isinstance(sub, bool) or not isinstance(sub, int) or not 1 <= sub <= 1000
    ):
        raise InvalidParameterError(
            "orientation DMP state: 'substeps' must be null or an integer in [1, 1000], "
            f"got {sub!r:.30}"
        )
    if t is not None:
        state = {**state, "t": t}
    model = cls(float(state["alpha_z"]), int(state["nfs"]), substeps=sub)
    return model.set_state(state)
