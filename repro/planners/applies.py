"""Which planner parameters each built-in planner reads, on the PUMA560 and on any other
arm: a parameter either changes what a planner does on the arm it is given, or it is
refused (:func:`refuse_unused`) in one line naming the parameter, the planner and the arm.

Every planner takes the one :class:`~repro.planners.params.PlannerParams`, but each reads
only its own mechanisms' fields.  The declaration is data, one entry per planner and kind
of arm (:data:`PUMA_READS`, :data:`ARM_READS`), built from the sets of the mechanisms the
planners share:

* the PUMA560's planners (:mod:`repro.planners`): the lattice walk of Sec. 4.3 that the
  improved planner and the baseline share (:mod:`~repro.planners.lattice_walk`, the
  neighbour search of :mod:`~repro.planners.neighbours`, the field of
  :mod:`~repro.planners.field`, the workspace RRT), the improved planner's Sec. 4.2
  (:mod:`~repro.planners.improved`), the baseline's Sec. 5.3 virtual target, OMPL's query
  (:mod:`~repro.planners.ompl`), the lattice A* and improved-complete's trap watch with
  its fallback (RRT-Connect with OMPL installed, else the lattice A*:
  :func:`~repro.planners.complete.fallback_planner`, so its entry has one set per
  fallback);
* any other arm: the same walks on the arm's lattice
  (:func:`~repro.planners.lattice_walk.plan_on_chain`), which steer a control point and
  end with one move to the goal configuration (no ``force_at``, ``goal_snap``,
  ``count_jumpouts``), OMPL's query in the arm's joint
  space, and improved-complete as the improved walk, with its trap watch, and RRT-Connect
  from where it ends (no lattice A*).  The lattice A* plans the PUMA560 alone.

A field is declared read when some run can change the plan (its path, its success or its
check counts) through it.  Some are read without that (:data:`READ_WITHOUT_EFFECT`): only
for a warning or a reported measure, never for the plan; they are not declared.  Fields
read only under another field's value (``eq17_step`` under ``selection = "eq17"``) are
declared: the declaration is per planner and arm, not per combination of values.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from ..errors import ReproError
from .complete import fallback_planner
from .lattice_astar import NAME as LATTICE_ASTAR
from .ompl import OMPL_PLANNERS
from .params import PlannerParams, number_text

PUMA = "puma560"
"""The arm of Table 1; any other name is another arm's."""

# -- the mechanisms' fields ------------------------------------------------------------------

WORLD = frozenset({"link_radius"})
"""The PUMA560's world: the balls inflated by the link radius for every check (Sec. 3.2)."""
FIELD = frozenset({"k_att", "eta", "b", "rho0_variable", "repulse_inflated", "rho0_from"})
"""The potential field, Eqs. (6)-(16) with Sec. 4.2.2's rho0_i (:class:`~.field.Field`;
``repulse_inflated`` adds ``link_radius``)."""
NEIGHBOURS = frozenset({"step", "selection", "eq17_step"})
"""Sec. 4.3 steps (4)-(7): the lambda-lattice's neighbours and their ranking."""
WALK = frozenset(
    {"goal_tolerance", "max_steps", "repeat_tolerance", "repeat_window", "max_jumpouts"}
)
"""The walk's end, budgets and the repeat test of step (9)."""
RRT = frozenset({"link_radius", "rrt_step", "rrt_iterations"})
"""The workspace RRT of Sec. 4.2.4 (both walks), its edges against the inflated balls."""
VIRTUAL_TARGET = frozenset(
    {
        "virtual_target",
        "vt_point_step",
        "vt_max_points",
        "vt_threshold",
        "vt_range_min",
        "vt_range_max",
    }
)
"""Sec. 4.2.1, the dynamic virtual target."""
INVISIBLE = frozenset({"link_radius", "invisible_factor", "invisible_at", "invisible_rho0"})
"""Sec. 4.2.3, the invisible obstacle (its radius a multiple of the link radius)."""
BQGA = frozenset(
    {
        "bqga_population",
        "bqga_generations",
        "bqga_box",
        "bqga_rotation",
        "bqga_mutation",
        "bqga_quantum",
    }
)
"""Sec. 4.2.4, BQGA's displacement."""
BASELINE_VT = frozenset({"baseline_vt_tolerance", "baseline_vt_steps"})
"""Sec. 5.3, the baseline's RRT virtual target."""
PUMA_WALK = frozenset({"force_at", "goal_snap"})
"""The PUMA560's walk alone: step (7)'s control points and Table 4's last row."""
PUMA_JUMP_RECORD = frozenset({"count_jumpouts"})
"""The PUMA560's improved walk alone: its uncounted jump-out moves."""
OMPL_QUERY = frozenset({"ompl_iterations", "ompl_time_guard"})
"""One OMPL query's budget and clock guard (:func:`~.ompl.solve_query`)."""
SIMPLIFY = frozenset({"ompl_simplify_checks"})
"""OMPL's path simplification (``rrtconnect-simplify``)."""
ASTAR = frozenset({"astar_cost", "astar_max_expansions"})
"""The lattice A*'s cost and budget."""
TRAP_WATCH = frozenset({"complete_escapes", "complete_escape_distance"})
"""improved-complete's trap watch (:class:`~.complete.Trap`), on every arm."""

