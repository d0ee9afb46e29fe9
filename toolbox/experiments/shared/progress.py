"""Progress of an experiment: named stages with weights, reported as one overall fraction."""

from __future__ import annotations

from collections.abc import Callable, Sequence

__all__ = ["ProgressCallback", "Stages"]

#: ``progress(message, fraction)``: what the experiment is doing, how far it is overall in [0, 1].
ProgressCallback = Callable[[str, float], None]


class Stages:
    """Turn the progress of weighted stages into calls of one :data:`ProgressCallback`.

    Args:
        weights: ``(name, weight)`` of every stage, in order; weights are relative (e.g. seconds).
        progress: the callback, or ``None`` (then every call is a no-op).
    """

    def __init__(
        self, weights: Sequence[tuple[str, float]], progress: ProgressCallback | None
    ) -> None:
        total = float(sum(w for _, w in weights)) or 1.0
        self._start: dict[str, float] = {}
        self._share: dict[str, float] = {}
        acc = 0.0
        for name, w in weights:
            self._start[name], self._share[name] = acc / total, w / total
            acc += w
        self._progress = progress

    def update(self, stage: str, done: float = 0.0, total: float = 1.0, note: str = "") -> None:
        """Report ``done`` of ``total`` units of ``stage`` (an unknown stage reports nothing)."""
        if self._progress is None or stage not in self._start:
            return
        part = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
        self._progress(f"{stage} {note}".strip(), self._start[stage] + part * self._share[stage])

    def callback(self, stage: str, note: str = "") -> Callable[[int, int], None]:
        """A ``progress(done, total)`` callback for the toolbox's functions, within ``stage``."""

        def report(done: int, total: int) -> None:
            self.update(stage, done, total, note)

        return report

    def done(self) -> None:
        """Report the end of the experiment."""
        if self._progress is not None:
            self._progress("done", 1.0)
