"""The :class:`Demonstration`: a named, time-stamped signal Y of shape (T, D)."""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import interpolate, signal

from ..exceptions import (
    InvalidParameterError,
    NamesMismatchError,
    ShapeMismatchError,
    TooFewSamplesError,
)
from . import files
from .timestamps import NonUniformSamplingError, TimeStampWarning, merge_repeated_stamps
from .validation import as_signal, as_time, check_names

__all__ = ["Demonstration"]

#: Relative spread of the sampling steps above which a signal is not treated as uniformly sampled.
UNIFORM_TOLERANCE = 1e-3


#: Most samples :meth:`Demonstration.resample` makes (33 min at 1 kHz; 16 MB per column).
MAX_RESAMPLED = 2_000_000
#: Highest Butterworth order of :meth:`Demonstration.smooth` (higher ones are ill-conditioned).
MAX_FILTER_ORDER = 10
#: Lowest cutoff of :meth:`Demonstration.smooth` relative to the sampling rate.
MIN_CUTOFF_RATIO = 1e-5


def _read_only(arr: NDArray[np.float64], source: object) -> NDArray[np.float64]:
    """``arr`` made read-only, copied first when it is (a view of) the caller's own array.

    The demonstration's arrays are read-only; the caller's array stays writeable and a later
    change to it does not change the demonstration.
    """
    if isinstance(source, np.ndarray) and np.may_share_memory(arr, source):
        arr = arr.copy()
    arr.flags.writeable = False
    return arr


