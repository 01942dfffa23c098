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
from ..scenarios.spec import PUMA
from .compare import step_kind

COLUMNS: tuple[tuple[str, str], ...] = (
    ("scenario", "the scenario's name"),
    ("robot", "the arm: puma560 (Table 1), a shipped arm's name or its file's"),
    ("planner", "the planner's name"),
    ("seed", "the planner's seed"),
    ("backend", "the collision world planned on (the PUMA560's analytic or bullet; exact)"),
    ("success", "whether the plan reached the goal (true/false)"),
    ("reason", "why the plan ended"),
    ("steps", "what s_sum counts: lattice steps or path segments (they do not compare)"),
    ("s_sum", "Eq. (18)'s step count of the solution (empty when the plan failed)"),
    (
        "dtheta_sum_rad",
        "Eq. (19): the summed joint changes of the lattice's joints (the PUMA560's 1-3), rad "
        "(empty: failed)",
    ),
    (
        "dx_sum_m",
        "Eqs. (20)-(21): the control point's (the PUMA560's wrist centre's) path along the "
        "executed motion, m (empty: failed)",
    ),
    ("joint_length_rad", "the joint path's length, each move's L2 norm summed (empty: failed)"),
    ("tip_travel_m", "the tool frame's travel along the executed motion, m (empty: failed)"),
    ("travelled_s_sum", "s_sum of what was travelled, until the goal or the failure"),
    ("travelled_dtheta_sum_rad", "dtheta_sum of what was travelled, rad"),
    ("travelled_dx_sum_m", "dx_sum of what was travelled, m"),
    ("extreme_points", "how many extreme points (traps) the plan met"),
    ("final_distance_m", "the control point's distance from the goal point at the end, m"),
    (
        "min_clearance_mm",
        "the smallest clearance of the arm's collision model along the path, mm (empty: no "
        "obstacles)",
    ),
    ("dense_valid", "another arm: whether the path re-checked every 0.01 rad is free"),
    ("plan_time_s", "planning time, s (machine-dependent)"),
    ("checks", "configurations the one checker was asked about"),
    ("motion_checks", "motions the one checker validated"),
    ("motion_unproven", "motions the checker could not prove free"),
    ("time_limit_s", "the time limit the plan ran under, s (0: a built-in's own budgets)"),
    ("machine", "the CPU and core count of the machine that planned it"),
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
        "scenario": text_cell(r.scenario),
        "robot": text_cell(r.robot or PUMA),
        "planner": text_cell(r.planner),
        "seed": str(r.seed),
        "backend": r.backend,
        "success": "true" if solved else "false",
        "reason": text_cell(r.reason),
        "steps": steps,
        "s_sum": _number(r.s_sum) if solved else "",
        "dtheta_sum_rad": _number(r.dtheta_sum) if solved else "",
        "dx_sum_m": _number(r.dx_executed) if solved else "",
        "joint_length_rad": _number(r.joint_length) if solved else "",
        "tip_travel_m": _number(r.tip_travel) if solved else "",
        "travelled_s_sum": _number(r.s_sum),
        "travelled_dtheta_sum_rad": _number(r.dtheta_sum),
        "travelled_dx_sum_m": _number(r.dx_executed),
        "extreme_points": str(len(r.extreme_points)),
        "final_distance_m": _number(r.final_distance),
        "min_clearance_mm": _number(clearance),
        "dense_valid": "" if r.dense_valid is None else _cell(r.dense_valid),
        "plan_time_s": _number(r.plan_s, 6),
        "checks": str(r.checks),
        "motion_checks": str(r.motion_checks),
        "motion_unproven": str(r.motion_unproven),
        "time_limit_s": _number(r.time_limit),
        "machine": text_cell(r.machine),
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
    if isinstance(v, int):
        return str(v)
    return text_cell(str(v))


FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
"""What a spreadsheet reads as the start of a formula in a cell (OWASP's CSV injection)."""


def text_cell(v: str) -> str:
    """A text cell as a spreadsheet cannot run it: one starting as a formula would
    (:data:`FORMULA_STARTS`) gets a leading apostrophe, as OWASP's CSV-injection guidance
    says; numbers are written by :func:`_number`, never through here."""
    return "'" + v if v.startswith(FORMULA_STARTS) else v


def csv_text(records: Sequence[Record]) -> str:
    """The records as CSV: a header of :data:`COLUMNS`, then the ``set_*`` and ``tag_*``
    columns the records have (sorted), then a row per record in the file's order."""
    planners = dict.fromkeys(r.planner for r in records)
    kinds = {p: step_kind([r for r in records if r.planner == p]) for p in planners}
    rows = [row(r, kinds[r.planner]) for r in records]
    extra = sorted({k for cells in rows for k in cells} - {name for name, _ in COLUMNS})
    header = [name for name, _ in COLUMNS] + extra
    buf = io.StringIO()
    writer = csv.DictWriter(buf, header, restval="", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def _planners(records: Sequence[Record]) -> list[str]:
    return list(dict.fromkeys(configuration(r) for r in records))


def configuration(r: Record) -> str:
    """The planner configuration a record's run is, as an OMPL log names it: the planner,
    with its overrides when it has any (a sweep's settings are configurations of their
    own, ``improved[b=0.5]``), in one word (OMPL's reader keeps a line's words)."""
    over = ",".join(f"{k}={v}" for k, v in sorted(r.overrides.items()))
    return one_word(f"{r.planner}[{over}]" if over else r.planner)


def one_word(text: str) -> str:
    """``text`` with its white space as ``_``: OMPL's reader splits lines at white space."""
    return "_".join(text.split()) or "_"


def write_csv(records: Sequence[Record], path: str | Path) -> Path:
    """The CSV of ``records`` at ``path`` (written atomically; ``-`` for standard output)."""
    write_text_atomic(path, csv_text(records))
    return Path(path)


OMPL_STATUS = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)
"""OMPL's ``PlannerStatus`` names, in its order: the ``status ENUM`` of a log's runs."""

OMPL_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("time REAL", "planning time, s"),
    ("solved BOOLEAN", "reached the goal"),
    ("status ENUM", "Exact solution; Timeout at the time limit; else Approximate solution"),
    ("solution length REAL", "Δθ_sum of the solution (Eq. 19, rad; empty when it failed)"),
    ("seed INTEGER", "the planner's seed"),
    ("s_sum INTEGER", "Eq. (18), the solution's steps (empty when it failed)"),
    ("dtheta_sum REAL", "Eq. (19), rad (empty when it failed)"),
    ("dx_sum REAL", "Eqs. (20)-(21) along the executed motion, m (empty when it failed)"),
    ("extreme_points INTEGER", "traps met"),
    ("clearance REAL", "the smallest link-ball clearance along the path, m"),
    ("checks INTEGER", "configurations checked"),
    ("motion_checks INTEGER", "motions validated"),
    ("final_distance REAL", "distance from the goal at the end, m"),
)
"""The per-run properties of an exported OMPL benchmark log: OMPL's own four, then ours."""


