"""The optimal path on the paper's own lambda-lattice (Sec. 4.3), by A*.

The improved planner and the baseline walk the lattice of Sec. 4.3 step (4): joints 1-3
move by -lambda, 0 or +lambda each, within Table 1's limits, a move taken only when its
target is out of collision (step (6)) and its straight joint motion is proved free.  This
module searches that same graph exhaustively: nodes are q = q_start[:3] + lambda k,
k in Z^3 within the limits; moves the 26 non-zero d in {-1, 0, 1}^3; a move is an edge when
its target passes the Table 2 test and the exact motion test of
:class:`~repro.planners.motion.Checker` says FREE; goals are the nodes whose wrist centre is
within ``goal_tolerance`` of X_g0 (distance <= tolerance, as the improved planner's test).
The cost of a path is one of the paper's metrics: ``"dtheta"`` (Eqs. 18-19, Sum |dtheta_i|:
lambda times the number of joints a move changes), ``"steps"`` (s_sum) or ``"dx"``
(Eqs. 20-21, the wrist centres' displacements).  The result is the optimum, a proof that
there is none on the lattice (the reachable set exhausted with every motion tested proved
free or in collision), no path found (exhausted, but some motions were neither: the
reason says how many) or the expansion budget spent.

Heuristics (each zero on goal nodes and consistent, h(u) <= c(u, v) + h(v) for every move,
hence admissible, so A* with settled nodes never reopened returns the optimum):

* ``dtheta``: the L1 index distance D1(k) = min over goal nodes k' of |k - k'|_1 (in units
  of lambda), by breadth-first search over the whole box, obstacles ignored.  Any path from
  k to a goal k' with moves d_s costs Sum_s |d_s|_1 >= |k' - k|_1 >= D1(k): the obstacle-free
  lattice's exact cost-to-go, a relaxation.  D1 is 1-Lipschitz in |.|_1, and a move d
  costs |d|_1, so it is consistent.  It dominates the workspace bound
  max(0, |x(q) - X_g0| - tol) / R_max, R_max = max_i R_i with R_i the largest distance of
  the wrist centre from joint i's axis (row 3 of
  :func:`~repro.robot.kinematics.link_sweep_bounds`: the reach, a2 + |(a3, d4)|,
  |(a3, d4)|; the wrist centre is a point of the forearm), because along a straight move
  |x(a) - x(b)| <= Sum_i R_i |a_i - b_i| <= R_max |a - b|_1 (tested).
* ``steps``: the L-infinity index distance Dinf(k) = min over goal nodes of |k - k'|_inf,
  over the whole box (a two-pass chamfer transform): every move changes each index by at most 1, so
  s_sum >= Dinf; consistent since Dinf changes by at most 1 per move.  It dominates
  max(0, |x(q) - X_g0| - tol) / (lambda Sum_i R_i).
* ``dx``: h = max(0, |x(q) - X_g0| - tol) (times 1 - 1e-12 against rounding): the wrist
  centre's path is at least as long as the straight line to the tolerance ball, and
  consistency is the triangle inequality.

An inverse-kinematics heuristic, the L1 joint distance to the nearest closed-form IK
solution of X_g0 less what the tolerance allows, is not used: its subtraction would need a
bound on how far in joint space the tolerance ball's preimage reaches from the IK
solutions, which is unbounded in general near the shoulder and elbow singularities (and
no such bound is proved here).  D1 needs no such bound: it enumerates the goal nodes of the
lattice themselves, so it is at least as strong wherever the IK term would be valid.

Every verdict is the checker's (:class:`~repro.planners.motion.Checker`): the compiled
search is handed its geometry and its counts array, so the A*'s checks are counted by the
same kernels (:mod:`repro.kernels.checks`) and in the same place as every other planner's.
Configuration verdicts and motions are both the analytic Table 2 geometry, on either
backend (the search is compiled; PyBullet cannot answer inside it).

The lattice's box of nodes and the search's memory, 26 bytes per node, are :mod:`.lattice`'s.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..kernels import astar as K
from ..kernels import lattice as L
from ..kernels.checks import CHECKS, MOTIONS, UNPROVEN_MOTIONS
from ..robot.chain import Chain
from ..robot.kinematics import arm_arrays, is_puma_structure
from ..robot.model import PUMA560
from ..world.base import World
from .catalogue import LATTICE_ASTAR
from .details import Details
from .field import goal_warnings
from .lattice import BYTES_PER_NODE, MAX_NODES, Lattice, Workspace, make_lattice
from .motion import Checker
from .params import PlannerParams
from .problem import Problem
from .result import PlanResult, finish
from .trace import Trace

Array = npt.NDArray[np.float64]

COSTS = {"dtheta": K.DTHETA, "steps": K.STEPS, "dx": K.DX}
"""The selectable path costs, Eqs. (18)-(19), s_sum and Eqs. (20)-(21)."""
DEFAULT_EXPANSIONS = 5_000_000
"""The default node budget: more than the 4.06e6 nodes of the lattice at lambda = 0.01 pi,
so at Table 3's step the search always ends with the optimum or a proof of none."""
NAME = LATTICE_ASTAR  # the planner's name in the registry and in its results
ANALYTIC = "configurations and motions: analytic (exact, inside the compiled search)"
"""What answers the A*'s checks on either backend (``PlanResult.checked_by``)."""
STATUS = {
    K.FOUND: "optimal path on the lattice",
    K.EXHAUSTED: "no path on the lattice",
    K.BUDGET: "expansion budget spent",
    K.START_COLLIDES: "start in collision",
}


