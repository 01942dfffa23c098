"""Scenarios: a goal, a start, obstacle balls and boxes, and planner overrides, from TOML.

File format (all lengths m, angles rad, base frame)::

    name = "paper-5.1"
    goal = [0.35, -0.25, 0.40]     # the wrist-centre target X_g0
    start = [0, 0, 0, 0, 0, 0]     # optional; default T0 of Table 3
    [[obstacles]]                  # balls, as the paper gives them
    center = [0.40, -0.30, -0.15]
    radius = 0.25
    [[boxes]]                      # optional raw obstacles, turned into balls by Sec. 3.1
    center = [0.6, 0.0, 0.2]
    size = [0.1, 0.1, 0.5]
    rpy = [0, 0, 0]                # optional orientation (roll, pitch, yaw about x, y, z)
    [planner]                      # optional overrides of repro.planners.params.PlannerParams

Built-in scenarios (``paper-5.1``, ``paper-5.2``) ship with the package and can be named
instead of a path.  Every problem raises :class:`~repro.errors.ReproError` with a message
that names the file and the key.
"""

from __future__ import annotations

import functools
import math
import tomllib
import unicodedata
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import shown
from ..errors import ReproError, did_you_mean
from ..robot.chain import Chain
from ..robot.model import PUMA560
from ..world.obstacles import Ball, Box, box_to_balls, rotation_from_rpy
from .model import T0, Scenario
from .spec import is_arm_scenario, read_spec
from .validate import validate

TOP_KEYS = {"name", "goal", "start", "obstacles", "boxes", "planner"}
BALL_KEYS = {"center", "radius"}
BOX_KEYS = {"center", "size", "rpy"}
PYTHON_BOX_KEYS = {"center", "size", "rotation"}
"""A :class:`Box` built in Python, as a table: its rotation matrix in place of ``rpy``."""
MAX_ABS = 1000.0
"""No coordinate or size in a scenario may exceed this (m or rad): a sanity bound."""
MAX_DEPTH = 8
"""Most lists and tables inside each other in a scenario file (its own need at most 4:
the file, ``[[boxes]]``, one box, its ``center``)."""
MAX_NAME = 100
"""Longest scenario name, in characters (a name heads summaries, tables and plots)."""


def load_scenario(spec: str | Path, robot: Chain = PUMA560) -> Scenario:
    """Load a scenario from a path, or a built-in one by name, and validate it."""
    return parse_scenario(read_spec(spec), shown(spec), robot)


@functools.lru_cache(maxsize=4096)
def parse_cached(text: str, source: str) -> Scenario:
    """:func:`parse_scenario`, once per text and source: a reproduction keys hundreds of
    runs over a few dozen scenarios, validation runs inverse kinematics, and the workers a
    run forks inherit the scenarios its tasks parsed (a few megabytes for the 4,096 kept)."""
    return parse_scenario(text, source)


def expand_specs(specs: list[str]) -> list[tuple[str, str, str]]:
    """Scenario names, files or folders of .toml files to (spec, name, TOML text), each
    validated with its file named in errors."""
    out = []
    for spec in specs:
        if str(spec) == "":
            read_spec(spec)  # refused: an empty path is no folder either
        p = Path(spec)
        files = sorted(p.glob("*.toml")) if p.is_dir() else [p]
        if p.is_dir() and not files:
            raise ReproError(f"{shown(spec)}: no .toml files in this folder")
        for f in files:
            text = read_spec(f)
            out.append((str(f), scenario_name(text, f), text))
    return out


def scenario_name(text: str, spec: str | Path) -> str:
    """The name of the scenario ``text`` (the file ``spec``): a PUMA560 scenario parsed
    and validated, an arm scenario's ``name`` (its file's stem by default; it is validated
    for its arm when a task is made of it, :mod:`repro.runs.posed`)."""
    if is_arm_scenario(text):
        name = tomllib.loads(text).get("name", Path(spec).stem)
        return str(name)
    return parse_cached(text, shown(spec)).name


def check_distinct_scenarios(scenarios: list[tuple[str, str, str]]) -> None:
    """Refuse a scenario given twice, or two scenarios of one name (:func:`expand_specs`'s
    triples; an empty name is not checked): the name pairs a study's runs, and one
    scenario twice would count its plans twice."""
    names: dict[str, str] = {}
    specs: set[str] = set()
    for spec, name, _ in scenarios:
        if spec in specs:
            raise ReproError(f"{shown(spec)}: given twice; give each scenario once")
        specs.add(spec)
        if not name:  # a caller that did not read the names: the files alone are checked
            continue
        if name in names:
            raise ReproError(
                f"{shown(spec)}: its scenario name {name!r} is also {shown(names[name])}'s; "
                "the name pairs the runs, give each scenario its own"
            )
        names[name] = spec


