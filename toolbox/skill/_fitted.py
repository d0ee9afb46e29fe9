"""What a skill's dimension and its orientation do alike with the fitted model they hold."""

from __future__ import annotations

import copy
from typing import Any, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..dmp._checks import require_fitted

__all__ = ["fitted_value", "own_copy", "read_only_history"]


class _Fitted(Protocol):
    weights_: NDArray[np.float64] | None
    t_: NDArray[np.float64] | None


_M = TypeVar("_M", bound=_Fitted)


def own_copy(dmp: _M) -> _M:
    """The skill's own copy of a fitted model: refitting the given model changes nothing.

    Raises:
        NotFittedError: ``dmp`` is not fitted.
    """
    require_fitted(dmp)
    own = copy.copy(dmp)
    own.weights_ = np.array(dmp.weights_, dtype=np.float64)
    own.t_ = np.array(dmp.t_, dtype=np.float64)
    return own


def read_only_history(history: Any) -> NDArray[np.float64]:
    """A BO history as a read-only array of shape (n, 3): ``alpha_z, nfs, epsilon`` rows."""
    h = np.array(history, dtype=np.float64).reshape(-1, 3)
    h.flags.writeable = False
    return h


def fitted_value(dmp: object, key: str) -> float | None:
    """The model's fitted ``<key>_`` as a float, or ``None`` if the model has none."""
    value = getattr(dmp, f"{key}_", None)
    return None if value is None else float(value)
