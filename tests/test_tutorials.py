"""Run every tutorial script in docs/tutorials/ as a user would, in a subprocess.

Each tutorial ends with assertions on its own results, so a tutorial that runs but computes the
wrong thing fails here. ``DMP_TOOLBOX_SMOKE=1`` shrinks its budgets. A tutorial names the toolbox
modules it needs on a ``# tutorial-requires:`` line; its test is skipped, saying which module, only
while such a module does not exist yet. Once the module exists, the tutorial must run and pass.
"""

from __future__ import annotations

import ast
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TUTORIALS = sorted((ROOT / "docs" / "tutorials").glob("*.py"))
REQUIRES = re.compile(r"^# tutorial-requires:(.*)$", re.MULTILINE)
#: seconds one tutorial may take in the smoke setting before it counts as failed
TIMEOUT_S = 300


def required_modules(path: Path) -> list[str]:
    """The modules named on the tutorial's ``# tutorial-requires:`` lines."""
    return [name for line in REQUIRES.findall(path.read_text()) for name in line.split()]


def missing_module(name: str) -> bool:
    """True when the module does not exist (its parent packages may or may not)."""
    try:
        return importlib.util.find_spec(name) is None
    except ModuleNotFoundError:
        return True


def test_there_are_tutorials() -> None:
    assert len(TUTORIALS) >= 1, "no tutorial scripts in docs/tutorials/"


@pytest.mark.parametrize("path", TUTORIALS, ids=[p.stem for p in TUTORIALS])
def test_tutorial_is_well_formed(path: Path) -> None:
    """A docstring, a requires line naming toolbox modules, and assertions at the end."""
    tree = ast.parse(path.read_text(), filename=str(path))
    assert ast.get_docstring(tree), f"{path.name}: no module docstring"
    modules = required_modules(path)
    assert modules, f"{path.name}: no '# tutorial-requires:' line"
    assert all(m == "toolbox" or m.startswith("toolbox.") for m in modules), modules
    assert isinstance(tree.body[-1], ast.Assert), f"{path.name} must end with an assertion"


@pytest.mark.parametrize("path", TUTORIALS, ids=[p.stem for p in TUTORIALS])
def test_tutorial_runs(path: Path, tmp_path: Path) -> None:
    for module in required_modules(path):
        if missing_module(module):
            pytest.skip(f"{path.name} needs {module}, which does not exist yet")
    env = {
        **os.environ,
        "DMP_TOOLBOX_SMOKE": "1",
        "DMP_TOOLBOX_OUT": str(tmp_path),
        "MPLBACKEND": "Agg",
        "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.run(
        [sys.executable, str(path)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
        check=False,
    )
    assert proc.returncode == 0, (
        f"{path.name} exited with {proc.returncode}\n--- stdout ---\n{proc.stdout[-4000:]}"
        f"\n--- stderr ---\n{proc.stderr[-4000:]}"
    )
