r"""The library of movements: a folder of skill files, and recognition of a new demonstration.

The paper stores every verified model "in the library of motions" and, following Ijspeert et al.
(2013), uses the DMP weights to recognise movements: topologically similar trajectories are fit by
similar weight vectors, compared with Eq. 13, :math:`r = w_a^T w_b / (|w_a| |w_b|)`.

:meth:`SkillLibrary.recognize` applies each stored skill's preprocessing to the new demonstration,
refits each dimension with the stored pattern and (alpha_z, nfs) (a rhythmic refit estimates the
demonstration's own period), compares the weights with the stored ones by Eq. 13 and scores the
skill by the mean :math:`r` over its dimensions, matched by name (the orientation group qw..qz,
if the skill has one, counts as one dimension, ``"q"``, its three weight columns flattened).
Two choices beyond the paper:

- rhythmic weights are compared at the best cyclic shift (the basis functions are evenly spaced
  in phase, so a shift by one is a change of the phase origin by :math:`2\pi / nfs`: where a
  demonstration starts in its cycle says nothing about the movement);
- a dimension whose counterpart the pattern analysis (:func:`toolbox.analysis.analyze_pattern`)
  gives another pattern than the skill's scores :math:`r = 0`, as does a rhythmic one whose
  counterpart shows no period: weights of different models are not comparable.

Slow discrete motions are recognised poorly at the default 5 Hz cutoff: their forcing target is
:math:`\tau^2` times the acceleration, which camera noise dominates (see
``docs/benchmarks/learn.rst``); learn skills for recognition with a low cutoff.
"""

from __future__ import annotations

import builtins
import os
import re
import warnings
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from .demonstration import Demonstration
from .exceptions import InvalidParameterError, SkillFileError, ToolboxError, ToolboxWarning
from .progress import Progress
from .skill import Skill, load_skill

__all__ = ["SkillLibrary", "SkillMatch"]

#: Accepted skill names: letters, digits, ``_``, ``-`` and ``.``, not starting with ``.``.
NAME_PATTERN = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}$")
SUFFIX = ".json"


class SkillMatch(NamedTuple):
    """One stored skill's match with a demonstration.

    Attributes:
        name: the skill's name in the library.
        similarity: mean Eq. 13 similarity over the skill's dimensions, in [-1, 1].
        similarities: per dimension name, the Eq. 13 similarity.
    """

    name: str
    similarity: float
    similarities: dict[str, float]


class SkillLibrary:
    """A folder of skill files ``<name>.json``.

    Args:
        folder: the library's folder; created (with its parents) if missing.

    Raises:
        FileFormatError: ``folder`` exists and is not a folder, or cannot be created.
    """

    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.folder = Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except (FileExistsError, NotADirectoryError):
            raise SkillFileError(f"library folder {self.folder} is a file, not a folder") from None
        except OSError as exc:
            raise SkillFileError(
                f"cannot create library folder {self.folder}: {exc.strerror}"
            ) from exc

    def __repr__(self) -> str:
        return f"SkillLibrary({str(self.folder)!r}, {len(self.list())} skills)"

    def _path(self, name: str) -> Path:
        if not isinstance(name, str) or not NAME_PATTERN.match(name):
            raise InvalidParameterError(
                f"skill name {name!r:.60} is not accepted: use 1 to 100 letters, digits, '_', '-' "
                "or '.', not starting with '.'"
            )
        return self.folder / f"{name}{SUFFIX}"

    def add(self, name: str, skill: Skill, *, overwrite: bool = False) -> Path:
        """Store ``skill`` as ``<folder>/<name>.json`` (atomically) and return that path.

        Raises:
            InvalidParameterError: a bad name, not a :class:`Skill`, or the name is taken and
                ``overwrite`` is false.
        """
        path = self._path(name)
        if not isinstance(skill, Skill):
            raise InvalidParameterError(f"add() stores a Skill, got {type(skill).__name__}")
        if path.exists() and not overwrite:
            raise InvalidParameterError(
                f"the library already holds a skill {name!r}; pass overwrite=True to replace it"
            )
        skill.save(path)
        return path

    def get(self, name: str) -> Skill:
        """Load the skill called ``name``.

        Raises:
            InvalidParameterError: no such skill (the message lists the stored names).
            SkillFileError: the stored file is damaged.
        """
        path = self._path(name)
        if not path.is_file():
            raise InvalidParameterError(
                f"no skill {name!r} in {self.folder}; stored: {self.list()}"
            )
        return load_skill(path)

    def list(self) -> list[str]:
        """Names of the stored skills, sorted."""
        return sorted(
            p.name[: -len(SUFFIX)]
            for p in self.folder.glob(f"*{SUFFIX}")
            if p.is_file() and NAME_PATTERN.match(p.name[: -len(SUFFIX)])
        )

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self.list()

    def __len__(self) -> int:
        return len(self.list())

    @classmethod
    def learn(
        cls,
        demos: Any,
        folder: str | os.PathLike[str],
        *,
        client: Any = None,
        workers: int | None = None,
        resume: bool = False,
        budget: int = 40,
        seed: int = 0,
        progress: Progress | None = None,
    ) -> SkillLibrary:
        """Learn one skill per demonstration into ``folder``, on Dask (a LocalCluster by default).

        ``SkillLibrary.learn({"wipe": d1, "stack": d2}, "lib/")`` learns each recording with
        :func:`toolbox.learn` (same ``budget`` and ``seed`` everywhere: the skills do not depend on
        where they were learned) and writes each skill atomically as soon as it is learned; see
        :func:`toolbox.library_batch.learn_library` for the arguments. Recordings that fail are
        reported with a :class:`~toolbox.exceptions.ToolboxWarning` naming each and why; the
        others are learned.

        Returns:
            The library (``recognize`` works on it at once).
        """
        from .library_batch import learn_library

        result = learn_library(
            demos,
            folder,
            client=client,
            workers=workers,
            resume=resume,
            budget=budget,
            seed=seed,
            progress=progress,
        )
        if result.failed:
            lines = "; ".join(f"{n}: {why}" for n, why in result.failed.items())
            warnings.warn(
                f"{len(result.failed)} of {len(result.failed) + len(result.learned)} recordings "
                f"could not be learned ({lines})",
                ToolboxWarning,
                stacklevel=2,
            )
        return result.library

    def recognize(self, demo: Demonstration) -> builtins.list[SkillMatch]:
        """Rank the stored skills by their Eq. 13 similarity to ``demo``, best first.

        Each stored skill's own preprocessing is applied to ``demo`` first, so weights are compared
        on like data. Skills with a dimension that ``demo`` lacks are left out of the ranking.

        Args:
            demo: the new demonstration; dimensions matched to the skills' by name.

        Returns:
            One :class:`SkillMatch` per comparable skill, highest similarity first (ties by name).

        Raises:
            InvalidParameterError: ``demo`` is not a Demonstration.

        Warns:
            ToolboxWarning: a stored skill that cannot be compared (a damaged file, preprocessing
                settings the demonstration cannot take) is left out, with the reason.
        """
        if not isinstance(demo, Demonstration):
            raise InvalidParameterError(
                f"recognize() takes a Demonstration, got {type(demo).__name__}"
            )
        out = []
        for name in self.list():
            try:  # one damaged or extreme stored skill does not stop the ranking
                skill = self.get(name)
                if not set(skill.names) <= set(demo.names):
                    continue
                sims = _similarities(skill, demo)
            except ToolboxError as exc:
                warnings.warn(
                    f"skill {name!r} left out of the ranking: {exc}", ToolboxWarning, stacklevel=2
                )
                continue
            out.append(SkillMatch(name, float(np.mean(list(sims.values()))), sims))
        return sorted(out, key=lambda m: (-m.similarity, m.name))


