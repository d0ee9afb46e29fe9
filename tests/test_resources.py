"""Package data: robot configs, scenes and samples are read from the package, not the checkout."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

import toolbox
from toolbox import _resources
from toolbox.exceptions import ToolboxError
from toolbox.robot import RobotConfigError, UnknownNameError, available_robots, load_config

PACKAGE = Path(toolbox.__file__).resolve().parent


def test_bundled_folders_are_found() -> None:
    robots = _resources.bundled_robots_dir()
    # the wheel's copy under toolbox/_data, or the checkout's own top-level robots/
    assert robots in (PACKAGE / "_data" / "robots", PACKAGE.parent / "robots")
    for name in ("ur5", "panda", "xarm7"):
        assert (robots / name / "config.json").is_file()
        assert (robots / name / "LICENSE").is_file()
    scenes = {p.name for p in _resources.scenes_dir().glob("*.xml")}
    assert scenes == {"whiteboard.xml", "table.xml"}
    for name in ("wipe_mode1.mp4", "wipe_camera.json", "wipe_mode1_truth.csv"):
        assert _resources.data_file("samples", name).stat().st_size > 0


def test_missing_data_file_is_a_toolbox_error() -> None:
    with pytest.raises(ToolboxError, match=r"data/samples/nothing.csv is missing"):
        _resources.data_file("samples", "nothing.csv")


def _user_robot(folder: Path, name: str, **changes: object) -> Path:
    raw = json.loads((_resources.bundled_robots_dir() / "ur5" / "config.json").read_text())
    raw.update(name=name, **changes)
    raw["scenes"] = {k: {**v, "file": Path(v["file"]).stem} for k, v in raw["scenes"].items()}
    (folder / name).mkdir(parents=True)
    path = folder / name / "config.json"
    path.write_text(json.dumps(raw))
    return path


def test_user_folder_is_searched_first(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _user_robot(tmp_path / "a", "my_ur5")
    _user_robot(tmp_path / "b", "ur5", home=[0.1, -1.5, 1.5, -1.5, -1.5, 0.0])
    monkeypatch.setenv("DMP_TOOLBOX_ROBOTS", f"{tmp_path / 'a'}:{tmp_path / 'b'}")
    assert {"my_ur5", "ur5", "panda", "xarm7"} <= set(available_robots())
    assert load_config("ur5").home[0] == pytest.approx(0.1)  # the user's ur5 replaces the bundled
    mine = load_config("my_ur5")
    assert mine.folder == tmp_path / "a" / "my_ur5"
    bundled = (_resources.scenes_dir() / "table.xml").resolve()
    assert mine.scene("table").file == bundled  # a bundled scene named by its name
    monkeypatch.delenv("DMP_TOOLBOX_ROBOTS")
    with pytest.raises(UnknownNameError, match=r"unknown robot 'my_ur5'.*DMP_TOOLBOX_ROBOTS"):
        load_config("my_ur5")


@pytest.mark.parametrize(
    "changes,message",
    [
        ({"urdf": "nothing/here.urdf"}, r"URDF file .*here.urdf does not exist"),
        ({"urdf": "ur5", "model": "ur5"}, "either 'urdf' or 'model'"),
        ({"urdf": ""}, "missing key 'urdf'"),
        ({"srdf": "none.srdf"}, r"SRDF file .*none.srdf does not exist"),
        ({"scenes": {"w": {"file": "ceiling", "task_frame": "whiteboard"}}}, "bundled: table, "),
        ({"scenes": {"w": {"file": "../w.xml", "task_frame": "whiteboard"}}}, "outside the robot"),
        ({"urdf": "../../arm.urdf"}, "URDF file .*arm.urdf lies outside the robot's folder"),
    ],
)
def test_bad_urdf_srdf_or_scene_entries(tmp_path: Path, changes: dict, message: str) -> None:
    raw = json.loads((_resources.bundled_robots_dir() / "ur5" / "config.json").read_text())
    raw.pop("urdf")
    raw["urdf"] = "ur5"
    raw["scenes"] = {}
    raw.update(changes)
    if raw.get("urdf") == "":
        raw.pop("urdf")
    path = tmp_path / "config.json"
    path.write_text(json.dumps(raw))
    with pytest.raises(RobotConfigError, match=message):
        load_config(path)


def test_unresolvable_mesh_package_names_the_fix(tmp_path: Path) -> None:
    from toolbox.robot.urdf import mesh_path

    urdf = tmp_path / "arm_description" / "urdf" / "arm.urdf"
    root = tmp_path / "arm_description"
    assert mesh_path("package://arm_description/meshes/a.stl", urdf) == root / "meshes" / "a.stl"
    assert mesh_path("meshes/b.stl", urdf) == root / "urdf" / "meshes" / "b.stl"
    erd = mesh_path("package://example-robot-data/robots/ur_description/x.stl", urdf)
    assert erd.parent.parent.name == "robots" and erd.parts[-4] == "example-robot-data"
    with pytest.raises(RobotConfigError, match="no folder named 'other_pkg' holds the URDF"):
        mesh_path("package://other_pkg/meshes/c.stl", urdf)


def test_shutil_copy_of_bundled_robot_is_a_plain_folder(tmp_path: Path) -> None:
    # what a user does to start their own config: copy a bundled one (real files, not links)
    shutil.copytree(_resources.bundled_robots_dir() / "xarm7", tmp_path / "arm")
    assert load_config(tmp_path / "arm" / "config.json").name == "xarm7"
