"""The order of the tutorial gallery: from the first steps to the whole pipeline.

sphinx-gallery sorts the scripts of a gallery with ``within_subsection_order``; this key puts the
ones listed in :data:`ORDER` first, in that order, and any other script after them by file name.
"""

from __future__ import annotations

#: tutorial scripts in reading order
ORDER = (
    "from_csv.py",
    "whiteboard.py",
    "stacking.py",
    "wrong_patterns.py",
    "capture_to_robot.py",
    "orientation.py",
)


class TutorialOrder:
    """Sort key: the position of a script in :data:`ORDER`, then its name."""

    def __init__(self, src_dir: str) -> None:
        self.src_dir = src_dir

    def __call__(self, filename: str) -> tuple[int, str]:
        return (ORDER.index(filename) if filename in ORDER else len(ORDER), filename)

    def __repr__(self) -> str:  # sphinx-gallery compares configs by repr
        return f"<{type(self).__name__}>"