UNRECORDED_DATE = "1970-01-01 00:00:00"
"""The date a log gives: the runs' own dates are not recorded (so the same records give
the same bytes)."""


def _status(r: Record) -> int:
    if r.success:
        return OMPL_STATUS.index("Exact solution")
    if "time limit" in r.reason:
        return OMPL_STATUS.index("Timeout")
    return OMPL_STATUS.index("Approximate solution")


def _log_value(x: Any) -> str:
    if isinstance(x, bool):
        return "1" if x else "0"
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    return str(x) if isinstance(x, int) else f"{x:.12g}"


def _run_values(r: Record) -> list[str]:
    solved = r.success is True
    values: list[Any] = [
        r.plan_s,
        solved,
        _status(r),
        r.dtheta_sum if solved else None,
        r.seed,
        r.s_sum if solved else None,
        r.dtheta_sum if solved else None,
        r.dx_executed if solved else None,
        len(r.extreme_points),
        r.min_clearance,
        r.checks,
        r.motion_checks,
        r.final_distance,
    ]
    return [_log_value(v) for v in values]


def experiment(r: Record) -> str:
    """The OMPL experiment a record belongs to: its scenario, and on another arm than the
    PUMA560 ``ROBOT/SCENARIO`` (one problem's name on two arms is two experiments)."""
    return f"{r.robot}/{r.scenario}" if r.robot else r.scenario


