"""MuJoCo's verdict on a run, in the words every experiment's report uses."""

from __future__ import annotations

from ...robot import CheckReport

__all__ = ["mujoco_verdict"]


def mujoco_verdict(report: CheckReport | None, failure: str) -> str:
    """``PASS``, ``FAIL: <reasons>`` or ``not simulated: <why>``.

    Args:
        report: MuJoCo's report of the run, ``None`` if the run was not simulated.
        failure: why it was not simulated (an IK error, say); read only when ``report`` is
            ``None``.

    Returns:
        ``"PASS"`` if MuJoCo passed the run, ``"FAIL: "`` and its reasons joined by ``"; "``
        if not, ``"not simulated: "`` and ``failure`` without a report.
    """
    if report is None:
        return f"not simulated: {failure}"
    return "PASS" if report.passed else "FAIL: " + "; ".join(report.reasons)
