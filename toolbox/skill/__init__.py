"""Skills: the learned DMP of every dimension, generalisation to new situations, JSON files.

A :class:`Skill` is what :func:`toolbox.learn` returns: one :class:`DimensionSkill` per dimension
(pattern, alpha_z, nfs, weights, cost, the virtual-generalisation evidence and the BO history) on
the demonstration's time base. :meth:`Skill.save` and :func:`load_skill` write and read it as JSON
(:mod:`toolbox.skill.serialization`).
"""

from .dimension_skill import DimensionSkill, Pattern, Verification
from .serialization import load_skill, save_skill
from .skill import Skill

__all__ = ["DimensionSkill", "Pattern", "Skill", "Verification", "load_skill", "save_skill"]
