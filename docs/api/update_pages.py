"""Write the API pages docs/api/<subpackage>.rst from the modules found on disk.

Run it after adding a module (``tests/test_docs.py`` fails until the module is on a page)::

    .venv/bin/python docs/api/update_pages.py            # every module on disk
    .venv/bin/python docs/api/update_pages.py --tracked  # only the files git tracks (to commit)

Each page gets the subpackage's title and intro below, the subpackage's own docstring and one
section per module, in file order; docs/api/index.rst lists the pages in layer order. Edit the
titles and intros here, not in the generated pages.
"""

from __future__ import annotations

import pkgutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PACKAGE = HERE.parent.parent / "toolbox"

#: What a user calls first, in the order of a first session: the "Start here" page documents
#: these (``tb.<name>``), the subpackage pages follow.
FIRST: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Learn a skill", ("learn", "Skill", "DimensionSkill", "load_skill", "skill_from_dmps")),
    ("Demonstrations", ("Demonstration",)),
    ("DMPs", ("DiscreteDMP", "RhythmicDMP", "epsilon", "analyze_pattern", "optimize")),
    ("Robots", ("Robot", "solve_ik", "check_trajectory", "JointTrajectory")),
    ("Skill libraries", ("SkillLibrary",)),
)
#: the pages in the order of the reference: what users call first, internals last
ORDER = ("learning", "skill", "demonstration", "dmp", "robot", "execution", "library", "analysis",
         "tuning", "capture", "datasets", "plotting", "cli", "experiments", "core")  # fmt: skip

#: page name -> (title, intro, the subpackages or top-level modules on it)
PAGES: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "cli": (
        "Command line",
        "The console script ``dmp-toolbox`` (also ``python -m toolbox``). Each sub-command is a "
        "module of ``toolbox.cli`` with ``add_parser(subparsers)`` and ``run(args) -> int``; exit "
        "codes: 0 success, 1 a check that ran and failed, 2 bad input.",
        ("toolbox.cli",),
    ),
    "experiments": (
        "Experiments",
        "The paper's experiments end to end: the whiteboard, box stacking, wrong patterns and "
        "capture to robot.",
        ("toolbox.experiments",),
    ),
    "learning": (
        "Learning (Algorithm 1)",
        "``learn`` runs Algorithm 1 on every dimension of a demonstration: preprocessing, pattern "
        "analysis, Bayesian optimisation of (alpha_z, nfs), and verification by virtual "
        "generalisation.",
        ("toolbox.learning",),
    ),
    "library": (
        "Skill library",
        "A folder of skills, and recognition of a new demonstration among them (Eq. 13).",
        ("toolbox.library", "toolbox.library_batch"),
    ),
    "skill": (
        "Skills",
        "A ``Skill`` holds one ``DimensionSkill`` per dimension on one time base; it reproduces, "
        "generalises, and saves to JSON with a schema version.",
        ("toolbox.skill",),
    ),
    "analysis": (
        "Pattern analysis and recognition",
        "Discrete or rhythmic (Algorithm 1, lines 1-12) and the recognition criterion (Eq. 13).",
        ("toolbox.analysis",),
    ),
    "tuning": (
        "Parameter optimisation",
        "The BoTorch search over (alpha_z, nfs) of the cost epsilon (Eq. 9-12; Algorithm 1, "
        "line 13).",
        ("toolbox.tuning",),
    ),
    "execution": (
        "Online execution",
        "Fitted DMPs stepped in a control loop (``Skill.executor``): the rollout's exact update "
        "one step at a time, goals, amplitudes and duration that change without a jump, phase "
        "stopping, coupling terms and obstacle avoidance.",
        ("toolbox.execution",),
    ),
    "dmp": (
        "Dynamic Movement Primitives",
        "Discrete and rhythmic DMPs (Eq. 1-8), their basis functions, canonical systems, "
        "integration, period estimation and the cost epsilon. The notation is fixed in the "
        "subpackage docstring below; see also :doc:`../notation`.",
        ("toolbox.dmp",),
    ),
    "capture": (
        "Capture from video",
        "AprilTag tracking with OpenCV: a video of a tag on the tool becomes a Demonstration.",
        ("toolbox.capture",),
    ),
    "robot": (
        "Robots",
        "Pinocchio inverse kinematics from Cartesian trajectories to joints, the MuJoCo check, and "
        "export.",
        ("toolbox.robot",),
    ),
    "datasets": (
        "Datasets",
        "Demonstration sets made by the project's own scripts, standing in for the paper's "
        "recordings.",
        ("toolbox.datasets",),
    ),
    "demonstration": (
        "Demonstrations",
        "The first stage of the data flow: named, time-stamped signals, their files and their "
        "filters.",
        ("toolbox.demonstration",),
    ),
    "plotting": (
        "Plotting",
        "Figures of demonstrations, reproductions and generalisations (matplotlib).",
        ("toolbox.plotting",),
    ),
    "core": (
        "Exceptions, input checks and progress",
        "The one exception hierarchy (every bad input a user can give raises a subclass of "
        ":class:`toolbox.exceptions.ToolboxError`), the checks every public entry point makes, "
        "and the one progress protocol ``progress(done, total)``.",
        ("toolbox.exceptions", "toolbox.validation", "toolbox.progress"),
    ),
}


