"""``repro export`` of the arm runs' JSON lines (``repro benchmark-mbm``, and ``repro
compare`` or ``sweep`` with ``--robot``): CSV, and OMPL benchmark logs for Planner Arena
through the same writer as the PUMA560's records (:func:`.export.ompl_log_text`), each
arm result seen as the record that writer reads (:class:`ArmRow`)."""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..atomic import shown, write_text_atomic
from ..errors import ReproError

ARM_KEYS = ("planner", "robot", "scenario", "success", "dense_valid", "joint_length")
"""Keys every arm result has (a line with them all is an arm result)."""
CSV_COLUMNS = (
    "planner",
    "robot",
    "scenario",
    "scene",
    "seed",
    "success",
    "reason",
    "plan_s",
    "checks",
    "motion_checks",
    "unproven",
    "extreme_points",
    "moves",
    "joint_length",
    "dtheta_sum",
    "dx_sum",
    "min_clearance",
    "dense_valid",
    "at_goal",
)
"""The CSV's columns, in order (lengths m, angles rad, times s)."""


def is_arm_results(path: str | Path) -> bool:
    """Is the first line of ``path`` an arm result?"""
    try:
        with open(path, encoding="utf-8") as f:
            first = json.loads(f.readline())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return False
    return isinstance(first, dict) and (
        first.get("kind") == "ik" or all(k in first for k in ARM_KEYS)
    )


def read_arm_results(path: str | Path) -> list[dict[str, Any]]:
    """The plans of an arm runs' file (its numeric-IK lines left out); a line that is not
    an arm result is refused with its number."""
    out = []
    text = Path(path).read_text(encoding="utf-8")
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ReproError(f"{shown(path)}: line {n} is not JSON ({exc.msg})") from None
        if isinstance(row, dict) and row.get("kind") == "ik":
            continue
        if not isinstance(row, dict) or not all(k in row for k in ARM_KEYS):
            raise ReproError(f"{shown(path)}: line {n} is not an arm result")
        out.append(row)
    if not out:
        raise ReproError(f"{shown(path)}: no arm plan in it")
    return out


def arm_csv_text(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow(["" if r.get(c) is None else r.get(c) for c in CSV_COLUMNS])
    return buf.getvalue()


@dataclass(frozen=True)
class _Params:
    values: dict[str, Any]

    def as_dict(self) -> dict[str, Any]:
        return dict(self.values)


@dataclass(frozen=True)
class ArmRow:
    """An arm result as :func:`~.export.ompl_log_text` reads a record: Δθ_sum is the
    path's L1 joint travel, s_sum its moves, ΔX the tip's travel, the final distance
    unknown (empty)."""

    scenario: str
    planner: str
    machine: str
    time_limit: float
    plan_s: float
    seed: int
    success: bool
    reason: str
    dtheta_sum: float
    s_sum: int
    dx_executed: float
    extreme_points: tuple[int, ...]
    min_clearance: float
    checks: int
    motion_checks: int
    final_distance: float
    params: _Params

    @classmethod
    def of(cls, r: dict[str, Any]) -> ArmRow:
        return cls(
            scenario=f"{r['robot']}/{r['scenario']}",
            planner=r["planner"],
            machine=r.get("machine", ""),
            time_limit=float(r.get("time_limit", 0.0)),
            plan_s=float(r["plan_s"]),
            seed=int(r["seed"]),
            success=bool(r["success"]),
            reason=str(r.get("reason", "")),
            dtheta_sum=float(r["dtheta_sum"]),
            s_sum=int(r.get("moves", 0)),
            dx_executed=float(r["dx_sum"]),
            extreme_points=tuple(range(int(r.get("extreme_points", 0)))),
            min_clearance=float(r["min_clearance"]),
            checks=int(r["checks"]),
            motion_checks=int(r["motion_checks"]),
            final_distance=math.nan,
            params=_Params(r.get("params", {})),
        )


def write_arm_csv(rows: list[dict[str, Any]], path: str | Path) -> None:
    write_text_atomic(path, arm_csv_text(rows))
