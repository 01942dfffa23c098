"""Saved plans read back to be drawn (``repro show``): the plan file ``repro plan --out``
writes or a cached plan of a reproduction (``results/**/*.json``; one JSON object each),
or a results file of ``repro sweep``, ``repro compare`` or ``repro bench`` (one record a
line), one record picked by its index in the file.

Drawing needs what the record keeps of its scenario (``scenario_data``) and its path
(``joints`` and ``end_points``): a plan file has both, a sweep's or a compare's records
have their path only when it ran with ``--keep-paths`` (for one without,
:func:`replan_command` is the ``repro plan`` that plans it again).
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path
from typing import Any

from ..atomic import shown
from ..errors import ReproError
from ..machine import machine_line
from ..planners.result import PlanResult
from ..scenarios.model import Scenario
from ..scenarios.spec import builtin_names
from .record import Record, ScenarioData
from .task import planner_of_label

PLAN_FILE = "a plan file of `repro plan --out` or a results file of `repro sweep`"


def plan_json(result: PlanResult, scenario: Scenario) -> dict[str, Any]:
    """What ``repro plan --out`` writes: the result's JSON, the scenario it was planned
    on (``scenario_data``, :class:`ScenarioData`), so that the file can be drawn alone, and
    the machine that planned it (as a run's record names it; an OMPL log of the file
    said "Running on not recorded")."""
    return {
        **result.to_json(),
        "scenario_data": ScenarioData.of(scenario).to_json(),
        "machine": machine_line(),
    }


def _objects(path: Path) -> list[Any]:
    """The JSON values of a plan file (one) or a results file (one a line; an unfinished
    last line, the write of a killed run, is left out)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ReproError(f"{shown(path)}: no such file; give {PLAN_FILE}") from None
    except IsADirectoryError:
        inside = sorted(p.name for p in path.glob("*.jsonl"))[:3]
        hint = f" (it holds {', '.join(shown(path / n) for n in inside)})" if inside else ""
        raise ReproError(f"{shown(path)}: is a folder; give {PLAN_FILE}{hint}") from None
    except UnicodeDecodeError:
        raise ReproError(f"{shown(path)}: not UTF-8 text; give {PLAN_FILE}") from None
    try:
        return [json.loads(text)]
    except RecursionError:
        raise ReproError(f"{shown(path)}: nested too deep to be a plan; give {PLAN_FILE}") from None
    except ValueError:
        pass
    lines = text.split("\n")
    torn = lines.pop()  # "" when the file ends with a newline
    out = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except (ValueError, RecursionError):
            raise ReproError(f"{shown(path)} line {n}: not JSON; give {PLAN_FILE}") from None
    if not out and not torn.strip():
        raise ReproError(f"{shown(path)}: empty; give {PLAN_FILE}")
    if not out:
        raise ReproError(f"{shown(path)}: not JSON; give {PLAN_FILE}")
    return out


def saved_plan(path: str | Path, index: int | None = None) -> Record:
    """Record ``index`` (0 first) of the plan or results file ``path``, with its scenario and
    its path; ``index`` may be left out when the file holds one record.  Raises
    :class:`ReproError` naming the file, the record and the fix."""
    path = Path(path)
    objects = _objects(path)
    n = len(objects)
    if index is None:
        if n > 1:
            raise ReproError(
                f"{shown(path)}: holds {n} records; pick one with --index N (0 to {n - 1})"
            )
        index = 0
    if not 0 <= index < n:
        held = "one record (--index 0)" if n == 1 else f"{n} records (--index 0 to {n - 1})"
        raise ReproError(f"{shown(path)}: no record {index}; the file holds {held}")
    where = f"{shown(path)}" if n == 1 else f"{shown(path)} record {index}"
    try:
        record = Record.from_json(objects[index])
    except KeyError as exc:
        raise ReproError(f"{where}: not a plan record (no {exc}); give {PLAN_FILE}") from None
    except (TypeError, ValueError, AttributeError) as exc:
        raise ReproError(f"{where}: not a plan record ({exc}); give {PLAN_FILE}") from None
    if record.scenario_data is None:
        raise ReproError(
            f"{where}: holds no scenario_data (written by an older repro); plan it again "
            "with `repro plan SCENARIO --out FILE.json`"
        )
    if record.joints is None or record.end_points is None or len(record.joints) == 0:
        raise ReproError(
            f"{where}: holds no path (joints null: repro sweep and repro compare keep paths "
            "only with --keep-paths, repro bench never); run it again with --keep-paths on a "
            f"new --out, or plan this one: {replan_hint(record)}"
        )
    return record


def replan_command(record: Record) -> str:
    """The ``repro plan`` command that plans ``record`` again with its path: its scenario
    (a built-in by name, else ``SCENARIO.toml``, its file), planner and seed, its ``--set``
    values and time limit, and its arm, wrist reading and lattice joints, or its backend
    (compare's default, analytic, is not plan's, bullet); every word quoted for a shell."""
    planner, wrist = planner_of_label(record.planner)
    data = record.scenario_data
    robot = data.robot if data is not None else ""
    scenario = record.scenario if record.scenario in builtin_names() else "SCENARIO.toml"
    words = ["plan", scenario, "--planner", planner, "--seed", str(record.seed)]
    if robot:
        words += ["--robot", robot]
        words += ["--wrist", wrist] if wrist else []
        words += ["--moved-joints", str(record.moved_joints)] if record.moved_joints else []
    else:
        words += ["--backend", record.backend]
    for key, value in record.overrides.items():
        shown_value = str(value).lower() if isinstance(value, bool) else str(value)
        words += ["--set", f"{key}={shown_value}"]
    if record.time_limit:
        words += ["--time-limit", f"{record.time_limit:g}"]
    return "repro " + " ".join(shlex.quote(w) for w in [*words, "--out", "FILE.json"])


def replan_hint(record: Record) -> str:
    """:func:`replan_command` in backticks, with what ``SCENARIO.toml`` stands for."""
    command = replan_command(record)
    where = f" (SCENARIO.toml: the file of {record.scenario})" if "SCENARIO.toml" in command else ""
    return f"`{command}`{where}"


def saved_records(path: str | Path) -> list[Record]:
    """Every record of the plan or results file ``path`` (a result JSON of ``repro plan
    --out``, or the JSON lines of a sweep, compare or benchmark), paths or not; raises
    :class:`ReproError` naming the file, the record and the fix."""
    path = Path(path)
    objects = _objects(path)
    out = []
    for n, obj in enumerate(objects):
        where = f"{shown(path)}" if len(objects) == 1 else f"{shown(path)} record {n}"
        try:
            out.append(Record.from_json(obj))
        except KeyError as exc:
            raise ReproError(f"{where}: not a plan record (no {exc}); give {PLAN_FILE}") from None
        except (TypeError, ValueError, AttributeError) as exc:
            raise ReproError(f"{where}: not a plan record ({exc}); give {PLAN_FILE}") from None
    return out
