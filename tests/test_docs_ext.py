"""The docs' own Sphinx extensions (docs/_ext): re-exported names and the command-line help."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "docs" / "_ext"))

import clihelp
import reexports


@pytest.mark.parametrize(
    ("public", "defined"),
    [
        ("toolbox.learn", "toolbox.learning.learn.learn"),
        ("toolbox.Demonstration", "toolbox.demonstration.demonstration.Demonstration"),
        ("toolbox.SkillLibrary.recognize", "toolbox.library.SkillLibrary.recognize"),
        ("toolbox.robot.solve_ik", "toolbox.robot.ik.solve_ik"),
        ("toolbox.skill.skill.Skill.generalize", "toolbox.skill.skill.Skill.generalize"),
    ],
)
def test_public_paths_map_to_their_definitions(public: str, defined: str) -> None:
    assert reexports._defining_path(public) == defined


@pytest.mark.parametrize("missing", ["toolbox.no_such_name", "toolbox.robot.solve_ik.nope"])
def test_unknown_paths_map_to_nothing(missing: str) -> None:
    assert reexports._defining_path(missing) is None


def test_cli_help_lists_the_sub_commands() -> None:
    from toolbox.cli import COMMANDS, build_parser

    subs = clihelp._subcommands(build_parser())
    assert set(subs) == {name.replace("_", "-") for name in COMMANDS}
    assert "--budget" in subs["learn"].format_help()
