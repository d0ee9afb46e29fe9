"""Bounds checked before work: small inputs never ask for huge work or memory.

No clock is read (a loaded machine would fail a timed bound): each test shows instead that the
refusal comes before the work, by the memory it took (tracemalloc peak: numpy reports its arrays)
or by the rows the reader was asked for.
"""

from __future__ import annotations

import csv
import io
import tracemalloc
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import toolbox as tb
from toolbox.capture import load_camera
from toolbox.capture.exceptions import CameraFileError
from toolbox.exceptions import FileFormatError, InvalidParameterError, NamesMismatchError

#: Peak memory a refused or bounded call may take [bytes]: the inputs here are a few hundred
#: samples (kilobytes); the work the guards refuse takes 40 MB (a 5e6-point integration grid) or
#: 240 MB (a 3e7-sample uniform grid).
SMALL_PEAK = 4 * 1024**2


def _peak_bytes(call: Callable[[], Any]) -> tuple[int, Any, Exception | None]:
    """``(peak, result, error)``: the tracemalloc peak [bytes] while ``call()`` ran, above what
    was allocated before, and its result or the exception it raised."""
    was_tracing = tracemalloc.is_tracing()
    if not was_tracing:
        tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    result, error = None, None
    try:
        result = call()
    except Exception as exc:  # returned to the test, which checks its type
        error = exc
    finally:
        peak = tracemalloc.get_traced_memory()[1] - base
        if not was_tracing:
            tracemalloc.stop()
    return peak, result, error


def test_millisecond_time_stamps_get_a_message_that_says_so() -> None:
    t = np.arange(0.0, 10_000.0, 1000 / 30)  # 10 s at 30 Hz, in milliseconds
    y = np.sin(t / 1000.0) + t / 1000.0
    for model in (tb.DiscreteDMP(alpha_z=25.0, nfs=20), tb.RhythmicDMP(alpha_z=25.0, nfs=20)):
        peak, _, error = _peak_bytes(lambda m=model: m.fit(t, y))  # type: ignore[misc]
        assert isinstance(error, InvalidParameterError), error
        assert "look like milliseconds" in str(error)
        assert peak < SMALL_PEAK  # refused before the 5e6-point integration grid (40 MB)
    dmp = tb.DiscreteDMP(alpha_z=25.0, nfs=20).fit(t / 1000.0, y)  # in seconds: fine
    # stretched: the fitted grid and substeps, not 2 ms steps over 1e5 s (5e7 points)
    peak, out, error = _peak_bytes(lambda: dmp.rollout(duration=1e5))
    assert error is None, error
    assert len(out) == t.size and np.isfinite(out.y).all()
    assert peak < SMALL_PEAK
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


def test_csv_size_and_field_bounds(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    big = tmp_path / "big.csv"
    rows = "\n".join(f"{k / 1000},{k}" for k in range(150_000))
    big.write_text("t,x\n" + rows + "\n")
    parsed = 0
    real_reader = csv.reader

    def counting_reader(*args: Any, **kwargs: Any) -> Iterator[list[str]]:
        nonlocal parsed
        for row in real_reader(*args, **kwargs):
            parsed += 1
            yield row

    monkeypatch.setattr("toolbox.demonstration.files.csv.reader", counting_reader)
    with pytest.raises(FileFormatError, match="at most 100000 are read"):
        tb.Demonstration.from_csv(big)
    assert parsed == 100_002  # the header and one row over the bound; the rest is never parsed
    monkeypatch.undo()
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
    peak, _, error = _peak_bytes(lambda: tb.analyze_pattern(t, Y))
    assert isinstance(error, tb.exceptions.DemonstrationError), error
    assert "outlier or a gap" in str(error)
    assert peak < SMALL_PEAK  # refused before the uniform grid of 3e7 samples (240 MB)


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
