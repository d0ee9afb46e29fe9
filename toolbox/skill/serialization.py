"""Skill files: JSON written atomically, read back with strict validation of every field.

A skill file is one JSON object::

    {"format": "dmp-toolbox skill", "schema_version": 2, "toolbox_version": "0.1.0",
     "time": {"start": 0.0, "stop": 10.0, "n_samples": 10001}      # or {"values": [...]}
     "preprocessing": {...}, "settings": {...},
     "dimensions": [{"name": "x", "cost": 0.42, "polished": false,
                     "dmp": {"pattern": "discrete", "alpha_z": 3.2, "nfs": 138, "substeps": null,
                             "weights": [...], "start": 0.1, "goal": 0.7, ...},
                     "members": [{...}, ...], "votes": ["discrete", ...],
                     "verification": {...}, "history": {...}}],
     "orientation": null}                # or the orientation group qw..qz, see below

``"orientation"`` (schema 3) is ``null`` or ``{"dmp": ..., "cost", "polished", "history",
"verification", "analysis", "members"}``: the quaternion DMP's own
:meth:`~toolbox.dmp.DiscreteQuaternionDMP.state` (fields and bounds in
:mod:`toolbox.dmp.orientation_state`) beside the same evidence as a dimension's, and (schema 4,
optional) its ``"members"``: one quaternion DMP state per recording for a skill learned from
several (an orientation written without them loads with none).

The ``"dmp"`` object is the DMP's own :meth:`~toolbox.dmp.DiscreteDMP.state` (its fields and
bounds are declared once, in :mod:`toolbox.dmp.state`), validated by the same
:func:`~toolbox.dmp.state.check_state` that ``set_state`` uses; so are the ``"members"`` (schema
4: one DMP per recording, for a skill learned from several; empty otherwise). Schema 1 files (the
fitted numbers side by side with the evidence), schema 2 files (no orientation) and schema 3 files
(no members) are still read.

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
from ..dmp.state import FIELDS, MAX_DURATION, MAX_NFS, MAX_SAMPLES, check_time, dmp_from_state
from ..exceptions import SkillFileError, ToolboxError
from ..validation import check_count, check_number
from ._validation import MAX_NAME, Checker
from .dimension_skill import DMP, DimensionSkill, Verification
from .orientation_skill import OrientationSkill
from .skill import Skill

__all__ = [
    "FORMAT",
    "MAX_FILE_BYTES",
    "SCHEMA_VERSION",
    "load_skill",
    "save_skill",
    "skill_from_dict",
    "skill_to_dict",
    "skill_to_json",
]

FORMAT = "dmp-toolbox skill"
#: The schema written. 4: as 3, plus, per dimension of a skill learned from several recordings,
#: one member DMP per recording (``"members"``, its spread) and each recording's pattern call
#: (``"votes"``); the orientation's member quaternion DMPs (``"members"``, optional).
#: 3: as 2, plus ``"orientation"`` (the qw..qz group, or null).
#: 2: each dimension stores its DMP's state (``"dmp"``, the dict of
#: :meth:`toolbox.dmp.DiscreteDMP.state` without ``t`` and ``name``) beside the evidence.
#: 1: the fitted numbers beside the evidence (still read).
SCHEMA_VERSION = 4
#: Schemas read.
READABLE_SCHEMAS = (1, 2, 3, 4)
#: Largest skill file read [bytes].
MAX_FILE_BYTES = 64 * 2**20
#: Limits that keep a hostile file from allocating without bound.
MAX_DIMENSIONS = 64
MAX_HISTORY = 10_000
MAX_SETTINGS = 32
#: Most member DMPs (recordings) per dimension.
MAX_MEMBERS = 1000
#: Stored preprocessing: bounds of its rates [Hz] and filter order.
MAX_STORED_RATE_HZ = 1e5
MAX_FILTER_ORDER = 10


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


def _history_to_dict(history: np.ndarray) -> dict[str, Any]:
    return {
        "alpha_z": [float(v) for v in history[:, 0]],
        "nfs": [int(v) for v in history[:, 1]],
        "epsilon": [float(v) if math.isfinite(v) else None for v in history[:, 2]],
    }


def _state_to_dict(dmp: DMP) -> dict[str, Any]:
    state = dmp.state()
    del state["t"], state["name"]  # the skill stores the time base once, the name beside
    return state


def _dimension_to_dict(d: DimensionSkill) -> dict[str, Any]:
    return {
        "name": d.name,
        "dmp": _state_to_dict(d.dmp),
        "members": [_state_to_dict(m) for m in d.members],
        "votes": list(d.votes),
        "cost": float(d.cost),
        "polished": bool(d.polished),
        "history": _history_to_dict(d.history),
        "verification": _verification_to_dict(d.verification),
    }


def _orientation_to_dict(o: OrientationSkill | None) -> dict[str, Any] | None:
    if o is None:
        return None
    return {
        "dmp": _quaternion_state_to_dict(o.dmp),
        "cost": float(o.cost),
        "polished": bool(o.polished),
        "history": _history_to_dict(o.history),
        "verification": _verification_to_dict(o.verification),
        "analysis": o.analysis,
        "members": [_quaternion_state_to_dict(m) for m in o.members],
    }


def _quaternion_state_to_dict(dmp: Any) -> dict[str, Any]:
    state = dmp.state()
    del state["t"]  # the skill stores the time base once
    return dict(state)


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
        "orientation": _orientation_to_dict(skill.orientation),
    }


def save_skill(skill: Skill, path: str | os.PathLike[str]) -> None:
    """Write ``skill`` to ``path`` as JSON, atomically (no half-written file on failure).

    Raises:
        FileFormatError: the folder does not exist or cannot be written.
    """
    text = skill_to_json(skill)
    with atomic_write(path) as fh:
        fh.write(text)


def skill_to_json(skill: Skill) -> str:
    """The text of ``skill``'s file, exactly as :func:`save_skill` writes it (ends with a newline).

    A batch learned on Dask sends this text (some 20 kB) from the worker instead of the pickled
    skill (some 200 kB), and the client writes it as it is.
    """
    return json.dumps(skill_to_dict(skill), indent=1, allow_nan=False) + "\n"


# --- reading ------------------------------------------------------------------------------------
def _time_from(obj: Any) -> np.ndarray:
    """The time base, bounded before anything is allocated (see ``check_time``)."""
    if isinstance(obj, dict) and "values" in obj:
        c = Checker(obj, "time", {"values"})
        t = c.array("values", MAX_SAMPLES)
    else:
        c = Checker(obj, "time", {"start", "stop", "n_samples"})
        start, stop = c.real("start"), c.real("stop")
        n = c.integer("n_samples", 2, MAX_SAMPLES)
        if not 0 < stop - start <= MAX_DURATION:
            raise SkillFileError(
                f"time spans {stop - start:g} s; from more than 0 to {MAX_DURATION:g} s (one hour) "
                "accepted"
            )
        t = np.linspace(start, stop, n)
    try:
        return check_time(t, "time")
    except ToolboxError as exc:
        raise SkillFileError(str(exc)) from exc


def _preprocessing_from(obj: Any) -> dict[str, Any]:
    """The stored preprocessing settings, their rates and order bounded."""
    out = _plain_mapping(obj, "skill.preprocessing")
    for key in ("cutoff_hz", "rate_hz", "applied_cutoff_hz"):
        if out.get(key) is not None:
            what = f"skill.preprocessing.{key} [Hz] (null or)"
            check_number(
                out[key], what, lo=0.0, hi=MAX_STORED_RATE_HZ, open_lo=True, error=SkillFileError
            )
    order = out.get("order", 2)
    what = "skill.preprocessing.order"
    check_count(order, what, minimum=1, maximum=MAX_FILTER_ORDER, error=SkillFileError)
    if not isinstance(out.get("enabled", True), bool):
        raise SkillFileError("skill.preprocessing.enabled must be true or false")
    return out


def _verification_from(obj: Any, where: str, pattern: str) -> Verification:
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
    threshold = c.real("threshold", positive=True)
    if not threshold < 1.0:
        raise SkillFileError(f"{where}.threshold must lie in (0, 1), got {threshold!r}")
    passed, kept = c.boolean("similarity_passed"), c.boolean("pattern_kept")
    if passed != bool(np.all(np.abs(1.0 - sims) < threshold)):
        raise SkillFileError(
            f"{where}.similarity_passed is {passed} but the similarities {sims.tolist()} say "
            f"otherwise (every |1 - r| must be below the threshold {threshold:g})"
        )
    if kept != all(p == pattern for p in pats):
        raise SkillFileError(
            f"{where}.pattern_kept is {kept} but the generalized patterns {pats} say otherwise "
            f"(the model is {pattern})"
        )
    if not -1.0 - 1e-9 <= float(np.min(np.append(sims, learned), initial=0.0)) or not (
        float(np.max(np.append(sims, learned), initial=0.0)) <= 1.0 + 1e-9
    ):
        raise SkillFileError(f"{where}: similarities are cosines, in [-1, 1]")
    return Verification(
        settings=tuple(float(v) for v in settings),
        similarities=tuple(float(v) for v in sims),
        threshold=threshold,
        similarity_passed=passed,
        generalized_patterns=tuple(pats),
        pattern_kept=kept,
        demo_pattern=c.string("demo_pattern", ("discrete", "rhythmic")),
        forced=c.boolean("forced"),
        learned_similarities=tuple(float(v) for v in learned),
    )


def _v1_dimension(obj: Any, where: str) -> dict[str, Any]:
    """A schema-1 dimension (the fitted numbers beside the evidence) in the schema-2 form."""
    keys = {"name", "pattern", "alpha_z", "nfs", "weights", "cost", "start", "goal", "duration",
            "period", "anchor", "amplitude", "v0", "scaling", "range", "polished", "history",
            "verification"}  # fmt: skip
    Checker(obj, where, keys)
    pattern = obj["pattern"]
    if pattern not in FIELDS:
        raise SkillFileError(
            f"{where}.pattern must be one of {sorted(FIELDS)}, got {pattern!r:.30}"
        )
    if pattern == "rhythmic" and (obj["scaling"], obj["range"]) != (None, None):
        raise SkillFileError(f"{where}: a rhythmic dimension has null scaling and range")
    if pattern == "discrete" and (obj["period"], obj["anchor"], obj["amplitude"]) != (None,) * 3:
        raise SkillFileError(f"{where}: a discrete dimension has null period, anchor and amplitude")
    state = {f.name: obj[f.name] for f in FIELDS[pattern] if f.name in obj}  # later ones default
    state.update(pattern=pattern, alpha_z=obj["alpha_z"], nfs=obj["nfs"], weights=obj["weights"])
    evidence = ("name", "cost", "polished", "history", "verification")
    return {"dmp": state, **{k: obj[k] for k in evidence}}


def _dimension_from(obj: Any, i: int, t: np.ndarray, schema: int) -> DimensionSkill:
    where = f"dimensions[{i}]"
    if schema == 1:
        obj = _v1_dimension(obj, where)
    keys = {"name", "dmp", "cost", "polished", "history", "verification"}
    c = Checker(obj, where, keys, {"members", "votes"} if schema >= 4 else set())
    name = c.string("name")
    dmp = _dmp_from(obj["dmp"], f"{where}.dmp", name, t)
    members_raw = obj.get("members", [])
    votes = obj.get("votes", [])
    if not isinstance(members_raw, list) or len(members_raw) > MAX_MEMBERS:
        raise SkillFileError(f"{where}.members must be a list of at most {MAX_MEMBERS} DMP states")
    members = tuple(
        _dmp_from(m, f"{where}.members[{k}]", name, t) for k, m in enumerate(members_raw)
    )
    if any(m.pattern != dmp.pattern or m.nfs != dmp.nfs for m in members):
        raise SkillFileError(f"{where}.members must be {dmp.pattern} DMPs with nfs {dmp.nfs}")
    if (
        not isinstance(votes, list)
        or len(votes) > MAX_MEMBERS
        or not all(v in ("discrete", "rhythmic") for v in votes)
    ):
        raise SkillFileError(f"{where}.votes must list 'discrete' or 'rhythmic' per recording")
    return DimensionSkill(
        name=name,
        dmp=dmp,
        cost=c.real("cost"),
        polished=c.boolean("polished"),
        history=_history_from(obj["history"], f"{where}.history"),
        verification=_verification_from(obj["verification"], f"{where}.verification", dmp.pattern),
        members=members,
        votes=tuple(votes),
    )


def _dmp_from(state: Any, where: str, name: str, t: np.ndarray) -> DMP:
    """A DMP state of the file (no ``t``, no ``name``), through the one validator."""
    if not isinstance(state, dict):
        raise SkillFileError(f"{where} must be a JSON object (a DMP state)")
    if isinstance(state.get("weights"), list) and len(state["weights"]) > MAX_NFS:
        raise SkillFileError(f"{where}.weights has more than {MAX_NFS} entries")
    if "t" in state or "name" in state:
        raise SkillFileError(f"{where} holds no 't' nor 'name' (the skill stores them)")
    try:
        dmp: DMP = dmp_from_state({**state, "name": name}, t)
    except ToolboxError as exc:
        raise SkillFileError(f"{where}: {exc}") from exc
    return dmp


def _history_from(obj: Any, where: str) -> np.ndarray:
    h = Checker(obj, where, {"alpha_z", "nfs", "epsilon"})
    cols = [
        h.array("alpha_z", MAX_HISTORY),
        h.array("nfs", MAX_HISTORY, integer=True),
        h.array("epsilon", MAX_HISTORY, nullable_items=True),
    ]
    if len({col.size for col in cols}) != 1:
        raise SkillFileError(f"{where} columns must have equal lengths")
    return np.column_stack(cols) if cols[0].size else np.zeros((0, 3))


def _quaternion_dmp_from(state: Any, where: str, t: np.ndarray) -> Any:
    """A quaternion DMP state of the file (no ``t``), through the one validator."""
    from ..dmp.orientation_state import quaternion_dmp_from_state

    if not isinstance(state, dict):
        raise SkillFileError(f"{where} must be a JSON object")
    weights = state.get("weights")
    if isinstance(weights, list) and len(weights) > MAX_NFS:
        raise SkillFileError(f"{where}.weights has more than {MAX_NFS} rows")
    if "t" in state:
        raise SkillFileError(f"{where} holds no 't' (the skill stores it)")
    try:
        return quaternion_dmp_from_state(state, t)
    except ToolboxError as exc:
        raise SkillFileError(f"{where}: {exc}") from exc


def _orientation_from(obj: Any, t: np.ndarray, schema: int) -> OrientationSkill | None:
    """The orientation group of a schema-3 or -4 file (or None)."""
    if obj is None:
        return None
    where = "orientation"
    keys = {"dmp", "cost", "polished", "history", "verification", "analysis"}
    c = Checker(obj, where, keys, {"members"} if schema >= 4 else set())
    dmp = _quaternion_dmp_from(obj["dmp"], f"{where}.dmp", t)
    members_raw = obj.get("members", [])
    if not isinstance(members_raw, list) or len(members_raw) > MAX_MEMBERS:
        raise SkillFileError(
            f"{where}.members must be a list of at most {MAX_MEMBERS} quaternion DMP states"
        )
    members = tuple(
        _quaternion_dmp_from(m, f"{where}.members[{k}]", t) for k, m in enumerate(members_raw)
    )
    if any(m.pattern != dmp.pattern or m.nfs != dmp.nfs for m in members):
        raise SkillFileError(
            f"{where}.members must be {dmp.pattern} quaternion DMPs with nfs {dmp.nfs}"
        )
    return OrientationSkill(
        dmp,
        cost=c.real("cost"),
        polished=c.boolean("polished"),
        history=_history_from(obj["history"], f"{where}.history"),
        verification=_verification_from(obj["verification"], f"{where}.verification", dmp.pattern),
        analysis=c.string("analysis", empty=True),  # "" when built by hand
        members=members,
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
    schema = data.get("schema_version") if isinstance(data, dict) else None
    c = Checker(data, "skill", top | ({"orientation"} if schema in (3, 4) else set()))
    if data["format"] != FORMAT:
        raise SkillFileError(
            f"not a skill file: format is {data['format']!r:.60}, expected {FORMAT!r}"
        )
    schema = data["schema_version"]
    if isinstance(schema, bool) or schema not in READABLE_SCHEMAS:
        raise SkillFileError(
            f"skill schema_version {schema!r:.20} is not supported; this toolbox reads versions "
            f"{list(READABLE_SCHEMAS)}"
        )
    version = c.string("toolbox_version")
    dims = data["dimensions"]
    least = 0 if schema in (3, 4) and data["orientation"] is not None else 1
    if not isinstance(dims, list) or not least <= len(dims) <= MAX_DIMENSIONS:
        raise SkillFileError(
            f"skill.dimensions must be a list of {least} to {MAX_DIMENSIONS} objects"
        )
    t = _time_from(data["time"])
    try:
        orientation = None
        if schema in (3, 4):
            orientation = _orientation_from(data["orientation"], t, int(schema))
        return Skill(
            orientation=orientation,
            dimensions=tuple(_dimension_from(d, i, t, int(schema)) for i, d in enumerate(dims)),
            t=t,
            preprocessing=_preprocessing_from(data["preprocessing"]),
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
    from .._files import read_bytes

    p = Path(path)
    # a regular file only (a FIFO or a device is refused before it is opened for reading)
    raw = read_bytes(p, "skill file", max_bytes=MAX_FILE_BYTES, error=SkillFileError)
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
