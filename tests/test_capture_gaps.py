"""Occlusions: short gaps bridged by default with a warning and marked, longer ones refused."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.capture import GapFilledWarning, GapTooLongError
from toolbox.capture.gaps import bridge_gaps
from toolbox.capture.options import DEFAULT_MAX_GAP_S

FPS = 30.0


def _path(n: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) / FPS
    # a hand stroke: 0.2 m in x over 3 s, a 5 cm sway in y [m]
    Y = np.column_stack([0.1 + 0.2 * np.sin(0.5 * np.pi * t / 3.0), 0.05 * np.sin(2.0 * t)])
    return t, Y


def test_a_quarter_second_occlusion_is_bridged_by_default() -> None:
    t, Y = _path(90)
    seen = np.ones(t.size, bool)
    seen[40:48] = False  # 8 frames: 0.27 s hidden, 0.3 s between the detections around it
    with pytest.warns(GapFilledWarning, match=r"frames 40-47 \(0\.3 s\)"):
        out = bridge_gaps(t, Y, seen, DEFAULT_MAX_GAP_S)
    assert [(g.start, g.stop) for g in out.filled_gaps] == [(40, 48)] and not out.long_gaps
    ((a, b, values, filled),) = out.parts
    assert (a, b) == (0, 90)
    assert filled.sum() == 8 and filled[40:48].all()
    # the spline through the gap is within 2 mm of the path
    assert np.max(np.abs(values[40:48] - Y[40:48])) < 2e-3
    np.testing.assert_array_equal(values[seen], Y[seen])


def test_longer_gaps_still_fail_by_default() -> None:
    t, Y = _path(90)
    seen = np.ones(t.size, bool)
    seen[30:50] = False  # 0.7 s
    with pytest.raises(GapTooLongError, match=r"frames 30-49 \(0\.7 s\)") as info:
        bridge_gaps(t, Y, seen, DEFAULT_MAX_GAP_S)
    assert info.value.max_gap_s == DEFAULT_MAX_GAP_S


def test_split_at_long_gaps_marks_the_filled_samples_per_part() -> None:
    t, Y = _path(120)
    seen = np.ones(t.size, bool)
    seen[20:24] = False  # short: bridged
    seen[60:90] = False  # long: split
    with pytest.warns(GapFilledWarning, match="1 gap"):
        out = bridge_gaps(t, Y, seen, DEFAULT_MAX_GAP_S, split=True)
    assert [(a, b) for a, b, *_ in out.parts] == [(0, 60), (90, 120)]
    assert out.parts[0][3].sum() == 4 and not out.parts[1][3].any()
    assert [(g.start, g.stop) for g in out.long_gaps] == [(60, 90)]