LATTICE = FIELD | NEIGHBOURS | WALK | RRT
"""What both of the paper's walks read, on any arm."""
IMPROVED = LATTICE | VIRTUAL_TARGET | INVISIBLE | BQGA | {"record_repeat"}
"""The improved walk, on any arm (its repeats recorded as steps with ``record_repeat``)."""
BASELINE = LATTICE | BASELINE_VT
"""The baseline's walk, on any arm."""

# -- why a planner leaves a field ------------------------------------------------------------

OWNERS: dict[str, str] = {
    **dict.fromkeys(FIELD, "it shapes the potential field of Sec. 4.1-4.2.2"),
    "step": "it is the lambda-lattice's step, Sec. 4.3 step (4)",
    "selection": "it ranks the lattice neighbours, Sec. 4.3 step (7)",
    "eq17_step": "it ranks the lattice neighbours, Sec. 4.3 step (7)",
    "force_at": "it places step (7)'s control points on the PUMA560's links",
    "link_radius": "it inflates the PUMA560's balls and the lattice walks' RRT edges",
    "goal_tolerance": "it ends a walk near the goal point",
    **dict.fromkeys(("max_steps", "repeat_tolerance", "repeat_window"), "it sets the lattice walk"),
    "max_jumpouts": "it is the lattice walks' jump-out or trap budget",
    "goal_snap": "it ends a PUMA560 lattice walk on an IK solution of X_g0 (Table 4)",
    "record_repeat": "it records the improved walk's repeats as steps (Table 4)",
    "count_jumpouts": "it leaves the PUMA560 improved walk's jump-out moves out of the metrics",
    **dict.fromkeys(VIRTUAL_TARGET, "it sets the improved planner's virtual target, Sec. 4.2.1"),
    **dict.fromkeys(
        INVISIBLE - WORLD, "it sets the improved planner's invisible obstacle, Sec. 4.2.3"
    ),
    **dict.fromkeys(BQGA, "it sets the improved planner's BQGA jump-out, Sec. 4.2.4"),
    **dict.fromkeys(RRT - WORLD, "it sets the lattice walks' workspace RRT, Sec. 4.2.4"),
    **dict.fromkeys(BASELINE_VT, "it sets the baseline's RRT virtual target, Sec. 5.3"),
    **dict.fromkeys(OMPL_QUERY, "it sets OMPL's queries"),
    "ompl_simplify_checks": "it sets rrtconnect-simplify's path simplification",
    **dict.fromkeys(ASTAR, "it sets the lattice A*"),
    **dict.fromkeys(TRAP_WATCH, "it sets improved-complete's trap watch"),
}
"""Why a planner that does not read a field leaves it: the mechanism the field sets."""

