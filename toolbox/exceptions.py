"""One exception hierarchy for the whole toolbox, and a parallel one of warnings.

Every bad input a user can give raises a subclass of :class:`ToolboxError` whose message says
what was wrong and what is accepted. Where callers would expect a builtin (``ValueError``...),
the class also inherits from it, so ``except ValueError`` keeps working.

Subpackages add their own children (for example ``toolbox.capture``), always below these classes.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "CaptureError",
    "ConstantSignalError",
    "DemonstrationError",
    "FileFormatError",
    "InvalidParameterError",
    "NamesMismatchError",
    "NonFiniteError",
    "NotFittedError",
    "PatternAmbiguityWarning",
    "PatternVoteError",
    "RobotError",
    "ShapeMismatchError",
    "SkillFileError",
    "TimeNotIncreasingError",
    "TooFewSamplesError",
    "ToolboxError",
    "ToolboxWarning",
    "UnreachableError",
]


class ToolboxError(Exception):
    """Base class of every error the toolbox raises on purpose."""


# --- demonstrations and signals -------------------------------------------------------------------
class DemonstrationError(ToolboxError, ValueError):
    """A time series cannot be used as given."""


class NonFiniteError(DemonstrationError):
    """The data hold NaN or infinite values."""


class TimeNotIncreasingError(DemonstrationError):
    """The time stamps are not strictly increasing."""


class ShapeMismatchError(DemonstrationError):
    """Arrays whose shapes must agree do not."""


class NamesMismatchError(DemonstrationError):
    """The dimension names do not match the data's columns."""


class TooFewSamplesError(DemonstrationError):
    """Fewer samples than the operation needs."""


class ConstantSignalError(DemonstrationError):
    """The signal is constant where a model needs it to move."""


class PatternVoteError(DemonstrationError):
    """Several recordings of one skill disagree evenly on a dimension's pattern."""


# --- models ---------------------------------------------------------------------------------------
class InvalidParameterError(ToolboxError, ValueError):
    """A model or algorithm parameter is out of its accepted range."""


class NotFittedError(ToolboxError, AttributeError):
    """A model was used before ``fit`` was called."""


# --- files ----------------------------------------------------------------------------------------
class FileFormatError(ToolboxError, ValueError):
    """A file is missing, empty, truncated or malformed."""


class SkillFileError(FileFormatError):
    """A skill or library file cannot be loaded safely."""


# --- capture and robots ---------------------------------------------------------------------------
class CaptureError(ToolboxError):
    """A video cannot be turned into a demonstration."""


class RobotError(ToolboxError):
    """A robot model, configuration or trajectory cannot be used."""


class UnreachableError(RobotError):
    """Some samples of a Cartesian trajectory are out of the robot's reach.

    Attributes:
        samples: indices of the unreachable samples.
        distances: for each of them, the remaining position error of the best IK solution [m].
        configurations: for each of them, that solution's joint positions [rad] (or empty).
        velocity_limited: for each of them, whether the joint velocity limits clipped the step.
    """

    def __init__(
        self,
        message: str,
        samples: Sequence[int],
        distances: Sequence[float],
        *,
        configurations: Sequence[Sequence[float]] = (),
        velocity_limited: Sequence[bool] = (),
    ) -> None:
        super().__init__(message)
        self.samples = list(samples)
        self.distances = list(distances)
        self.configurations = [list(q) for q in configurations]
        self.velocity_limited = list(velocity_limited)


# --- warnings -------------------------------------------------------------------------------------
class ToolboxWarning(UserWarning):
    """Base class of the toolbox's warnings (soft failures)."""


class PatternAmbiguityWarning(ToolboxWarning):
    """The discrete / rhythmic decision was close to its threshold."""
