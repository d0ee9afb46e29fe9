"""The whole user path on real recordings: ``dmp-toolbox learn``, generalise, save, load, plot.

Over a seeded sample of the real-recording corpus (``data/real``, see its README, or any folder
with the same ``manifest.csv`` given by ``--real``): per source, ``--n`` recordings, split evenly
between ``dev`` and ``held-out`` where the source has both. Each recording's CSV is learned as a
user would learn it, by the console script in this process::

    dmp-toolbox learn REC.csv -o skill.json --plot skill.png --budget B --seed S --quiet

(all its columns; ``--columns manifest`` learns only the columns the manifest lists), then:

1. the skill file is read back (:func:`toolbox.load_skill`) and every number in it is finite;
2. ``dmp-toolbox generalize skill.json -o traj.csv`` with a new goal for every discrete dimension
   (the demonstrated goal moved by 30 % of the dimension's range) and amplitude x1.5 for every
   rhythmic one; the CSV must hold finite values and agree with :meth:`toolbox.Skill.generalize`
   on the loaded skill; a discrete dimension's end is compared with its new goal and a rhythmic
   dimension's swing about its anchor with 1.5 times the reproduction's;
3. the loaded skill is saved again and loaded again, and reproduces the same trajectory.

Per recording it records the outcome: a skill, a :class:`~toolbox.exceptions.ToolboxError` (the
CLI's one-line message), or an unexpected outcome (another exception, with its traceback, a
recording that takes longer than ``--timeout``, a NaN, a skill file the toolbox cannot read back,
a generalisation the toolbox refuses); whether the generalisation is off (a discrete end more
than 10 % of the range beyond the reproduction's own miss from the new goal, a rhythmic swing
not within 10 % of x1.5); per dimension: the pattern called against the
manifest's truth, epsilon (Eq. 9) per sample, whether the success criteria pass ("verified": the
Eq. 13 similarity and the pattern kept by the virtual generalisations); and the wall time of the
learn command. Prints a table per source and split, then every failure with its message, every
pattern miss and every dimension that is not verified. Exits 1 on any unexpected outcome or
generalisation that is off.

Usage (a few minutes on 2 cores with the defaults)::

    PYTHONPATH=. .venv/bin/python bench/bench_real_learn.py [--n 8] [--seed 0] [--budget 6]
        [--columns all|manifest] [--timeout 300] [--real DIR] [--only SOURCE] [--keep DIR]
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import csv
import io
import math
import os
import signal
import statistics
import sys
import tempfile
import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
#: new goal of a discrete dimension: the demonstrated goal moved by this share of its range
GOAL_SHIFT = 0.3
#: new amplitude factor of a rhythmic dimension
AMPLITUDE = 1.5
#: a generalisation is wrong if a discrete end misses its new goal by more than this share of the
#: range (beyond the reproduction's own miss), or a rhythmic swing is off 1.5x by more than this
GENERALISATION_TOLERANCE = 0.1


@dataclass
class Recording:
    """One CSV of the corpus: its file, source, split and the truth of each listed column."""

    file: str
    source: str
    split: str
    truth: dict[str, str]


@dataclass
class Dimension:
    """What was learned for one column."""

    name: str
    truth: str | None
    pattern: str
    eps_per_sample: float
    verified: bool
    reason: str = ""  # why not verified


@dataclass
class Result:
    """The outcome of one recording."""

    rec: Recording
    outcome: str = "skill"  # "skill" | "ToolboxError" | "unexpected"
    message: str = ""
    wall: float = math.nan
    dims: list[Dimension] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    off: str = ""  # what is wrong with the generalisation, if anything


class Hang(BaseException):
    """A recording took longer than ``--timeout`` (a BaseException: no ``except Exception``)."""


def read_manifest(folder: Path) -> list[Recording]:
    """Every recording of ``folder/manifest.csv``, in the manifest's order."""
    recs: dict[str, Recording] = {}
    with (folder / "manifest.csv").open() as fh:
        for row in csv.DictReader(fh):
            rec = recs.setdefault(
                row["file"], Recording(row["file"], row["source"], row["split"], {})
            )
            rec.truth[row["column"]] = row["pattern"]
    return list(recs.values())


