"""Learning: Algorithm 1 of the paper over a demonstration, and its parts.

- :func:`learn`: preprocessing, then per dimension pattern analysis, BO of (alpha_z, nfs) and the
  virtual generalisation, into a :class:`toolbox.skill.Skill`.
- :func:`~toolbox.learning.learn.shutdown_workers`: stop the worker processes :func:`learn` keeps
  for its later calls (they hold torch in memory until the Python process exits).
- :func:`learn` given a list: one skill from several recordings of one task
  (:mod:`~toolbox.learning.several`; alignment in :mod:`~toolbox.learning.alignment`).
- :func:`skill_from_dmps`: a skill from DMPs you fitted yourself, with the same evidence.
- :mod:`~toolbox.learning.preprocessing`: the paper's filter and resampling.
- :mod:`~toolbox.learning.verification`: virtual generalisation and recognition (Eq. 13).
- :mod:`~toolbox.learning.goal_reach`: the least alpha_z of a discrete motion that returns to its
  start, so that a new goal moves its end.
"""

from .alignment import Aligned, align_demonstrations
from .assemble import skill_from_dmps
from .learn import learn, shutdown_workers
from .preprocessing import Preprocessing, preprocess
from .verification import virtual_generalization

__all__ = [
    "Aligned",
    "Preprocessing",
    "align_demonstrations",
    "learn",
    "preprocess",
    "shutdown_workers",
    "skill_from_dmps",
    "virtual_generalization",
]