@dataclass
class Search:
    """A search's outcome: ``status`` (:data:`STATUS`), the path's nodes and joints (n + 1, 3)
    (the start alone when none was found), its cost in the searched metric (``cost``'s
    units: rad, steps or m) and the counts.  With ``keep`` the dense arrays stay for tests."""

    status: str
    lattice: Lattice
    cost: str
    nodes: npt.NDArray[np.int64]
    joints: Array
    optimal_cost: float
    counts: dict[str, int]
    goal_nodes: int
    arrays: dict[str, np.ndarray] = field(default_factory=dict)


def heuristic(ws: Workspace, lat: Lattice, goal: Array, tol: float, cost: str, robot: Chain):
    """Fill ``ws.h`` with the heuristic for ``cost`` and ``ws.flags`` with the goal bits;
    returns the number of goal nodes.  The module docstring proves each admissible and
    consistent."""
    h = ws.h
    found = L.goal_nodes(lat.kernel(), arm_arrays(robot).consts, goal, float(tol), ws.flags, h)
    if cost == "dx":
        np.maximum(h - tol, 0.0, out=h)
        h *= 1.0 - 1e-12
    elif cost == "dtheta":
        L.l1_distance(ws.flags, lat.shape, h)
    else:
        L.linf_distance(ws.flags, lat.shape, h)
    return found


def _path(goal: int, parent: npt.NDArray[np.int8], lat: Lattice) -> npt.NDArray[np.int64]:
    """The nodes from the start to ``goal`` by the recorded moves."""
    stride = L.MOVES @ np.array([lat.shape[1] * lat.shape[2], lat.shape[2], 1])
    nodes = [goal]
    while parent[nodes[-1]] >= 0:
        nodes.append(nodes[-1] - int(stride[parent[nodes[-1]]]))
    return np.array(nodes[::-1], dtype=np.int64)


