"""A library learned in a batch: serial and on Dask workers, failures, resume, recognition."""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import toolbox as tb
from toolbox.library_batch import (
    SchedulerUnreachableError,
    learn_library,
    recordings_in,
)

BUDGET = 5


def _demo(kind: str, seed: int) -> tb.Demonstration:
    """2 s at 30 Hz with 1 mm noise: a sweep (discrete) or a wipe (rhythmic, 4 cycles)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 2.0 + 1e-9, 1.0 / 30.0)
    s = t / t[-1]
    x = (
        0.3 * (10 * s**3 - 15 * s**4 + 6 * s**5)
        if kind == "sweep"
        else 0.05 * np.sin(np.pi * 4 * t)
    )
    return tb.Demonstration(t, x + rng.normal(0.0, 0.001, t.size), ("x",))


def _files(folder: Path) -> dict[str, str]:
    return {p.stem: p.read_text() for p in sorted(folder.glob("*.json"))}


@pytest.fixture(scope="module")
def batch() -> dict[str, tb.Demonstration]:
    return {"sweep_a": _demo("sweep", 0), "wipe_a": _demo("wipe", 1), "sweep_b": _demo("sweep", 2)}


@pytest.fixture(scope="module")
def serial(tmp_path_factory, batch) -> tuple[Path, list[tuple[int, int]], object]:
    """The batch learned in this process, once; with the progress calls and the result."""
    folder = tmp_path_factory.mktemp("serial")
    calls: list[tuple[int, int]] = []
    result = learn_library(
        batch, folder, workers=0, budget=BUDGET, progress=lambda d, n: calls.append((d, n))
    )
    return folder, calls, result


def test_serial_learns_every_recording_and_recognition_works(serial) -> None:
    folder, calls, result = serial
    assert result.learned == ("sweep_a", "wipe_a", "sweep_b") and not result.failed
    assert calls[0] == (0, 3) and calls[-1] == (3, 3)
    lib = tb.SkillLibrary(folder)
    assert lib.list() == ["sweep_a", "sweep_b", "wipe_a"]
    assert lib.recognize(_demo("wipe", 7))[0].name == "wipe_a"


@pytest.mark.slow
def test_dask_workers_give_the_serial_skills_and_report_a_bad_recording(
    tmp_path, batch, serial
) -> None:
    bad = tmp_path / "broken.csv"
    bad.write_text("t,x\n0,1\n")  # one sample: cannot be learned
    mixed: dict[str, object] = dict(batch, broken=str(bad))
    result = learn_library(mixed, tmp_path / "dask", workers=2, budget=BUDGET)  # type: ignore[arg-type]
    assert set(result.learned) == set(serial[2].learned)
    assert list(result.failed) == ["broken"] and "sample" in result.failed["broken"]
    assert _files(tmp_path / "dask") == _files(serial[0])  # byte-identical skill files


def test_resume_skips_finished_skills(tmp_path, batch, serial) -> None:
    (tmp_path / "lib").mkdir()  # an interrupted run: one skill finished
    (tmp_path / "lib" / "sweep_a.json").write_text((serial[0] / "sweep_a.json").read_text())
    stamp = (tmp_path / "lib" / "sweep_a.json").stat().st_mtime_ns
    with pytest.raises(tb.ToolboxError, match="resume"):
        learn_library(batch, tmp_path / "lib", workers=0, budget=BUDGET)
    result = learn_library(batch, tmp_path / "lib", workers=0, budget=BUDGET, resume=True)
    assert result.skipped == ("sweep_a",) and result.learned == ("wipe_a", "sweep_b")
    assert (tmp_path / "lib" / "sweep_a.json").stat().st_mtime_ns == stamp  # not relearned
    assert _files(tmp_path / "lib") == _files(serial[0])


@pytest.mark.slow
def test_a_worker_killed_mid_batch_has_its_recording_retried(tmp_path, batch) -> None:
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None)
    client = Client(cluster)
    try:
        pid = next(iter(client.run(os.getpid).values()))
        killer = threading.Timer(1.0, os.kill, (pid, 9))  # mid-learning of the first recording
        killer.start()
        result = learn_library(batch, tmp_path / "lib", client=client, budget=BUDGET)
        killer.join()
        assert client.run(os.getpid) and pid not in client.run(os.getpid).values()  # restarted
        assert set(result.learned) == set(batch) and not result.failed
    finally:
        client.close()
        cluster.close()


def test_an_unanswering_scheduler_fails_fast_with_its_address(tmp_path, batch) -> None:
    start = time.perf_counter()
    with pytest.raises(SchedulerUnreachableError, match=r"tcp://127\.0\.0\.1:9"):
        learn_library(batch, tmp_path / "lib", client="tcp://127.0.0.1:9", budget=BUDGET)
    assert time.perf_counter() - start < 30.0
    assert not list((tmp_path / "lib").glob("*.json"))


@pytest.mark.parametrize(
    ("demos", "match"),
    [
        ([], "empty"),
        ({"a b": None}, "not accepted"),
        ({"g": [None, None]}, "expected a Demonstration"),
        ({"g": []}, "empty group"),
        ({"x": 3}, "Demonstration or the path"),
        ("demo.csv", "list of demonstrations"),
    ],
)
def test_bad_batches_are_refused(tmp_path, demos, match) -> None:
    with pytest.raises(tb.ToolboxError, match=match):
        learn_library(demos, tmp_path / "lib", workers=0)


def test_recordings_in_a_folder(tmp_path, batch) -> None:
    for name, demo in batch.items():
        demo.to_csv(tmp_path / f"{name}.csv")
    (tmp_path / "notes.txt").write_text("not a recording")
    assert list(recordings_in(tmp_path)) == ["sweep_a", "sweep_b", "wipe_a"]
    with pytest.raises(tb.ToolboxError, match="no recording"):
        recordings_in(tmp_path / "empty" if (tmp_path / "empty").mkdir() is None else tmp_path)


def test_skill_library_learn_warns_about_failures(tmp_path, batch) -> None:
    """One good recording, one broken: the good one is learned, the broken one named."""
    bad = tmp_path / "broken.csv"
    bad.write_text("t,x\n0,1\n")
    with pytest.warns(tb.ToolboxWarning, match="broken"):
        lib = tb.SkillLibrary.learn(
            {"sweep_a": batch["sweep_a"], "broken": str(bad)},
            tmp_path / "lib",
            workers=0,
            budget=BUDGET,
        )
    assert lib.list() == ["sweep_a"]


def test_cli_library_learn_and_recognize(tmp_path, batch, serial, capsys) -> None:
    from toolbox.cli import main

    rec = tmp_path / "rec"
    rec.mkdir()
    for name, demo in batch.items():
        demo.to_csv(rec / f"{name}.csv")
    out = tmp_path / "lib"
    out.mkdir()
    for name in ("sweep_a", "wipe_a"):  # two finished before an interruption
        (out / f"{name}.json").write_text((serial[0] / f"{name}.json").read_text())
    assert main(["library", "learn", str(rec), "-o", str(out), "--workers", "0",
                 "--budget", str(BUDGET), "--quiet"]) == 2  # fmt: skip
    assert "--resume" in capsys.readouterr().err
    assert main(["library", "learn", str(rec), "-o", str(out), "--workers", "0", "--resume",
                 "--budget", str(BUDGET), "--quiet"]) == 0  # fmt: skip
    assert "1 skills learned, 2 already in the library, 0 failed" in capsys.readouterr().out
    assert _files(out) == _files(serial[0])
    probe = tmp_path / "probe.csv"
    _demo("wipe", 9).to_csv(probe)
    assert main(["library", "recognize", str(probe), str(out)]) == 0
    assert capsys.readouterr().out.splitlines()[0].startswith("wipe_a:")
    assert main(["library", "learn", str(rec), "-o", str(tmp_path / "new"), "--scheduler",
                 "tcp://127.0.0.1:9", "--quiet"]) == 2  # fmt: skip
    assert "tcp://127.0.0.1:9" in capsys.readouterr().err


def test_a_group_is_learned_as_one_skill_from_all_its_demonstrations(tmp_path) -> None:
    """A list under one name gives one skill with a member per demonstration (serial run)."""
    group = [_demo("sweep", 10), _demo("sweep", 11), _demo("sweep", 12)]
    result = learn_library({"sweep": group}, tmp_path, workers=0, budget=BUDGET)
    assert not result.failed
    skill = tb.load_skill(tmp_path / "sweep.json")
    (dim,) = skill.dimensions
    assert dim.pattern == "discrete" and len(dim.members) == 3


@pytest.mark.parametrize(("n", "workers"), [(1, 2), (7, 2), (16, 2), (1000, 2), (1000, 64), (5, 1)])
def test_the_batch_is_cut_into_even_chunks_enough_for_every_worker(n, workers) -> None:
    from toolbox.library_batch import CHUNKS_PER_WORKER, MAX_CHUNK, chunked

    todo = [(f"r{i}", f"r{i}.csv") for i in range(n)]
    chunks = chunked(todo, workers)
    assert [item for chunk in chunks for item in chunk] == todo  # all, once, in order
    sizes = [len(c) for c in chunks]
    assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1 and max(sizes) <= MAX_CHUNK
    assert len(chunks) >= min(n, workers * CHUNKS_PER_WORKER)
