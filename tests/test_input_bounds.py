"""Bounds checked before work: small inputs never ask for huge work or memory."""

from __future__ import annotations

import io
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.capture import load_camera
from toolbox.capture.exceptions import CameraFileError
from toolbox.exceptions import FileFormatError, InvalidParameterError, NamesMismatchError


def test_millisecond_time_stamps_get_a_message_that_says_so() -> None:
    t = np.arange(0.0, 10_000.0, 1000 / 30)  # 10 s at 30 Hz, in milliseconds
    y = np.sin(t / 1000.0) + t / 1000.0
    for model in (tb.DiscreteDMP(alpha_z=25.0, nfs=20), tb.RhythmicDMP(alpha_z=25.0, nfs=20)):
        start = time.perf_counter()
        with pytest.raises(InvalidParameterError, match="look like milliseconds"):
            model.fit(t, y)
        assert time.perf_counter() - start < 2.0
    dmp = tb.DiscreteDMP(alpha_z=25.0, nfs=20).fit(t / 1000.0, y)  # in seconds: fine
    start = time.perf_counter()
    out = dmp.rollout(duration=1e5)  # stretched: the fitted grid and substeps, bounded work
    assert len(out) == t.size and np.isfinite(out.y).all()
    assert time.perf_counter() - start < 2.0
    with pytest.raises(InvalidParameterError, match="integration points"):
        tb.DiscreteDMP(alpha_z=25.0, nfs=20).fit(np.linspace(0.0, 1e5, 50), np.linspace(0, 1, 50))


def test_a_huge_declared_camera_matrix_is_refused_before_allocation(tmp_path: Path) -> None:
    path = tmp_path / "cam.yml"
    path.write_text(
        "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 100000\n   cols: 100000\n"
        "   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
    )
    with pytest.raises(CameraFileError, match="declares 100000 x 100000"):
        load_camera(path)
    for text in ("%YAML:1.0\ncamera_matrix: [1, 2\n", "%YAML:1.0\ncamera_matrix: 3\n", "<a>"):
        path.write_text(text)
        with pytest.raises(CameraFileError):
            load_camera(path)
    json_path = tmp_path / "cam.json"
    json_path.write_text('{"fx":' * 10_000)
    with pytest.raises(CameraFileError, match="nested"):
        load_camera(json_path)


def _npz_declaring(path: Path, shape: tuple[int, ...]) -> None:
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": shape}
    )
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("t.npy", header.getvalue() + b"\0" * 64)
        archive.writestr("Y.npy", header.getvalue() + b"\0" * 64)
        archive.writestr("names.npy", header.getvalue())


def test_an_npz_header_declaring_1e12_samples_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "demo.npz"
    _npz_declaring(path, (10**12,))
    with pytest.raises(FileFormatError, match="declares shape"):
        tb.Demonstration.from_npz(path)


def test_csv_size_and_field_bounds(tmp_path: Path) -> None:
    big = tmp_path / "big.csv"
    rows = "\n".join(f"{k / 1000},{k}" for k in range(100_002))
    big.write_text("t,x\n" + rows + "\n")
    start = time.perf_counter()
    with pytest.raises(FileFormatError, match="at most 100000 are read"):
        tb.Demonstration.from_csv(big)
    assert time.perf_counter() - start < 5.0
    field = tmp_path / "field.csv"
    field.write_text('t,x\n0,"' + "1" * 200_000 + '"\n')
    with pytest.raises(FileFormatError, match="not a CSV file"):
        tb.Demonstration.from_csv(field)


@pytest.mark.parametrize("name", ["\udc80", "x\ny", "a\x00b", "n" * 201])
def test_unprintable_names_are_refused(name: str) -> None:
    with pytest.raises(NamesMismatchError, match="printable"):
        tb.Demonstration(np.arange(5.0), np.arange(5.0), names=(name,))


T = np.linspace(0.0, 5.0, 151)
Y = np.sin(2 * np.pi * T) + 0.1 * T


def test_a_time_outlier_is_a_demonstration_error_not_an_index_error() -> None:
    t = T.copy()
    t[-1] = 1e6  # one corrupt time stamp
    start = time.perf_counter()
    with pytest.raises(tb.exceptions.DemonstrationError, match="outlier or a gap"):
        tb.analyze_pattern(t, Y)
    assert time.perf_counter() - start < 2.0


@pytest.mark.parametrize("scale", [1e-6, 1e-9])
def test_microsecond_and_nanosecond_time_bases_are_refused(scale: float) -> None:
    with pytest.raises(tb.exceptions.TimeNotIncreasingError, match="in seconds"):
        tb.analyze_pattern(T * scale, Y)
    with pytest.raises(tb.exceptions.TimeNotIncreasingError, match="in seconds"):
        tb.DiscreteDMP(alpha_z=25.0, nfs=20).fit(T * scale, Y)


@pytest.mark.parametrize(
    ("params", "words"),
    [
        ({"alpha_z": 1e300}, "alpha_z must be a finite number in"),
        ({"alpha_z": 10**400}, "alpha_z must be a finite number in"),
        ({"alpha_z": 1e-300}, "alpha_z must be a finite number in"),
        ({"nfs": 10**18}, "nfs must be an integer"),
    ],
)
def test_extreme_model_parameters_are_refused(params: dict[str, object], words: str) -> None:
    kwargs: dict[str, object] = {"alpha_z": 25.0, "nfs": 20, **params}
    for model in (tb.DiscreteDMP, tb.RhythmicDMP):
        with pytest.raises(InvalidParameterError, match=words):
            model(**kwargs).fit(T, Y)


@pytest.mark.parametrize("duration", [1e300, 1e-300, 10**400])
def test_extreme_durations_are_refused(duration: float) -> None:
    dmp = tb.DiscreteDMP(alpha_z=25.0, nfs=20).fit(T, Y)
    with pytest.raises(InvalidParameterError, match=r"duration must (lie in|be (a )?finite)"):
        dmp.rollout(duration=duration)


def test_time_stamps_beyond_any_clock_are_refused() -> None:
    with pytest.raises(tb.exceptions.TimeNotIncreasingError, match="within"):
        tb.Demonstration([0.0, 1e308, 1.7e308], [0.0, 1.0, 2.0])
    with pytest.raises(tb.exceptions.TimeNotIncreasingError, match="at least"):
        tb.Demonstration([0.0, 5e-324, 1e-323], [0.0, 1.0, 2.0])


@pytest.mark.parametrize("seed", [2**64, 2**32, -1])
def test_seeds_torch_cannot_take_are_refused(seed: int) -> None:
    with pytest.raises(InvalidParameterError, match="seed must be an integer"):
        tb.learn(tb.Demonstration(T, Y), budget=5, seed=seed)
