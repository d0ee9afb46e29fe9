"""Progress of an experiment: named stages with weights, reported through the one protocol.

An experiment calls its ``progress`` as ``progress(done, total, message=...)``
(:class:`toolbox.progress.MessageProgress`): ``done`` of :data:`UNITS` thousandths of the whole
run, the stages weighted by their expected share of it, and ``message`` the stage running now.
"""

from __future__ import annotations

from collections.abc import Sequence

from ...progress import MessageProgress, Progress, check_message_progress

__all__ = ["UNITS", "Stages"]

#: the whole experiment, in units of progress (thousandths)
UNITS = 1000


class Stages:
    """Turn the progress of weighted stages into calls of one :class:`MessageProgress`.

    Args:
        weights: ``(name, weight)`` of every stage, in order; weights are relative (e.g. seconds).
        progress: ``progress(done, total, message="")``, or ``None`` (then every call is a
            no-op).

    Raises:
        InvalidParameterError: ``progress`` is not callable with a ``message`` keyword.
    """

    def __init__(
        self, weights: Sequence[tuple[str, float]], progress: MessageProgress | None
    ) -> None:
        total = float(sum(w for _, w in weights)) or 1.0
        self._start: dict[str, float] = {}
        self._share: dict[str, float] = {}
        acc = 0.0
        for name, w in weights:
            self._start[name], self._share[name] = acc / total, w / total
            acc += w
        self._progress = check_message_progress(progress)

    def update(self, stage: str, done: float = 0.0, total: float = 1.0, note: str = "") -> None:
        """Report ``done`` of ``total`` units of ``stage`` (an unknown stage reports nothing)."""
        if self._progress is None or stage not in self._start:
            return
        part = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
        overall = self._start[stage] + part * self._share[stage]
        self._progress(round(UNITS * overall), UNITS, message=f"{stage} {note}".strip())

    def callback(self, stage: str, note: str = "") -> Progress:
        """A ``progress(done, total)`` callback for the toolbox's functions, within ``stage``."""

        def report(done: int, total: int, /) -> None:
            self.update(stage, done, total, note)

        return report

    def done(self) -> None:
        """Report the end of the experiment."""
        if self._progress is not None:
            self._progress(UNITS, UNITS, message="done")
