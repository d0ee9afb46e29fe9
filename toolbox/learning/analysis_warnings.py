"""The pattern analysis' warnings, as ``learn`` passes them on: named by dimension, or dropped.

:func:`~toolbox.analysis.analyze_pattern` does not know which dimension it reads, so its advice
says ``patterns={name: 'rhythmic'}``. ``learn`` re-issues each of its
:class:`~toolbox.exceptions.PatternAmbiguityWarning` prefixed with the dimension's name and with
that name in the advice; when the user forced the dimension's pattern the doubt is theirs to
have settled, and the analysis' warnings are dropped.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any, TypeVar

from ..exceptions import PatternAmbiguityWarning

__all__ = ["named_analysis"]

#: The analysis' placeholder for the dimension in its advice.
PLACEHOLDER = "patterns={name: "

Analysis = TypeVar("Analysis")


def named_analysis(
    analyze: Callable[..., Analysis], name: str, forced: str | None, *args: Any
) -> Analysis:
    """``analyze(*args)``, its pattern warnings re-issued for dimension ``name`` (or dropped).

    Args:
        analyze: the analysis (``analyze_pattern`` or ``analyze_orientation``).
        name: the dimension's name (``"q"`` for the orientation).
        forced: the pattern the user forced for it, or None.
        *args: the analysis' arguments.

    Returns:
        What ``analyze`` returns.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PatternAmbiguityWarning)
        result = analyze(*args)
    for w in caught:
        if not issubclass(w.category, PatternAmbiguityWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        elif forced is None:
            text = str(w.message).replace(PLACEHOLDER, f"patterns={{{name!r}: ")
            warnings.warn(f"{name}: {text}", PatternAmbiguityWarning, stacklevel=3)
    return result