ARM_WALK_WHY: dict[str, str] = {
    "force_at": "the arm walk steers a control point; its force is the field's at that point",
    "goal_snap": "the arm walk ends with one validated move to the goal configuration",
    "count_jumpouts": "an arm result counts every move",
}
"""Why the walks on another arm leave the PUMA560 walk's own fields."""
NO_FIELD = "it plans without the potential field; only the goal warnings of Sec. 4.2.2 use it"
OMPL_PUMA_WHY: dict[str, str] = {
    "step": "OMPL moves continuously in joint space; step only samples the reported dense "
    "Delta-X_sum",
    "b": NO_FIELD,
    "rho0_from": NO_FIELD,
}
"""Why OMPL's planners on the PUMA560 leave the fields they read without effect."""
OMPL_ARM_WHY: dict[str, str] = {
    "link_radius": "an arm's collision model is its spheres; link_radius inflates the "
    "PUMA560's balls",
    "goal_tolerance": "OMPL plans to the goal configuration itself",
}
"""Why OMPL's planners on another arm leave the fields they leave on it alone."""
COMPLETE_ARM_WHY: dict[str, str] = {
    **ARM_WALK_WHY,
    **dict.fromkeys(ASTAR, "on another arm the fallback is RRT-Connect"),
}
"""Why improved-complete on another arm leaves what it reads on the PUMA560."""


@dataclass(frozen=True)
class Reads:
    """What one planner reads on one kind of arm: the ``fields``, and ``why`` it leaves
    some of the others where the field's mechanism (:data:`OWNERS`) does not say it
    (``why_all``: for every field it leaves)."""

    fields: frozenset[str]
    why: Mapping[str, str] = field(default_factory=dict)
    why_all: str = ""

    def reason(self, name: str) -> str:
        return self.why_all or self.why.get(name) or OWNERS[name]


def _ompl(simplify: bool, base: frozenset[str], why: Mapping[str, str]) -> Reads:
    return Reads(base | OMPL_QUERY | (SIMPLIFY if simplify else frozenset()), why)


# -- the declaration -------------------------------------------------------------------------

PUMA_READS: dict[str, Reads | dict[str, Reads]] = {
    "improved": Reads(WORLD | IMPROVED | PUMA_WALK | PUMA_JUMP_RECORD),
    "baseline": Reads(
        WORLD | BASELINE | PUMA_WALK,
        {"count_jumpouts": "the baseline makes no jump-out move, so its metrics count every move"},
    ),
    **{p.name: _ompl(p.simplify, WORLD | {"goal_tolerance"}, OMPL_PUMA_WHY) for p in OMPL_PLANNERS},
    "improved-complete": {  # by its fallback, :func:`~.complete.fallback_planner`
        "rrtconnect": Reads(
            WORLD | IMPROVED | PUMA_WALK | PUMA_JUMP_RECORD | TRAP_WATCH | OMPL_QUERY,
            dict.fromkeys(ASTAR, "with OMPL installed its fallback is RRT-Connect"),
        ),
        LATTICE_ASTAR: Reads(
            WORLD | IMPROVED | PUMA_WALK | PUMA_JUMP_RECORD | TRAP_WATCH | ASTAR,
            dict.fromkeys(OMPL_QUERY, "without OMPL its fallback is the lattice A*"),
        ),
    },
    LATTICE_ASTAR: Reads(
        WORLD | {"step", "goal_tolerance"} | ASTAR, {"b": NO_FIELD, "rho0_from": NO_FIELD}
    ),
}
"""What each built-in planner reads on the PUMA560 (improved-complete: by its fallback)."""

ARM_READS: dict[str, Reads] = {
    "improved": Reads(IMPROVED, ARM_WALK_WHY),
    "baseline": Reads(BASELINE, ARM_WALK_WHY),
    "improved-complete": Reads(IMPROVED | TRAP_WATCH | OMPL_QUERY, COMPLETE_ARM_WHY),
    **{p.name: _ompl(p.simplify, frozenset(), OMPL_ARM_WHY) for p in OMPL_PLANNERS},
    LATTICE_ASTAR: Reads(frozenset(), why_all="lattice-astar plans the PUMA560 alone"),
}
"""What each built-in planner reads on any other arm."""