def sample(recs: list[Recording], n: int, seed: int) -> list[Recording]:
    """``n`` recordings per source, seeded, split evenly over the source's splits."""
    rng = np.random.default_rng(seed)
    by_source: dict[str, dict[str, list[Recording]]] = collections.defaultdict(dict)
    for r in recs:
        by_source[r.source].setdefault(r.split, []).append(r)
    out = []
    for source in sorted(by_source):
        splits = sorted(by_source[source])
        left = n
        for i, split in enumerate(splits):
            pool = by_source[source][split]
            want = min(len(pool), -(-left // (len(splits) - i)))  # ceil: share what is left
            picks = rng.choice(len(pool), size=want, replace=False)
            out += [pool[int(k)] for k in sorted(picks)]
            left -= want
    return out


@contextlib.contextmanager
def deadline(seconds: float) -> Iterator[None]:
    """Raise :class:`Hang` after ``seconds`` of wall time (SIGALRM; main thread only)."""

    def fire(_signum: int, _frame: Any) -> None:
        raise Hang(f"no result after {seconds:g} s")

    old = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def cli(argv: list[str]) -> tuple[int, str, str]:
    """``dmp-toolbox ARGV`` in this process: exit code, stdout, stderr.

    ``DMP_TOOLBOX_DEBUG=1`` is set, so an exception the CLI did not foresee propagates with its
    traceback instead of becoming the one-line "unexpected ..." message.
    """
    from toolbox.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def finite_skill(skill: Any) -> str:
    """An empty string if every stored number of the skill is finite, else what is not."""
    bad = []
    for d in skill.dimensions:
        values = [d.alpha_z, d.cost, d.similarity, *np.ravel(d.weights)]
        if d.period is not None:
            values.append(d.period)
        if not all(math.isfinite(float(v)) for v in values):
            bad.append(d.name)
    return f"non-finite numbers in the skill of {bad}" if bad else ""


def generalisation_request(skill: Any, demo: Any) -> tuple[dict[str, float], dict[str, float]]:
    """New goals (discrete, +30 % of the range) and amplitudes (rhythmic, x1.5) per dimension."""
    goal, amplitude = {}, {}
    for d in skill.dimensions:
        if d.pattern == "discrete":
            goal[d.name] = float(d.goal) + GOAL_SHIFT * float(np.ptp(demo.column(d.name)))
        else:
            amplitude[d.name] = AMPLITUDE
    return goal, amplitude


def check_generalisation(skill: Any, demo: Any, traj: Any, goal: dict[str, float]) -> list[str]:
    """What is wrong with ``traj`` (the CLI's generalisation), dimension by dimension."""
    rep = skill.reproduce()
    problems = []
    for d in skill.dimensions:
        y, r = traj.column(d.name), rep.column(d.name)
        span = float(np.ptp(demo.column(d.name))) or 1.0
        if d.pattern == "discrete":
            k = (goal[d.name] - float(d.start)) / ((float(d.goal) - float(d.start)) or 1.0)
            own = abs(float(r[-1]) - float(d.goal)) * max(1.0, abs(k))  # the reproduction's miss
            miss = abs(float(y[-1]) - goal[d.name])
            if miss > own + GENERALISATION_TOLERANCE * span:
                problems.append(
                    f"{d.name}: ends at {y[-1]:.4g}, {miss / span:.0%} of the range from the "
                    f"new goal {goal[d.name]:.4g} (the reproduction misses its goal by "
                    f"{abs(float(r[-1]) - float(d.goal)) / span:.0%})"
                )
        else:
            swing = float(np.ptp(y)) / (float(np.ptp(r)) or 1.0)
            if abs(swing - AMPLITUDE) > GENERALISATION_TOLERANCE * AMPLITUDE:
                problems.append(f"{d.name}: swing x{swing:.3g} of the reproduction's, asked x1.5")
    return problems


def run_one(rec: Recording, folder: Path, work: Path, args: argparse.Namespace) -> Result:
    """Learn, check, generalise, save and load one recording (see the module docstring)."""
    import toolbox as tb

    res = Result(rec)
    source = folder / rec.file
    stem = rec.file.replace("/", "__").removesuffix(".csv")
    if args.columns == "manifest":
        demo = tb.Demonstration.from_csv(source).select(list(rec.truth))
        source = work / f"{stem}.csv"
        demo.to_csv(source)
    skill_path, fig = work / f"{stem}.json", work / f"{stem}.png"
    argv = ["learn", str(source), "-o", str(skill_path), "--plot", str(fig)]
    argv += ["--budget", str(args.budget), "--seed", str(args.seed), "--quiet"]
    start = time.perf_counter()
    try:
        with deadline(args.timeout):
            code, _, err = cli(argv)
            res.wall = time.perf_counter() - start
            lines = err.strip().splitlines()
            res.warnings = [ln for ln in lines if ": warning: " in ln]
            if code == 2:
                res.outcome = "ToolboxError"
                res.message = next((ln for ln in lines if ": error: " in ln), err.strip())
                if skill_path.exists() or fig.exists():
                    res.outcome = "unexpected"
                    res.message += " (and a file was written all the same)"
                return res
            if code != 0:
                raise RuntimeError(f"learn exited {code}: {err.strip()}")
            skill = tb.load_skill(skill_path)
            problem = finite_skill(skill)
            if problem:
                raise RuntimeError(problem)
            if fig.read_bytes()[:8] != b"\x89PNG\r\n\x1a\n":
                raise RuntimeError(f"--plot wrote no PNG to {fig}")
            demo = tb.Demonstration.from_csv(source)
            for d in skill.dimensions:
                ver = d.verification
                why = []
                if not ver.similarity_passed:
                    why.append(f"r={d.similarity:.4f}")
                if not ver.pattern_kept:
                    why.append(f"generalisations analysed {','.join(ver.generalized_patterns)}")
                res.dims.append(
                    Dimension(
                        d.name,
                        rec.truth.get(d.name),
                        d.pattern,
                        float(d.cost) / skill.t.size,
                        bool(d.verified),
                        "; ".join(why),
                    )
                )
            goal, amplitude = generalisation_request(skill, demo)
            traj_path = work / f"{stem}_generalized.csv"
            argv = ["generalize", str(skill_path), "-o", str(traj_path)]
            argv += [f"--goal={n}={v!r}" for n, v in goal.items()]
            argv += [f"--amplitude={n}={v!r}" for n, v in amplitude.items()]
            code, _, err = cli(argv)
            if code != 0:
                raise RuntimeError(f"generalize exited {code}: {err.strip()}")
            traj = tb.Demonstration.from_csv(traj_path)
            if not np.all(np.isfinite(traj.Y)):
                raise RuntimeError("the generalised trajectory holds non-finite values")
            api = skill.generalize(goal=goal, amplitude=amplitude)
            if api.Y.shape != traj.Y.shape or not np.allclose(api.Y, traj.Y, rtol=1e-9, atol=0):
                raise RuntimeError("dmp-toolbox generalize and Skill.generalize disagree")
            res.off = "; ".join(check_generalisation(skill, demo, traj, goal))
            again = work / f"{stem}_again.json"
            skill.save(again)
            back = tb.load_skill(again)
            if not np.array_equal(back.reproduce().Y, skill.reproduce().Y):
                raise RuntimeError("a saved and loaded skill reproduces another trajectory")
    except Hang as exc:
        res.outcome, res.message = "unexpected", f"hang: {exc}"
    except tb.ToolboxError as exc:  # outside the CLI: load, generalize, save
        res.outcome, res.message = "unexpected", f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # every other exception is a finding
        res.outcome = "unexpected"
        res.message = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=-6)}"
    if math.isnan(res.wall):
        res.wall = time.perf_counter() - start
    return res


