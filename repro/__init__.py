"""repro: a reproduction of Zhao & Lv (2020), "Improved Manipulator Obstacle Avoidance Path
Planning Based on Potential Field Method", Mathematical Problems in Engineering.

Layers, each importing only from itself and those above it in this list: ``kernels``
(the compiled hot loops, importing nothing of the package), the top level (``__init__``,
``errors``, ``numbers``, ``atomic``, ``machine``, ``child``: this index, the errors the
command line reports, strict number reading, atomic file writes, the machine's CPU and
memory, work in a child process stopped at a time limit),
``robot`` (Table 1 as data, kinematics,
inverse kinematics, URDF), ``world`` (obstacles, collision, the analytic and PyBullet
worlds), ``planners`` (one registry; one module per paper mechanism; the one counted
checker), ``toolkit`` (building blocks and a template for plug-in planners),
``scenarios``, ``runs`` (one task type, one runner, the stores, the typed
record), ``viz``, ``studies`` (benchmark, sensitivity, timing, comparison), ``paper`` (the
reproduction: data, targets, figures, tables, report), ``api`` (the Python front door:
load_scenario, plan, sweep, compare) and ``cli``.  A test reads this list
and checks every import of the package against it.

The names of :mod:`repro.api` (:data:`API`) are offered here as ``repro.plan`` and so on,
imported on first use, so that ``import repro`` itself loads nothing heavy.

Index of the paper: where each section, equation and table is implemented.  Every entry
names a ``module:object``; a test imports each, so the index cannot rot.

Paper index:
    Table 1            repro.robot.model:PUMA560
    Eq. 1              repro.robot.kinematics:link_transform
    Eq. 2              repro.robot.kinematics:link_frames
    Sec. 2.1           repro.robot.kinematics:arm_points
    Sec. 2.1, IK       repro.robot.ik:solutions
    Sec. 3.1           repro.world.obstacles:box_to_balls
    Sec. 3.1, points   repro.world.obstacles:points_to_balls
    Sec. 3.2           repro.world.collision:arm_hits_balls
    Eqs. 3-5           repro.world.collision:segment_hits_ball
    Table 2            repro.world.collision:segment_hits_ball
    Eqs. 6, 12         repro.planners.field:potential
    Eqs. 6-8           repro.planners.field:attraction
    Eqs. 9-14          repro.planners.field:repulsion
    Eqs. 15-16         repro.planners.field:resultant
    Eq. 17             repro.planners.field:eq17_step
    Sec. 4.1           repro.planners.field:Field
    Sec. 4.2.1         repro.planners.improved.virtual_target:virtual_target
    Sec. 4.2.2         repro.planners.field:influence_distances
    Sec. 4.2.3         repro.planners.improved.invisible:invisible_obstacle
    Sec. 4.2.4         repro.planners.improved.jump_out:jump_out
    Sec. 4.2.4, BQGA   repro.planners.improved.bqga:bqga_minimise
    Sec. 4.2.4, RRT    repro.planners.rrt:grow_tree
    Sec. 4.3           repro.planners.improved:plan_improved
    Sec. 4.3 (4)-(7)   repro.planners.neighbours:NeighbourSearch
    Sec. 4.3 (7)       repro.planners.neighbours:select
    Sec. 4.3 (9)       repro.planners.trace:Trace.repeats
    Table 3            repro.planners.params:PlannerParams
    Eqs. 18-19         repro.planners.result:PlanResult.dtheta_sum
    Eqs. 20-21         repro.planners.result:PlanResult.dx_sum
    Sec. 5.1           repro.scenarios.builtin:paper-5.1.toml
    Sec. 5.2           repro.scenarios.builtin:paper-5.2.toml
    Table 4            repro.paper.tables:table4_markdown
    Table 4, last row  repro.planners.lattice_walk:snap_to_goal
    Table 4, states    repro.paper.identify.states:STATES
    Table 4, one step  repro.paper.identify.scoring:score_transition
    Tables 5-7         repro.paper.tables:comparison_markdown
    Tables 5-7, data   repro.scenarios.generator:write_set
    Sec. 5.3           repro.planners.baseline:plan_baseline
    Sec. 5.3, headline repro.paper.headline:headline
    Figs. 2, 4         repro.paper.figures:fig_arm
    Figs. 3, 5         repro.paper.figures:fig_joints
    Figs. 6-14         repro.paper.figures:fig_bars
    the paper's data   repro.paper.data:TABLES
    beyond: optimum    repro.planners.lattice_astar:plan_lattice_astar
    beyond: complete   repro.planners.complete:plan_improved_complete
    beyond: any arm    repro.planners.lattice_walk:plan_on_chain
"""

from __future__ import annotations

import importlib

API = tuple(
    "load_scenario plan sweep compare planner_names PlanResult Record Scenario Ball Box "
    "PlannerParams Problem Query PlannerSpec Comparison MemoryStore Task ReproError".split()
)
"""The names of :mod:`repro.api` that ``repro.NAME`` gives."""

__all__ = list(API)


def __getattr__(name: str):
    """``repro.plan`` and the other :data:`API` names, imported from :mod:`repro.api` the
    first time one is asked for."""
    if name in API:
        value = getattr(importlib.import_module("repro.api"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'repro' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *API})
