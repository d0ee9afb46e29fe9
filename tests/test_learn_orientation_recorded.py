"""The orientation's virtual generalisations are analysed as a recording of them would look.

A generalisation is the raw recording turned by what it changes in the model's reproduction,
:math:`q_{gen} \\bar q_{rep} q_{raw}` (:func:`toolbox.learning.orientation.as_recorded`), as a
position is :math:`y_{raw} + (y_{gen} - y_{rep})`. Before, the rotation the preprocessing removed
was applied to the generalisation, :math:`q_{gen} \\bar q_{pre} q_{raw}`: on a wrist whose period
varies by 10 % the one-period model drifts out of phase with the recording, and that reading put
the recording's sharp 7 Hz content at the recording's phase beside the model's rollout, so the
half-amplitude run read as discrete and the skill was reported as not verified.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import toolbox as tb
from toolbox.dmp.quaternion import angle_between
from toolbox.learning.orientation import _at, as_recorded
from toolbox.learning.preprocessing import Preprocessing

FAST = Preprocessing(rate_hz=200.0)
NAMES = ("qw", "qx", "qy", "qz")


def varying_wrist(seed: int = 0, jitter: float = 0.1, tremor: float = 8.0):
    """10 s at 30 Hz: a 20 degree wrist swing, period 1.2 s varying by ``jitter``, with a
    ``tremor`` degree square wave at 7 Hz about another axis and 0.5 degree noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 10.0, 1.0 / 30.0)
    freq = (1.0 / 1.2) * (1.0 + jitter * np.sin(2.0 * np.pi * t / 7.0 + seed))
    phase = 2.0 * np.pi * np.cumsum(freq) / 30.0
    axis = np.array([0.3, 1.0, 0.0]) / math.hypot(0.3, 1.0)
    swing = np.outer(math.radians(20.0) * np.sin(phase), axis)
    shake = np.outer(math.radians(tremor) * np.sign(np.sin(2 * np.pi * 7.0 * t + seed)), [0, 0, 1])
    noise = Rotation.from_rotvec(rng.normal(0.0, math.radians(0.5), (t.size, 3)))
    rot = noise * Rotation.from_rotvec(swing + shake) * Rotation.from_euler("z", 40, degrees=True)
    return t, rot.as_quat(scalar_first=True)


@pytest.fixture(scope="module")
def wrist_skill():
    t, q = varying_wrist(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tb.exceptions.ToolboxWarning)
        skill = tb.learn(tb.Demonstration(t, q, NAMES), budget=8, seed=0, preprocess=FAST, n_jobs=1)
    return t, q, skill


def test_the_reproduction_as_recorded_is_the_recording(wrist_skill):
    t, q, skill = wrist_skill
    dmp = skill.orientation.dmp
    rep = dmp.rollout()
    # the model does not reproduce the recording's phase: 10 degrees off somewhere ...
    at_t = _at(rep.t, rep.y, t).as_quat(scalar_first=True)
    assert math.degrees(float(angle_between(at_t, q).max())) > 10.0
    # ... yet its reproduction, as recorded, is the recording itself
    t_seen, seen = as_recorded(rep, rep, (t, q))
    np.testing.assert_array_equal(t_seen, t)
    assert float(angle_between(seen, q).max()) <= 1e-9
    # and a generalisation turned by R everywhere is the recording turned by R
    turn = Rotation.from_euler("y", 25, degrees=True)
    turned = (turn * Rotation.from_quat(rep.y, scalar_first=True)).as_quat(scalar_first=True)
    moved = replace(rep, y=turned)
    want = (turn * Rotation.from_quat(q, scalar_first=True)).as_quat(scalar_first=True)
    assert float(angle_between(as_recorded(moved, rep, (t, q))[1], want).max()) <= 1e-9


def test_a_wrist_whose_period_varies_is_verified(wrist_skill):
    """The reading before reported this skill not verified: ('discrete', 'rhythmic')."""
    _, _, skill = wrist_skill
    o = skill.orientation
    assert o.pattern == "rhythmic"
    assert o.verification.generalized_patterns == ("rhythmic", "rhythmic")
    assert o.verified