def _vector(where: str, key: str, value: Any, n: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise ReproError(f"{where}: '{key}' must be a list of {n} numbers, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ReproError(f"{where}: '{key}' must hold numbers, got {v!r}")
        if not math.isfinite(v):
            raise ReproError(f"{where}: '{key}' must be finite, got {v}")
        if abs(v) > MAX_ABS:
            raise ReproError(f"{where}: '{key}' values must lie within ±{MAX_ABS:g}, got {v}")
        out.append(float(v))
    return tuple(out)


def _positive(where: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ReproError(f"{where}: '{key}' must be a number, got {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise ReproError(f"{where}: '{key}' must be a positive finite number, got {value}")
    if value > MAX_ABS:
        raise ReproError(f"{where}: '{key}' must be at most {MAX_ABS:g}, got {value}")
    return float(value)


def _unknown(where: str, data: dict, allowed: set[str]) -> None:
    extra = sorted(set(data) - allowed)
    if extra:
        hint = did_you_mean(str(extra[0]), sorted(allowed))
        raise ReproError(
            f"{where}: unknown key {extra[0]!r}; {hint}allowed: {', '.join(sorted(allowed))}"
        )


def _depth(value: Any) -> int:
    """How many lists and tables ``value`` holds inside each other (counted without
    recursion, so any depth is measured)."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict | list):
            deepest = max(deepest, d)
            stack.extend((x, d + 1) for x in (v.values() if isinstance(v, dict) else v))
    return deepest


def _tables(src: str, data: dict, key: str) -> list[dict]:
    items = data.get(key, [])
    if not isinstance(items, list) or not all(isinstance(t, dict) for t in items):
        raise ReproError(f"{src}: '{key}' must be an array of tables ([[{key}]])")
    return items


def parse_scenario(text: str, source: str = "<memory>", robot: Chain = PUMA560) -> Scenario:
    """Parse and validate scenario TOML text; ``source`` names it in error messages (as
    its ``repr`` when it holds unprintable characters)."""
    source = shown(source)
    deep = f"{source}: nests too deeply (arrays or tables more than {MAX_DEPTH} levels inside "
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise ReproError(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ReproError(deep + "each other); no scenario key takes that") from None
    if _depth(data) > MAX_DEPTH:
        raise ReproError(deep + "each other); no scenario key takes that")
    _unknown(source, data, TOP_KEYS)
    for key in ("name", "goal"):
        if key not in data:
            raise ReproError(f"{source}: missing key '{key}'")
    name = _name(source, data["name"])
    planner = data.get("planner", {})
    if not isinstance(planner, dict):
        raise ReproError(f"{source}: 'planner' must be a table ([planner])")
    scenario = Scenario(
        name=name,
        goal=_vector(source, "goal", data["goal"], 3),
        start=_vector(source, "start", data.get("start", list(T0)), 6),
        obstacles=_balls(source, data),
        boxes=_boxes(source, data),
        planner=dict(planner),
        source=source,
    )
    validate(scenario, robot)
    return scenario


def _name(source: str, name: Any) -> str:
    """The scenario's name: a non-empty one-line string of printable characters."""
    if not isinstance(name, str) or not name.strip():
        raise ReproError(
            f"{source}: 'name' must be a non-empty string (not only spaces), got {name!r}"
        )
    if len(name) > MAX_NAME:
        raise ReproError(f"{source}: 'name' is {len(name)} characters long; use at most {MAX_NAME}")
    bad = [c for c in name if unicodedata.category(c) in {"Cc", "Cf", "Cs", "Zl", "Zp"}]
    if bad:
        raise ReproError(
            f"{source}: 'name' holds the control character {bad[0]!r} (in {name!r}); use "
            "printable characters only"
        )
    return name


def _balls(source: str, data: dict) -> tuple[Ball, ...]:
    tables = _tables(source, data, "obstacles")
    return tuple(_ball(f"{source}: obstacles[{i}]", t) for i, t in enumerate(tables))


def _ball(where: str, t: dict) -> Ball:
    """One ``[[obstacles]]`` table as a :class:`Ball`: its keys, centre and radius checked."""
    _unknown(where, t, BALL_KEYS)
    for key in BALL_KEYS:
        if key not in t:
            raise ReproError(f"{where}: missing key '{key}'")
    return Ball(_vector(where, "center", t["center"], 3), _positive(where, "radius", t["radius"]))


def _boxes(source: str, data: dict) -> tuple[Box, ...]:
    tables = _tables(source, data, "boxes")
    return tuple(_box(f"{source}: boxes[{i}]", t) for i, t in enumerate(tables))


def _box(where: str, t: dict, allowed: set[str] = BOX_KEYS) -> Box:
    """One ``[[boxes]]`` table as a :class:`Box`: its keys, size, orientation and centre
    checked, and that Sec. 3.1 can cover it with balls.  The orientation is ``rpy`` in a
    file; a box built in Python gives its ``rotation`` matrix instead (``allowed`` holds
    that key only then)."""
    _unknown(where, t, allowed)
    for key in ("center", "size"):
        if key not in t:
            raise ReproError(f"{where}: missing key '{key}'")
    size = _vector(where, "size", t["size"], 3)
    if min(size) <= 0:
        raise ReproError(f"{where}: 'size' must be positive, got {list(size)}")
    R = _rotation(where, t["rotation"]) if "rotation" in t else _rpy(where, t)
    box = Box(_vector(where, "center", t["center"], 3), size, R)
    try:
        balls = box_to_balls(box)
    except ValueError as exc:
        raise ReproError(f"{where}: 'size': {exc}; split it into several boxes") from None
    if any(not b.radius > 0 for b in balls):  # a size whose squares underflow
        raise ReproError(
            f"{where}: 'size' {list(size)} is too small: its covering balls (Sec. 3.1) come "
            "out with radius 0; give a size of at least 1e-150 m"
        )
    return box


def _rpy(where: str, t: dict) -> tuple[tuple[float, ...], ...]:
    """A file's box orientation: roll, pitch, yaw (default none) as a rotation matrix."""
    R = rotation_from_rpy(_vector(where, "rpy", t.get("rpy", [0, 0, 0]), 3))
    return tuple(map(tuple, R))


def _rotation(where: str, rows: Any) -> tuple[tuple[float, ...], ...]:
    """A Python box's rotation matrix: 3 rows of 3 numbers with determinant ±1."""
    if not isinstance(rows, list) or len(rows) != 3:
        raise ReproError(f"{where}: 'rotation' must be 3 rows of 3 numbers")
    R = tuple(_vector(where, "rotation", _plain(r), 3) for r in rows)
    if not math.isclose(abs(float(np.linalg.det(R))), 1.0, abs_tol=1e-6):
        raise ReproError(f"{where}: 'rotation' is not a rotation matrix")
    return R


def _plain(value: Any) -> Any:
    """A tuple or array of numbers as the list a scenario file would give (numpy scalars
    as Python numbers); anything else as it is, for the checks to name."""
    if isinstance(value, tuple | list) or hasattr(value, "tolist"):
        items = value.tolist() if hasattr(value, "tolist") else list(value)
        return [v.item() if hasattr(v, "item") else v for v in items]
    return value


def check_scenario(scenario: Scenario, robot: Chain = PUMA560) -> Scenario:
    """A scenario built in Python checked as a scenario file is (its name, every vector
    and radius, its boxes, its ``planner`` overrides, then :func:`validate`: limits,
    collisions, reach), with its numbers as plain float tuples; :class:`ReproError`
    naming the field otherwise."""
    if not isinstance(scenario, Scenario):
        raise ReproError(f"not a Scenario: {type(scenario).__name__}")
    src = shown(scenario.source)
    balls = []
    for i, b in enumerate(scenario.obstacles):
        where = f"{src}: obstacles[{i}]"
        if not isinstance(b, Ball):
            raise ReproError(f"{where}: must be a Ball, got {type(b).__name__}")
        balls.append(_ball(where, {"center": _plain(b.center), "radius": b.radius}))
    boxes = []
    for i, box in enumerate(scenario.boxes):
        where = f"{src}: boxes[{i}]"
        if not isinstance(box, Box):
            raise ReproError(f"{where}: must be a Box, got {type(box).__name__}")
        rows = _plain(box.rotation)
        t = {"center": _plain(box.center), "size": _plain(box.size), "rotation": rows}
        boxes.append(_box(where, t, PYTHON_BOX_KEYS))
    if not isinstance(scenario.planner, dict):
        raise ReproError(f"{src}: 'planner' must be a dict of parameter overrides")
    out = Scenario(
        name=_name(src, scenario.name),
        goal=_vector(src, "goal", _plain(scenario.goal), 3),
        start=_vector(src, "start", _plain(scenario.start), 6),
        obstacles=tuple(balls),
        boxes=tuple(boxes),
        planner=dict(scenario.planner),
        source=src,
    )
    validate(out, robot)
    return out
