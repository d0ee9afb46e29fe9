import numpy as np
import pytest
from utils import assert_close

from toolbox.demonstration import Demonstration
from toolbox.exceptions import (
    FileFormatError,
    InvalidParameterError,
    NamesMismatchError,
    NonFiniteError,
    ShapeMismatchError,
    TimeNotIncreasingError,
    TooFewSamplesError,
)


def _demo(n=201):
    t = np.linspace(0, 2, n)
    return Demonstration(t, np.column_stack([np.sin(t), np.cos(3 * t)]), names=("x", "z"))


def test_derivatives_are_second_order():
    t = np.linspace(0, 2, 2001)
    d = Demonstration(t, np.sin(3 * t))
    assert_close(d.Yd[:, 0], 3 * np.cos(3 * t), atol=1e-4, what="velocity")
    assert_close(d.Ydd[2:-2, 0], -9 * np.sin(3 * t[2:-2]), atol=1e-4, what="acceleration")
    assert_close(d.Ydd[[0, -1], 0], -9 * np.sin(3 * t[[0, -1]]), atol=0.03, what="edges")


def test_csv_round_trip_is_exact(tmp_path):
    d = _demo()
    path = tmp_path / "demo.csv"
    d.to_csv(path)
    back = Demonstration.from_csv(path)
    assert back.names == d.names
    assert np.array_equal(back.t, d.t) and np.array_equal(back.Y, d.Y)


def test_npz_round_trip_is_exact(tmp_path):
    d = _demo()
    path = tmp_path / "demo.npz"
    d.to_npz(path)
    back = Demonstration.from_npz(path)
    assert back.names == d.names and np.array_equal(back.Y, d.Y) and np.array_equal(back.t, d.t)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "empty"),
        ("t,x\n", "no data rows"),
        ("x,y\n0,1\n", "first column 't'"),
        ("t,x\n0,1\n1\n", "field"),
        ("t,x\n0,abc\n", "non-numeric"),
        ("# only a comment\n", "no header"),
    ],
)
def test_malformed_csv(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(FileFormatError, match=match):
        Demonstration.from_csv(path)


def test_missing_file_and_bad_npz(tmp_path):
    with pytest.raises(FileFormatError, match="no such file"):
        Demonstration.from_csv(tmp_path / "nope.csv")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip file at all")
    with pytest.raises(FileFormatError):
        Demonstration.from_npz(bad)


def test_csv_values_are_validated(tmp_path):
    path = tmp_path / "nan.csv"
    path.write_text("t,x\n0,1\n1,nan\n2,3\n")
    with pytest.raises(NonFiniteError, match=r"nan.csv: line 3, column 'x' is nan; every value"):
        Demonstration.from_csv(path)
    path.write_text("t,x,y\n0,1,2\n1,2,inf\n2,-inf,3\n")
    with pytest.raises(NonFiniteError, match=r"line 3, column 'y' is inf \(2 such values in all\)"):
        Demonstration.from_csv(path)
    path.write_text("t,x\n0,1\n2,2\n1,3\n")
    with pytest.raises(TimeNotIncreasingError, match="increase"):
        Demonstration.from_csv(path)


def test_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(FileFormatError, match="does not exist"):
        _demo().to_csv(tmp_path / "missing" / "out.csv")
    assert not (tmp_path / "missing").exists()


def test_bad_inputs():
    t = np.linspace(0, 1, 10)
    with pytest.raises(NonFiniteError):
        Demonstration(t, np.full(10, np.inf))
    with pytest.raises(TooFewSamplesError):
        Demonstration([0.0], [1.0])
    with pytest.raises(TimeNotIncreasingError):
        Demonstration(t[::-1], t)
    with pytest.raises(ShapeMismatchError, match="samples"):
        Demonstration(t, np.zeros(9))
    with pytest.raises(ShapeMismatchError):
        Demonstration(t, np.zeros((10, 2, 2)))
    with pytest.raises(NamesMismatchError, match="name"):
        Demonstration(t, np.zeros((10, 2)), names=("x",))
    with pytest.raises(NamesMismatchError, match="unique"):
        Demonstration(t, np.zeros((10, 2)), names=("x", "x"))
    with pytest.raises(ShapeMismatchError, match="Yd"):
        Demonstration(t, np.zeros((10, 2)), Yd=np.zeros((10, 1)))


def test_smooth_and_resample():
    rng = np.random.default_rng(0)
    t = np.arange(0, 3, 1 / 30)
    clean = np.sin(2 * t)
    noisy = Demonstration(t, clean + rng.normal(scale=0.01, size=t.size))
    smooth = noisy.smooth(3.0)
    assert np.sqrt(np.mean((smooth.Y[:, 0] - clean) ** 2)) < 0.01
    fine = smooth.resample(1000.0)
    assert fine.rate_hz == pytest.approx(1000.0, rel=1e-9)
    assert t[-1] - 1e-3 < fine.t[-1] <= t[-1]  # the last whole step of the uniform grid
    with pytest.raises(InvalidParameterError, match="cutoff"):
        noisy.smooth(20.0)
    with pytest.raises(InvalidParameterError, match="rate"):
        noisy.resample(-1.0)


def test_the_callers_arrays_stay_writeable_and_apart() -> None:
    """A Demonstration's arrays are read-only copies: the caller's stay writeable, unchanged."""
    t = np.linspace(0.0, 1.0, 50)
    y = np.sin(t)[:, None]
    yd = np.cos(t)[:, None]
    demo = Demonstration(t, y, Yd=yd)
    assert t.flags.writeable and y.flags.writeable and yd.flags.writeable
    assert not (demo.t.flags.writeable or demo.Y.flags.writeable or demo.Yd.flags.writeable)
    y[0, 0] = 5.0
    t[-1] = 9.0
    assert demo.Y[0, 0] == 0.0
    assert demo.t[-1] == 1.0
