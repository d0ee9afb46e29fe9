"""The paper's tables of learned patterns and parameters (Table II, Table III)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ...skill import DimensionSkill, Skill
from ...skill.orientation_skill import OrientationSkill

__all__ = ["cell", "pattern_rows", "table_ii_markdown", "table_iii_markdown"]


def cell(pattern: str, alpha_z: float, nfs: int) -> str:
    """The paper's ``Pattern(alpha_z, nfs)`` cell, e.g. ``Discrete (3.17, 138)``."""
    return f"{pattern.capitalize()} ({alpha_z:.2f}, {nfs})"


def pattern_rows(
    skills: Mapping[tuple[int, int], Skill], expected: Mapping[int, Mapping[str, str]]
) -> list[dict[str, Any]]:
    """One row per learned dimension.

    Args:
        skills: ``(group, demonstration number)`` -> skill; the group is the mode (whiteboard) or
            0 (stacking).
        expected: group -> dimension name -> the demonstrated pattern.

    Returns:
        Rows with keys ``mode, demonstration, dimension, expected, pattern, alpha_z, nfs,
        epsilon, verified, cell``; a skill with an orientation adds one row after its
        dimensions, dimension ``q`` (its expected pattern is ``expected[group]["q"]``).
    """
    rows = []
    for (group, number), skill in sorted(skills.items()):
        parts: list[tuple[str, DimensionSkill | OrientationSkill]]
        parts = [(d.name, d) for d in skill.dimensions]
        if skill.orientation is not None:
            parts.append(("q", skill.orientation))
        for name, d in parts:
            rows.append(
                {
                    "mode": group,
                    "demonstration": number,
                    "dimension": name,
                    "expected": expected.get(group, {}).get(name, ""),
                    "pattern": d.pattern,
                    "alpha_z": round(float(d.alpha_z), 4),
                    "nfs": int(d.nfs),
                    "epsilon": float(d.cost),
                    "verified": bool(d.verified),
                    "cell": cell(d.pattern, d.alpha_z, d.nfs),
                }
            )
    return rows


def _lookup(rows: Sequence[Mapping[str, Any]]) -> dict[tuple[int, int, str], Mapping[str, Any]]:
    return {(r["mode"], r["demonstration"], r["dimension"]): r for r in rows}


def _mark(row: Mapping[str, Any] | None) -> str:
    if row is None:
        return "-"
    wrong = "" if row["pattern"] == row["expected"] else " **(wrong)**"
    return f"{row['cell']}{wrong}"


def table_ii_markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    """Table II in the paper's layout: one line per demonstration, ``Pattern(alpha_z, nfs)``."""
    table = _lookup(rows)
    numbers = sorted({r["demonstration"] for r in rows})
    lines = [
        "| D | Mode 1 x | Mode 1 y | Mode 2 x | Mode 2 y |",
        "|---|---|---|---|---|",
    ]
    for n in numbers:
        cells = [_mark(table.get((m, n, name))) for m in (1, 2) for name in ("x", "y")]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table_iii_markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    """Table III in the paper's layout: per demonstration, alpha_z and nfs of x, y, z."""
    table = _lookup(rows)
    numbers = sorted({r["demonstration"] for r in rows})
    lines = ["| D | x | y | z |", "|---|---|---|---|"]
    for n in numbers:
        cells = [_mark(table.get((0, n, name))) for name in ("x", "y", "z")]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
