r"""Step fitted DMPs one control step at a time, with goals, amplitudes and timing that may change.

The executor integrates the same exact discretisation as the batch rollout
(:mod:`toolbox.execution.transition`), so that stepping with nothing changed reproduces
``rollout`` to rounding. What may change while it runs, and how it stays smooth:

- **goal** (:meth:`Executor.set_goal`) and **amplitude** (:meth:`Executor.set_amplitude`):
  the new value is a target that the goal actually used follows through a first-order filter,
  :math:`\tau \dot g = \alpha_g (g_{target} - g)` (Ijspeert et al. 2013, Sec. 3.3), so the
  spring's pull and the forcing term's scale (:math:`g - y_0` for a discrete DMP, Eq. 3) move
  continuously: position, velocity and acceleration have no jump. The default
  :math:`\alpha_g = \alpha_z / 2` is Ijspeert's.
- **duration** (:meth:`Executor.set_duration`): tau changes at once, the phase keeps its value
  and :math:`v = \tau \dot y` is rescaled, so position and velocity are continuous (the
  acceleration may jump).
- **phase stopping** (``step(dt, error=e)``): the phase advances at the rate
  :math:`1 / (1 + \alpha_e \lVert e \rVert^2)` (Ijspeert et al. 2013, Eq. 3.3), so the movement
  waits for a robot that lags behind.
- **coupling** (``coupling=`` or :attr:`Executor.coupling`): a callable ``c(t, y, yd)`` whose
  result [units/s^2], shape (D,), is added to the acceleration, held over the control step (for
  example :class:`~toolbox.execution.obstacles.ObstacleAvoidance`).

The forcing terms depend on the phase only: while the phase advances at one rate they are
computed ahead for a block of steps (:mod:`toolbox.execution.forcing`), and a step is a handful
of array operations on (D,) vectors and one (2D, 4D) matrix product. Phase stopping with a
non-zero error changes the rate at every step; the forcing terms are then evaluated for that
step only, which costs more.

After ``done`` (the phase has reached the end of the duration) stepping may go on: a discrete
dimension holds its goal (its forcing term has faded and the spring settles on the goal), a
rhythmic one keeps oscillating about its anchor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dmp._checks import check_factor, check_positive, require_fitted
from ..dmp.primitive import Primitive
from ..exceptions import InvalidParameterError, NamesMismatchError
from .exceptions import CouplingError, ExecutionError, InvalidStepError
from .forcing import BandedForcing
from .orientation import QUATERNION_COLUMNS, OrientationStepper, quaternion_rates
from .transition import StepMatrices, step_matrices

__all__ = ["DEFAULT_PHASE_STOPPING_GAIN", "Coupling", "Executor"]

#: alpha_e of phase stopping [1/units^2]: a tracking error of 1 cm halves the phase rate.
DEFAULT_PHASE_STOPPING_GAIN = 1e4
#: Steps whose forcing terms are computed ahead while the phase rate stays the same.
BLOCK = 64
#: A coupling term: ``coupling(t, y, yd) -> acceleration (D,)``.
Coupling = Callable[[float, NDArray[np.float64], NDArray[np.float64]], ArrayLike]


def _per_dimension(
    values: Mapping[str, Any] | None, names: tuple[str, ...], what: str
) -> dict[str, float]:
    if values is None:
        return {}
    if not isinstance(values, Mapping):
        raise InvalidParameterError(
            f"{what} must be a mapping from dimension name to a number, got {type(values).__name__}"
        )
    unknown = [k for k in values if k not in names]
    if unknown:
        raise NamesMismatchError(
            f"{what} names unknown dimensions {unknown}; the dimensions are {list(names)}"
        )
    return {k: check_factor(v, f"{what}[{k!r}]") for k, v in values.items()}


def _check_dt(dt: Any) -> float:
    if isinstance(dt, bool) or not isinstance(dt, int | float | np.floating | np.integer):
        raise InvalidStepError(f"dt must be a positive number of seconds, got {dt!r}")
    value = float(dt)
    if not (value > 0.0 and math.isfinite(value)):
        raise InvalidStepError(f"dt must be finite and > 0 [s], got {dt!r}")
    return value


class Executor:
    """Online execution of fitted DMPs (see the module docstring for what may change and how).

    Args:
        models: fitted :class:`~toolbox.dmp.DiscreteDMP` / :class:`~toolbox.dmp.RhythmicDMP`,
            one per dimension, fitted on the same time base; their names (``name_``) are the
            column names and must differ.
        goal: new goal (anchor, if rhythmic) per dimension name, as in ``rollout``.
        start: new start per dimension name.
        amplitude: factor on the forcing term's scale per dimension name (1 = as fitted).
        duration: the movement's duration [s] (temporal scaling of every dimension).
        goal_gain: alpha_g of the goal filter, one number for every dimension (None: alpha_z / 2
            of each).
        phase_stopping_gain: alpha_e of phase stopping [1/units^2], >= 0.
        coupling: an acceleration term ``c(t, y, yd) -> (D,)`` [units/s^2] on the scalar
            dimensions (:attr:`scalar_names`), or None.
        orientation: the stepper of the skill's quaternion DMP (its columns are ``qw, qx, qy,
            qz``; its goal is set with the key ``"q"``), or None; see
            :mod:`toolbox.execution.orientation`.
        columns: the order of the output columns (the skill's), a permutation of the models'
            names and, with an orientation, the quaternion columns; default: models first.

    Attributes:
        names: the column names (D,), the order of :meth:`step`'s result.
        scalar_names: the models' names, the columns the coupling term sees.
        coupling: the coupling term (may be replaced between steps).

    Raises:
        NotFittedError: a model is not fitted. NamesMismatchError: duplicate names, or an
            override for an unknown dimension. InvalidParameterError: a non-finite override, a
            duration or gain out of range, or models fitted on different durations.
    """

    def __init__(
        self,
        models: Sequence[Primitive],
        *,
        goal: Mapping[str, float] | None = None,
        start: Mapping[str, float] | None = None,
        amplitude: Mapping[str, float] | None = None,
        duration: float | None = None,
        goal_gain: float | None = None,
        phase_stopping_gain: float = DEFAULT_PHASE_STOPPING_GAIN,
        coupling: Coupling | None = None,
        orientation: OrientationStepper | None = None,
        columns: Sequence[str] | None = None,
    ) -> None:
        models = list(models)
        if not models or not all(isinstance(m, Primitive) for m in models):
            raise InvalidParameterError(
                "models must be a non-empty sequence of DiscreteDMP / RhythmicDMP"
            )
        for m in models:
            require_fitted(m)
        self.names = tuple(m.name_ for m in models)
        if len(set(self.names)) != len(self.names):
            raise NamesMismatchError(f"the models' names must differ, got {list(self.names)}")
        self.scalar_names = self.names
        self._orientation = orientation
        self._columns(columns)
        durations = np.array([m.duration_ for m in models])  # type: ignore[attr-defined]
        if np.ptp(durations) > 1e-9 * durations.max():
            raise InvalidParameterError(
                f"the models must be fitted on one time base; their durations differ: "
                f"{dict(zip(self.names, durations.tolist(), strict=True))} s"
            )
        goals = _per_dimension(goal, self.scalar_names, "goal")
        starts = _per_dimension(start, self.scalar_names, "start")
        amps = _per_dimension(amplitude, self.scalar_names, "amplitude")
        gain = float(phase_stopping_gain)
        if not (gain >= 0.0 and math.isfinite(gain)):
            raise InvalidParameterError(
                f"phase_stopping_gain must be finite and >= 0, got {phase_stopping_gain!r}"
            )
        self._models = models
        self._stop_gain = gain
        self.coupling = coupling
        self._fitted_duration = float(durations.max())
        self._duration = (
            self._fitted_duration if duration is None else check_positive(duration, "duration")
        )
        d = len(models)
        self._d = d
        alpha = np.array([m.alpha_z for m in models])
        self._alpha, self._ab = alpha, alpha * alpha / 4.0
        if goal_gain is None:
            self._alpha_g = alpha / 2.0
        else:
            self._alpha_g = np.full(d, check_positive(goal_gain, "goal_gain"))
        # per-model fitted constants
        tau_fit, u_per_p, s_fit, mg, cs = (np.empty(d) for _ in range(5))
        y_start, v_start, g0, a0 = (np.empty(d) for _ in range(4))
        for i, m in enumerate(models):
            name = m.name_
            prob = m.problem(goals.get(name), starts.get(name), amps.get(name), None)
            a = amps.get(name, 1.0)
            if m.pattern == "discrete":
                tau_fit[i], s_fit[i] = m.duration_, m.scale_  # type: ignore[attr-defined]
                goal_scaled = m.scaling_ == "goal"  # type: ignore[attr-defined]
                y0 = prob.x0[0] + prob.goal
                mg[i] = 1.0 if goal_scaled else 0.0
                cs[i] = -y0 if goal_scaled else m.range_  # type: ignore[attr-defined]
            else:
                tau_fit[i], s_fit[i] = m.tau_, m.amplitude_  # type: ignore[attr-defined]
                mg[i], cs[i] = 0.0, m.amplitude_  # type: ignore[attr-defined]
            u_per_p[i] = self._fitted_duration / tau_fit[i]
            y_start[i], v_start[i] = prob.x0[0] + prob.goal, prob.x0[1]
            g0[i], a0[i] = prob.goal, a
        self._tau_fit, self._u_per_p, self._mg, self._cs = tau_fit, u_per_p, mg, cs
        self._tau = tau_fit * (self._duration / self._fitted_duration)
        self._forcing = BandedForcing(models)
        # the filtered goal and amplitude factor, and their targets
        self._ga, self._ga_target = np.concatenate([g0, a0]), np.concatenate([g0, a0])
        self._g, self._amp = self._ga[:d], self._ga[d:]
        self._g_target, self._amp_target = self._ga_target[:d], self._ga_target[d:]
        self._filtering = False
        self._deviation = 0.0  # bound on |filtered - target| while filtering
        self._tolerance = 0.0
        self._scale = a0 * (mg * g0 + cs)
        # the stacked state (y, v, w_k, w_k+1) and work buffers
        self._z = np.zeros(4 * d)
        self._z[:d], self._z[d : 2 * d] = y_start, v_start
        self._xy = self._z[: 2 * d]
        self._y, self._v = self._z[:d], self._z[d : 2 * d]
        self._w0, self._w1 = self._z[2 * d : 3 * d], self._z[3 * d :]
        self._out = np.empty(2 * d)
        self._w_pure = np.empty(d)
        self._held = np.zeros(d)  # tau^2 * coupling of the current step
        self._coupled = np.zeros(d)  # the coupling acceleration of the last step
        f0 = self._forcing.shape_at(np.zeros((1, d)))[0]
        self._w0[:] = f0 * self._scale + self._ab * self._g
        self._w1[:] = self._w0
        self._phase = 0.0  # normalised phase: 0 at the start, 1 at the end of the duration
        self._t = 0.0
        self._maps: dict[float, StepMatrices] = {}
        self._block = np.empty((0, d))
        self._block_w = np.empty((0, d))
        self._block_rate = -1.0
        self._block_p0 = 0.0
        self._row = 0
        self._u_grid = np.arange(1, BLOCK + 1, dtype=float)[:, None]

    def _columns(self, columns: Sequence[str] | None) -> None:
        """Set :attr:`names` and the positions of the scalar and quaternion columns."""
        if self._orientation is not None and not isinstance(self._orientation, OrientationStepper):
            raise InvalidParameterError(
                "orientation must be a quaternion DMP's stepper (q, velocity, acceleration, "
                f"done, step, set_goal, set_duration), got {type(self._orientation).__name__}"
            )
        quat = QUATERNION_COLUMNS if self._orientation is not None else ()
        clash = [q for q in quat if q in self.scalar_names]
        if clash:
            raise NamesMismatchError(
                f"the columns {clash} belong to the orientation; scalar models cannot use them"
            )
        default = self.scalar_names + quat
        order = default if columns is None else tuple(columns)
        if sorted(order) != sorted(default):
            raise NamesMismatchError(
                f"columns must be a permutation of {list(default)}, got {list(order)}"
            )
        self.names = order
        self._scalar_pos = np.array([order.index(n) for n in self.scalar_names], dtype=np.intp)
        self._quat_pos = np.array([order.index(n) for n in quat], dtype=np.intp)
        self._natural_order = order == default

    def _assemble(self, scalar: NDArray[np.float64], quat: ArrayLike) -> NDArray[np.float64]:
        if self._natural_order:  # scalars first, then qw..qz: one concatenation
            return np.concatenate((scalar, quat))
        out = np.empty(len(self.names))
        out[self._scalar_pos] = scalar
        out[self._quat_pos] = quat
        return out

    # --- reading ------------------------------------------------------------------------------
    @property
    def t(self) -> float:
        """Time since the start [s] (the sum of the steps)."""
        return self._t

    @property
    def phase(self) -> float:
        """Progress through the movement: 0 at the start, 1 at the end of the duration."""
        return self._phase

    @property
    def done(self) -> bool:
        """Whether the phase has reached the end of the duration (and the orientation's)."""
        scalar = self._phase >= 1.0 - 1e-12
        return scalar and (self._orientation is None or bool(self._orientation.done))

    @property
    def duration(self) -> float:
        """The current duration [s]."""
        return self._duration

    @property
    def position(self) -> NDArray[np.float64]:
        """Current positions (D,), the columns of :attr:`names`."""
        if self._orientation is None:
            return self._y.copy()
        return self._assemble(self._y, self._orientation.q)

    @property
    def velocity(self) -> NDArray[np.float64]:
        """Current velocities dy/dt (D,) [units/s] (dq/dt for the quaternion columns)."""
        v = self._v / self._tau
        if self._orientation is None:
            return v
        o = self._orientation
        return self._assemble(v, quaternion_rates(o.q, o.velocity, o.acceleration)[0])

    @property
    def acceleration(self) -> NDArray[np.float64]:
        """Current accelerations d2y/dt2 (D,) [units/s^2], the coupling term included."""
        acc = self._w_now() - self._ab * self._y - self._alpha * self._v
        acc = acc / (self._tau * self._tau) + self._coupled
        if self._orientation is None:
            return acc
        o = self._orientation
        return self._assemble(acc, quaternion_rates(o.q, o.velocity, o.acceleration)[1])

    @property
    def goals(self) -> dict[str, float]:
        """The goal targets per dimension (the filtered goal follows them)."""
        return dict(zip(self.scalar_names, self._g_target.tolist(), strict=True))

    def _w_now(self) -> NDArray[np.float64]:
        """The pure input w = f + alpha_z beta_z g at the current sample (no coupling)."""
        return self._w0

    # --- changing -----------------------------------------------------------------------------
    def set_goal(self, goal: Mapping[str, Any]) -> None:
        """Move the goal (anchor, if rhythmic) of some dimensions; the change is filtered.

        With an orientation, the key ``"q"`` sets its goal (w, x, y, z) (the stepper switches
        without a jump in orientation or angular velocity).

        Raises:
            NamesMismatchError: an unknown dimension (the message lists them).
            InvalidParameterError: a value that is not a finite number.
        """
        if self._orientation is not None and isinstance(goal, Mapping) and "q" in goal:
            goal = dict(goal)
            self._orientation.set_goal(goal.pop("q"))
        for name, value in _per_dimension(goal, self.scalar_names, "goal").items():
            self._g_target[self.names.index(name)] = value
        self._start_filter()

    def set_amplitude(self, amplitude: Mapping[str, float]) -> None:
        """Change the amplitude factor (1 = as fitted) of some dimensions; filtered as the goal.

        Raises:
            NamesMismatchError: an unknown dimension. InvalidParameterError: not finite.
        """
        for name, value in _per_dimension(amplitude, self.scalar_names, "amplitude").items():
            self._amp_target[self.names.index(name)] = value
        self._start_filter()

    def set_duration(self, duration: float) -> None:
        """Change the movement's duration [s] from now on (position and velocity stay continuous).

        Raises:
            InvalidParameterError: not a finite number > 0.
        """
        new = check_positive(duration, "duration")
        tau_new = self._tau_fit * (new / self._fitted_duration)
        self._v *= tau_new / self._tau  # keep dy/dt = v / tau
        self._tau, self._duration = tau_new, new
        self._maps.clear()
        self._block_rate = -1.0
        if self._orientation is not None:
            self._orientation.set_duration(new)

    # --- stepping -----------------------------------------------------------------------------
    def _matrices(self, dt: float) -> StepMatrices:
        maps = self._maps.get(dt)
        if maps is None:
            stretch = self._duration / self._fitted_duration
            maps = step_matrices(dt, self._alpha, self._tau, self._alpha_g, stretch)
            if len(self._maps) > 16:
                self._maps.clear()
            self._maps[dt] = maps
        return maps

    def _refill(self, rate: float, rows: int) -> None:
        """Forcing terms (unscaled) at the ends of the next ``rows`` substeps at phase ``rate``."""
        p = self._phase + rate * self._u_grid[:rows]
        self._block = self._forcing.shape_at(p * self._u_per_p)
        self._block_rate, self._block_p0, self._row = rate, self._phase, 0
        self._scaled_block()

    def _scaled_block(self) -> None:
        if not self._filtering:
            self._block_w = self._block * self._scale + self._ab * self._g

    def _start_filter(self) -> None:
        ga, target = self._ga, self._ga_target
        self._deviation = float(np.abs(ga - target).max())
        self._tolerance = 1e-15 * (1.0 + float(np.abs(target).max()))
        self._filtering = self._deviation > self._tolerance
        if not self._filtering:
            ga[:] = target
            self._rescale()

    def _rescale(self) -> None:
        np.multiply(self._mg, self._g, out=self._scale)
        self._scale += self._cs
        self._scale *= self._amp
        if not self._filtering:
            self._scaled_block()

    def _filter(self, decay: NDArray[np.float64], slowest: float) -> None:
        ga, target = self._ga, self._ga_target
        ga -= target
        ga *= decay
        ga += target
        self._deviation *= slowest
        if self._deviation <= self._tolerance:
            ga[:] = target
            self._filtering = False
        self._rescale()

    def _phase_rate(self, h: float, error: Any) -> tuple[float, bool]:
        rate = h / self._duration
        if error is None:
            return rate, False
        if type(error) is float and error >= 0.0 and error < math.inf:  # the common case, fast
            return (
                (rate, False) if error == 0.0 else (rate / (1.0 + self._stop_gain * error**2), True)
            )
        try:
            e = np.asarray(error, dtype=float)
        except (TypeError, ValueError):
            raise InvalidStepError(
                f"error must be a number or an array of {len(self.names)} numbers, got {error!r}"
            ) from None
        n = len(self.names)
        if e.ndim > 1 or (e.ndim == 1 and e.size != n) or not np.all(np.isfinite(e)):
            raise InvalidStepError(
                f"error must be a finite tracking error: one number >= 0 or {n} numbers "
                f"(one per dimension), got {error!r}"
            )
        if e.ndim == 0 and e < 0:
            raise InvalidStepError(f"error must be >= 0 when one number, got {error!r}")
        e2 = float(e @ e) if e.ndim else float(e) ** 2
        if e2 == 0.0:
            return rate, False
        return rate / (1.0 + self._stop_gain * e2), True

    def _coupling_term(self) -> None:
        coupling = self.coupling
        assert coupling is not None
        y, yd = self._y.copy(), self._v / self._tau
        try:
            raw = coupling(self._t, y, yd)
            c = np.asarray(raw, dtype=float)
        except Exception as exc:  # a user's callable: wrap whatever it raised
            raise CouplingError(f"the coupling term raised {type(exc).__name__}: {exc}") from exc
        if c.shape != (self._d,) or not np.all(np.isfinite(c)):
            raise CouplingError(
                f"the coupling term must return {self._d} finite accelerations (one per "
                f"dimension {list(self.scalar_names)}), got shape {c.shape}"
                + ("" if c.shape != (self._d,) else " with non-finite values")
            )
        self._coupled = c
        np.multiply(self._tau * self._tau, c, out=self._held)

    def step(self, dt: float, *, error: ArrayLike | None = None) -> NDArray[np.float64]:
        """Advance by one control step and return the new positions.

        Args:
            dt: the control step [s], finite and > 0 (longer steps are integrated in equal
                substeps of at most 2 ms of the fitted timing, as the batch rollout on its
                default grid; so stepping at the interval of ``rollout()`` or
                ``Skill.generalize`` reproduces it).
            error: the tracking error for phase stopping: None (no stopping), one number >= 0
                (its magnitude) or one number per column of :attr:`names`, shape (D,) [units].

        Returns:
            Positions after the step, shape (D,), the columns of :attr:`names` (a new array).

        Raises:
            InvalidStepError: dt zero, negative or not finite; a malformed error.
            CouplingError: the coupling term raised or returned a bad value.
        """
        h_dt = _check_dt(dt)
        maps = self._matrices(h_dt)
        rate, stopping = self._phase_rate(maps.h, error)
        coupled = self.coupling is not None
        if coupled:
            self._coupling_term()
        elif self._coupled.any():
            self._coupled = np.zeros(self._d)
            self._held[:] = 0.0
        z, out, w1 = self._z, self._out, self._w1
        update = maps.update
        for _ in range(maps.substeps):
            if stopping:
                self._refill(rate, 1)
            elif rate != self._block_rate or self._row >= self._block.shape[0]:
                self._refill(rate, BLOCK)
            row = self._row
            if self._filtering:
                self._filter(maps.goal_decay, maps.slowest_decay)
                np.multiply(self._block[row], self._scale, out=w1)
                w1 += self._ab * self._g
            else:
                w1[:] = self._block_w[row]
            if coupled:
                self._w_pure[:] = w1
                w1 += self._held
                self._w0 += self._held
                np.dot(update, z, out=out)
                self._xy[:] = out
                self._w0[:] = self._w_pure
            else:
                np.dot(update, z, out=out)
                self._xy[:] = out
                self._w0[:] = w1
            self._row = row + 1
            self._phase = self._block_p0 + rate * self._row
        self._t += h_dt
        if self._orientation is None:
            return self._y.copy()
        h = maps.h if not stopping else rate * self._duration  # slowed with the phase
        for _ in range(maps.substeps):  # the same substeps as the scalar part
            q = self._orientation.step(h)
        return self._assemble(self._y, q)

    def run(self, dt: float, duration: float | None = None) -> NDArray[np.float64]:
        """Step at a fixed ``dt`` until ``duration`` [s] has passed (default: until ``done``).

        Returns:
            Positions after each step, shape (n, D).

        Raises:
            InvalidStepError: a bad dt. ExecutionError: a bad duration.
        """
        h = _check_dt(dt)
        if duration is None:
            n = max(0, math.ceil((1.0 - self._phase) * self._duration / h - 1e-9))
        else:
            try:
                total = check_positive(duration, "duration")
            except InvalidParameterError as exc:
                raise ExecutionError(str(exc)) from None
            n = math.ceil(total / h - 1e-9)
        return np.array([self.step(h) for _ in range(n)]).reshape(n, len(self.names))