WARNINGS_ONLY = "the goal warnings of Sec. 4.2.2 (whether the goal lies in an influence zone)"
NO_JUMPOUT_MOVES = "the metrics, which have no jump-out move to leave out"
READ_WITHOUT_EFFECT: dict[str, dict[str, str]] = {
    **{
        p.name: {
            "step": "the reported dense Delta-X_sum, which samples the path every step / 10",
            "b": WARNINGS_ONLY,
            "rho0_from": WARNINGS_ONLY,
        }
        for p in OMPL_PLANNERS
    },
    LATTICE_ASTAR: {
        "b": WARNINGS_ONLY,
        "rho0_from": WARNINGS_ONLY,
        "count_jumpouts": NO_JUMPOUT_MOVES,
    },
    "baseline": {"count_jumpouts": NO_JUMPOUT_MOVES},
}
"""The fields a planner on the PUMA560 reads without effect on its plan, with what reads
them (on the other arms the planners read nothing they do not use): not declared, so
refused all the same."""


def declared(planner: str, robot: str, arm: bool | None = None) -> frozenset[str] | None:
    """The fields the built-in ``planner`` reads on ``robot``; None for a planner that is
    not built in (a plug-in).  ``arm``: whether it plans another arm's
    problem (None: every arm but :data:`PUMA`; true for an arm file named puma560, planned
    as another arm too)."""
    reads = _reads(planner, robot, arm)
    return None if reads is None else reads.fields


def _reads(planner: str, robot: str, arm: bool | None) -> Reads | None:
    on_arm = robot != PUMA if arm is None else arm
    entry = (ARM_READS if on_arm else PUMA_READS).get(planner)
    if isinstance(entry, dict):
        return entry[fallback_planner()]
    return entry


def read_by(planner: str, overrides: Mapping[str, Any], robot: str = PUMA) -> dict[str, Any]:
    """The ``overrides`` the built-in ``planner`` reads on ``robot`` (all of them for a
    plug-in): a reading given to several planners (:mod:`repro.paper.calibrate`'s) applies
    to each planner as the parameters it reads, the rest of it being nothing to that
    planner (:func:`refuse_unused` would refuse them)."""
    fields_ = declared(planner, robot)
    if fields_ is None:
        return dict(overrides)
    return {k: v for k, v in overrides.items() if k in fields_}


def unused(planner: str, robot: str, params: PlannerParams, arm: bool | None = None) -> list[str]:
    """The fields of ``params`` off their defaults that the built-in ``planner`` does not
    read on ``robot`` (``arm`` as for :func:`declared`), in field order; none for a
    plug-in."""
    reads = _reads(planner, robot, arm)
    if reads is None:
        return []
    return [
        f.name
        for f in fields(PlannerParams)
        if f.name not in reads.fields and getattr(params, f.name) != f.default
    ]


def refuse_unused(
    planner: str,
    robot: str,
    params: PlannerParams,
    where: str = "--set",
    *,
    arm: bool | None = None,
) -> None:
    """Raise :class:`ReproError` when ``params`` sets a field off its default that the
    built-in ``planner`` never reads on ``robot`` (:data:`PUMA`, or another arm's name;
    ``arm`` as for :func:`declared`): one line naming the first such field with its value
    (as given to ``where``), the planner, the arm and why, then any others.

    Plug-in planners (not in :data:`PUMA_READS`) are not judged: what they read is their
    own, and this returns without a word."""
    names = unused(planner, robot, params, arm)
    if not names:
        return
    reads = _reads(planner, robot, arm)
    assert reads is not None
    first = names[0]
    on = "PUMA560" if robot == PUMA and not arm else robot
    line = (
        f"{where} {first}={value_text(getattr(params, first))}: planner {planner!r} on the "
        f"{on} never reads {first} ({reads.reason(first)}); leave it out"
    )
    if len(names) > 1:
        line += f" (nor {', '.join(names[1:])}, which it never reads either)"
    raise ReproError(line)


def value_text(value: object) -> str:
    """A parameter's value as ``--set`` takes it: ``true``, ``0.05``, ``links``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return number_text(value)
    return str(value)
