"""The objective the search minimises, and the recorder that keeps every evaluation.

An objective is anything with the call shape of :class:`toolbox.dmp.FitObjective`::

    objective(alpha_z: float, nfs: int) -> float           # epsilon (Eq. 9-12), required
    objective.value_and_grad(alpha_z, nfs) -> (eps, deps/dalpha_z)   # optional: enables the polish
    objective.fitted(alpha_z, nfs) -> fitted DMP (``weights_``)      # optional: result.dmp, weights
    objective.pattern -> "discrete" | "rhythmic"                      # optional
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..exceptions import ToolboxError
from .exceptions import ObjectiveError
from .result import History

__all__ = ["Recorder", "TuningObjective"]

#: failures of a single evaluation that count as "this parameter pair is unusable" (epsilon = inf)
_EVALUATION_FAILURES = (ToolboxError, ArithmeticError, np.linalg.LinAlgError)


@runtime_checkable
class TuningObjective(Protocol):
    """The call shape every objective has: epsilon of the model at (alpha_z, nfs)."""

    def __call__(self, alpha_z: float, nfs: int) -> float:
        """Epsilon of the model with spring gain ``alpha_z`` [1/s] and ``nfs`` basis functions."""
        ...


class Recorder:
    """Evaluates an objective, remembers every point in order and answers repeats from a cache.

    Args:
        objective: the objective to evaluate.
    """

    def __init__(self, objective: TuningObjective) -> None:
        self.objective = objective
        self._alpha: list[float] = []
        self._nfs: list[int] = []
        self._eps: list[float] = []
        self._stage: list[str] = []
        self._seconds: list[float] = []
        self._cache: dict[tuple[float, int], float] = {}
        self._index: dict[tuple[float, int], int] = {}

    def __len__(self) -> int:
        return len(self._eps)

    def __call__(self, alpha_z: float, nfs: int, stage: str) -> float:
        """Epsilon at (alpha_z, nfs), recorded under ``stage``; ``inf`` if the evaluation failed.

        A pair already evaluated is answered from the cache and not recorded again.
        """
        key = (float(alpha_z), int(nfs))
        if key in self._cache:
            return self._cache[key]
        start = time.perf_counter()
        try:
            raw = self.objective(key[0], key[1])
        except _EVALUATION_FAILURES:
            value = math.inf
        else:
            value = _as_epsilon(raw)
        self._record(key, value, stage, time.perf_counter() - start)
        return value

    def value_and_grad(self, alpha_z: float, nfs: int, stage: str) -> tuple[float, float]:
        """Epsilon and d epsilon / d alpha_z [s] at (alpha_z, nfs), recorded under ``stage``.

        Raises:
            ObjectiveError: the objective has no ``value_and_grad``.
        """
        method: Callable[..., Any] | None = getattr(self.objective, "value_and_grad", None)
        if method is None:
            raise ObjectiveError("the objective has no value_and_grad(alpha_z, nfs)")
        key = (float(alpha_z), int(nfs))
        start = time.perf_counter()
        try:
            raw_value, raw_grad = method(key[0], key[1])
        except _EVALUATION_FAILURES:
            value, grad = math.inf, math.nan
        else:
            value, grad = _as_epsilon(raw_value), _as_number(raw_grad, "d epsilon / d alpha_z")
        if key not in self._cache:
            self._record(key, value, stage, time.perf_counter() - start)
        else:  # the value was known, the gradient was not: charge its time to the first record
            self._seconds[self._index[key]] += time.perf_counter() - start
        return value, grad

    @property
    def has_gradient(self) -> bool:
        """Whether the objective offers ``value_and_grad``."""
        return callable(getattr(self.objective, "value_and_grad", None))

    def best(self) -> tuple[float, int, float]:
        """``(alpha_z, nfs, epsilon)`` of the least epsilon recorded (the first one on ties).

        Raises:
            ObjectiveError: nothing recorded, or every evaluation failed.
        """
        finite = [i for i, e in enumerate(self._eps) if math.isfinite(e)]
        if not finite:
            raise ObjectiveError(
                f"the objective failed at all {len(self._eps)} evaluated (alpha_z, nfs) pairs; "
                "check the demonstration and the bounds"
            )
        i = min(finite, key=lambda j: self._eps[j])
        return self._alpha[i], self._nfs[i], self._eps[i]

    def history(self) -> History:
        """Every evaluation so far, in order."""
        return History(
            alpha_z=np.asarray(self._alpha, dtype=np.float64),
            nfs=np.asarray(self._nfs, dtype=np.int64),
            epsilon=np.asarray(self._eps, dtype=np.float64),
            stage=np.asarray(self._stage, dtype=np.str_),
            seconds=np.asarray(self._seconds, dtype=np.float64),
        )

    def _record(self, key: tuple[float, int], value: float, stage: str, seconds: float) -> None:
        self._index[key] = len(self._eps)
        self._seconds.append(float(seconds))
        self._cache[key] = value
        self._alpha.append(key[0])
        self._nfs.append(key[1])
        self._eps.append(value)
        self._stage.append(stage)


def _as_number(raw: object, what: str) -> float:
    try:
        return float(raw)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise ObjectiveError(f"the objective must return a number for {what}, got {raw!r}") from exc


def _as_epsilon(raw: object) -> float:
    value = _as_number(raw, "epsilon")
    if math.isnan(value):
        return math.inf  # a diverged or broken model: unusable, but the search goes on
    if value < 0.0:
        raise ObjectiveError(
            f"epsilon is a sum of absolute deviations, >= 0; the objective gave {value!r}"
        )
    return value
