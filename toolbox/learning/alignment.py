r"""Several demonstrations of one task on one time base, each dimension aligned by its pattern.

A skill has one time base (:attr:`toolbox.skill.Skill.t`), so the recordings are mapped onto a
common grid :math:`t_c = t_0 + [0, \bar D]` (:math:`\bar D` the mean duration, sampled as finely
as the densest recording), dimension by dimension:

- **discrete: time normalisation.** Recording :math:`i` of duration :math:`D_i` is read at
  :math:`t_{0,i} + (t_c - t_0) D_i / \bar D`. A DMP models a change of duration as exactly this
  uniform stretch (its :math:`\tau`), so normalising the time keeps the shape of each velocity
  profile. Dynamic time warping would align the shapes more closely, but it warps time
  non-uniformly: it changes the velocities and accelerations that epsilon (Eq. 9-12) compares,
  and it needs a reference recording whose choice biases the mean. The demonstrations of one
  task are point-to-point motions of similar speed profile, for which a uniform stretch suffices.
- **rhythmic: phase alignment.** Each recording's period :math:`P_i` is estimated
  (:func:`toolbox.dmp.period.estimate_period`) and it is read at
  :math:`t_{0,i} + \mathrm{lag}_i + (t_c - t_0) P_i / \bar P` (:math:`\bar P` the mean period),
  so that every stroke of every recording falls on the same phase; the lag (within half a period)
  is the one of the largest cross-correlation with the first recording. Recordings with fewer
  strokes than the common grid needs are continued by whole periods (the last strokes repeat),
  as the rhythmic DMP itself continues. Where no period can be estimated the dimension falls back
  to time normalisation.

The aligned recordings are what the mean, the joint fit and the spread of a skill learned from
several demonstrations are made of (:func:`toolbox.learning.learn`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..demonstration import Demonstration
from ..exceptions import InvalidParameterError, NamesMismatchError, ToolboxError

__all__ = [
    "MAX_DURATION_RATIO",
    "Aligned",
    "align_demonstrations",
    "check_demonstrations",
    "common_time",
]

#: Recordings whose durations differ by more than this factor are refused: stretched that much,
#: they are not one task performed at one speed.
MAX_DURATION_RATIO = 2.0


class Aligned(NamedTuple):
    """Demonstrations on one time base.

    Attributes:
        t: the common time base, shape (T,) [s], starting at the first recording's start.
        Y: the aligned recordings, shape (N, T, D): recording, sample, dimension.
        names: the dimension names, length D.
        periods: per dimension, the recordings' periods [s] (rhythmic) or ``None``.
    """

    t: NDArray[np.float64]
    Y: NDArray[np.float64]
    names: tuple[str, ...]
    periods: tuple[tuple[float, ...] | None, ...]

    @property
    def mean(self) -> Demonstration:
        """The mean recording, shape (T, D)."""
        return Demonstration(self.t, self.Y.mean(axis=0), self.names)

    def recording(self, i: int) -> Demonstration:
        """Aligned recording ``i``, shape (T, D)."""
        return Demonstration(self.t, self.Y[i], self.names)


def check_demonstrations(demos: object) -> tuple[Demonstration, ...]:
    """Several recordings of one task: a non-empty sequence, one column set, similar durations.

    Raises:
        InvalidParameterError: not a sequence of Demonstrations, empty, or durations differing by
            more than :data:`MAX_DURATION_RATIO`.
        NamesMismatchError: recordings with other column names (the message lists them).
    """
    if isinstance(demos, Demonstration):
        return (demos,)
    if not isinstance(demos, Sequence) or isinstance(demos, str | bytes):
        raise InvalidParameterError(
            f"learn() takes a Demonstration or a list of them, got {type(demos).__name__}"
        )
    if not demos:
        raise InvalidParameterError("learn() got an empty list; give at least one Demonstration")
    for i, d in enumerate(demos):
        if not isinstance(d, Demonstration):
            raise InvalidParameterError(
                f"learn() takes Demonstrations; item {i} is a {type(d).__name__}"
            )
    names = demos[0].names
    for i, d in enumerate(demos):
        if d.names != names:
            raise NamesMismatchError(
                f"every recording of one skill has the same columns: recording 0 has "
                f"{list(names)}, recording {i} has {list(d.names)}"
            )
    durations = [float(d.t[-1] - d.t[0]) for d in demos]
    if max(durations) > MAX_DURATION_RATIO * min(durations):
        raise InvalidParameterError(
            f"the recordings last {', '.join(f'{x:.3g}' for x in durations)} s: more than "
            f"{MAX_DURATION_RATIO:g} times apart, they are not one task at one speed; learn "
            "them as separate skills (or trim them)"
        )
    return tuple(demos)


def _period(t: NDArray[np.float64], y: NDArray[np.float64]) -> float | None:
    from ..dmp.period import estimate_period

    try:
        return float(estimate_period(t, y).period)
    except ToolboxError:
        return None


def _read(t: NDArray[np.float64], y: NDArray[np.float64], at: NDArray[np.float64]) -> NDArray:
    return np.interp(at, t, y)


def _phase_reader(
    t_rel: NDArray[np.float64], y: NDArray[np.float64], period: float, span: float, mean_p: float
) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """``y`` read at common times (from the start) [s], its period scaled to ``mean_p``.

    Beyond the recording (``span`` [s]), it is continued by whole periods.
    """

    def y_of(r: NDArray[np.float64]) -> NDArray[np.float64]:
        local = np.clip(r, 0.0, None) * period / mean_p
        over = local - span
        local = np.where(over > 0, local - period * np.ceil(over / period), local)
        return _read(t_rel, y, local)

    return y_of


def _lag(
    ref: NDArray[np.float64],
    y_of: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    base: NDArray[np.float64],
    period: float,
) -> float:
    """The shift in [-P/2, P/2] [s] of the largest cross-correlation with ``ref``."""
    lags = np.linspace(-period / 2, period / 2, 41)
    ref0 = ref - ref.mean()
    scores = []
    for lag in lags:
        y = y_of(base + lag)
        scores.append(float(np.dot(ref0, y - y.mean())))
    return float(lags[int(np.argmax(scores))])


def common_time(demos: Sequence[Demonstration]) -> NDArray[np.float64]:
    """The common time base [s], shape (T,).

    It starts at the first recording's start, spans the mean duration and is sampled as finely
    as the densest recording.
    """
    mean_d = float(np.mean([d.t[-1] - d.t[0] for d in demos]))
    dt = min(float(np.min(np.diff(d.t))) for d in demos)
    return demos[0].t[0] + np.linspace(0.0, mean_d, round(mean_d / dt) + 1)


def align_demonstrations(demos: Sequence[Demonstration], patterns: Mapping[str, str]) -> Aligned:
    """Map several recordings onto one time base, each dimension as its pattern needs.

    Args:
        demos: the recordings (same names; see :func:`check_demonstrations`), shapes (T_i, D).
        patterns: ``"discrete"`` or ``"rhythmic"`` per dimension name.

    Returns:
        The :class:`Aligned` recordings.
    """
    demos = check_demonstrations(demos)
    names = demos[0].names
    durations = np.array([d.t[-1] - d.t[0] for d in demos])
    mean_d = float(durations.mean())
    t = common_time(demos)
    rel = t - t[0]
    n = t.size
    Y = np.empty((len(demos), n, len(names)))
    periods: list[tuple[float, ...] | None] = []
    for j, name in enumerate(names):
        cols = [d.column(name) for d in demos]
        found = [_period(d.t, y) for d, y in zip(demos, cols, strict=True)]
        if patterns.get(name) == "rhythmic" and all(p is not None for p in found):
            ps = np.array(found, dtype=float)
            mean_p = float(ps.mean())
            for i, (d, y) in enumerate(zip(demos, cols, strict=True)):
                span = float(durations[i])

                y_of = _phase_reader(d.t - d.t[0], y, float(ps[i]), span, mean_p)
                lag = 0.0 if i == 0 else _lag(Y[0, :, j], y_of, rel, mean_p)
                Y[i, :, j] = y_of(rel + lag)
            periods.append(tuple(float(p) for p in ps))
        else:
            for i, (d, y) in enumerate(zip(demos, cols, strict=True)):
                Y[i, :, j] = _read(d.t - d.t[0], y, rel * durations[i] / mean_d)
            periods.append(None)
    return Aligned(t, Y, names, tuple(periods))