def share(ok: int, n: int) -> str:
    """``ok/n (p %)``, or ``-`` for nothing counted."""
    return f"{ok}/{n} ({100.0 * ok / n:.0f} %)" if n else "-"


def _table_row(source: str, split: str, rs: list[Result]) -> tuple[str, ...]:
    """One row of the report's table: the outcomes and shares of the recordings ``rs``."""
    dims = [d for r in rs for d in r.dims]
    truth = [d for d in dims if d.truth is not None]
    eps = [d.eps_per_sample for d in dims]
    walls = [r.wall for r in rs]
    return (
        source, split, str(len(rs)),
        str(sum(r.outcome == "skill" for r in rs)),
        str(sum(r.outcome == "ToolboxError" for r in rs)),
        str(sum(r.outcome == "unexpected" for r in rs)),
        str(sum(bool(r.off) for r in rs)),
        share(sum(d.pattern == d.truth for d in truth), len(truth)),
        share(sum(d.verified for d in dims), len(dims)),
        f"{statistics.median(eps):.3g}" if eps else "-",
        f"{statistics.median(walls):.1f} / {max(walls):.1f}",
    )  # fmt: skip


def report(results: list[Result]) -> None:
    """The table per source and split, then every failure, pattern miss and unverified one."""
    groups: dict[tuple[str, str], list[Result]] = collections.defaultdict(list)
    for r in results:
        groups[(r.rec.source, r.rec.split)].append(r)
    head = ("source", "split", "rec", "skill", "ToolboxError", "unexpected", "gen. off",
            "pattern right", "verified", "eps/sample (median)", "wall med / max [s]")  # fmt: skip
    rows = [head]
    for (source, split), rs in sorted(groups.items()):
        rows.append(_table_row(source, split, rs))
    rows.append(_table_row("all", "", results))
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    for k, row in enumerate(rows):
        print("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
        if k == 0 or k == len(rows) - 2:
            print("  ".join("-" * w for w in widths))
    failures = [r for r in results if r.outcome != "skill" or r.off]
    print(f"\nfailures ({len(failures)}):")
    for r in failures:
        what = r.message.rstrip() if r.outcome != "skill" else f"generalisation off: {r.off}"
        print(f"  {r.rec.file} [{r.outcome}, {r.wall:.1f} s]: {what}")
    misses = [(r, d) for r in results for d in r.dims if d.truth and d.pattern != d.truth]
    print(f"\npattern misses ({len(misses)}):")
    for r, d in misses:
        print(f"  {r.rec.file} {d.name}: called {d.pattern}, truth {d.truth}")
    unverified = [(r, d) for r in results for d in r.dims if not d.verified]
    print(f"\nnot verified ({len(unverified)}):")
    for r, d in unverified:
        print(f"  {r.rec.file} {d.name} ({d.pattern}): {d.reason}")


def main() -> int:
    """Parse the flags, run the sample, print the report; 1 on any unexpected outcome."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--real", type=Path, default=ROOT / "data" / "real", help="corpus folder")
    parser.add_argument("--n", type=int, default=8, help="recordings per source (default 8)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sample and the search")
    parser.add_argument("--budget", type=int, default=6, help="BO evaluations per dimension")
    parser.add_argument("--columns", choices=("all", "manifest"), default="all")
    parser.add_argument("--timeout", type=float, default=300.0, help="per recording [s]")
    parser.add_argument("--only", default=None, help="only sources whose name contains this")
    parser.add_argument("--keep", type=Path, default=None, help="keep the files written here")
    parser.add_argument("-v", "--verbose", action="store_true", help="a line per recording")
    args = parser.parse_args()
    os.environ["DMP_TOOLBOX_DEBUG"] = "1"  # unforeseen exceptions propagate with a traceback
    recs = sample(read_manifest(args.real), args.n, args.seed)
    if args.only:
        recs = [r for r in recs if args.only.lower() in r.source.lower()]
    print(
        f"{len(recs)} recordings from {args.real} (--n {args.n} per source, --seed {args.seed}), "
        f"dmp-toolbox learn --budget {args.budget}, columns: {args.columns}; "
        f"{time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}, "
        f"load {os.getloadavg()[0]:.1f}, {os.cpu_count()} CPUs",
        flush=True,
    )
    with contextlib.ExitStack() as stack:
        if args.keep is None:
            work = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="real_learn_")))
        else:
            work = args.keep
            work.mkdir(parents=True, exist_ok=True)
        results = []
        started = time.perf_counter()
        for i, rec in enumerate(recs, 1):
            res = run_one(rec, args.real, work, args)
            results.append(res)
            if args.verbose:
                pats = " ".join(
                    f"{d.name}={d.pattern[0]}{'' if d.truth in (None, d.pattern) else '!'}"
                    f"{'' if d.verified else '?'}"
                    for d in res.dims
                )
                off = " (generalisation off)" if res.off else ""
                print(f"[{i}/{len(recs)}] {rec.file}: {res.outcome}{off} {res.wall:.1f} s {pats}",
                      file=sys.stderr, flush=True)  # fmt: skip
    print(
        f"done in {time.perf_counter() - started:.0f} s, "
        f"{time.strftime('%H:%M:%S UTC', time.gmtime())}, load {os.getloadavg()[0]:.1f}\n"
    )
    report(results)
    return 1 if any(r.outcome == "unexpected" or r.off for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
