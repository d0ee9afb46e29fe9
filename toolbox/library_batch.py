"""A library learned at scale: one skill per recording, on Dask distributed or in this process.

:func:`learn_library` (and :meth:`toolbox.SkillLibrary.learn`) learns every recording of a batch
with :func:`toolbox.learn` and writes each skill into the library folder as soon as it is learned:

* **where**: ``client=None`` starts a ``LocalCluster`` of ``workers`` single-threaded worker
  processes (default: one per CPU); a ``distributed.Client`` or a scheduler address runs the same
  code on that cluster; ``workers=0`` learns in this process, one recording after the other (the
  serial run). Inside a worker a recording is learned on one core (``n_jobs=1``: no nested process
  pool; torch on one thread, as :func:`toolbox.tuning.optimize` always runs it; Dask's nanny sets
  ``OMP_NUM_THREADS=1`` and its kin for the BLAS), so N workers use N cores;
* **the same skills**: every recording is learned with the same ``budget`` and ``seed`` by the same
  function wherever it runs, so a skill does not depend on the worker, the order or the cluster;
* **failures**: a recording that cannot be read or learned is reported (its name and why) and the
  others go on; a worker that dies mid-recording has the recording retried on another worker (the
  scheduler's ``allowed-failures``, 3 by default), and is reported only if it keeps killing workers;
* **atomic, resumable**: each skill file is written atomically (a temporary file moved into place),
  so an interrupted batch leaves only whole skills; ``resume=True`` skips the recordings whose
  skill is already in the folder and learns the rest;
* **progress**: ``progress(done, total)`` over the recordings of the whole batch.

A recording is a :class:`~toolbox.demonstration.Demonstration`, or the path of a CSV or NPZ file
that the worker reads itself (so a batch of files sends paths, not samples, to the cluster).
"""

from __future__ import annotations

import os
import time
import uuid
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .demonstration import Demonstration
from .exceptions import InvalidParameterError, ToolboxError
from .progress import Progress, check_progress

if TYPE_CHECKING:
    from .library import SkillLibrary
    from .skill import Skill

__all__ = [
    "RECORDING_SUFFIXES",
    "BatchResult",
    "SchedulerUnreachableError",
    "learn_library",
    "recordings_in",
]

#: the recording files :func:`recordings_in` reads
RECORDING_SUFFIXES = (".csv", ".npz")

#: seconds to wait for a scheduler given by address before giving up
CONNECT_TIMEOUT_S = 5.0

Recording = Demonstration | str | tuple[Demonstration | str, ...]


class SchedulerUnreachableError(ToolboxError, ConnectionError):
    """The Dask scheduler at the given address did not answer."""


@dataclass(frozen=True)
class BatchResult:
    """What a batch did.

    Attributes:
        library: the library folder the skills were written to.
        learned: names learned and written by this run, in the order given.
        skipped: names whose skill was already in the folder (``resume=True``), not relearned.
        failed: name -> why it could not be learned (the recording is not in the library).
        seconds: wall time of the batch [s].
    """

    library: SkillLibrary
    learned: tuple[str, ...]
    skipped: tuple[str, ...]
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0


def recordings_in(folder: str | os.PathLike[str]) -> dict[str, str]:
    """The recordings of a folder: ``<name>.csv`` / ``<name>.npz`` files, name -> path, sorted.

    Raises:
        FileFormatError: ``folder`` is not a folder, or holds no recording, or two files share a
            name (``a.csv`` and ``a.npz``).
        InvalidParameterError: a file's name is not an accepted skill name.
    """
    from .exceptions import FileFormatError
    from .library import NAME_PATTERN

    root = Path(folder)
    if not root.is_dir():
        raise FileFormatError(f"{root} is not a folder of recordings")
    found: dict[str, str] = {}
    for path in sorted(root.iterdir()):
        if not path.is_file() or path.suffix.lower() not in RECORDING_SUFFIXES:
            continue
        if not NAME_PATTERN.match(path.stem):
            raise InvalidParameterError(
                f"recording {path.name}: {path.stem!r} is not an accepted skill name (1 to 100 "
                "letters, digits, '_', '-' or '.', not starting with '.'); rename the file"
            )
        if path.stem in found:
            raise FileFormatError(
                f"two recordings are named {path.stem!r} in {root}: keep one of "
                f"{Path(found[path.stem]).name} and {path.name}"
            )
        found[path.stem] = str(path)
    if not found:
        raise FileFormatError(
            f"no recording in {root}: expected <name>.csv or <name>.npz files (one skill each)"
        )
    return found


