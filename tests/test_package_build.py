"""The sdist and the wheel built from it carry the robot configs, scenes and sample data.

The wheel holds what the package reads at run time: ``robots/``, ``data/samples`` and
``data/demonstrations``; never the real-recording corpus ``data/real`` (whatever it holds), which
the sdist keeps for the tests it carries.

The source tree is copied as plain files (what a checkout without symbolic links, e.g. on Windows,
holds), an sdist is built from it and a wheel from the unpacked sdist, both through setuptools'
own PEP 517 hooks without build isolation (offline: no download).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import toolbox

ROOT = Path(toolbox.__file__).resolve().parent.parent
SOURCES = ("toolbox", "robots", "data", "pyproject.toml", "setup.py", "MANIFEST.in", "README.md")
HOOK = "import sys; from setuptools import build_meta as b; print(b.{}(sys.argv[1]))"


def _build(hook: str, source: Path, out: Path) -> Path:
    done = subprocess.run(
        [sys.executable, "-c", HOOK.format(hook), str(out)],
        cwd=source,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return out / done.stdout.strip().splitlines()[-1]


def _plain_copy(dest: Path) -> Path:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "_data", "*.egg-info")
    for name in SOURCES:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, symlinks=False, ignore=ignore)
        else:
            shutil.copy2(src, dest / name)
    links = [p for p in dest.rglob("*") if p.is_symlink()]
    assert not links, links
    return dest


#: folders of the checkout the wheel ships (under toolbox/_data/), as setup.py's SHIPPED says
SHIPPED = ("robots", "data/samples", "data/demonstrations")


def _files(root: Path, folder: str) -> set[str]:
    return {
        f"{folder}/{p.relative_to(root / folder).as_posix()}"
        for p in (root / folder).rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }


def _expected(folder: str) -> set[str]:
    return {f"toolbox/_data/{name}" for name in _files(ROOT, folder)}


def test_wheel_built_from_the_sdist_lists_robots_scenes_and_samples(tmp_path: Path) -> None:
    source = _plain_copy(tmp_path / "src")
    sdist = _build("build_sdist", source, tmp_path / "dist")
    with tarfile.open(sdist) as tar:
        members = {m.name.split("/", 1)[1] for m in tar.getmembers() if "/" in m.name}
        tar.extractall(tmp_path / "unpacked", filter="data")
    assert {"robots/ur5/config.json", "data/samples/wipe_mode1.mp4", "setup.py"} <= members
    # the sdist keeps all of robots/ and data/, the real-recording corpus too (its tests read it)
    assert _files(source, "robots") | _files(source, "data") <= members
    assert any(m.startswith("data/real/") for m in members)
    unpacked = next((tmp_path / "unpacked").iterdir())
    wheel = _build("build_wheel", unpacked, tmp_path / "wheel")
    names = set(zipfile.ZipFile(wheel).namelist())
    for robot in ("ur5", "panda", "xarm7"):
        assert f"toolbox/_data/robots/{robot}/config.json" in names
        assert f"toolbox/_data/robots/{robot}/LICENSE" in names
    for scene in ("whiteboard.xml", "table.xml"):
        assert f"toolbox/_data/robots/scenes/{scene}" in names
    for sample in ("wipe_mode1.mp4", "wipe_camera.json", "wipe_mode1_truth.csv"):
        assert f"toolbox/_data/data/samples/{sample}" in names
    for demonstration in ("whiteboard_mode1_1.csv", "stacking_yaw_1.csv"):
        assert f"toolbox/_data/data/demonstrations/{demonstration}" in names
    # every file of the shipped folders, nothing else under _data, and the code beside it
    shipped = {n for n in names if n.startswith("toolbox/_data/")}
    assert shipped == set().union(*(_expected(folder) for folder in SHIPPED))
    # not the corpus of real recordings, nor any other folder of data/ (read from a checkout only)
    assert not any(n.startswith("toolbox/_data/data/real") for n in names)
    data_folders = {n.split("/")[3] for n in shipped if n.startswith("toolbox/_data/data/")}
    assert data_folders == {"samples", "demonstrations"}
    assert "toolbox/_resources.py" in names and "toolbox/py.typed" in names
    record = next(n for n in names if n.endswith(".dist-info/RECORD"))
    lines = zipfile.ZipFile(wheel).read(record).decode().splitlines()
    listed = {line.split(",")[0] for line in lines}
    assert shipped <= listed


def test_installed_copy_is_read_before_the_checkout(tmp_path: Path, monkeypatch) -> None:
    # an installed wheel's toolbox/_data/robots wins; without it the checkout's robots/ is read
    from toolbox import _resources

    found = _resources.bundled_robots_dir()
    assert found in (ROOT / "robots", ROOT / "toolbox" / "_data" / "robots")
    fake = tmp_path / "toolbox"
    (fake / "_data" / "robots").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    monkeypatch.setattr(_resources, "files", lambda package: fake)
    assert _resources.bundled_robots_dir() == fake / "_data" / "robots"
