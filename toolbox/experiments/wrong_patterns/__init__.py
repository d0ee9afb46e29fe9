"""The wrong-pattern study (paper Sec. IV-A, Fig. 10-12).

- :mod:`.path_errors`: reproduction and path RMS errors per dimension;
- :mod:`.experiment`: :func:`run_wrong_patterns` and its results.
"""

from .experiment import WrongPatternCase, WrongPatternResult, opposite_patterns, run_wrong_patterns

__all__ = ["WrongPatternCase", "WrongPatternResult", "opposite_patterns", "run_wrong_patterns"]
