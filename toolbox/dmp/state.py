"""The fitted state of a DMP: every stored field declared once, with its bounds.

:meth:`~toolbox.dmp.DiscreteDMP.state` writes, and :meth:`~toolbox.dmp.DiscreteDMP.set_state`
reads (through :func:`check_state`), exactly the fields of :data:`FIELDS`; a skill file stores
the same dict per dimension (:mod:`toolbox.skill.serialization`). Adding a fitted attribute is
one entry in :data:`FIELDS` (plus the line of ``fit`` that sets it; give it a ``default`` so that
older states and skill files still load): ``state``, ``set_state``, the skill file and its
validation follow from the table.

Every number is range-checked, so that a hostile or corrupted state cannot make a rollout
allocate without bound (a time base of 1e5 s, say) or overflow (weights of 1e299).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from ..validation import check_count, check_number

__all__ = [
    "FIELDS",
    "MAX_ALPHA_Z",
    "MAX_DURATION",
    "MAX_NFS",
    "MAX_POSITION",
    "MAX_SAMPLES",
    "MAX_WEIGHT",
    "MIN_DURATION",
    "Field",
    "check_state",
    "check_time",
    "check_weights",
    "dmp_from_state",
    "weight_limits",
]

#: Largest absolute position (start, goal, anchor, range, amplitude, scaled start velocity) [m].
MAX_POSITION = 1e6
#: Durations and periods accepted [s]: from 1 ms to one hour (a rollout integrates in steps of
#: at most 2 ms, so the time base bounds the memory a rollout takes).
MIN_DURATION, MAX_DURATION = 1e-3, 3600.0
#: Largest absolute phase-scaled weight :math:`|c_i w_i|` accepted, with :math:`c_i` the phase at
#: basis function i's centre (1 for a rhythmic DMP). A discrete DMP's forcing term is
#: :math:`s S \bar w(s)`, so its weights grow as 1 / s towards the end of the movement: a fit
#: with alpha_z = 50 has s = 6e-8 there and weights of 1e9 and more, legitimately; the
#: phase-scaled weight is the forcing term per unit scale S near the centre (hundreds on the
#: bundled recordings). Both the fit (:func:`check_weights` in ``fit``) and the loader
#: (:func:`check_state`) use it, so a fitted model's state always loads.
MAX_WEIGHT = 1e12
#: Smallest phase centre :func:`weight_limits` divides by (alpha_z near :data:`MAX_ALPHA_Z` puts
#: the last centres below 1e-300): the largest weight accepted is ``MAX_WEIGHT / PHASE_FLOOR``.
PHASE_FLOOR = 1e-200
#: Largest alpha_z accepted (the paper's search stops at 50) [-].
MAX_ALPHA_Z = 1e4
#: Largest number of basis functions accepted.
MAX_NFS = 10_000
#: Largest number of time stamps accepted.
MAX_SAMPLES = 4 * 10**6


@dataclass(frozen=True)
class Field:
    """One fitted attribute (``<name>_`` on the model), as stored.

    Attributes:
        name: the key in the state (the attribute without its trailing underscore).
        lo: smallest accepted value (numbers).
        hi: largest accepted value (numbers).
        open_lo: whether ``lo`` itself is refused (amplitude > 0).
        choices: the accepted strings (a string field), else ``None``.
        default: the value for a state written before the field existed (older skill files);
            ``None``: the field is required.
    """

    name: str
    lo: float = -MAX_POSITION
    hi: float = MAX_POSITION
    open_lo: bool = False
    choices: tuple[str, ...] | None = None
    default: float | str | None = None

    def check(self, value: Any) -> float | str:
        """The value, checked; raises InvalidParameterError naming the field and the range."""
        if self.choices is not None:
            if value not in self.choices:
                raise InvalidParameterError(
                    f"DMP state: {self.name!r} must be one of {list(self.choices)}, "
                    f"got {value!r:.60}"
                )
            return str(value)
        what = f"DMP state: {self.name!r}"
        return check_number(value, what, lo=self.lo, hi=self.hi, open_lo=self.open_lo)


#: The fitted attributes of each pattern (besides ``weights``, ``t`` and ``name``). Derived ones
#: (the discrete scale S, the rhythmic tau) are not stored: the model recomputes them.
FIELDS: dict[str, tuple[Field, ...]] = {
    "discrete": (
        Field("start"),
        Field("goal"),
        Field("duration", lo=MIN_DURATION, hi=MAX_DURATION),
        Field("range", lo=0.0),
        Field("scaling", choices=("goal", "range")),
        Field("v0"),
    ),
    "rhythmic": (
        Field("period", lo=MIN_DURATION, hi=MAX_DURATION),
        Field("anchor"),
        Field("amplitude", lo=0.0, open_lo=True),
        Field("start"),
        Field("duration", lo=MIN_DURATION, hi=MAX_DURATION),
        Field("v0"),
        Field("drift", default=0.0),  # [m/s]; 0.0 for states written before it
    ),
}
#: Keys of a state besides the fitted fields: the parameters a rollout needs, and the data.
COMMON = ("pattern", "alpha_z", "nfs", "substeps", "name", "weights", "t")
#: Keys an older state may hold, recomputed from the others (accepted and ignored).
DERIVED = ("scale", "tau")


def _numbers(value: Any, where: str) -> NDArray[np.float64]:
    """A 1-D float array from a list (items plain numbers, no bools or strings) or an array."""
    if isinstance(value, list | tuple):
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            raise InvalidParameterError(f"{where} must be a list of numbers")
    elif not isinstance(value, np.ndarray) or value.dtype.kind not in "iuf":
        raise InvalidParameterError(f"{where} must be a list of numbers")
    try:
        return np.array(value, dtype=np.float64)  # a copy: the model owns it
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameterError(f"{where} must be a list of numbers") from None


def check_time(value: Any, where: str = "t") -> NDArray[np.float64]:
    """A checked time base: a new array of shape (T,) [s].

    2 to :data:`MAX_SAMPLES` finite, strictly increasing stamps spanning at most
    :data:`MAX_DURATION` seconds.

    Raises:
        InvalidParameterError: anything else (the message names ``where``).
    """
    if isinstance(value, list | tuple) and len(value) > MAX_SAMPLES:
        raise InvalidParameterError(f"{where} has {len(value)} samples; at most {MAX_SAMPLES}")
    t = _numbers(value, where)
    if t.ndim != 1 or not 2 <= t.size <= MAX_SAMPLES or not np.all(np.isfinite(t)):
        raise InvalidParameterError(
            f"{where} must be 2 to {MAX_SAMPLES} finite time stamps, got shape {t.shape}"
        )
    if np.any(np.diff(t) <= 0):
        raise InvalidParameterError(f"{where} must increase strictly (>= 2 samples)")
    if t[-1] - t[0] > MAX_DURATION or abs(t[0]) > 1e9:
        raise InvalidParameterError(
            f"{where} spans {t[-1] - t[0]:g} s from {t[0]:g} s; at most {MAX_DURATION:g} s "
            "(one hour) from a start within 1e9 s are accepted"
        )
    return t


def weight_limits(pattern: str, nfs: int, alpha_z: float) -> NDArray[np.float64]:
    """The largest absolute weight accepted per basis function, shape (nfs,).

    ``MAX_WEIGHT / c_i`` with :math:`c_i` the phase at the centre of basis function i (discrete,
    floored at :data:`PHASE_FLOOR`), or :data:`MAX_WEIGHT` (rhythmic: no phase factor).
    """
    if pattern != "discrete":
        return np.full(nfs, MAX_WEIGHT)
    from .basis import discrete_centers

    c, _ = discrete_centers(nfs, alpha_z)
    return MAX_WEIGHT / np.maximum(c, PHASE_FLOOR)


def check_weights(
    weights: NDArray[np.float64], pattern: str, alpha_z: float, where: str
) -> NDArray[np.float64]:
    """``weights`` (nfs,) or (nfs, K), if finite and within :func:`weight_limits`.

    Raises:
        InvalidParameterError: a weight that is not finite or beyond its limit (the message names
            ``where``, the basis function and alpha_z, nfs).
    """
    nfs = weights.shape[0]
    size = np.abs(weights).reshape(nfs, -1).max(axis=1)
    over = ~(size <= weight_limits(pattern, nfs, alpha_z))  # NaN counts as over
    if np.any(over):
        i = int(np.argmax(over))
        raise InvalidParameterError(
            f"{where} must lie within +-{MAX_WEIGHT:g} divided by the phase at each basis "
            f"function's centre: weight {i} of {nfs} is {size[i]:g}, its limit "
            f"{weight_limits(pattern, nfs, alpha_z)[i]:g} ({pattern} DMP, alpha_z={alpha_z:g}, "
            f"nfs={nfs}); a degenerate fit: a smaller alpha_z or nfs, or a smoothed "
            "demonstration, is accepted"
        )
    return weights


def _weights(value: Any, nfs: int, pattern: str, alpha_z: float) -> NDArray[np.float64]:
    w = _numbers(value, "DMP state: 'weights'")
    if w.ndim != 1 or w.size != nfs or not np.all(np.isfinite(w)):
        raise InvalidParameterError(
            f"DMP state: 'weights' must be {nfs} finite numbers (nfs), got shape {w.shape}"
        )
    return check_weights(w, pattern, alpha_z, "DMP state: 'weights'")


def check_state(
    state: Any, pattern: str, nfs: int, alpha_z: float | None = None, substeps: int | None = None
) -> dict[str, Any]:
    """Validate a state dict made by ``state()``; return the fitted attributes to set.

    Args:
        state: the dict (lists or arrays).
        pattern: the model's pattern; the state's ``pattern``, if present, must match.
        nfs: the model's number of basis functions (the length of ``weights``).
        alpha_z: the model's alpha_z; the state's, if present, must match.
        substeps: the model's substeps (None: automatic); the state's, if present, must match.

    Returns:
        ``{"<field>_": value}`` for every fitted field, ``weights_``, ``t_`` and ``name_``.

    Raises:
        InvalidParameterError: not a dict, an unknown, missing or out-of-range field, weights of
            the wrong length, or parameters that differ from the model's.
    """
    if not isinstance(state, dict):
        raise InvalidParameterError(f"DMP state must be a dict, got {type(state).__name__}")
    fields = FIELDS[pattern]
    known = {f.name for f in fields} | set(COMMON) | set(DERIVED)
    extra = sorted(str(k) for k in set(state) - known)
    if extra:
        raise InvalidParameterError(
            f"DMP state has unknown keys {extra}; accepted: {sorted(known - set(DERIVED))}"
        )
    missing = sorted(f.name for f in fields if f.name not in state and f.default is None)
    if missing:
        raise InvalidParameterError(f"DMP state lacks the keys {missing}")
    if state.get("pattern", pattern) != pattern:
        raise InvalidParameterError(
            f"DMP state is {state['pattern']!r:.30}; this model is {pattern!r}"
        )
    out: dict[str, Any] = {f"{f.name}_": f.check(state.get(f.name, f.default)) for f in fields}
    if alpha_z is None:  # the weights' bound depends on it
        alpha_z = check_number(
            state.get("alpha_z"), "DMP state: 'alpha_z'", lo=0.0, hi=MAX_ALPHA_Z, open_lo=True
        )
    out["weights_"] = _weights(state.get("weights"), nfs, pattern, alpha_z)
    if state.get("substeps", substeps) != substeps:
        raise InvalidParameterError(
            f"DMP state: 'substeps' is {state['substeps']!r:.30}; the model has {substeps}"
        )
    if "nfs" in state and state["nfs"] != nfs:
        raise InvalidParameterError(
            f"DMP state: 'nfs' is {state['nfs']!r:.30}; the model has {nfs}"
        )
    if alpha_z is not None and "alpha_z" in state and state["alpha_z"] != alpha_z:
        raise InvalidParameterError(
            f"DMP state: 'alpha_z' is {state['alpha_z']!r:.30}; the model has {alpha_z}"
        )
    if "t" not in state:
        raise InvalidParameterError("DMP state lacks the key 't' (the time base)")
    out["t_"] = check_time(state["t"], "DMP state: 't'")
    name = state.get("name", "y")
    if not isinstance(name, str) or not 0 < len(name) <= 200:
        raise InvalidParameterError("DMP state: 'name' must be a string of 1 to 200 characters")
    out["name_"] = name
    return out


def dmp_from_state(state: Any, t: Any = None) -> Any:
    """The fitted DMP of a state that names its ``pattern``, ``alpha_z`` and ``nfs``.

    A :class:`~toolbox.dmp.DiscreteDMP` or :class:`~toolbox.dmp.RhythmicDMP`, as
    :meth:`~toolbox.dmp.DiscreteDMP.state` wrote it.

    Args:
        state: the dict.
        t: the time base, shape (T,) [s], if the state does not hold it (a skill file stores it
            once for all dimensions).

    Raises:
        InvalidParameterError: an unknown pattern, bad parameters or a bad field.
    """
    from .discrete import DiscreteDMP
    from .rhythmic import RhythmicDMP

    if not isinstance(state, dict):
        raise InvalidParameterError(f"DMP state must be a dict, got {type(state).__name__}")
    classes = {"discrete": DiscreteDMP, "rhythmic": RhythmicDMP}
    pattern = state.get("pattern")
    cls = classes.get(pattern) if isinstance(pattern, str) else None
    if cls is None:
        raise InvalidParameterError(
            f"DMP state: 'pattern' must be one of {sorted(classes)}, "
            f"got {state.get('pattern')!r:.30}"
        )
    check_number(state.get("alpha_z"), "DMP state: 'alpha_z'", lo=0.0, hi=MAX_ALPHA_Z, open_lo=True)
    check_count(state.get("nfs"), "DMP state: 'nfs'", minimum=2, maximum=MAX_NFS)
    if state.get("substeps") is not None:
        check_count(state["substeps"], "DMP state: 'substeps' (null or)", minimum=1, maximum=1000)
    if t is not None:
        state = {**state, "t": t}
    return cls.from_state(state)  # type: ignore[attr-defined]
