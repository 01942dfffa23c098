"""Scenarios of the shipped serial arms (:mod:`repro.robot.arms`): a joint-space start and
goal and exact obstacle primitives (:mod:`repro.world.primitives`), as the field's
benchmarks pose their problems (MotionBenchMaker, :mod:`.mbm`).

File format (lengths m, angles rad, the arm's base frame)::

    name = "box-0001"
    robot = "ur5"                         # a shipped arm
    start = [1.57, -1.5707, 0, -1.5707, -1.57, 3.14]
    goal = [-0.597, -0.767, 1.373, -2.185, -1.564, 0.115]

    [[obstacles]]
    kind = "box"                          # box, cylinder or sphere
    name = "base"
    center = [0.425, 0.563, 0.345]
    quaternion = [0, 0, 0.417, 0.909]     # x, y, z, w
    dims = [0.7, 0.7, 0.04]               # box: sizes; cylinder: length, radius

    [source]                              # where the problem comes from (free text)
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import shown
from ..errors import ReproError, refuse_unknown_keys
from ..planners.problem import ArmProblem
from ..robot.arms import ARMS, arm
from ..robot.chain import Chain
from ..world.arm_world import ArmWorld
from ..world.primitives import Primitive, quaternion_of, spheres_clearance
from .model import Scenario


@dataclass(frozen=True, eq=False)
class ArmScenario:
    """A problem for a shipped arm: its ``start`` and ``goal`` configurations (rad) and
    its ``obstacles``; ``source`` says where it comes from."""

    name: str
    robot: str
    start: tuple[float, ...]
    goal: tuple[float, ...]
    obstacles: tuple[Primitive, ...]
    source: dict[str, Any] = field(default_factory=dict)

    def clearances(self) -> tuple[float, float]:
        """The start's and the goal's clearance from the obstacles (the arm's collision
        spheres against the exact primitives), m."""
        chain = arm(self.robot)
        return tuple(  # type: ignore[return-value]
            spheres_clearance(self.obstacles, chain.sphere_centres(np.asarray(q)), chain.radii)
            for q in (self.start, self.goal)
        )


def _vec(v) -> str:
    return "[" + ", ".join(f"{float(x):.10g}" for x in v) + "]"


def _text(v: Any) -> str:
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_toml(sc: ArmScenario) -> str:
    """The scenario as TOML text in the documented format."""
    lines = [
        f"name = {_text(sc.name)}",
        f"robot = {_text(sc.robot)}",
        f"start = {_vec(sc.start)}",
        f"goal = {_vec(sc.goal)}",
    ]
    for o in sc.obstacles:
        lines += [
            "",
            "[[obstacles]]",
            f"kind = {_text(o.kind)}",
            f"name = {_text(o.name)}",
            f"center = {_vec(o.center)}",
            f"quaternion = {_vec(o.quat_xyzw)}",
            f"dims = {_vec(o.dims)}",
        ]
    if sc.source:
        lines += ["", "[source]"]
        for k, v in sc.source.items():
            value = str(v).lower() if isinstance(v, bool) else v
            lines.append(f"{k} = {value if isinstance(v, int | float) else _text(value)}")
    return "\n".join(lines) + "\n"


def parse_arm_scenario(
    text: str, where: str = "<memory>", chain: Chain | None = None
) -> ArmScenario:
    """Parse and validate an arm scenario: a shipped robot, start and goal of its joint
    count within its limits, well-formed obstacles; with ``chain``, for that arm instead
    of the file's (``repro plan --robot``).  :class:`ReproError` names the file and the
    key."""
    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ReproError(f"{shown(where)}: not TOML: {exc}") from None
    except RecursionError:
        raise ReproError(f"{shown(where)}: nests too deeply; no arm scenario key does") from None
    refuse_unknown_keys(d, TOP_KEYS, shown(where))
    if not isinstance(d.get("obstacles", []), list) or not all(
        isinstance(o, dict) for o in d.get("obstacles", [])
    ):
        raise ReproError(f"{shown(where)}: 'obstacles' must be [[obstacles]] tables")
    if not isinstance(d.get("source", {}), dict):
        raise ReproError(f"{shown(where)}: 'source' must be a [source] table")
    too_many_obstacles(len(d.get("obstacles", [])), where)
    for i, o in enumerate(d.get("obstacles", [])):
        refuse_unknown_keys(o, OBSTACLE_KEYS, f"{shown(where)}: obstacles[{i}]")
    robot = d.get("robot")
    if chain is None:
        if robot not in ARMS:
            raise ReproError(f"{shown(where)}: 'robot' {robot!r}: use one of {', '.join(ARMS)}")
        chain = arm(robot)
    robot = chain.name
    joints = {}
    for key in ("start", "goal"):
        q = d.get(key)
        if not isinstance(q, list) or len(q) != chain.dof:
            raise ReproError(
                f"{shown(where)}: '{key}' must be {chain.dof} joint angles (rad) for the arm "
                f"{chain.name}"
            )
        qa = np.asarray(q, dtype=float)
        bad = np.flatnonzero((qa < chain.lower - 1e-9) | (qa > chain.upper + 1e-9))
        if bad.size:
            j = int(bad[0])
            raise ReproError(
                f"{shown(where)}: '{key}' joint {j + 1} = {qa[j]:.10g} rad is outside its "
                f"range [{chain.lower[j]:.10g}, {chain.upper[j]:.10g}]"
            )
        joints[key] = tuple(float(x) for x in qa)
    obstacles = []
    for i, o in enumerate(d.get("obstacles", [])):
        try:
            obstacles.append(
                Primitive(
                    str(o["kind"]),
                    tuple(float(x) for x in o["center"]),
                    tuple(float(x) for x in o["quaternion"]),
                    tuple(float(x) for x in o["dims"]),
                    str(o.get("name", "")),
                )
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ReproError(f"{shown(where)}: obstacles[{i}]: {exc}") from None
    return ArmScenario(
        str(d.get("name", Path(where).stem)),
        robot,
        joints["start"],
        joints["goal"],
        tuple(obstacles),
        dict(d.get("source", {})),
    )


MAX_OBSTACLES = 1_000
"""The most obstacles another arm plans among: its exact checks test each of its spheres
against every primitive, so memory and time grow with their count (20,000 boxes took 9 GB;
MotionBenchMaker's scenes hold at most 21)."""


def too_many_obstacles(n: int, where: str) -> None:
    """Refuse ``n`` obstacles for another arm when there are more than
    :data:`MAX_OBSTACLES`, naming ``where``."""
    if n > MAX_OBSTACLES:
        raise ReproError(
            f"{shown(where)}: {n:,} obstacles, more than another arm plans among "
            f"({MAX_OBSTACLES:,}: it tests each sphere against every one); merge or drop some"
        )

TOP_KEYS = ("name", "robot", "start", "goal", "obstacles", "source")
"""The keys of an arm scenario file; any other is refused (a misspelt ``[[obstacle]]``
would otherwise plan an empty world)."""
OBSTACLE_KEYS = ("kind", "name", "center", "quaternion", "dims")
"""The keys of one ``[[obstacles]]`` table."""


def load_arm_scenario(path: str | Path, chain: Chain | None = None) -> ArmScenario:
    """The arm scenario file ``path``, validated (:func:`parse_arm_scenario`)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ReproError(f"{shown(path)}: cannot read it: {exc}") from None
    return parse_arm_scenario(text, str(path), chain)


def paper_scene_for(scenario: Scenario, chain: Chain) -> tuple[tuple[Primitive, ...], ArmProblem]:
    """A PUMA560 scenario (balls, Sec. 3.1 boxes, a wrist-centre goal X_g0) posed to another
    arm: the scene's base frame, the PUMA's shoulder, placed at the arm's joint 1 (axes
    kept); each ball an exact sphere and each box an exact box; the goal the point X_g0
    for the arm's control point (:func:`repro.planners.lattice_walk.plan_on_chain`); the
    start the arm's zero configuration, as Table 3's T0, or a named one where that
    collides with the arm itself (:func:`posed_start`; the scenario's own start is PUMA
    joints and does not carry over)."""
    shoulder = chain.shoulder

    def at(c) -> tuple[float, float, float]:
        x, y, z = np.asarray(c, dtype=float) + shoulder
        return float(x), float(y), float(z)

    obstacles = [
        Primitive("sphere", at(b.center), (0.0, 0.0, 0.0, 1.0), (float(b.radius),), f"ball {i}")
        for i, b in enumerate(scenario.obstacles)
    ]
    obstacles += [
        Primitive("box", at(b.center), quaternion_of(b.R), tuple(map(float, b.size)), f"box {i}")
        for i, b in enumerate(scenario.boxes)
    ]
    name = f"{scenario.name} ({chain.name})"
    problem = ArmProblem(posed_start(chain), None, name, at(scenario.goal))
    return tuple(obstacles), problem


def posed_start(chain: Chain) -> tuple[float, ...]:
    """Where a posed paper scene starts the arm: its zero configuration, as Table 3's T0
    (clipped into its limits), unless the arm collides with itself there (the Panda's
    hand folds onto its fifth link); then the named configuration of its SRDF nearest to
    it (largest joint difference) that does not, clipped likewise (the Panda's
    "extended"); without one, the zero configuration, which every planner then refuses."""
    def clipped(q) -> np.ndarray:
        return np.clip(np.asarray(q, dtype=float), chain.lower, chain.upper)

    zero = clipped(np.zeros(chain.dof))
    alone = ArmWorld(chain, ())
    if not alone.colliding(zero):
        return tuple(float(v) for v in zero)
    free = [clipped(q) for _, q in chain.named_states if not alone.colliding(clipped(q))]
    if not free:
        return tuple(float(v) for v in zero)
    best = min(free, key=lambda q: float(np.max(np.abs(q - zero))))
    return tuple(float(v) for v in best)