def is_private(name: str) -> bool:
    """Whether a module is internal: a component of its name starts with ``_`` (not documented)."""
    return any(part.startswith("_") for part in name.split(".")[1:])


def start_page() -> str:
    """The RST of the "Start here" page: the names of :data:`FIRST`, documented in place."""
    sys.path.insert(0, str(PACKAGE.parent))
    import toolbox

    title = "Start here"
    lines = [title, "=" * len(title), "",
             "What a first session calls, in that order; every name is ``tb.<name>`` after "
             "``import toolbox as tb``. The pages after this one document each subpackage whole.",
             ""]  # fmt: skip
    for heading, names in FIRST:
        lines += [heading, "-" * len(heading), ""]
        for name in names:
            obj = getattr(toolbox, name)
            kind = "autoclass" if isinstance(obj, type) else "autofunction"
            lines += [f".. {kind}:: {obj.__module__}.{obj.__qualname__}", "   :no-index:", ""]
            if kind == "autoclass":
                lines.insert(-1, "   :members:")
    return "\n".join(lines)


def tracked_files() -> set[Path]:
    """The files of the package that git tracks."""
    out = subprocess.run(
        ["git", "ls-files", "toolbox"],
        cwd=PACKAGE.parent,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return {PACKAGE.parent / line for line in out.splitlines()}


def modules_of(name: str, tracked: set[Path] | None = None) -> list[str]:
    """``name`` and, if it is a package on disk, all its modules (depth first, sorted)."""

    def exists(path: Path) -> bool:
        return path.exists() and (tracked is None or path in tracked)

    if is_private(name):
        return []
    rel = name.split(".")[1:]
    path = PACKAGE.joinpath(*rel)
    if not path.is_dir():
        return [name] if exists(path.with_suffix(".py")) else []
    if not exists(path / "__init__.py"):
        return []
    found = [name]
    for info in sorted(pkgutil.iter_modules([str(path)], name + "."), key=lambda i: i.name):
        if info.ispkg:
            found += modules_of(info.name, tracked)
        elif exists(path / (info.name.rsplit(".", 1)[-1] + ".py")):
            found.append(info.name)
    return [m for m in found if not is_private(m)]


def page_text(title: str, intro: str, modules: list[str]) -> str:
    """The RST of one page."""
    lines = [title, "=" * len(title), "", intro, ""]
    for module in modules:
        if module.count(".") == 1 and (PACKAGE / module.split(".")[1]).is_dir():
            lines += [f".. automodule:: {module}", ""]  # the subpackage's docstring, no heading
            continue
        lines += [module, "-" * len(module), "", f".. automodule:: {module}", ""]
    return "\n".join(lines)


def public_names_table() -> str:
    """A list-table of the top-level names (``tb.<name>``) with links to their definitions."""
    sys.path.insert(0, str(PACKAGE.parent))
    import toolbox

    rows = []
    for name in sorted(toolbox._EXPORTS, key=str.lower):
        obj = getattr(toolbox, name)
        role = "class" if isinstance(obj, type) else "func"
        summary = (obj.__doc__ or "").strip().splitlines()[0].rstrip(".") if obj.__doc__ else ""
        target = f"{obj.__module__}.{obj.__qualname__}"
        rows.append(f"   * - :{role}:`tb.{name} <{target}>`\n     - {summary}\n")
    head = "   :header-rows: 1\n   :widths: 30 70\n\n   * - name\n     - what it is\n"
    return ".. list-table::\n" + head + "".join(rows)


def main() -> None:
    """Write every page that has modules, and the toctree of the index."""
    tracked = tracked_files() if "--tracked" in sys.argv[1:] else None
    listed = {root for _, _, roots in PAGES.values() for root in roots}
    others = tuple(
        info.name
        for info in pkgutil.iter_modules([str(PACKAGE)], "toolbox.")
        if info.name not in listed and info.name != "toolbox.__main__" and not is_private(info.name)
    )
    order = [name for name in ORDER if name in PAGES] + [n for n in PAGES if n not in ORDER]
    pages = {name: PAGES[name] for name in order}
    pages["other"] = ("Other modules", "Modules without a page of their own.", others)
    (HERE / "start.rst").write_text(start_page())
    written = ["start"]
    for page, (title, intro, roots) in pages.items():
        modules = [m for root in roots for m in modules_of(root, tracked)]
        target = HERE / f"{page}.rst"
        if not modules:
            target.unlink(missing_ok=True)
            continue
        target.write_text(page_text(title, intro, modules))
        written.append(page)
    index = HERE / "index.rst"
    head = index.read_text().split(".. toctree::")[0]
    start, end = ".. public-names-start\n", ".. public-names-end\n"
    if start in head and end in head:
        before, rest = head.split(start)
        after = rest.split(end)[1]
        head = f"{before}{start}\n{public_names_table()}\n{end}{after}"
    toc = "".join(f"   {page}\n" for page in written)
    index.write_text(f"{head}.. toctree::\n   :maxdepth: 2\n\n{toc}")
    print("pages:", ", ".join(written))


if __name__ == "__main__":
    main()
