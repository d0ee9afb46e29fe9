"""Typed, size-limited access to the JSON objects of a skill file (used by serialization)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..exceptions import SkillFileError

__all__ = ["MAX_NAME", "Checker"]

#: Longest accepted string (names, versions) [characters].
MAX_NAME = 200


class Checker:
    """Typed access to a JSON object, raising SkillFileError naming the field."""

    def __init__(self, obj: Any, where: str, required: set[str], optional: set[str] = frozenset()):  # type: ignore[assignment]
        if not isinstance(obj, dict):
            raise SkillFileError(f"{where} must be a JSON object, got {type(obj).__name__}")
        extra = set(obj) - required - optional
        if extra:
            raise SkillFileError(
                f"{where} has unknown keys {sorted(extra)}; accepted: {sorted(required | optional)}"
            )
        missing = required - set(obj)
        if missing:
            raise SkillFileError(f"{where} lacks the keys {sorted(missing)}")
        self.obj = obj
        self.where = where

    def _at(self, key: str) -> str:
        return f"{self.where}.{key}"

    def number(self, key: str, *, positive: bool = False, nullable: bool = False) -> float | None:
        value = self.obj.get(key)
        if value is None and nullable:
            return None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise SkillFileError(f"{self._at(key)} must be a number, got {value!r:.60}")
        try:
            value = float(value)
        except OverflowError:
            value = math.inf
        if not math.isfinite(value):
            raise SkillFileError(f"{self._at(key)} must be finite, got {value!r}")
        if positive and value <= 0:
            raise SkillFileError(f"{self._at(key)} must be positive, got {value!r}")
        return value

    def real(self, key: str, *, positive: bool = False) -> float:
        value = self.number(key, positive=positive)
        if value is None:  # pragma: no cover - number() raises on None when not nullable
            raise SkillFileError(f"{self._at(key)} must be a number, got null")
        return value

    def integer(self, key: str, lo: int, hi: int) -> int:
        value = self.obj.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            raise SkillFileError(
                f"{self._at(key)} must be an integer in [{lo}, {hi}], got {value!r:.60}"
            )
        return value

    def boolean(self, key: str) -> bool:
        value = self.obj.get(key)
        if not isinstance(value, bool):
            raise SkillFileError(f"{self._at(key)} must be true or false, got {value!r:.60}")
        return value

    def string(
        self, key: str, choices: tuple[str, ...] | None = None, *, empty: bool = False
    ) -> str:
        value = self.obj.get(key)
        shortest = 0 if empty else 1
        if not isinstance(value, str) or not shortest <= len(value) <= MAX_NAME:
            raise SkillFileError(
                f"{self._at(key)} must be a string of {shortest} to {MAX_NAME} characters"
            )
        if choices is not None and value not in choices:
            raise SkillFileError(f"{self._at(key)} must be one of {list(choices)}, got {value!r}")
        return value

    def array(
        self, key: str, max_len: int, *, integer: bool = False, nullable_items: bool = False
    ) -> np.ndarray:
        value = self.obj.get(key)
        if not isinstance(value, list):
            raise SkillFileError(f"{self._at(key)} must be a list of numbers")
        if len(value) > max_len:
            raise SkillFileError(
                f"{self._at(key)} has {len(value)} entries; at most {max_len} accepted"
            )
        out = np.empty(len(value), dtype=np.float64)
        for i, item in enumerate(value):
            if item is None and nullable_items:
                out[i] = np.inf
                continue
            ok = isinstance(item, int) if integer else isinstance(item, int | float)
            ok = ok and not isinstance(item, bool) and abs(item) < 1e300
            if not ok or not math.isfinite(item):
                kind = "an integer" if integer else "a finite number"
                raise SkillFileError(f"{self._at(key)}[{i}] must be {kind}, got {item!r:.60}")
            out[i] = item
        return out
