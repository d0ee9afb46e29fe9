"""Time stamps of real logs: repeated stamps, and the error of a filter on non-uniform samples.

Logs of cameras, motion capture and ROS carry stamps that jitter by a few milliseconds, drop
frames, are rounded to milliseconds, or repeat (two samples written with one stamp). Jitter,
dropped frames and rounding need nothing here: :meth:`Demonstration.resample` puts the samples on
a uniform grid (the learning preprocessing does so by default). Repeated stamps are merged by
:func:`merge_repeated_stamps` (:meth:`Demonstration.from_csv` does it with a
:class:`TimeStampWarning`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError, ToolboxWarning

__all__ = ["NonUniformSamplingError", "TimeStampWarning", "merge_repeated_stamps"]


class TimeStampWarning(ToolboxWarning):
    """The time stamps of a recording were repaired (repeated stamps merged)."""


class NonUniformSamplingError(InvalidParameterError):
    """A step needs uniformly sampled data and got non-uniform time stamps.

    The message names the Python arguments; :attr:`cli_message` says the same in the console
    script's flags (the CLI prints it instead).

    Attributes:
        cli_message: the message for a user of the ``dmp-toolbox`` command.
    """

    def __init__(self, message: str, cli_message: str) -> None:
        super().__init__(message)
        self.cli_message = cli_message


def merge_repeated_stamps(
    t: NDArray[np.float64], Y: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.intp]]:
    """Merge the rows that share a time stamp into one row, their mean.

    Only runs of *equal* neighbouring stamps are merged; a stamp that goes back in time is left
    for validation to refuse.

    Args:
        t: time stamps, shape (T,) [s], non-decreasing where they repeat.
        Y: values, shape (T, D).

    Returns:
        ``(t, Y, repeated)``: the stamps without repetition, shape (T',); the values, shape
        (T', D), each merged row the mean of its group; and the indices (into the input) of the
        rows merged into the row before them, shape (T - T',).
    """
    t = np.asarray(t, dtype=float)
    Y = np.asarray(Y, dtype=float)
    if t.size < 2:
        return t, Y, np.zeros(0, np.intp)
    repeated = np.flatnonzero(np.diff(t) == 0.0) + 1
    if repeated.size == 0:
        return t, Y, repeated
    starts = np.flatnonzero(np.r_[True, np.diff(t) != 0.0])
    counts = np.diff(np.r_[starts, t.size])
    sums = np.add.reduceat(Y, starts, axis=0)
    return t[starts], sums / counts[:, None], repeated