def search_lattice(
    checker: Checker,
    lat: Lattice,
    goal: npt.ArrayLike,
    tol: float,
    cost: str = "dtheta",
    start: int | None = None,
    informed: bool = True,
    max_expansions: int = DEFAULT_EXPANSIONS,
    keep: bool = False,
    chunk: int = K.CHUNK,
) -> Search:
    """A* (Dijkstra when not ``informed``) on ``lat`` from node ``start`` (the lattice's
    origin when None) to the nearest node within ``tol`` of ``goal`` under ``cost``, every
    verdict the ``checker``'s and counted in its counts (the search's ``counts`` are what
    this search added to them).  The compiled search returns to Python every ``chunk``
    expansions (so that a signal stops it), with the same result for any ``chunk``."""
    if cost not in COSTS:
        raise ValueError(f"unknown cost {cost!r}; use one of {sorted(COSTS)}")
    robot = checker.robot
    if not is_puma_structure(robot):
        raise ValueError("the lattice search needs the PUMA560 structure of Table 1")
    if lat.size > MAX_NODES:
        raise ValueError(f"{lat.size} lattice nodes exceed {MAX_NODES} ({BYTES_PER_NODE} B each)")
    goal = np.asarray(goal, dtype=float)
    start = lat.node((0, 0, 0)) if start is None else int(start)
    ws = Workspace.get(lat.size)
    found = heuristic(ws, lat, goal, tol, cost, robot)
    if not informed:
        ws.h[:] = 0.0
    tally = np.zeros(3, dtype=np.int64)
    state = K.SearchState(ws.flags, ws.g, ws.h, ws.parent, ws.heap, ws.pos, tally)
    before = checker.counts.copy()
    outcome, reached = K.EXHAUSTED, -1  # without goal nodes there is nothing to search
    if found:
        outcome, reached = K.search(
            start, lat.kernel(), checker.geometry, state, checker.counts, COSTS[cost],
            max_expansions, chunk,
        )
    nodes = np.array([start], dtype=np.int64)
    best = math.nan
    if outcome == K.FOUND:
        nodes = _path(reached, ws.parent, lat)
        best = float(ws.g[reached]) * (lat.step if cost == "dtheta" else 1.0)
    added = checker.counts - before
    counts = {
        "expanded": int(tally[K.EXPANDED]),
        "generated": int(tally[K.GENERATED]),
        "checks": int(added[CHECKS]),
        "motion_checks": int(added[MOTIONS]),
        "motion_unproven": int(added[UNPROVEN_MOTIONS]),
    }
    arrays = {"flags": ws.flags.copy(), "g": ws.g.copy(), "h": ws.h.copy()} if keep else {}
    return Search(
        STATUS[outcome], lat, cost, nodes, lat.config(nodes), best, counts, found, arrays
    )


def plan_lattice_astar(
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    robot: Chain = PUMA560,
    cost: str = "dtheta",
    max_expansions: int = DEFAULT_EXPANSIONS,
) -> PlanResult:
    """The optimal path under ``cost`` on the lambda-lattice (lambda = ``params.step``) from
    ``problem.start`` to ``params.goal_tolerance`` of ``problem.goal``, as a
    :class:`PlanResult` (``seed`` is recorded only: the search is deterministic)."""
    t0 = time.perf_counter()
    checker = Checker(world, robot)
    lat = make_lattice(problem.start, params.step, robot)
    goal = np.asarray(problem.goal, dtype=float)
    found = search_lattice(
        checker, lat, goal, params.goal_tolerance, cost, max_expansions=max_expansions
    )
    trace = Trace(robot)
    for q in found.joints:
        trace.add(q)
    reason = found.status
    if found.status == STATUS[K.EXHAUSTED] and found.goal_nodes == 0:
        reason += ": no lattice node lies within the goal tolerance"
    elif found.status == STATUS[K.EXHAUSTED] and found.counts["motion_unproven"]:
        reason = (
            f"no path found on the lattice, but {found.counts['motion_unproven']} motions "
            "were not provably free, so the search proves nothing"
        )
    ok = found.status == STATUS[K.FOUND]
    warnings = goal_warnings(tuple(world.balls), goal, params)
    result = finish(
        trace, ok, reason, NAME, seed, world.name, problem.name, goal, [], params, warnings
    )
    result.timing["plan_s"] = time.perf_counter() - t0
    result.counted(checker, ANALYTIC)
    result.details = Details(
        status=str(found.status),
        cost=str(cost),
        optimal_cost=float(found.optimal_cost),
        expanded=int(found.counts["expanded"]),
        generated=int(found.counts["generated"]),
        lattice_nodes=int(lat.size),
        goal_nodes=int(found.goal_nodes),
    )
    return result
