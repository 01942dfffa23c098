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
    [planner]                      # optional overrides of repro.params.PlannerParams

Built-in scenarios (``paper-5.1``, ``paper-5.2``) ship with the package and can be named
instead of a path.  Every problem raises :class:`~repro.errors.ReproError` with a message
that names the file and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ReproError
from .kinematics import PUMA560, Robot, within_limits, wrist_centre
from .obstacles import Ball, Box, box_to_balls, rotation_from_rpy
from .params import PlannerParams, params_from_mapping

T0 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""Table 3's initial joint angles, rad."""

TOP_KEYS = {"name", "goal", "start", "obstacles", "boxes", "planner"}
BALL_KEYS = {"center", "radius"}
BOX_KEYS = {"center", "size", "rpy"}
MAX_ABS = 1000.0
"""No coordinate or size in a scenario may exceed this (m or rad): a sanity bound."""
REACH_TOLERANCE = 1e-3
"""A goal is reachable when some configuration within the limits puts the wrist there, m."""


@dataclass(frozen=True)
class Scenario:
    """A validated planning problem."""

    name: str
    goal: tuple[float, float, float]
    start: tuple[float, ...] = T0
    obstacles: tuple[Ball, ...] = ()
    boxes: tuple[Box, ...] = ()
    planner: dict[str, Any] = field(default_factory=dict)
    source: str = "<memory>"

    @property
    def box_balls(self) -> tuple[Ball, ...]:
        """Balls made from the boxes by Sec. 3.1."""
        return tuple(b for box in self.boxes for b in box_to_balls(box))

    @property
    def balls(self) -> tuple[Ball, ...]:
        """Every obstacle ball: the given ones, then those made from boxes."""
        return self.obstacles + self.box_balls

    def params(self, base: PlannerParams | None = None) -> PlannerParams:
        """The planner parameters with this scenario's overrides applied."""
        return params_from_mapping(self.planner, base, where=f"{self.source}: [planner]")


def builtin_names() -> list[str]:
    """Names of the scenarios that ship with the package."""
    folder = resources.files("repro.scenarios")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_scenario(spec: str | Path, robot: Robot = PUMA560) -> Scenario:
    """Load a scenario from a path, or a built-in one by name, and validate it."""
    spec_str = str(spec)
    if spec_str in builtin_names() and not Path(spec_str).exists():
        text = (resources.files("repro.scenarios") / f"{spec_str}.toml").read_text()
        return parse_scenario(text, spec_str, robot)
    path = Path(spec_str)
    if not path.is_file():
        known = ", ".join(builtin_names())
        raise ReproError(f"{spec_str}: no such scenario file (built-in scenarios: {known})")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ReproError(f"{spec_str}: cannot read: {exc}") from None
    return parse_scenario(text, spec_str, robot)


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
        raise ReproError(
            f"{where}: unknown key '{extra[0]}' (allowed: {', '.join(sorted(allowed))})"
        )


def _tables(src: str, data: dict, key: str) -> list[dict]:
    items = data.get(key, [])
    if not isinstance(items, list) or not all(isinstance(t, dict) for t in items):
        raise ReproError(f"{src}: '{key}' must be an array of tables ([[{key}]])")
    return items


