"""dmp-toolbox: teach a robot a skill by showing it once.

The data flow, one subpackage a stage::

    capture (video)  or  Demonstration.from_csv  ->  Demonstration        toolbox.demonstration
    analyze_pattern: discrete or rhythmic, per dimension                  toolbox.analysis
    DiscreteDMP / RhythmicDMP, epsilon (Eq. 9-12)                         toolbox.dmp
    DiscreteQuaternionDMP / RhythmicQuaternionDMP (orientation qw..qz)    toolbox.dmp
    optimize: BoTorch search of (alpha_z, nfs)                            toolbox.tuning
    learn -> Skill (verified by virtual generalisation, Eq. 13)           toolbox.learning, .skill
    Skill.generalize -> Cartesian path -> IK -> MuJoCo check -> export    toolbox.robot

Public names are imported lazily, so ``import toolbox`` stays fast and the command line starts
quickly; ``toolbox.<name>`` loads its module on first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: public name -> module that defines it
_EXPORTS: dict[str, str] = {
    "Demonstration": "toolbox.demonstration",
    "DiscreteDMP": "toolbox.dmp",
    "RhythmicDMP": "toolbox.dmp",
    "DiscreteQuaternionDMP": "toolbox.dmp",
    "RhythmicQuaternionDMP": "toolbox.dmp",
    "epsilon": "toolbox.dmp",
    "analyze_pattern": "toolbox.analysis",
    "analyze_orientation": "toolbox.analysis",
    "PatternAnalysis": "toolbox.analysis",
    "weight_similarity": "toolbox.analysis",
    "optimize": "toolbox.tuning",
    "OptimizationResult": "toolbox.tuning",
    "learn": "toolbox.learning",
    "skill_from_dmps": "toolbox.learning",
    "Skill": "toolbox.skill",
    "DimensionSkill": "toolbox.skill",
    "load_skill": "toolbox.skill",
    "SkillLibrary": "toolbox.library",
    "capture_video": "toolbox.capture",
    "load_camera": "toolbox.capture",
    "CameraModel": "toolbox.capture",
    "Robot": "toolbox.robot",
    "solve_ik": "toolbox.robot",
    "check_trajectory": "toolbox.robot",
    "JointTrajectory": "toolbox.robot",
    "ToolboxError": "toolbox.exceptions",
    "ToolboxWarning": "toolbox.exceptions",
}

__all__ = [
    "CameraModel",
    "Demonstration",
    "DimensionSkill",
    "DiscreteDMP",
    "DiscreteQuaternionDMP",
    "JointTrajectory",
    "OptimizationResult",
    "PatternAnalysis",
    "RhythmicDMP",
    "RhythmicQuaternionDMP",
    "Robot",
    "Skill",
    "SkillLibrary",
    "ToolboxError",
    "ToolboxWarning",
    "__version__",
    "analyze_orientation",
    "analyze_pattern",
    "capture_video",
    "check_trajectory",
    "epsilon",
    "learn",
    "load_camera",
    "load_skill",
    "optimize",
    "skill_from_dmps",
    "solve_ik",
    "weight_similarity",
]

if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs only
    from .analysis import PatternAnalysis, analyze_orientation, analyze_pattern, weight_similarity
    from .capture import CameraModel, capture_video, load_camera
    from .demonstration import Demonstration
    from .dmp import (
        DiscreteDMP,
        DiscreteQuaternionDMP,
        RhythmicDMP,
        RhythmicQuaternionDMP,
        epsilon,
    )
    from .exceptions import ToolboxError, ToolboxWarning
    from .learning import learn, skill_from_dmps
    from .library import SkillLibrary
    from .robot import JointTrajectory, Robot, check_trajectory, solve_ik
    from .skill import DimensionSkill, Skill, load_skill
    from .tuning import OptimizationResult, optimize


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'toolbox' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