def _host(machines: Sequence[str]) -> str:
    """The log's host, one word (OMPL's reader keeps the line's last word): the runs'
    machine by its CPU and cores, or how many machines ran them."""
    one = machines[0] if len(machines) == 1 else f"{len(machines)} machines"
    return one.replace(", ", "_").replace(" ", "_")


def ompl_log_text(records: Sequence[Record], scenario: str, version: str) -> str:
    """One experiment's records (:func:`experiment`) as an OMPL benchmark log (the format
    ``ompl.tools``' reader, ``ompl_benchmark_statistics``, turns into Planner Arena's
    database): the scenario is the experiment, each planner a planner, each seed a run."""
    mine = [r for r in records if experiment(r) == scenario]
    planners = _planners(mine)
    machines = sorted({r.machine for r in mine if r.machine}) or ["not recorded"]
    limits = sorted({r.time_limit for r in mine})
    runs = max((sum(configuration(r) == p for r in mine) for p in planners), default=0)
    spent = sum(r.plan_s for r in mine if math.isfinite(r.plan_s))
    lines = [
        f"repro version {version}",
        f"Experiment {one_word(scenario)}",
        "0 experiment properties",
        f"Running on {_host(machines)}",
        f"Starting at {UNRECORDED_DATE}",
        "<<<|",
        f"repro: {len(mine)} plans of scenario {scenario} by {', '.join(planners)}; the "
        f"runs' dates are not recorded ({UNRECORDED_DATE} stands for none) and the host is "
        "named by its CPU",
        "|>>>",
        "<<<|",
        *(f"{m}" for m in machines),
        "|>>>",
        f"{min((r.seed for r in mine), default=0)} is the random seed",
        f"{max(limits, default=0.0):g} seconds per run",
        "0 MB per run",
        f"{runs} runs per planner",
        f"{spent:.6g} seconds spent to collect the data",
        "1 enum types",
        "status|" + "|".join(OMPL_STATUS),
        f"{len(planners)} planners",
    ]
    for p in planners:
        rs = [r for r in mine if configuration(r) == p]
        settings = sorted(rs[0].params.as_dict().items())
        lines += [p, f"{len(settings)} common properties"]
        lines += [f"{k} = {v}" for k, v in settings]
        lines.append(f"{len(OMPL_PROPERTIES)} properties for each run")
        lines += [name for name, _ in OMPL_PROPERTIES]
        lines.append(f"{len(rs)} runs")
        lines += ["; ".join(_run_values(r)) + "; " for r in rs]
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_ompl_logs(records: Sequence[Record], out: str | Path, version: str) -> list[Path]:
    """The OMPL benchmark log of ``records`` at ``out`` when they hold one scenario; else
    one log per scenario, ``<scenario>.log``, in the folder ``out`` (created)."""
    scenarios = list(dict.fromkeys(experiment(r) for r in records))
    out = Path(out)
    if len(scenarios) == 1:
        write_text_atomic(out, ompl_log_text(records, scenarios[0], version))
        return [out]
    paths, taken = [], set()
    for s in scenarios:
        stem, k = _file_name(s), 1
        while stem.lower() in taken:  # two names that sanitise alike: two files
            k += 1
            stem = f"{_file_name(s)}-{k}"
        taken.add(stem.lower())
        path = out / f"{stem}.log"
        write_text_atomic(path, ompl_log_text(records, s, version))
        paths.append(path)
    return paths


def _file_name(name: str) -> str:
    """A scenario's name as a file name: what is not a letter, digit, ``-``, ``_`` or
    ``.`` becomes ``_``."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "scenario"
