r"""Recognition of movements by their DMP weights: the cosine similarity of Eq. 13.

.. math:: r_{ab} = \frac{\mathbf{w}_a^T \mathbf{w}_b}{|\mathbf{w}_a|\,|\mathbf{w}_b|}

Topologically similar trajectories are fitted by similar weight vectors (Ijspeert et al. 2013), so
:math:`r_{ab}` near 1 means "the same kind of movement".
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..exceptions import InvalidParameterError, NonFiniteError, ShapeMismatchError

__all__ = ["ZeroWeightsError", "weight_similarity"]


class ZeroWeightsError(InvalidParameterError):
    """A weight vector is zero, so its direction (and the cosine similarity) is undefined."""


def _as_vector(w: ArrayLike, name: str) -> np.ndarray:
    try:
        arr = np.asarray(w, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ShapeMismatchError(f"{name} must be a numeric vector: {exc}") from exc
    if arr.ndim != 1:
        raise ShapeMismatchError(f"{name} must be one-dimensional (nfs,), got shape {arr.shape}")
    if arr.size == 0:
        raise ShapeMismatchError(f"{name} is empty; a weight vector needs at least one weight")
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{name} holds NaN or infinite weights; all must be finite")
    return arr


def weight_similarity(w_a: ArrayLike, w_b: ArrayLike) -> float:
    """Cosine similarity of two DMP weight vectors (Eq. 13).

    Args:
        w_a: weights of the first trajectory, shape (nfs,).
        w_b: weights of the second trajectory, shape (nfs,) (the same number of basis functions).

    Returns:
        :math:`r_{ab}` in [-1, 1]; 1 for parallel weight vectors.

    Raises:
        ShapeMismatchError: a vector is not one-dimensional, is empty, or the lengths differ.
        NonFiniteError: NaN or inf among the weights.
        ZeroWeightsError: a vector is zero (within 1e-300), so no direction can be compared.
    """
    a = _as_vector(w_a, "w_a")
    b = _as_vector(w_b, "w_b")
    if a.size != b.size:
        raise ShapeMismatchError(
            f"w_a has {a.size} weights and w_b {b.size}; recognition compares weight vectors of "
            "models with the same number of basis functions"
        )
    # scale first so that huge or tiny weights neither overflow nor underflow
    na_inf, nb_inf = float(np.max(np.abs(a))), float(np.max(np.abs(b)))
    for name, norm in (("w_a", na_inf), ("w_b", nb_inf)):
        if norm <= 1e-300:
            raise ZeroWeightsError(
                f"{name} is a zero vector; the cosine similarity needs non-zero weights"
            )
    a, b = a / na_inf, b / nb_inf
    r = float(a @ b) / (float(np.linalg.norm(a)) * float(np.linalg.norm(b)))
    return float(np.clip(r, -1.0, 1.0))