def _named(demos: object) -> dict[str, Recording]:
    """Validate the batch: a list (names ``demo0000``...) or a mapping name -> recording."""
    from .library import NAME_PATTERN

    if isinstance(demos, Mapping):
        items = [(k, v) for k, v in demos.items()]
    elif isinstance(demos, Sequence) and not isinstance(demos, str | bytes):
        width = max(4, len(str(len(demos) - 1)))
        items = [(f"demo{i:0{width}d}", v) for i, v in enumerate(demos)]
    else:
        raise InvalidParameterError(
            "demos must be a list of demonstrations or a dict name -> demonstration, got "
            f"{type(demos).__name__}"
        )
    if not items:
        raise InvalidParameterError("the batch is empty: give at least one demonstration")
    out: dict[str, Recording] = {}
    for name, value in items:
        if not isinstance(name, str) or not NAME_PATTERN.match(name):
            raise InvalidParameterError(
                f"skill name {name!r:.60} is not accepted: use 1 to 100 letters, digits, '_', "
                "'-' or '.', not starting with '.'"
            )
        members = list(value) if isinstance(value, list | tuple) else [value]
        if not members:
            raise InvalidParameterError(
                f"{name!r}: an empty group; give at least one demonstration"
            )
        checked: list[Demonstration | str] = []
        for member in members:
            if isinstance(member, os.PathLike):
                member = os.fspath(member)
            if not isinstance(member, Demonstration | str):
                raise InvalidParameterError(
                    f"{name!r}: expected a Demonstration or the path of a CSV/NPZ recording, got "
                    f"{type(member).__name__}"
                )
            checked.append(member)
        # a group (several demonstrations of one skill) is learned as one skill from all of them
        value = checked[0] if len(checked) == 1 else tuple(checked)
        out[name] = value
    return out


def _read(recording: Recording) -> Demonstration | list[Demonstration]:
    if isinstance(recording, tuple):
        return [_read_one(r) for r in recording]
    return _read_one(recording)


def _read_one(recording: Demonstration | str) -> Demonstration:
    if isinstance(recording, Demonstration):
        return recording
    if recording.lower().endswith(".npz"):
        return Demonstration.from_npz(recording)
    return Demonstration.from_csv(recording)


def learn_one(recording: Recording, budget: int, seed: int) -> tuple[Skill | None, str]:
    """Learn one recording on one core: ``(skill, "")``, or ``(None, why)`` if it failed.

    The task a worker runs (also the serial run's step): reads the file if given a path, then
    :func:`toolbox.learn` with ``n_jobs=1``. Bad recordings come back as a message, not an
    exception, so that one of them never stops the batch.
    """
    from .learning import learn

    try:
        return learn(_read(recording), budget=budget, seed=seed, n_jobs=1), ""
    except ToolboxError as exc:
        return None, " ".join(str(exc).split())
    except Exception as exc:  # a batch reports any failure of one recording and goes on
        return None, f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def _client(client: Any, workers: int | None) -> tuple[Any, Any]:
    """``(client, owned cluster or None)`` for ``client`` (None, an address or a Client)."""
    from distributed import Client, LocalCluster

    if isinstance(client, str):
        try:
            return Client(client, timeout=f"{CONNECT_TIMEOUT_S}s"), None
        except (OSError, TimeoutError) as exc:
            raise SchedulerUnreachableError(
                f"no Dask scheduler answered at {client} within {CONNECT_TIMEOUT_S:g} s "
                "(give the address the scheduler prints, e.g. tcp://host:8786, or omit "
                "--scheduler to start workers on this machine)"
            ) from exc
    if client is not None:
        if not isinstance(client, Client):
            raise InvalidParameterError(
                "client must be None, a scheduler address or a distributed.Client, got "
                f"{type(client).__name__}"
            )
        return client, None
    n = workers if workers is not None else (os.cpu_count() or 1)
    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None
    )
    return Client(cluster), cluster


