"""Skill files: JSON written atomically, read back with strict validation of every field.

A skill file is one JSON object::

    {"format": "dmp-toolbox skill", "schema_version": 1, "toolbox_version": "0.1.0",
     "time": {"start": 0.0, "stop": 10.0, "n_samples": 10001}      # or {"values": [...]}
     "preprocessing": {...}, "settings": {...},
     "dimensions": [{"name": "x", "pattern": "discrete", "alpha_z": 3.2, "nfs": 138,
                     "weights": [...], ..., "verification": {...}, "history": {...}}]}

Loading never unpickles and never evaluates anything: the file is parsed by :func:`json.loads`
(``NaN``/``Infinity`` and duplicate keys rejected), then every field is checked for its type, range
and size; unknown keys are errors. Anything wrong raises :class:`~toolbox.exceptions.SkillFileError`
with the path of the offending field.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .._files import atomic_write
from ..exceptions import SkillFileError, ToolboxError
from ._validation import MAX_NAME, Checker
from .dimension_skill import DimensionSkill, Verification
from .skill import Skill

__all__ = [
    "FORMAT",
    "MAX_FILE_BYTES",
    "SCHEMA_VERSION",
    "load_skill",
    "save_skill",
    "skill_from_dict",
    "skill_to_dict",
]

FORMAT = "dmp-toolbox skill"
SCHEMA_VERSION = 1
#: Largest skill file read [bytes].
MAX_FILE_BYTES = 64 * 2**20
#: Limits that keep a hostile file from allocating without bound.
MAX_DIMENSIONS = 64
MAX_NFS = 10_000
MAX_HISTORY = 10_000
MAX_SAMPLES = 10**7
MAX_TIME_VALUES = 2 * 10**6
MAX_SETTINGS = 32
#: Largest alpha_z accepted (the paper's search stops at 50) [-].
MAX_ALPHA_Z = 1e4
#: Durations and periods accepted: from 1 ms to about 11 days [s].
MIN_SECONDS, MAX_SECONDS = 1e-3, 1e6


# --- writing ------------------------------------------------------------------------------------
def _time_to_dict(t: np.ndarray) -> dict[str, Any]:
    compact = np.linspace(t[0], t[-1], t.size)
    if np.array_equal(compact, t):
        return {"start": float(t[0]), "stop": float(t[-1]), "n_samples": int(t.size)}
    return {"values": [float(v) for v in t]}


def _verification_to_dict(v: Verification) -> dict[str, Any]:
    return {
        "settings": list(v.settings),
        "similarities": list(v.similarities),
        "threshold": v.threshold,
        "similarity_passed": v.similarity_passed,
        "generalized_patterns": list(v.generalized_patterns),
        "pattern_kept": v.pattern_kept,
        "demo_pattern": v.demo_pattern,
        "forced": v.forced,
        "learned_similarities": list(v.learned_similarities),
    }


def _dimension_to_dict(d: DimensionSkill) -> dict[str, Any]:
    return {
        "name": d.name,
        "pattern": d.pattern,
        "alpha_z": float(d.alpha_z),
        "nfs": int(d.nfs),
        "weights": [float(w) for w in d.weights],
        "cost": float(d.cost),
        "start": float(d.start),
        "goal": float(d.goal),
        "duration": float(d.duration),
        "period": None if d.period is None else float(d.period),
        "anchor": None if d.anchor is None else float(d.anchor),
        "amplitude": None if d.amplitude is None else float(d.amplitude),
        "v0": float(d.v0),
        "scaling": d.scaling,
        "range": None if d.range is None else float(d.range),
        "polished": bool(d.polished),
        "history": {
            "alpha_z": [float(v) for v in d.history[:, 0]],
            "nfs": [int(v) for v in d.history[:, 1]],
            "epsilon": [float(v) if math.isfinite(v) else None for v in d.history[:, 2]],
        },
        "verification": _verification_to_dict(d.verification),
    }


def skill_to_dict(skill: Skill) -> dict[str, Any]:
    """The skill as plain JSON values (schema above)."""
    return {
        "format": FORMAT,
        "schema_version": SCHEMA_VERSION,
        "toolbox_version": skill.version,
        "time": _time_to_dict(skill.t),
        "preprocessing": dict(skill.preprocessing),
        "settings": dict(skill.settings),
        "dimensions": [_dimension_to_dict(d) for d in skill.dimensions],
    }


def save_skill(skill: Skill, path: str | os.PathLike[str]) -> None:
    """Write ``skill`` to ``path`` as JSON, atomically (no half-written file on failure).

    Raises:
        FileFormatError: the folder does not exist or cannot be written.
    """
    text = json.dumps(skill_to_dict(skill), indent=1, allow_nan=False)
    with atomic_write(path) as fh:
        fh.write(text)
        fh.write("\n")


# --- reading ------------------------------------------------------------------------------------
def _within(value: float, where: str, hi: float, lo: float = 0.0) -> float:
    lo = MIN_SECONDS if hi == MAX_SECONDS else lo
    if not lo <= value <= hi:
        raise SkillFileError(f"{where} must lie in [{lo:g}, {hi:g}], got {value!r}")
    return value


def _time_from(obj: Any) -> np.ndarray:
    if isinstance(obj, dict) and "values" in obj:
        c = Checker(obj, "time", {"values"})
        t = c.array("values", MAX_TIME_VALUES)
    else:
        c = Checker(obj, "time", {"start", "stop", "n_samples"})
        t = np.linspace(c.real("start"), c.real("stop"), c.integer("n_samples", 2, MAX_SAMPLES))
    if t.size < 2 or not np.all(np.diff(t) > 0):
        raise SkillFileError("time must hold at least 2 strictly increasing time stamps")
    return t


def _verification_from(obj: Any, where: str) -> Verification:
    keys = {"settings", "similarities", "threshold", "similarity_passed", "generalized_patterns",
            "pattern_kept", "demo_pattern", "forced", "learned_similarities"}  # fmt: skip
    c = Checker(obj, where, keys)
    settings = c.array("settings", 100)
    sims = c.array("similarities", 100)
    learned = c.array("learned_similarities", 100)
    if sims.size != settings.size or learned.size not in (0, settings.size):
        raise SkillFileError(f"{where}.similarities must have one entry per setting")
    pats = obj["generalized_patterns"]
    if (
        not isinstance(pats, list)
        or len(pats) != settings.size
        or not all(p in ("discrete", "rhythmic") for p in pats)
    ):
        raise SkillFileError(
            f"{where}.generalized_patterns must list 'discrete' or 'rhythmic' once per setting"
        )
    return Verification(
        settings=tuple(float(v) for v in settings),
        similarities=tuple(float(v) for v in sims),
        threshold=c.real("threshold", positive=True),
        similarity_passed=c.boolean("similarity_passed"),
        generalized_patterns=tuple(pats),
        pattern_kept=c.boolean("pattern_kept"),
        demo_pattern=c.string("demo_pattern", ("discrete", "rhythmic")),
        forced=c.boolean("forced"),
        learned_similarities=tuple(float(v) for v in learned),
    )


def _dimension_from(obj: Any, i: int) -> DimensionSkill:
    where = f"dimensions[{i}]"
    keys = {"name", "pattern", "alpha_z", "nfs", "weights", "cost", "start", "goal", "duration",
            "period", "anchor", "amplitude", "v0", "scaling", "range", "polished", "history",
            "verification"}  # fmt: skip
    c = Checker(obj, where, keys)
    pattern = c.string("pattern", ("discrete", "rhythmic"))
    nfs = c.integer("nfs", 2, MAX_NFS)
    weights = c.array("weights", MAX_NFS)
    if weights.size != nfs:
        raise SkillFileError(f"{where}.weights has {weights.size} entries; nfs says {nfs}")
    rhythmic = pattern == "rhythmic"
    period = c.number("period", positive=True, nullable=not rhythmic)
    if period is not None:
        _within(period, f"{where}.period", MAX_SECONDS)
    anchor = c.number("anchor", nullable=not rhythmic)
    amplitude = c.number("amplitude", positive=True, nullable=not rhythmic)
    if not rhythmic and (period, anchor, amplitude) != (None, None, None):
        raise SkillFileError(f"{where}: a discrete dimension has null period, anchor and amplitude")
    if rhythmic:
        if obj["scaling"] is not None or obj["range"] is not None:
            raise SkillFileError(f"{where}: a rhythmic dimension has null scaling and range")
        scaling, span = None, None
    else:
        scaling = c.string("scaling", ("goal", "range"))
        span = c.number("range")
        if span is None or span < 0:
            raise SkillFileError(f"{where}.range must be a number >= 0")
    h = Checker(obj["history"], f"{where}.history", {"alpha_z", "nfs", "epsilon"})
    cols = [
        h.array("alpha_z", MAX_HISTORY),
        h.array("nfs", MAX_HISTORY, integer=True),
        h.array("epsilon", MAX_HISTORY, nullable_items=True),
    ]
    if len({col.size for col in cols}) != 1:
        raise SkillFileError(f"{where}.history columns must have equal lengths")
    return DimensionSkill(
        name=c.string("name"),
        pattern=pattern,  # type: ignore[arg-type]
        alpha_z=_within(c.real("alpha_z", positive=True), f"{where}.alpha_z", MAX_ALPHA_Z),
        nfs=nfs,
        weights=weights,
        cost=c.real("cost"),
        start=c.real("start"),
        goal=c.real("goal"),
        duration=_within(c.real("duration", positive=True), f"{where}.duration", MAX_SECONDS),
        period=period,
        anchor=anchor,
        amplitude=amplitude,
        v0=c.real("v0"),
        scaling=scaling,
        range=span,
        polished=c.boolean("polished"),
        history=np.column_stack(cols) if cols[0].size else np.zeros((0, 3)),
        verification=_verification_from(obj["verification"], f"{where}.verification"),
    )


def _plain_mapping(obj: Any, where: str) -> dict[str, Any]:
    """A small mapping of JSON scalars, short lists of numbers, or a small mapping of strings."""
    if not isinstance(obj, dict) or len(obj) > MAX_SETTINGS:
        raise SkillFileError(f"{where} must be a JSON object of at most {MAX_SETTINGS} entries")

    def scalar(v: Any) -> bool:
        if isinstance(v, float):
            return math.isfinite(v)
        return v is None or isinstance(v, bool | int) or (isinstance(v, str) and len(v) <= MAX_NAME)

    for key, value in obj.items():
        ok = scalar(value)
        ok = ok or (isinstance(value, list) and len(value) <= 16 and all(scalar(x) for x in value))
        ok = ok or (
            isinstance(value, dict)
            and len(value) <= MAX_DIMENSIONS
            and all(isinstance(x, str) and len(x) <= MAX_NAME for x in value.values())
        )
        if not ok:
            raise SkillFileError(f"{where}.{key} holds a value of an accepted kind: {value!r:.60}")
    return dict(obj)


def skill_from_dict(data: Any) -> Skill:
    """Build a :class:`Skill` from the plain values of a skill file, validating every field.

    Raises:
        SkillFileError: anything missing, extra, of the wrong type, out of range or too large.
    """
    top = {"format", "schema_version", "toolbox_version", "time", "preprocessing", "settings",
           "dimensions"}  # fmt: skip
    c = Checker(data, "skill", top)
    if data["format"] != FORMAT:
        raise SkillFileError(
            f"not a skill file: format is {data['format']!r:.60}, expected {FORMAT!r}"
        )
    if isinstance(data["schema_version"], bool) or data["schema_version"] != SCHEMA_VERSION:
        raise SkillFileError(
            f"skill schema_version {data['schema_version']!r:.20} is not supported; this toolbox "
            f"reads version {SCHEMA_VERSION}"
        )
    version = c.string("toolbox_version")
    dims = data["dimensions"]
    if not isinstance(dims, list) or not 1 <= len(dims) <= MAX_DIMENSIONS:
        raise SkillFileError(f"skill.dimensions must be a list of 1 to {MAX_DIMENSIONS} objects")
    try:
        return Skill(
            dimensions=tuple(_dimension_from(d, i) for i, d in enumerate(dims)),
            t=_time_from(data["time"]),
            preprocessing=_plain_mapping(data["preprocessing"], "skill.preprocessing"),
            settings=_plain_mapping(data["settings"], "skill.settings"),
            version=version,
        )
    except SkillFileError:
        raise
    except ToolboxError as exc:
        raise SkillFileError(f"skill file is inconsistent: {exc}") from exc


def _reject_constant(name: str) -> Any:
    raise SkillFileError(f"skill file holds {name}; only finite numbers are accepted")


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise SkillFileError(f"skill file repeats the key {key!r:.60}")
        out[key] = value
    return out


def load_skill(path: str | os.PathLike[str]) -> Skill:
    """Read a skill file written by :meth:`Skill.save`.

    Args:
        path: the JSON file.

    Returns:
        The skill, every field validated.

    Raises:
        SkillFileError: missing, unreadable, too large (over :data:`MAX_FILE_BYTES`), truncated,
            malformed, of another schema version, or holding a field that fails validation (wrong
            type, NaN, extra key, huge array...).
    """
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise SkillFileError(
                f"{p} is {size} bytes; skill files of at most {MAX_FILE_BYTES} are read"
            )
        raw = p.read_bytes()
    except OSError as exc:
        raise SkillFileError(f"cannot read skill file {p}: {exc.strerror or exc}") from exc
    try:
        text = raw.decode("utf-8")
        data = json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicates)
    except UnicodeDecodeError as exc:
        raise SkillFileError(f"{p} is not UTF-8 text: {exc.reason}") from exc
    except SkillFileError as exc:
        raise SkillFileError(f"{p}: {exc}") from exc
    except (ValueError, RecursionError) as exc:  # JSONDecodeError, or an int of too many digits
        raise SkillFileError(f"{p} is not valid JSON (truncated or malformed): {exc}") from exc
    if not isinstance(data, Mapping):
        raise SkillFileError(f"{p} must hold a JSON object, got {type(data).__name__}")
    try:
        return skill_from_dict(data)
    except SkillFileError as exc:
        raise SkillFileError(f"{p}: {exc}") from exc
