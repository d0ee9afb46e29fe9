"""``dmp-toolbox capture``: exit codes, one-line errors, no output file on failure."""

from __future__ import annotations

import numpy as np
import pytest

from toolbox.capture import CameraModel
from toolbox.capture.synthetic import facing_camera, render_frames, tag_texture, write_video
from toolbox.cli import main
from toolbox.demonstration import Demonstration

CAM = CameraModel(600.0, 600.0, 320.0, 240.0, dist=(0.0,) * 5)
N = 15


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    tag = tag_texture(0, 0.08)
    path = np.stack([np.linspace(-0.1, 0.1, N), np.zeros(N), np.full(N, 1.0)], 1)
    scenes = [[(tag, facing_camera(0.0, 0.3, 0.1), p)] for p in path]
    write_video(folder / "clip.avi", render_frames(CAM, scenes, noise_sigma=2.0), 30.0)
    CAM.save(folder / "cam.json")
    return folder, path


def capture(folder, *extra, out="demo.csv", camera="cam.json", video="clip.avi"):
    args = ["capture", str(folder / video), "--camera", str(folder / camera), "--tag-size", "0.08"]
    return main([*args, "-o", str(folder / out), "--quiet", *extra])


def test_writes_the_demonstration(files):
    folder, path = files
    assert capture(files[0], "--orientation") == 0
    demo = Demonstration.from_csv(folder / "demo.csv")
    assert demo.names == ("x", "y", "z", "qw", "qx", "qy", "qz")
    assert np.sqrt(np.mean((demo.Y[:, :3] - path) ** 2)) < 3e-3
    assert capture(folder, "--columns", "x", "y", out="xy.csv") == 0
    assert Demonstration.from_csv(folder / "xy.csv").names == ("x", "y")
    assert capture(folder, "--columns", "x", "y", "--orientation", out="xyq.csv") == 0
    xyq = Demonstration.from_csv(folder / "xyq.csv")
    assert xyq.names == ("x", "y", "qw", "qx", "qy", "qz")  # the orientation keeps its quaternion
    assert np.allclose(xyq.Y, demo.Y[:, [0, 1, 3, 4, 5, 6]], atol=1e-12)
    assert capture(folder, "--columns", "qx", "y", "--orientation", out="part.csv") == 0
    assert Demonstration.from_csv(folder / "part.csv").names == ("y", "qw", "qx", "qy", "qz")
    assert capture(folder, out="demo.npz") == 0
    assert Demonstration.from_npz(folder / "demo.npz").n_samples == N


@pytest.mark.parametrize(
    ("extra", "kwargs", "message"),
    [
        ((), {"camera": "missing.json"}, "no such file"),
        ((), {"video": "missing.avi"}, "no such video"),
        (("--tag-id", "4"), {}, "tag id 4 was not seen"),
        (("--reference-tag-id", "9"), {}, "reference tag id 9 was not seen"),
        (("--tag-size", "-1"), {}, "tag_size"),
        ((), {"out": "nofolder/demo.csv"}, "does not exist"),
        ((), {"out": "demo.txt"}, ".csv or .npz"),
        (("--max-gap", "-0.5"), {}, "max_gap_s"),
        (("--columns", "x", "qw"), {}, "distinct names from x y z"),
    ],
)
def test_bad_input_exits_2_without_output(files, capsys, extra, kwargs, message):
    folder, _ = files
    out = kwargs.pop("out", "bad.csv")
    assert capture(folder, *extra, out=out, **kwargs) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("dmp-toolbox capture: error:") and message in err[0]
    assert not (folder / out).exists()


def test_corrupt_video(files, capsys):
    folder, _ = files
    (folder / "corrupt.avi").write_bytes(b"RIFF" + bytes(range(256)) * 8)
    assert capture(folder, video="corrupt.avi", out="c.csv") == 2
    assert "not a video" in capsys.readouterr().err
    assert not (folder / "c.csv").exists()


def test_summary_is_printed(files, capsys):
    folder, _ = files
    args = ["capture", str(folder / "clip.avi"), "--camera", str(folder / "cam.json")]
    assert main([*args, "--tag-size", "0.08", "-o", str(folder / "s.csv")]) == 0
    assert f"{N} frames, tag seen in {N}" in capsys.readouterr().out


def test_a_quarter_second_occlusion_captures_by_default(tmp_path, capsys):
    from toolbox.capture.synthetic import Texture

    n, hidden = 40, range(15, 23)  # 8 frames (0.27 s) hidden by a card in front of the tag
    tag = tag_texture(0, 0.08)
    card = Texture(np.full((8, 8), 90, np.uint8), 0.2, 0.2)
    path = np.stack([np.linspace(-0.1, 0.1, n), np.zeros(n), np.full(n, 1.0)], 1)
    scenes = []
    for k, p in enumerate(path):
        scene = [(tag, facing_camera(0.0, 0.3, 0.1), p)]
        if k in hidden:
            scene.append((card, facing_camera(), p - [0, 0, 0.1]))
        scenes.append(scene)
    write_video(tmp_path / "occ.avi", render_frames(CAM, scenes, noise_sigma=2.0), 30.0)
    CAM.save(tmp_path / "cam.json")
    assert capture(tmp_path, video="occ.avi") == 0
    err = capsys.readouterr().err
    assert "warning:" in err and "frames 15-22 (0.3 s)" in err
    demo = Demonstration.from_csv(tmp_path / "demo.csv")
    assert demo.n_samples == n
    err = np.abs(demo.Y[15:23] - path[15:23])  # the spline through the gap
    assert np.max(err[:, :2]) < 2e-3 and np.max(err[:, 2]) < 1e-2  # depth is the noisier one
    marks = np.loadtxt(tmp_path / "demo.filled.csv", delimiter=",", skiprows=2)
    np.testing.assert_allclose(marks[:, 0], demo.t)
    assert np.flatnonzero(marks[:, 1]).tolist() == list(hidden)
