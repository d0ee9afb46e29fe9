"""The experiments are an application of the library: the library never imports them.

Also: the experiments take their settings as one checked object, with no test switch in any
public signature.
"""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import toolbox.experiments as experiments
from toolbox.exceptions import InvalidParameterError
from toolbox.experiments import ExperimentSettings

ROOT = Path(__file__).resolve().parent.parent

#: imports every module of the library (all of toolbox but the experiments and ``__main__``) one
#: after the other and prints, as JSON, the first one after which toolbox.experiments was loaded
PROBE = """
import importlib, json, pkgutil, sys
from pathlib import Path
import toolbox

def walk(path, prefix):  # found on disk, nothing imported (pkgutil.walk_packages imports packages)
    for info in pkgutil.iter_modules([str(path)], prefix):
        if info.name in ("toolbox.experiments", "toolbox.__main__"):
            continue
        yield info.name
        if info.ispkg:
            yield from walk(Path(path) / info.name.rsplit(".", 1)[-1], info.name + ".")

names = sorted(walk(Path(toolbox.__file__).parent, "toolbox."))
culprit = None
for name in names:
    importlib.import_module(name)
    if culprit is None and "toolbox.experiments" in sys.modules:
        culprit = name
print(json.dumps({"imported": names, "culprit": culprit}))
"""


def test_no_library_module_imports_the_experiments() -> None:
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    found = json.loads(proc.stdout.strip().splitlines()[-1])
    core = {n.split(".")[1] for n in found["imported"] if n.count(".") >= 1}
    assert {"dmp", "learning", "robot", "skill", "tuning", "cli"} <= core, core
    assert found["culprit"] is None, f"{found['culprit']} imports toolbox.experiments"


def test_public_runs_take_settings_and_no_test_switch() -> None:
    for name in ("run_whiteboard", "run_stacking", "run_wrong_patterns", "run_capture"):
        params = inspect.signature(getattr(experiments, name)).parameters
        assert "settings" in params, name
        assert not {"smoke", "quick", "test"} & set(params), (name, list(params))


def test_settings_are_checked_when_made() -> None:
    assert ExperimentSettings().budget == 40 and ExperimentSettings().render
    quick = ExperimentSettings(budget=8, demonstrations=1, render=False)
    assert quick.first(5) == 1 and ExperimentSettings().first(5) == 5
    assert quick.frames(4) == 0 and ExperimentSettings().frames(4) == 4
    for bad in ({"budget": 4}, {"budget": True}, {"budget": 8.0}, {"seed": -1},
                {"demonstrations": 0}, {"render": 1}):  # fmt: skip
        with pytest.raises(InvalidParameterError, match=next(iter(bad))):
            ExperimentSettings(**bad)  # type: ignore[arg-type]