def parse_scenario(text: str, source: str = "<memory>", robot: Robot = PUMA560) -> Scenario:
    """Parse and validate scenario TOML text; ``source`` names it in error messages."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ReproError(f"{source}: not valid TOML: {exc}") from None
    _unknown(source, data, TOP_KEYS)
    for key in ("name", "goal"):
        if key not in data:
            raise ReproError(f"{source}: missing key '{key}'")
    name = data["name"]
    if not isinstance(name, str) or not name:
        raise ReproError(f"{source}: 'name' must be a non-empty string, got {name!r}")
    goal = _vector(source, "goal", data["goal"], 3)
    start = _vector(source, "start", data.get("start", list(T0)), 6)
    obstacles = []
    for i, t in enumerate(_tables(source, data, "obstacles")):
        where = f"{source}: obstacles[{i}]"
        _unknown(where, t, BALL_KEYS)
        for key in BALL_KEYS:
            if key not in t:
                raise ReproError(f"{where}: missing key '{key}'")
        obstacles.append(
            Ball(_vector(where, "center", t["center"], 3), _positive(where, "radius", t["radius"]))
        )
    boxes = []
    for i, t in enumerate(_tables(source, data, "boxes")):
        where = f"{source}: boxes[{i}]"
        _unknown(where, t, BOX_KEYS)
        for key in ("center", "size"):
            if key not in t:
                raise ReproError(f"{where}: missing key '{key}'")
        size = _vector(where, "size", t["size"], 3)
        for s in size:
            if s <= 0:
                raise ReproError(f"{where}: 'size' must be positive, got {list(size)}")
        R = rotation_from_rpy(_vector(where, "rpy", t.get("rpy", [0, 0, 0]), 3))
        box = Box(_vector(where, "center", t["center"], 3), size, tuple(map(tuple, R)))
        try:
            box_to_balls(box)
        except ValueError as exc:
            raise ReproError(f"{where}: 'size': {exc}; split it into several boxes") from None
        boxes.append(box)
    planner = data.get("planner", {})
    if not isinstance(planner, dict):
        raise ReproError(f"{source}: 'planner' must be a table ([planner])")
    scenario = Scenario(
        name=name,
        goal=goal,
        start=start,
        obstacles=tuple(obstacles),
        boxes=tuple(boxes),
        planner=dict(planner),
        source=source,
    )
    validate(scenario, robot)
    return scenario


def reach_residual(goal: Any, robot: Robot = PUMA560) -> tuple[float, np.ndarray]:
    """Distance from ``goal`` to the nearest wrist centre reachable within the joint limits.

    Position inverse kinematics of the first three joints by bounded least squares from a
    few fixed starts.  Returns (residual in m, the best joints of shape (3,)).
    """
    from scipy.optimize import least_squares

    goal = np.asarray(goal, dtype=float)
    lo, hi = robot.lower[:3], robot.upper[:3]
    best = (np.inf, np.zeros(3))
    for frac in (0.25, 0.5, 0.75):
        for q1 in np.linspace(lo[0], hi[0], 5):
            x0 = lo + frac * (hi - lo)
            x0[0] = q1
            sol = least_squares(lambda q: wrist_centre(q, robot) - goal, x0, bounds=(lo, hi))
            res = float(np.linalg.norm(sol.fun))
            if res < best[0]:
                best = (res, sol.x)
            if res < 1e-9:
                return best
    return best


def validate(
    scenario: Scenario,
    robot: Robot = PUMA560,
    params: PlannerParams | None = None,
    check_reach: bool = True,
) -> None:
    """Semantic checks: limits, collisions, reach; raises :class:`ReproError`.

    The reach check (inverse kinematics) does not depend on ``params``; re-validating a
    loaded scenario with new parameters may skip it with ``check_reach=False``."""
    from .world import AnalyticWorld

    src = scenario.source
    params = params or scenario.params()
    start = np.asarray(scenario.start)
    if np.any(start[3:] != 0.0):
        raise ReproError(
            f"{src}: 'start' wrist joints 4-6 must be 0 (Sec. 2.1 fixes them), got "
            f"{list(scenario.start[3:])}"
        )
    if not within_limits(start, robot):
        bad = int(np.argmax((start < robot.lower) | (start > robot.upper)))
        raise ReproError(
            f"{src}: 'start' joint {bad + 1} = {start[bad]:.4f} rad is outside its range "
            f"[{robot.lower[bad]:.4f}, {robot.upper[bad]:.4f}]"
        )
    world = AnalyticWorld(scenario.balls, params.link_radius, robot)
    if scenario.balls and world.in_collision(start):
        raise ReproError(
            f"{src}: 'start' puts the arm in collision "
            f"(clearance {float(world.clearance(start)):.4f} m with link radius "
            f"{params.link_radius} m)"
        )
    goal = np.asarray(scenario.goal)
    for i, ball in enumerate(scenario.balls):
        if np.linalg.norm(goal - ball.c) <= ball.radius + params.link_radius:
            kind = f"obstacles[{i}]" if i < len(scenario.obstacles) else "a ball made from boxes"
            raise ReproError(
                f"{src}: 'goal' lies inside {kind} (centre {list(ball.center)}, "
                f"radius {ball.radius} + link radius {params.link_radius})"
            )
    if not check_reach:
        return
    residual, _ = reach_residual(goal, robot)
    if residual > REACH_TOLERANCE:
        raise ReproError(
            f"{src}: 'goal' {list(scenario.goal)} is out of the arm's reach "
            f"(nearest reachable wrist centre is {residual:.3f} m away)"
        )


def summary(scenario: Scenario, robot: Robot = PUMA560) -> str:
    """A human-readable summary for ``repro check``."""
    from .world import AnalyticWorld

    params = scenario.params()
    world = AnalyticWorld(scenario.balls, params.link_radius, robot)
    x0 = wrist_centre(np.asarray(scenario.start), robot)
    goal = np.asarray(scenario.goal)

    def fmt(v) -> str:
        return "(" + ", ".join(f"{x:+.4f}" for x in v) + ")"

    lines = [f"scenario {scenario.name}  ({scenario.source})"]
    lines.append(f"  balls: {len(scenario.balls)}")
    for i, b in enumerate(scenario.obstacles):
        lines.append(f"    [{i}] centre {fmt(b.center)} m, radius {b.radius:.4f} m")
    for j, box in enumerate(scenario.boxes):
        made = box_to_balls(box)
        lines.append(
            f"    box[{j}] centre {fmt(box.center)} size {fmt(box.size)} -> {len(made)} ball(s)"
        )
        for b in made:
            lines.append(f"        centre {fmt(b.center)} m, radius {b.radius:.4f} m")
    lines.append(f"  start joints   {fmt(scenario.start)} rad")
    lines.append(f"  start X0       {fmt(x0)} m (wrist centre)")
    lines.append(f"  goal  Xg0      {fmt(goal)} m")
    lines.append(f"  start-goal     {np.linalg.norm(goal - x0):.4f} m")
    clear = float(world.clearance(np.asarray(scenario.start)))
    clear_txt = "no obstacles" if math.isinf(clear) else f"{clear:.4f} m"
    lines.append(f"  start clearance {clear_txt} (link radius {params.link_radius} m)")
    if scenario.planner:
        over = ", ".join(f"{k}={v}" for k, v in scenario.planner.items())
        lines.append(f"  planner overrides: {over}")
    return "\n".join(lines)
