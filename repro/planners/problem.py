"""A planning problem: what every planner is asked.

:class:`Problem` is the PUMA560's: the start configuration, the wrist-centre goal X_g0 and
a name for the record; every planner's ``solve(world, problem, params, seed)`` takes one
(:mod:`repro.planners.registry`).  :class:`ArmProblem` is another arm's: a start and a
goal configuration (MotionBenchMaker's problems) or a goal point for the control point
(the paper's own problem), with :class:`ArmSettings`, what the PUMA560 fixes and another
arm must be told: the joints the paper's lattice moves, where the others sit, and the
plan's wall-clock guard.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ReproError

T0 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""Table 3's initial joint angles, rad."""


@dataclass(frozen=True)
class Problem:
    """Plan from ``start`` (rad, 6 joints) to the wrist-centre goal ``goal`` (m)."""

    goal: tuple[float, float, float]
    start: tuple[float, ...] = T0
    name: str = ""


DEFAULT_MOVED = {"ur5": 3, "panda": 4, "iiwa": 4}
"""The lattice's joints per shipped arm (any other arm: 3, as Sec. 4.3)."""
WRIST = ("goal", "start")
"""Where the joints the lattice does not move sit during the walk."""
MAX_MOVED = 5
"""At most this many joints on the lattice (3^5 = 243 neighbours a step)."""
TIME_LIMIT = 60.0
"""s: an arm plan's wall-clock guard unless told otherwise."""


@dataclass(frozen=True)
class ArmSettings:
    """Another arm's readings beyond :class:`~repro.planners.params.PlannerParams`.

    * ``moved_joints`` k: Sec. 4.3 moves joints 1-3 of the PUMA and steers the wrist
      centre.  On another arm the lattice moves joints 1..k (3^k neighbours, the current
      one among them) and the point steered, the control point, is the origin of link
      k + 1's frame, the first point only joints 1..k move (for the PUMA560 with k = 3 the
      wrist centre), or the arm's tip when k is every joint (a 3-joint arm's default).
      0: the arm's default, :data:`DEFAULT_MOVED` (3 for the UR5, its joint 4 at the
      wrist; 4 for the 7-joint Panda and iiwa, joint 3 their redundant upper-arm roll).
    * ``wrist`` (:data:`WRIST`): where the joints off the lattice sit.  MotionBenchMaker's
      goals are configurations; the paper plans a point.  ``"goal"`` first turns them from
      their start to their goal values in one validated move, then walks; ``"start"``
      keeps them at their start values until the end.  Either way the control point's
      goal X_g0 is the goal configuration's, and a walk that reaches it ends with one
      validated straight move to the goal configuration itself.
    * ``time_limit``: s of wall clock after which a plan stops and fails (a guard; the
      step and jump-out budgets end plans first)."""

    moved_joints: int = 0
    wrist: str = "goal"
    time_limit: float = TIME_LIMIT

    def moved(self, chain_name: str, dof: int) -> int:
        """The number of lattice joints for an arm of ``dof`` joints, validated."""
        top = min(dof, MAX_MOVED)
        k = self.moved_joints or min(DEFAULT_MOVED.get(chain_name, 3), top)
        if not 1 <= k <= top:
            raise ReproError(
                f"moved_joints = {k}: give 1 to {top} for the {dof}-joint arm {chain_name} "
                "(the control point is the origin of link K + 1, the tip for K = the arm's "
                "joints; 0: the arm's default)"
            )
        return k

    def __post_init__(self) -> None:
        if self.wrist not in WRIST:
            raise ReproError(f"wrist = {self.wrist!r}: use one of {', '.join(WRIST)}")
        if not 0.1 <= self.time_limit <= 3600:
            raise ReproError(f"time_limit = {self.time_limit:g} s: give 0.1 to 3600 s")


@dataclass(frozen=True)
class ArmProblem:
    """Plan from the configuration ``start`` (rad) to the configuration ``goal`` (rad,
    MotionBenchMaker's problems) or, with ``goal`` None, until the control point is within
    the goal tolerance of ``goal_point`` (m: the paper's own problem, on another arm)."""

    start: tuple[float, ...]
    goal: tuple[float, ...] | None
    name: str = ""
    goal_point: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if (self.goal is None) == (self.goal_point is None):
            raise ReproError("an arm problem has a goal configuration or a goal point")


START_COLLIDES = "the start configuration collides"
"""Why a plan from a colliding start fails, on every planner of another arm."""