def learn_library(
    demos: Sequence[Recording] | Mapping[str, Recording | Sequence[Recording]],
    folder: str | os.PathLike[str],
    *,
    client: Any = None,
    workers: int | None = None,
    resume: bool = False,
    budget: int = 40,
    seed: int = 0,
    progress: Progress | None = None,
) -> BatchResult:
    """Learn one skill per recording and write each into the library folder as it is learned.

    Args:
        demos: a list of recordings (named ``demo0000``, ``demo0001``...) or a dict name ->
            recording; a recording is a Demonstration or the path of a CSV/NPZ file, or a list of
            them (a group: one skill learned from several demonstrations, as
            ``toolbox.learn([...])``).
        folder: the library folder (created if missing).
        client: ``None`` (a LocalCluster of ``workers`` processes), a ``distributed.Client``, or
            a scheduler address such as ``"tcp://10.0.0.5:8786"``.
        workers: worker processes of the LocalCluster (default: one per CPU); ``0`` learns in this
            process without Dask. Only with ``client=None``.
        resume: skip the recordings whose skill is already in the folder. Without it, a name that
            is already stored is an error (nothing is learned).
        budget: the search's evaluations per dimension, as :func:`toolbox.learn`.
        seed: the seed of every recording's search, as :func:`toolbox.learn`.
        progress: ``progress(done, total)`` over the recordings of the batch (skipped ones count
            as done from the start).

    Returns:
        The :class:`BatchResult`: the library, the names learned, skipped and failed (with why).

    Raises:
        InvalidParameterError: an empty batch, a bad name, a group, a bad ``workers``, a name
            already in the library without ``resume``.
        SchedulerUnreachableError: no scheduler answered at the address given.
    """
    from .library import SkillLibrary
    from .validation import check_budget, check_seed

    named = _named(demos)
    budget = check_budget(budget)
    seed = check_seed(seed)
    report = check_progress(progress)
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 0
    ):
        raise InvalidParameterError(f"workers must be an integer >= 0 or None, got {workers!r}")
    if workers is not None and client is not None:
        raise InvalidParameterError("workers sizes the LocalCluster: give it only with client=None")
    library = SkillLibrary(folder)
    stored = set(library.list())
    done_before = [n for n in named if n in stored]
    if done_before and not resume:
        raise InvalidParameterError(
            f"the library {library.folder} already holds {len(done_before)} of these skills "
            f"({', '.join(done_before[:5])}{'...' if len(done_before) > 5 else ''}); pass "
            "resume=True (--resume) to keep them and learn the rest, or use another folder"
        )
    todo = {n: r for n, r in named.items() if n not in stored}
    total, done = len(named), len(done_before)
    learned: list[str] = []
    failed: dict[str, str] = {}
    start = time.perf_counter()
    if report is not None:
        report(done, total)

    def finish(name: str, skill: Skill | None, why: str) -> None:
        nonlocal done
        if skill is None:
            failed[name] = why
        else:
            library.add(name, skill, overwrite=True)  # atomic: a whole file or none
            learned.append(name)
        done += 1
        if report is not None:
            report(done, total)

    if workers == 0:
        for name, recording in todo.items():
            finish(name, *learn_one(recording, budget, seed))
    elif todo:
        _run_on_dask(todo, client, workers, budget, seed, finish)
    order = list(named)
    return BatchResult(
        library=library,
        learned=tuple(sorted(learned, key=order.index)),
        skipped=tuple(done_before),
        failed={n: failed[n] for n in order if n in failed},
        seconds=time.perf_counter() - start,
    )


def _run_on_dask(
    todo: dict[str, Recording],
    client: Any,
    workers: int | None,
    budget: int,
    seed: int,
    finish: Any,
) -> None:
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    dask_client, cluster = _client(client, workers)
    tag = uuid.uuid4().hex[:8]  # task keys unique per batch, even on a long-lived cluster
    try:
        futures = {
            dask_client.submit(
                learn_one, rec, budget, seed, pure=False, key=f"learn-{name}-{tag}"
            ): name
            for name, rec in todo.items()
        }
        for future in as_completed(futures):
            name = futures[future]
            try:
                skill, why = future.result()
            except KilledWorker:
                skill, why = None, "its worker died on every try (the recording kills the worker)"
            finish(name, skill, why)
    finally:
        if cluster is not None:
            dask_client.close()
            cluster.close()
