"""``dmp-toolbox learn`` and ``dmp-toolbox generalize``: exit codes, outputs, no partial files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.cli import main
from toolbox.datasets import whiteboard_demo
from toolbox.learning import Preprocessing, preprocess


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 100 Hz mode-1 demo as CSV, and the skill learned from it by the CLI."""
    folder = tmp_path_factory.mktemp("cli")
    demo = preprocess(whiteboard_demo(1, 0), Preprocessing(cutoff_hz=5.0, rate_hz=100.0))[0]
    demo.to_csv(folder / "demo.csv")
    argv = ["learn", str(folder / "demo.csv"), "-o", str(folder / "skill.json")]
    argv += ["--budget", "6", "--no-preprocess", "--jobs", "1", "--plot", str(folder / "fig.png")]
    assert main(argv) == 0
    return folder


def _fails(argv: list[str], capsys: pytest.CaptureFixture[str], *outputs: Path) -> str:
    for p in outputs:
        assert not p.exists()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("dmp-toolbox"), err  # one line
    for p in outputs:
        assert not p.exists(), p  # no partial output
    return err


def test_learn_writes_skill_and_figure(work: Path) -> None:
    skill = tb.load_skill(work / "skill.json")
    assert skill.names == ("x", "y")
    assert [d.pattern for d in skill.dimensions] == ["discrete", "rhythmic"]
    assert skill.settings["budget"] == 6
    assert (work / "fig.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(work.glob(".*.tmp"))  # no temporary files left


def test_learn_prints_labelled_lines_per_dimension(
    work: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = work / "again.json"
    assert main(["learn", str(work / "demo.csv"), "-o", str(out), "--budget", "6",
                 "--no-preprocess", "--jobs", "1", "--quiet"]) == 0  # fmt: skip
    printed = capsys.readouterr()
    lines = printed.out.strip().splitlines()
    skill = tb.load_skill(out)
    assert lines[0].startswith("learned 2 dimension(s)") and f"{skill.t.size} samples" in lines[0]
    for line, d in zip(lines[1:3], skill.dimensions, strict=True):
        fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
        assert line.split()[0] == d.name and fields["pattern"] == d.pattern
        assert float(fields["alpha_z"]) == pytest.approx(d.alpha_z, rel=1e-2)
        assert int(fields["nfs"]) == d.nfs
        assert float(fields["epsilon"]) == pytest.approx(d.cost, rel=1e-3)
        per_sample = float(line.split("epsilon=")[1].split("(")[1].split()[0])
        assert per_sample == pytest.approx(d.cost / skill.t.size, rel=1e-2)
        assert line.endswith("verified")
    assert "Eq. 9" in lines[3] and "m/s^2" in lines[3]
    # every optimum on the search box's edge is named, with what to do about it
    on_edge = [d.name for d in skill.dimensions if d.nfs >= 198 or d.alpha_z >= 49.0]
    warned = [w.split(":")[1].strip() for w in printed.err.splitlines() if "bound" in w]
    assert warned == on_edge, printed.err
    assert tb.load_skill(out).dimensions[0].weights.tolist() == (
        tb.load_skill(work / "skill.json").dimensions[0].weights.tolist()
    )  # same seed, same skill


def test_progress_bar_goes_to_stderr(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = work / "bar.json"
    assert main(["learn", str(work / "demo.csv"), "-o", str(out), "--budget", "6",
                 "--no-preprocess"]) == 0  # fmt: skip
    captured = capsys.readouterr()
    assert len(captured.out.strip().splitlines()) == 4  # the result only: head, x, y, legend
    assert "\r" not in captured.out
    assert "learn" in captured.err and "eval" in captured.err  # tqdm's bar


def test_learn_bad_input(work: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, fig = tmp_path / "s.json", tmp_path / "f.png"
    demo = str(work / "demo.csv")
    err = _fails(["learn", str(tmp_path / "missing.csv"), "-o", str(out)], capsys, out)
    assert "missing.csv" in err
    (tmp_path / "bad.csv").write_text("t,x\n0,1\n1,abc\n")
    _fails(["learn", str(tmp_path / "bad.csv"), "-o", str(out)], capsys, out)
    (tmp_path / "nan.csv").write_text(
        "t,x\n" + "".join(f"{i},{'nan' if i == 3 else i}\n" for i in range(20))
    )
    _fails(["learn", str(tmp_path / "nan.csv"), "-o", str(out)], capsys, out)
    err = _fails(["learn", demo, "-o", str(tmp_path / "no" / "s.json")], capsys)
    assert "does not exist" in err
    err = _fails(
        ["learn", demo, "-o", str(out), "--plot", str(fig.with_suffix(".gif"))], capsys, out
    )
    assert ".png" in err
    err = _fails(["learn", demo, "-o", str(out), "--budget", "1", "--quiet"], capsys, out)
    assert "budget" in err


def test_generalize_reaches_new_goal(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = work / "traj.csv"
    argv = ["generalize", str(work / "skill.json"), "-o", str(out), "--goal", "x=0.9",
            "--amplitude", "y=1.5", "--duration", "12"]  # fmt: skip
    assert main(argv) == 0
    head, x_line, y_line = capsys.readouterr().out.strip().splitlines()
    traj = tb.Demonstration.from_csv(out)
    assert head.startswith(f"wrote {out}: {traj.t.size} samples over 12 s")
    assert "-> goal 0.9 " in x_line and f"ends at {traj.column('x')[-1]:.4g}" in x_line
    assert "amplitude x1.5" in y_line and f"{traj.column('y').max():.4g}]" in y_line
    assert traj.names == ("x", "y")
    assert traj.duration == pytest.approx(12.0, abs=1e-6)
    assert abs(traj.column("x")[-1] - 0.9) < 0.01
    skill = tb.load_skill(work / "skill.json")
    base = skill.generalize(duration=12.0).column("y")
    anchor = skill["y"].anchor
    assert np.ptp(traj.column("y") - anchor) == pytest.approx(1.5 * np.ptp(base - anchor), rel=1e-6)


def test_generalize_without_options_reproduces(work: Path) -> None:
    out = work / "rep.csv"
    assert main(["generalize", str(work / "skill.json"), "-o", str(out)]) == 0
    np.testing.assert_allclose(
        tb.Demonstration.from_csv(out).Y,
        tb.load_skill(work / "skill.json").reproduce().Y,
        atol=1e-12,
    )


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--goal", "z=1"], "valid names"),
        (["--goal", "x:1"], "NAME=NUMBER"),
        (["--goal", "x=abc"], "NAME=NUMBER"),
        (["--goal", "x=nan"], "NAME=NUMBER"),
        (["--goal", "x=1", "--goal", "x=2"], "twice"),
        (["--amplitude", "x=2"], "rhythmic dimensions only"),
        (["--duration", "-1"], "positive"),
    ],
)
def test_generalize_bad_input(
    work: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], match: str
) -> None:
    out = tmp_path / "traj.csv"
    err = _fails(["generalize", str(work / "skill.json"), "-o", str(out), *extra], capsys, out)
    assert match in err


def test_generalize_bad_skill_files(
    work: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "traj.csv"
    text = (work / "skill.json").read_text()
    (tmp_path / "cut.json").write_text(text[: len(text) // 2])
    _fails(["generalize", str(tmp_path / "cut.json"), "-o", str(out)], capsys, out)
    (tmp_path / "nan.json").write_text(text.replace('"cost": ', '"cost": NaN, "x": ', 1))
    _fails(["generalize", str(tmp_path / "nan.json"), "-o", str(out)], capsys, out)
    _fails(["generalize", str(tmp_path / "none.json"), "-o", str(out)], capsys, out)


def test_failed_command_keeps_an_existing_output(
    work: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "traj.csv"
    out.write_text("previous\n")
    assert main(["generalize", str(work / "skill.json"), "-o", str(out), "--goal", "q=1"]) == 2
    assert out.read_text() == "previous\n"


def test_learn_search_box_flags_and_the_warning_names_them(
    work: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = work / "small.json"
    assert main(["learn", str(work / "demo.csv"), "-o", str(out), "--budget", "6",
                 "--no-preprocess", "--jobs", "1", "--quiet", "--nfs-max", "12",
                 "--alpha-max", "20"]) == 0  # fmt: skip
    skill = tb.load_skill(out)
    assert skill.settings["nfs_bounds"] == [2, 12] and skill.settings["alpha_bounds"] == [0.01, 20]
    assert all(d.nfs <= 12 and d.alpha_z <= 20.0 for d in skill.dimensions)
    err = capsys.readouterr().err
    for d in skill.dimensions:
        line = next((w for w in err.splitlines() if w.startswith(f"warning: {d.name}:")), "")
        assert ("--nfs-max (now 12)" in line) == (d.nfs >= 10), (d.nfs, line)
        assert ("--alpha-max (now 20)" in line) == (d.alpha_z >= 19.6), (d.alpha_z, line)
    assert main(["learn", str(work / "demo.csv"), "-o", str(out), "--nfs-max", "1"]) == 2
    assert "--nfs-max" in capsys.readouterr().err
    assert main(["learn", str(work / "demo.csv"), "-o", str(out), "--alpha-min", "0"]) == 2
    assert "--alpha-min" in capsys.readouterr().err


@pytest.fixture(scope="module")
def three_cycles(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 30 Hz demo: x a reach, y 3.3 periods of a 1.2 s sine (too few cycles for rhythmic)."""
    path = tmp_path_factory.mktemp("cycles") / "three.csv"
    t = np.arange(0.0, 3.3 * 1.2, 1 / 30)
    tb.Demonstration(
        t, np.c_[0.3 * t / t[-1], 0.1 * np.sin(2 * np.pi * t / 1.2)], names=("x", "y")
    ).to_csv(path)
    return path


def test_few_cycles_warning_names_the_flag_and_the_flag_forces_it(
    three_cycles: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = ["learn", str(three_cycles), "--budget", "5", "--jobs", "1", "--quiet"]
    assert main([*base, "-o", str(tmp_path / "a.json")]) == 0
    err = capsys.readouterr().err
    # the analysis' advice, said with the CLI's flag and the dimension's name
    assert "warning: y: doubtful discrete call" in err and "--pattern y=rhythmic" in err, err
    assert "learn(" not in err and "patterns=" not in err, err
    assert tb.load_skill(tmp_path / "a.json")["y"].pattern == "discrete"

    assert main([*base, "-o", str(tmp_path / "b.json"), "--pattern", "y=rhythmic"]) == 0
    out, err = capsys.readouterr()
    skill = tb.load_skill(tmp_path / "b.json")
    assert skill["y"].pattern == "rhythmic" and skill["x"].pattern == "discrete"
    assert "doubtful" not in err, err  # the user settled it: the analysis' doubt is not repeated
    # forced on 3 whole cycles, the generalisations keep the paper's two tests: verified
    assert skill["y"].verification.verified, out


def test_pattern_flag_bad_values(
    three_cycles: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "s.json"
    for item, words in (
        ("y=wavy", "expected NAME=discrete or NAME=rhythmic"),
        ("y", "expected NAME=discrete or NAME=rhythmic"),
        ("z=rhythmic", "unknown dimension 'z'"),
    ):
        argv = ["learn", str(three_cycles), "-o", str(out), "--pattern", item, "--quiet"]
        assert words in _fails(argv, capsys, out)
    argv = ["learn", str(three_cycles), "-o", str(out), "--quiet"]
    argv += ["--pattern", "y=rhythmic", "--pattern", "y=discrete"]
    assert "gives 'y' twice" in _fails(argv, capsys, out)
