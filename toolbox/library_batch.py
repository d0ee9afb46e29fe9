"""A library learned at scale: one skill per recording, on Dask distributed or in this process.

:func:`learn_library` (and :meth:`toolbox.SkillLibrary.learn`) learns every recording of a batch
with :func:`toolbox.learn` and writes each skill into the library folder as soon as it is learned:

* **where**: ``client=None`` starts a ``LocalCluster`` of ``workers`` single-threaded worker
  processes (default: one per CPU), which import the learning stack as they start and run with
  :data:`LOCAL_CLUSTER_CONFIG`; a ``distributed.Client`` or a scheduler address runs the same
  code on that cluster; ``workers=0`` learns in this process, one recording after the other (the
  serial run). Inside a worker a recording is learned on one core (``n_jobs=1``: no nested process
  pool; torch on one thread, as :func:`toolbox.tuning.optimize` always runs it; Dask's nanny sets
  ``OMP_NUM_THREADS=1`` and its kin for the BLAS), so N workers use N cores;
* **tasks**: a task learns a chunk of recordings (:func:`chunked`: at least
  :data:`CHUNKS_PER_WORKER` tasks per worker, at most :data:`MAX_CHUNK` recordings each) and sends
  back, per recording, the text of its skill file or why it failed; the client process only writes
  the files, so it leaves the cores to the workers;
* **the same skills**: every recording is learned with the same ``budget`` and ``seed`` by the same
  function wherever it runs, so a skill does not depend on the worker, the order or the cluster;
* **failures**: a recording that cannot be read or learned is reported (its name and why) and the
  others go on; a worker that dies mid-task has the task's recordings retried on another worker
  (the scheduler's ``allowed-failures``, 3 by default), and they are reported only if the task
  keeps killing workers;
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

from ._files import atomic_write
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

#: the module each worker of the LocalCluster imports as it starts (the learning stack)
WORKER_PRELOAD = "toolbox.learning"

#: Dask settings of the LocalCluster a batch starts itself (not of a cluster given to it). On a
#: machine whose cores all learn, Dask's bookkeeping is paid out of the learning: with Dask's
#: defaults an idle 2-worker cluster takes some 9 % of a core (the client process, which also runs
#: the scheduler and the nannies, 4-5 %; each worker 2-3 %), with these under 2 %. Off: the
#: statistical profiler (each worker's stack sampled every 10 ms), the disk monitor and work
#: stealing (the tasks are even chunks, queued on the scheduler until a worker is free); slower:
#: the event-loop health check (20 ms -> 500 ms), the system monitor (0.5 -> 2 s) and the workers'
#: memory check (0.1 -> 1 s; the memory limits still hold, checked less often).
LOCAL_CLUSTER_CONFIG: dict[str, object] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.system-monitor.disk": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.work-stealing": False,
}

#: tasks per worker at least (the load balance at the end of a batch), see :func:`chunked`
CHUNKS_PER_WORKER = 8

#: recordings per task at most (a killed worker's task is retried whole), see :func:`chunked`
MAX_CHUNK = 16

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

    Reads the file if given a path, then :func:`toolbox.learn` with ``n_jobs=1``. Bad recordings
    come back as a message, not an exception, so that one of them never stops the batch.
    """
    from .learning import learn

    try:
        return learn(_read(recording), budget=budget, seed=seed, n_jobs=1), ""
    except ToolboxError as exc:
        return None, " ".join(str(exc).split())
    except Exception as exc:  # a batch reports any failure of one recording and goes on
        return None, f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def learn_text(recording: Recording, budget: int, seed: int) -> tuple[str | None, str]:
    """:func:`learn_one` with the skill as the text of its file: ``(text, "")`` or ``(None, why)``.

    The step of the serial run and of every worker: the skill file's text is made where the skill
    was learned (a worker sends some 20 kB of text, not a 200 kB pickled skill), and the library
    writes it as it is, so serial and Dask files are the same bytes.
    """
    from .skill.serialization import skill_to_json

    skill, why = learn_one(recording, budget, seed)
    if skill is None:
        return None, why
    try:
        return skill_to_json(skill), ""
    except Exception as exc:  # a skill that cannot be written is that recording's failure
        return None, f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def learn_chunk(
    chunk: Sequence[tuple[str, Recording]], budget: int, seed: int
) -> list[tuple[str, str | None, str]]:
    """The task a worker runs: :func:`learn_text` for each ``(name, recording)`` of ``chunk``.

    Returns:
        ``(name, skill file text or None, why)`` per recording, in the order given.
    """
    return [(name, *learn_text(recording, budget, seed)) for name, recording in chunk]


def chunked(
    todo: Sequence[tuple[str, Recording]], workers: int
) -> list[list[tuple[str, Recording]]]:
    """Split the batch into tasks of even size (differing by one at most), in order.

    At least :data:`CHUNKS_PER_WORKER` tasks per worker, each of at most :data:`MAX_CHUNK`
    recordings.

    Fewer, larger tasks cut the scheduler's work and the round trips (a few ms each, paid in the
    client process, on the cores that learn); enough of them per worker keeps the workers
    balanced at the end of the batch.
    """
    n_chunks = max(
        1,
        min(len(todo), max(workers * CHUNKS_PER_WORKER, -(-len(todo) // MAX_CHUNK))),
    )
    size, extra = divmod(len(todo), n_chunks)
    out, at = [], 0
    for i in range(n_chunks):
        step = size + (1 if i < extra else 0)
        out.append(list(todo[at : at + step]))
        at += step
    return [c for c in out if c]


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
    import dask

    n = workers if workers is not None else (os.cpu_count() or 1)
    # The workers import the learning stack (torch, BoTorch) while they start, side by side,
    # rather than on their first task; and the cluster runs with LOCAL_CLUSTER_CONFIG.
    with dask.config.set(LOCAL_CLUSTER_CONFIG):
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            preload=[WORKER_PRELOAD],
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

    def finish(name: str, text: str | None, why: str) -> None:
        nonlocal done
        if text is None:
            failed[name] = why
        else:
            with atomic_write(library._path(name)) as fh:  # a whole file or none
                fh.write(text)
            learned.append(name)
        done += 1
        if report is not None:
            report(done, total)

    if workers == 0:
        for name, recording in todo.items():
            finish(name, *learn_text(recording, budget, seed))
    elif todo:
        _run_on_dask(list(todo.items()), client, workers, budget, seed, finish)
    order = list(named)
    return BatchResult(
        library=library,
        learned=tuple(sorted(learned, key=order.index)),
        skipped=tuple(done_before),
        failed={n: failed[n] for n in order if n in failed},
        seconds=time.perf_counter() - start,
    )


def _run_on_dask(
    todo: list[tuple[str, Recording]],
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
        n_workers = max(1, len(dask_client.scheduler_info().get("workers", {})))
        futures = {
            dask_client.submit(
                learn_chunk, chunk, budget, seed, pure=False, key=f"learn-{i}-{tag}"
            ): chunk
            for i, chunk in enumerate(chunked(todo, n_workers))
        }
        for future in as_completed(futures):
            try:
                results = future.result()
            except KilledWorker:
                why = "its worker died on every try (a recording of its task kills the worker)"
                results = [(name, None, why) for name, _ in futures[future]]
            for name, text, why in results:
                finish(name, text, why)
    finally:
        if cluster is not None:
            dask_client.close()
            cluster.close()
