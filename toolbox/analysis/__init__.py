"""Pattern analysis and recognition: discrete or rhythmic (Sec. II-C), and Eq. 13.

- :func:`analyze_pattern` decides, for one dimension, whether a demonstration is a discrete
  (point-to-point) or a rhythmic (periodic) movement: the paper's repeat test and extremum
  analysis (Algorithm 1, lines 1-12 and 29-37), made robust to raw recordings; a rhythmic call
  needs at least 4 whole cycles (a single stroke that wiggles shows up to three).
- :func:`analyze_orientation` makes the same decision for an orientation (qw, qx, qy, qz) as a
  whole, on the log map relative to its mean rotation.
- :func:`estimate_noise` measures the noise of a raw recording, for :func:`analyze_pattern` on a
  smoothed copy (``noise=``).
- :func:`weight_similarity` is the cosine similarity of two DMP weight vectors (Eq. 13), used to
  verify a model by virtual generalisation (lines 15-28) and to recognise movements in a library
  (:meth:`toolbox.SkillLibrary.recognize`, which returns :class:`toolbox.library.SkillMatch`).
"""

from .noise import estimate_noise
from .orientation import OrientationPatternAnalysis, analyze_orientation
from .pattern import PatternAnalysis, analyze_pattern
from .similarity import ZeroWeightsError, weight_similarity

__all__ = [
    "OrientationPatternAnalysis",
    "PatternAnalysis",
    "ZeroWeightsError",
    "analyze_orientation",
    "analyze_pattern",
    "estimate_noise",
    "weight_similarity",
]