class Demonstration:
    r"""A demonstrated (or generated) movement: time stamps, values and dimension names.

    Velocity and acceleration are, unless given, second-order central finite differences on the
    (possibly non-uniform) time base with second-order one-sided differences at the ends
    (:func:`numpy.gradient` with ``edge_order=2``):
    :math:`\dot y_k \approx (y_{k+1} - y_{k-1}) / (t_{k+1} - t_{k-1})` on a uniform grid. Smooth and
    resample a noisy recording first (:meth:`smooth`, :meth:`resample`): differences amplify noise.

    Args:
        t: time stamps, shape (T,), strictly increasing [s].
        Y: positions, shape (T, D) or (T,) [m or rad].
        names: one name per column; defaults to ``("y",)`` or ``("y0", "y1", ...)``.
        Yd: velocities, shape like ``Y``, when known exactly (a DMP rollout); else differentiated.
        Ydd: accelerations, shape like ``Y``, when known exactly; else differentiated.

    Raises:
        DemonstrationError: (a subclass of it) NaN or inf, fewer than 2 samples, time not strictly
            increasing, shapes that disagree, names not matching the columns.
    """

    __slots__ = ("_Y", "_Yd", "_Ydd", "_names", "_t")

    def __init__(
        self,
        t: ArrayLike,
        Y: ArrayLike,
        names: Sequence[str] | None = None,
        *,
        Yd: ArrayLike | None = None,
        Ydd: ArrayLike | None = None,
    ) -> None:
        self._t = _read_only(as_time(t), t)
        self._Y = _read_only(as_signal(Y, self._t.size, what="Y"), Y)
        self._names = check_names(names, self._Y.shape[1])
        self._Yd = None if Yd is None else _read_only(self._matching(Yd, "Yd"), Yd)
        self._Ydd = None if Ydd is None else _read_only(self._matching(Ydd, "Ydd"), Ydd)

    def _matching(self, value: ArrayLike, what: str) -> NDArray[np.float64]:
        arr = as_signal(value, self._t.size, what=what)
        if arr.shape != self._Y.shape:
            raise ShapeMismatchError(
                f"{what} has shape {arr.shape}; it must match Y, {self._Y.shape}"
            )
        return arr

    # --- data ---------------------------------------------------------------------------------
    @property
    def t(self) -> NDArray[np.float64]:
        """Time stamps, shape (T,) [s] (read-only)."""
        return self._t

    @property
    def Y(self) -> NDArray[np.float64]:
        """Positions, shape (T, D) (read-only)."""
        return self._Y

    @property
    def names(self) -> tuple[str, ...]:
        """Dimension names, one per column of :attr:`Y`."""
        return self._names

    @property
    def Yd(self) -> NDArray[np.float64]:
        """Velocities, shape (T, D) [unit/s]: given, or differentiated (see the class docstring)."""
        if self._Yd is None:
            yd = self._gradient(self._Y)
            yd.flags.writeable = False
            self._Yd = yd
        return self._Yd

    @property
    def Ydd(self) -> NDArray[np.float64]:
        """Accelerations, shape (T, D) [unit/s^2]: given, or differentiated from :attr:`Yd`."""
        if self._Ydd is None:
            ydd = self._gradient(self.Yd)
            ydd.flags.writeable = False
            self._Ydd = ydd
        return self._Ydd

    def _gradient(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        if self._t.size < 3:
            raise TooFewSamplesError("derivatives need at least 3 samples")
        return np.gradient(values, self._t, axis=0, edge_order=2)

    @property
    def n_samples(self) -> int:
        """T, the number of samples."""
        return int(self._t.size)

    @property
    def n_dims(self) -> int:
        """D, the number of dimensions."""
        return int(self._Y.shape[1])

    @property
    def duration(self) -> float:
        """``t[-1] - t[0]`` [s]."""
        return float(self._t[-1] - self._t[0])

    @property
    def rate_hz(self) -> float:
        """Mean sampling rate [Hz]."""
        return (self.n_samples - 1) / self.duration

    @property
    def is_uniform(self) -> bool:
        """Whether the sampling steps agree within :data:`UNIFORM_TOLERANCE` (relative)."""
        steps = np.diff(self._t)
        return bool(np.ptp(steps) <= UNIFORM_TOLERANCE * steps.mean())

    def __len__(self) -> int:
        return self.n_samples

    def __repr__(self) -> str:
        return (
            f"Demonstration(T={self.n_samples}, names={list(self._names)}, "
            f"duration={self.duration:.3g} s, rate={self.rate_hz:.4g} Hz)"
        )

    def index(self, name: str) -> int:
        """Column of the dimension ``name``.

        Raises:
            NamesMismatchError: no such dimension; the message lists the valid names.
        """
        try:
            return self._names.index(name)
        except ValueError:
            raise NamesMismatchError(
                f"no dimension named {name!r}; valid names: {list(self._names)}"
            ) from None

    def column(self, name: str) -> NDArray[np.float64]:
        """Positions of one dimension, shape (T,)."""
        return self._Y[:, self.index(name)]

    def select(self, names: Iterable[str]) -> Demonstration:
        """A demonstration with only the named dimensions, in the given order."""
        cols = [self.index(n) for n in names]
        return Demonstration(
            self._t,
            self._Y[:, cols],
            tuple(self._names[c] for c in cols),
            Yd=None if self._Yd is None else self._Yd[:, cols],
            Ydd=None if self._Ydd is None else self._Ydd[:, cols],
        )

    def with_time(self, t: ArrayLike) -> Demonstration:
        """The same values on new time stamps (for example shifted to start at zero)."""
        return Demonstration(t, self._Y, self._names)

    # --- filters --------------------------------------------------------------------------------
    def smooth(self, cutoff_hz: float, order: int = 2) -> Demonstration:
        """Zero-phase Butterworth low-pass filter, the paper's preprocessing (its Sec. III).

        :func:`scipy.signal.butter` designs the filter (second-order sections) and
        :func:`scipy.signal.sosfiltfilt` runs it forwards and backwards, so there is no lag; the
        effective order doubles.

        Args:
            cutoff_hz: -3 dB frequency of one pass [Hz], below the Nyquist frequency.
            order: filter order (the paper: 2).

        Returns:
            A new demonstration (velocities and accelerations are differentiated anew).

        Raises:
            InvalidParameterError: cutoff not in (0, Nyquist), order < 1, non-uniform sampling.
            TooFewSamplesError: too short for the filter's edge padding.
        """
        rate = self.rate_hz
        if not isinstance(order, int | np.integer) or not 1 <= order <= MAX_FILTER_ORDER:
            raise InvalidParameterError(
                f"order must be an integer in [1, {MAX_FILTER_ORDER}], got {order!r}"
            )
        if not np.isfinite(cutoff_hz) or not MIN_CUTOFF_RATIO * rate <= cutoff_hz < rate / 2:
            raise InvalidParameterError(
                f"cutoff_hz must lie in [{MIN_CUTOFF_RATIO * rate:g}, {rate / 2:g}) Hz (up to the "
                f"Nyquist frequency of {rate:g} Hz sampling), got {cutoff_hz!r}"
            )
        if not self.is_uniform:
            raise NonUniformSamplingError(
                "smooth() needs uniformly sampled data; call resample(rate_hz) first",
                "the filter needs uniformly sampled data; learn with the default preprocessing "
                "(which resamples) or with --no-preprocess",
            )
        sos = signal.butter(int(order), cutoff_hz, btype="low", fs=rate, output="sos")
        padlen = 3 * (2 * len(sos) + 1)
        if self.n_samples <= padlen:
            raise TooFewSamplesError(
                f"smooth() with order {order} needs more than {padlen} samples, "
                f"got {self.n_samples}"
            )
        Y = signal.sosfiltfilt(sos, self._Y, axis=0, padlen=padlen)
        return Demonstration(self._t, Y, self._names)

    def resample(self, rate_hz: float) -> Demonstration:
        """Interpolate onto a uniform grid with a cubic spline (the paper: 30 Hz -> 1 kHz).

        The grid is uniform by construction: it starts at ``t[0]`` and steps by exactly
        ``1 / rate_hz`` to the last step at or before ``t[-1]`` (a last partial step, less than
        ``1 / rate_hz``, is left out). Jittered, dropped-frame and millisecond-rounded stamps all
        resample onto such a grid. Uses :func:`scipy.interpolate.make_interp_spline`
        (not-a-knot cubic).

        Args:
            rate_hz: new sampling rate [Hz], positive.

        Returns:
            A new demonstration on the uniform grid.

        Raises:
            InvalidParameterError: non-positive or non-finite rate, or a grid over
                :data:`MAX_RESAMPLED` samples.
            TooFewSamplesError: fewer than 4 samples (a cubic spline needs 4).
        """
        if not np.isfinite(rate_hz) or rate_hz <= 0:
            raise InvalidParameterError(f"rate_hz must be positive, got {rate_hz!r}")
        if self.n_samples < 4:
            raise TooFewSamplesError(f"resample() needs at least 4 samples, got {self.n_samples}")
        n = int(np.floor(min(self.duration * rate_hz, 1e18) + 1e-9)) + 1
        if n > MAX_RESAMPLED:
            raise InvalidParameterError(
                f"resampling {self.duration:g} s to {rate_hz:g} Hz makes {n} samples; at most "
                f"{MAX_RESAMPLED} are made"
            )
        t_new = self._t[0] + np.arange(n) / rate_hz
        spline = interpolate.make_interp_spline(self._t, self._Y, k=3, axis=0)
        return Demonstration(t_new, spline(t_new), self._names)

    # --- files ----------------------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path: str | os.PathLike[str]) -> Demonstration:
        """Read a CSV file whose header row is ``t,<name>,<name>...`` (``#`` starts a comment).

        Rows that repeat a time stamp (a logger that wrote two samples with one stamp) are
        merged into their mean, with a :class:`~toolbox.demonstration.timestamps.TimeStampWarning`
        that lists them. Jittered, rounded or dropped-frame stamps are read as they are.

        Raises:
            FileFormatError: missing, empty or malformed file.
            DemonstrationError: the values fail validation (NaN, time going back...).
        """
        t, Y, names = files.read_csv(path)
        if t.size >= 2 and np.all(np.isfinite(t)):
            t, Y, repeated = merge_repeated_stamps(t, Y)
            if repeated.size:
                rows = ", ".join(str(int(k) + 2) for k in repeated[:5])  # +2: header, 1-based
                more = f" and {repeated.size - 5} more" if repeated.size > 5 else ""
                warnings.warn(
                    f"{path}: {repeated.size} row(s) repeat the time stamp of the row before "
                    f"(line(s) {rows}{more}); each group was merged into its mean",
                    TimeStampWarning,
                    stacklevel=2,
                )
        return cls(t, Y, names)

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``t,<names>`` rows at full float precision, atomically."""
        files.write_csv(path, self._t, self._Y, self._names)

    @classmethod
    def from_npz(cls, path: str | os.PathLike[str]) -> Demonstration:
        """Read a file written by :meth:`to_npz` (arrays ``t``, ``Y``, ``names``; no pickle)."""
        t, Y, names = files.read_npz(path)
        return cls(t, Y, names)

    def to_npz(self, path: str | os.PathLike[str]) -> None:
        """Write arrays ``t``, ``Y`` and ``names`` to a compressed NPZ file, atomically."""
        files.write_npz(path, self._t, self._Y, self._names)

    def to_dict(self) -> dict[str, Any]:
        """Plain lists, for JSON."""
        return {"t": self._t.tolist(), "Y": self._Y.tolist(), "names": list(self._names)}