def _similarities(skill: Skill, demo: Demonstration) -> dict[str, float]:
    from .analysis import analyze_pattern, weight_similarity
    from .dmp import DiscreteDMP, RhythmicDMP
    from .learning.preprocessing import Preprocessing, preprocess

    try:
        settings = Preprocessing(**dict(skill.preprocessing)) if skill.preprocessing else None
    except (TypeError, ToolboxError):
        settings = None
    data = preprocess(demo, settings)[0] if settings is not None else demo
    sims: dict[str, float] = {}
    for d in skill.dimensions:
        y = data.column(d.name)
        try:
            if str(analyze_pattern(data.t, y).pattern) != d.pattern:
                sims[d.name] = 0.0
                continue
            model = DiscreteDMP if d.pattern == "discrete" else RhythmicDMP
            w_b = np.asarray(model(alpha_z=d.alpha_z, nfs=d.nfs).fit(data.t, y).weights_)
            if d.pattern == "rhythmic":  # the phase origin is arbitrary: best cyclic shift
                r = max(float(weight_similarity(d.weights, np.roll(w_b, k))) for k in range(d.nfs))
            else:
                r = float(weight_similarity(d.weights, w_b))
        except ToolboxError:  # e.g. no period in the demonstration for a rhythmic skill
            r = 0.0
        sims[d.name] = r if np.isfinite(r) else 0.0
    if skill.orientation is not None:
        sims["q"] = _orientation_similarity(skill, data)
    return sims


def _orientation_similarity(skill: Skill, data: Demonstration) -> float:
    """Eq. 13 between the skill's orientation weights (nfs, 3) and those of the demonstration's."""
    from .analysis import analyze_orientation, weight_similarity
    from .dmp import DiscreteQuaternionDMP, RhythmicQuaternionDMP
    from .dmp.quaternion import quaternion_columns

    o = skill.orientation
    assert o is not None
    cols = quaternion_columns(data.names)
    if cols is None:
        return 0.0
    q = data.Y[:, list(cols)]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    try:
        if analyze_orientation(data.t, q).pattern != o.pattern:
            return 0.0
        model = DiscreteQuaternionDMP if o.pattern == "discrete" else RhythmicQuaternionDMP
        w_b = np.asarray(model(alpha_z=o.alpha_z, nfs=o.nfs).fit(data.t, q).weights_)
        shifts = range(o.nfs) if o.pattern == "rhythmic" else (0,)  # arbitrary phase origin
        r = max(
            float(weight_similarity(o.weights.ravel(), np.roll(w_b, k, axis=0).ravel()))
            for k in shifts
        )
    except ToolboxError:
        return 0.0
    return r if np.isfinite(r) else 0.0
