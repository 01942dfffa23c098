"""``repro export``: a results file flattened for pandas and spreadsheets.

One row per plan, one column per quantity, the unit in the column's name
(``dtheta_sum_rad``).  A failed plan has no path: its ``s_sum``, ``dtheta_sum_rad`` and
``dx_sum_m`` are empty (``NaN`` in pandas), so that a mean over a column is a mean over
solutions; what it travelled until it failed is in the ``travelled_*`` columns, given for
every plan.  ``steps`` says what ``s_sum`` counts (lattice steps or path segments,
:func:`repro.studies.compare.step_kind`): the two do not compare.  The parameters a sweep
set are ``set_<name>`` columns, a benchmark's tags ``tag_<name>``.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from ..runs.record import Record
from .compare import step_kind

COLUMNS: tuple[tuple[str, str], ...] = (
    ("scenario", "the scenario's name"),
    ("planner", "the planner's name"),
    ("seed", "the planner's seed"),
    ("backend", "the collision world planned on (analytic or bullet)"),
    ("success", "whether the plan reached the goal (true/false)"),
    ("reason", "why the plan ended"),
    ("steps", "what s_sum counts: lattice steps or path segments (they do not compare)"),
    ("s_sum", "Eq. (18)'s step count of the solution (empty when the plan failed)"),
    ("dtheta_sum_rad", "Eq. (19): the summed joint changes of joints 1-3, rad (empty: failed)"),
    (
        "dx_sum_m",
        "Eqs. (20)-(21): the wrist centre's path along the executed motion, m (empty: failed)",
    ),
    ("travelled_s_sum", "s_sum of what was travelled, until the goal or the failure"),
    ("travelled_dtheta_sum_rad", "dtheta_sum of what was travelled, rad"),
    ("travelled_dx_sum_m", "dx_sum of what was travelled, m"),
    ("extreme_points", "how many extreme points (traps) the plan met"),
    ("final_distance_m", "the wrist centre's distance from the goal at the end, m"),
    ("min_clearance_mm", "the smallest link-ball clearance along the path, mm (empty: no balls)"),
    ("plan_time_s", "planning time, s (machine-dependent)"),
    ("checks", "configurations the one checker was asked about"),
    ("motion_checks", "motions the one checker validated"),
    ("motion_unproven", "motions the checker could not prove free"),
    ("task_id", "the plan's key in the results file"),
)
"""The fixed columns, in order, with what each holds (``repro export --help`` lists them)."""


def _number(x: float | None, digits: int = 12) -> str:
    """A number as a cell: empty when missing or not finite, else ``digits`` significant
    digits (the float's noise beyond them dropped)."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    if isinstance(x, bool) or isinstance(x, int):
        return str(int(x))
    return f"{x:.{digits}g}"


def row(r: Record, steps: str) -> dict[str, str]:
    """The cells of record ``r`` (``steps``: what its planner's s_sum counts)."""
    solved = r.success is True
    clearance = None if r.min_clearance is None else 1e3 * r.min_clearance
    cells: dict[str, Any] = {
        "scenario": r.scenario,
        "planner": r.planner,
        "seed": str(r.seed),
        "backend": r.backend,
        "success": "true" if solved else "false",
        "reason": r.reason,
        "steps": steps,
        "s_sum": _number(r.s_sum) if solved else "",
        "dtheta_sum_rad": _number(r.dtheta_sum) if solved else "",
        "dx_sum_m": _number(r.dx_executed) if solved else "",
        "travelled_s_sum": _number(r.s_sum),
        "travelled_dtheta_sum_rad": _number(r.dtheta_sum),
        "travelled_dx_sum_m": _number(r.dx_executed),
        "extreme_points": str(len(r.extreme_points)),
        "final_distance_m": _number(r.final_distance),
        "min_clearance_mm": _number(clearance),
        "plan_time_s": _number(r.plan_s, 6),
        "checks": str(r.checks),
        "motion_checks": str(r.motion_checks),
        "motion_unproven": str(r.motion_unproven),
        "task_id": r.task_id,
    }
    for k, v in r.overrides.items():
        cells[f"set_{k}"] = _cell(v)
    for k, v in r.tags.items():
        cells[f"tag_{k}"] = _cell(v)
    return cells


def _cell(v: Any) -> str:
    if isinstance(v, float):
        return _number(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def csv_text(records: Sequence[Record]) -> str:
    """The records as CSV: a header of :data:`COLUMNS`, then the ``set_*`` and ``tag_*``
    columns the records have (sorted), then a row per record in the file's order."""
    kinds = {p: step_kind([r for r in records if r.planner == p]) for p in _planners(records)}
    rows = [row(r, kinds[r.planner]) for r in records]
    extra = sorted({k for cells in rows for k in cells} - {name for name, _ in COLUMNS})
    header = [name for name, _ in COLUMNS] + extra
    buf = io.StringIO()
    writer = csv.DictWriter(buf, header, restval="", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def _planners(records: Sequence[Record]) -> list[str]:
    return list(dict.fromkeys(r.planner for r in records))


def write_csv(records: Sequence[Record], path: str | Path) -> Path:
    """The CSV of ``records`` at ``path`` (written atomically; ``-`` for standard output)."""
    write_text_atomic(path, csv_text(records))
    return Path(path)
