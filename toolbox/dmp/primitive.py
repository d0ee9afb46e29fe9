"""What the discrete and rhythmic DMPs share: parameters, fitting data, rollout plumbing."""

from __future__ import annotations

from typing import Any, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..demonstration import Demonstration
from . import integration
from ._checks import (
    check_factor,
    check_fit_data,
    check_positive,
    require_fitted,
)
from ._parameters import ModelParameters
from .basis import BandedBasis, normalized_forcing
from .regression import RIDGE, fit_weights
from .rollout import Rollout
from .state import check_weights

__all__ = ["Primitive", "Problem"]


class Problem:
    """The numbers a rollout needs, whichever the pattern (what ``fit`` learned, plus overrides).

    Attributes:
        tau: time constant [s]. goal: g (anchor if rhythmic). x0: ``(y0 - g, v0)``.
        scale: the forcing term's factor (``g - y0`` or the range, discrete; ``r``, rhythmic).
    """

    __slots__ = ("goal", "scale", "tau", "x0")

    def __init__(self, tau: float, goal: float, x0: tuple[float, float], scale: float) -> None:
        self.tau, self.goal, self.x0, self.scale = tau, goal, x0, scale


class Primitive(ModelParameters):
    """Base of :class:`DiscreteDMP` and :class:`RhythmicDMP` (not public)."""

    def __init__(
        self,
        alpha_z: float = 25.0,
        nfs: int = 50,
        *,
        regression: str = "lwr",
        ridge: float = RIDGE,
        substeps: int | None = None,
    ) -> None:
        super().__init__(alpha_z, nfs, regression=regression, ridge=ridge, substeps=substeps)
        self.name_: str = "y"
        self._basis_cache: tuple[tuple[float, ...], NDArray[np.float64], BandedBasis] | None = None
        #: The data of the last fit: t, y, dy/dt, d2y/dt2, each (T,) (epsilon on it reuses them).
        self.fit_data_: tuple[NDArray[np.float64], ...] | None = None

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(alpha_z={self.alpha_z:g}, nfs={self.nfs}, "
            f"regression={self.regression!r})"
        )

    # --- hooks the subclasses provide ---------------------------------------------------------
    def basis(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> BandedBasis:
        """Basis values at times ``t_rel`` since the start, for time constant ``tau``."""
        raise NotImplementedError

    def xi(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> NDArray[np.float64]:
        """The forcing term's phase factor (s for discrete, 1 for rhythmic), shape (T,)."""
        raise NotImplementedError

    def _problem(
        self, goal: float | None, start: float | None, amplitude: float, duration: float | None
    ) -> Problem:
        """:meth:`problem` for checked overrides (None: as fitted; ``amplitude`` a factor)."""
        raise NotImplementedError

    def cached_basis(self, t_rel: NDArray[np.float64], tau: float, alpha_z: float) -> BandedBasis:
        """:meth:`basis`, remembering the last result (a rollout on the fitting grid reuses it)."""
        key = (tau, alpha_z, float(self.nfs), float(t_rel.size), float(t_rel[-1]))
        hit = self._basis_cache
        if hit is not None and hit[0] == key and np.array_equal(hit[1], t_rel):
            return hit[2]
        basis = self.basis(t_rel, tau, alpha_z)
        self._basis_cache = (key, t_rel, basis)
        return basis

    def problem(
        self,
        goal: float | None = None,
        start: float | None = None,
        amplitude: float | None = None,
        duration: float | None = None,
    ) -> Problem:
        """The rollout's numbers for the given overrides (see the model's ``rollout``).

        Raises:
            NotFittedError: before ``fit``. InvalidParameterError: non-finite overrides or a
                non-positive duration.
        """
        require_fitted(self)
        return self._problem(
            None if goal is None else check_factor(goal, "goal"),
            None if start is None else check_factor(start, "start"),
            1.0 if amplitude is None else check_factor(amplitude, "amplitude"),
            None if duration is None else check_positive(duration, "duration"),
        )

    # --- fitting ------------------------------------------------------------------------------
    def _prepare(self, t: ArrayLike, y: ArrayLike, name: str | None) -> tuple[Any, ...]:
        tt, yy = check_fit_data(t, y)
        demo = Demonstration(tt, yy, None if name is None else (name,))
        self.name_ = demo.names[0]
        self._set_time_base(tt)
        self.fit_data_ = (tt, yy, demo.Yd[:, 0], demo.Ydd[:, 0])
        return self.fit_data_

    @staticmethod
    def target_terms(
        tau: float, goal: float, y: NDArray[np.float64], yd: NDArray[np.float64], ydd: Any
    ) -> NDArray[np.float64]:
        """Forcing-term target as ``F0 + alpha_z F1 + alpha_z^2 F2``: returns (F0, F1, F2), (3, T).

        From Eq. 1-2, ``f = tau^2 ydd - alpha_z (beta_z (g - y) - tau yd)`` with beta_z = alpha_z/4.
        """
        return np.stack([tau**2 * ydd, tau * yd, -(goal - y) / 4.0])

    def _fit_weights(
        self,
        t: NDArray[np.float64],
        y: NDArray[np.float64],
        yd: NDArray[np.float64],
        ydd: NDArray[np.float64],
        problem: Problem,
    ) -> NDArray[np.float64]:
        a = self.alpha_z
        f0, f1, f2 = self.target_terms(problem.tau, problem.goal, y, yd, ydd)
        t_rel = t - t[0]
        xi = self.xi(t_rel, problem.tau, a) * problem.scale
        basis = self.cached_basis(t_rel, problem.tau, a)
        weights = fit_weights(
            basis, xi, f0 + a * f1 + a * a * f2, regression=self.regression, ridge=self.ridge
        )
        # the loader's bound, so that the state of every fit loads (toolbox.dmp.state)
        return check_weights(weights, self.pattern, a, f"DMP fit of {self.name_!r}: 'weights'")

    # --- state ---------------------------------------------------------------------------------
    def _derive(self) -> None:
        """Set the attributes computed from the stored fields (the scale S, tau); see ``fit``."""
        raise NotImplementedError

    def state(self) -> dict[str, Any]:
        """The fitted state as JSON-safe values: what a rollout needs, nothing derived.

        The keys are ``pattern``, ``alpha_z``, ``nfs``, ``substeps`` (the parameters a rollout
        needs), ``name``, ``weights`` (nfs,), ``t`` (T,) [s] and the pattern's fitted fields
        (:data:`toolbox.dmp.state.FIELDS`).

        Raises:
            NotFittedError: before ``fit``.
        """
        from .state import FIELDS

        require_fitted(self)
        assert self.t_ is not None and self.weights_ is not None
        out = self._state_header()
        for f in FIELDS[self.pattern]:
            value = getattr(self, f"{f.name}_")
            out[f.name] = str(value) if f.choices is not None else float(value)
        out.update(name=self.name_, weights=self.weights_.tolist(), t=self.t_.tolist())
        return out

    def set_state(self, state: dict[str, Any]) -> Self:
        """Restore a fitted state made by :meth:`state`.

        Example: ``DiscreteDMP(alpha_z, nfs).set_state(json.loads(text))``.

        Returns:
            self, fitted.

        Raises:
            InvalidParameterError: a missing, unknown, malformed or out-of-range field
                (:func:`toolbox.dmp.state.check_state`), or a state of other parameters.
        """
        from .state import check_state

        for key, value in check_state(
            state, self.pattern, self.nfs, self.alpha_z, self.substeps
        ).items():
            setattr(self, key, value)
        self._derive()
        assert self.t_ is not None
        self._set_time_base(self.t_)
        self._basis_cache = None
        return self

    @classmethod
    def from_state(cls, state: dict[str, Any], **params: Any) -> Self:
        """A fitted model rebuilt from stored numbers: ``cls(**params).set_state(state)``.

        Args:
            state: the fields of :meth:`state` (lists or arrays; ``weights`` of length nfs).
            params: the constructor's arguments; ``alpha_z``, ``nfs`` and ``substeps`` default to
                the state's.

        Returns:
            The fitted model; its rollouts equal those of the model the state was taken from.

        Raises:
            InvalidParameterError: a bad parameter, or a missing or malformed field.
        """
        if isinstance(state, dict):
            params = {k: state[k] for k in ("alpha_z", "nfs", "substeps") if k in state} | params
        return cls(**params).set_state(state)

    # --- rollout ------------------------------------------------------------------------------
    def _simulate(self, t: ArrayLike | None, problem: Problem, fitted_tau: float) -> Rollout:
        """The rollout of ``problem`` on ``t`` (None: the fitted grid, stretched as tau is).

        Args:
            t: explicit time stamps, shape (T,) [s], or None.
            problem: the rollout's numbers (:meth:`problem`).
            fitted_tau: tau of the fit [s] (``problem.tau / fitted_tau`` stretches the grid).
        """
        assert self.weights_ is not None
        t_out = self._times(t, problem.tau / fitted_tau)
        m = self.substeps_for(t)
        fine = integration.fine_grid(t_out, m)
        t_rel = fine - fine[0]
        a, tau = self.alpha_z, problem.tau
        f = self.xi(t_rel, tau, a) * problem.scale
        f = f * normalized_forcing(self.cached_basis(t_rel, tau, a), self.weights_)
        args = dict(alpha_z=a, tau=tau, forcing=f, x0=problem.x0, goal=problem.goal, every=m)
        if integration.is_uniform(fine):
            states = integration.rollout_numeric(t_fine=fine, **args)  # type: ignore[arg-type]
        else:
            states = integration.rollout_loop(t_fine=fine, **args)  # type: ignore[arg-type]
        return Rollout(t_out, states.y, states.yd, states.ydd, (self.name_,))
