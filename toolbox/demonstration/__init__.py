"""Demonstrations: named, time-stamped multi-dimensional signals, their files and their filters.

The first stage of the data flow: a recording (video capture or a CSV file) becomes a
:class:`Demonstration`, which later stages smooth, resample, analyse and learn from.
"""

from .demonstration import Demonstration
from .timestamps import NonUniformSamplingError, TimeStampWarning, merge_repeated_stamps

__all__ = ["Demonstration", "NonUniformSamplingError", "TimeStampWarning", "merge_repeated_stamps"]
