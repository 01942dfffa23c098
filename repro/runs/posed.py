"""A scenario posed to an arm other than the PUMA560: the world, the problem and the
parameters the arm planners take (:func:`repro.planners.lattice_walk.plan_on_chain`).

A task names its arm (:attr:`~repro.runs.task.Task.robot`: a shipped arm's name, a URDF
or a DH table; "" for the PUMA560) and its scenario text.  An arm scenario (a joint start
and goal among exact primitives, :mod:`repro.scenarios.arm`) plans on its own arm unless
the task names another; a PUMA560 scenario is posed to the named arm
(:func:`~repro.scenarios.arm.paper_scene_for`: the scene at the arm's joint 1, X_g0 for
its control point, from its zero configuration).
"""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError
from ..planners.params import PlannerParams
from ..planners.problem import ArmProblem
from ..robot.arms import ARMS, arm, robot_of
from ..robot.chain import Chain
from ..robot.srdf import srdf_beside
from ..scenarios.arm import paper_scene_for, parse_arm_scenario, too_many_obstacles
from ..scenarios.load import parse_cached
from ..scenarios.spec import PUMA, is_arm_scenario
from ..world.arm_world import ArmWorld
from ..world.primitives import cover_balls

EXACT = "exact"
"""The collision world of every other arm: its spheres against the exact primitives
(:class:`~repro.world.arm_world.ArmWorld`); a task's ``backend`` for such an arm."""


@dataclass(frozen=True, eq=False)
class Posed:
    """A scenario as an arm planner takes it: the world, the problem, the base parameters
    (a PUMA scenario's ``[planner]`` table applies) and its scene (an arm scenario's
    folder, else the scenario's name)."""

    world: ArmWorld
    problem: ArmProblem
    params: PlannerParams
    scene: str

    @property
    def chain(self) -> Chain:
        return self.world.chain


@functools.lru_cache(maxsize=256)
def cover_refusal(p: Posed) -> str:
    """Why the paper's planners cannot see ``p``'s obstacles through the ball cover of
    Sec. 3.1 (a box too flat for its halvings), naming the obstacle; "" when they can."""
    for prim in p.world.obstacles:
        try:
            cover_balls((prim,))
        except ValueError as exc:
            return (
                f"obstacle {prim.name!r}: {exc}; the paper's planners see the obstacles "
                "through this cover (their collisions are exact): make it thicker, or plan "
                "this scenario with OMPL's planners"
            )
    return ""


def robot_digest(robot: str) -> str:
    """What keys a task's arm beyond its name: the SHA-256 of a URDF's (with the SRDF
    beside it) or DH table's bytes ("" for a shipped arm, keyed by the package's own
    files), so that an edited file plans again."""
    if robot in ("", PUMA) or robot in ARMS:
        return ""
    robot_of(robot)  # not a shipped arm, a URDF nor a DH table: says so
    try:
        data = Path(robot).read_bytes()
        srdf = srdf_beside(Path(robot)) if Path(robot).suffix.lower() == ".urdf" else None
        if srdf is not None:  # its self-collision pairs
            data += b"\0srdf\0" + srdf.read_bytes()
        return hashlib.sha256(data).hexdigest()[:20]
    except OSError as exc:
        raise ReproError(f"--robot {shown(robot)}: cannot read it: {exc}") from None


@functools.lru_cache(maxsize=256)
def posed(text: str, where: str, robot: str, digest: str = "") -> Posed:
    """The scenario ``text`` (read from ``where``) for the arm ``robot`` ("" for an arm
    scenario's own arm); ``digest`` (:func:`robot_digest`) only keys this cache."""
    if is_arm_scenario(text):
        chain = robot_of(robot) if robot else None
        sc = parse_arm_scenario(text, where, chain)
        world = ArmWorld(chain or arm(sc.robot), sc.obstacles)
        problem = ArmProblem(sc.start, sc.goal, sc.name)
        return Posed(world, problem, PlannerParams(), Path(where).parent.name)
    scenario = parse_cached(text, where)
    chain = robot_of(robot)
    obstacles, problem = paper_scene_for(scenario, chain)
    too_many_obstacles(len(obstacles), where)
    return Posed(ArmWorld(chain, obstacles), problem, scenario.params(), scenario.name)
