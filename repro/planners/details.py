"""What only some planners report about a plan, typed: the lattice A*'s search, a sampling
planner's path and guard, another arm's walk and its complete fallback.  Each field is
None where the planner that made the plan does not report it; a record carries one
:class:`Details` on every arm (no string-keyed table)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any


@dataclass
class Details:
    """What one planner reports beyond the measures every plan has (None: not reported).

    The lattice A* (:mod:`repro.planners.lattice_astar`): ``status`` of its search, the
    ``cost`` it minimised (``dtheta`` or ``dx``) and its ``optimal_cost`` on the lattice
    (rad or m; NaN when no path was found), the nodes
    ``expanded`` and ``generated``, the ``lattice_nodes`` and the ``goal_nodes``.

    A sampling planner (OMPL's, a plug-in's): ``path_states``, the states of the path it
    returned; ``goal_configurations``, the goal states it was given; ``time_guard_hit``,
    whether OMPL's wall-clock guard ended a query (a plan is reproducible only when not).

    Another arm's paper walk (:func:`repro.planners.lattice_walk.plan_on_chain`):
    ``moved_joints``, the lattice's joints; ``reached_point``, whether the walk reached
    X_g0; ``control_goal``, X_g0 in the arm's base frame (m); ``field_balls``, the balls
    of the field's Sec. 3.1 cover.  Its ``improved-complete``: ``fallback_ran``, whether
    the fallback planned; ``walk_reason``, why the walk handed over; ``ik_s``,
    ``ik_starts`` and ``ik_found``, the numeric IK of a goal point (s, starts, a solution
    found).  A sampling planner on another arm, whose path is simplified
    (:func:`repro.planners.ompl.simplify`): ``raw_path``, the path it returned, flattened
    (its ``path_states`` configurations of the arm's joints), ``raw_joint_length`` its
    length (L2, rad), ``simplify_s`` and ``simplify_motion_checks`` what simplifying it
    cost (s, and motion checks, counted in the plan's too)."""

    status: str | None = None
    cost: str | None = None
    optimal_cost: float | None = None
    expanded: int | None = None
    generated: int | None = None
    lattice_nodes: int | None = None
    goal_nodes: int | None = None
    path_states: int | None = None
    goal_configurations: int | None = None
    time_guard_hit: bool | None = None
    moved_joints: int | None = None
    reached_point: bool | None = None
    control_goal: tuple[float, ...] | None = None
    field_balls: int | None = None
    fallback_ran: bool | None = None
    walk_reason: str | None = None
    ik_s: float | None = None
    ik_starts: int | None = None
    ik_found: bool | None = None
    raw_path: tuple[float, ...] | None = None
    raw_joint_length: float | None = None
    simplify_s: float | None = None
    simplify_motion_checks: int | None = None

    def to_json(self) -> dict[str, Any]:
        """The reported fields, in field order (a non-finite float is written as null by
        the file writer, :func:`repro.atomic.finite_json`)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if v is not None:
                out[f.name] = list(v) if isinstance(v, tuple) else v
        return out

    @classmethod
    def from_json(cls, d: Any) -> Details:
        """Read :meth:`to_json` back: a null float is NaN (how a non-finite one is
        written).  Raises ``ValueError`` for what no planner reports: not
        a table, an unknown name, a value of the wrong kind."""
        if not isinstance(d, dict):
            raise ValueError(f"details {d!r} is not a table")
        known = {f.name: f for f in fields(cls)}
        kw: dict[str, Any] = {}
        for name, v in d.items():
            if name not in known:
                raise ValueError(f"details: no planner reports {name!r}")
            kind = KINDS[name]
            if kind is float and v is None:
                v = math.nan
            elif kind is tuple and isinstance(v, list):
                if not all(_is(x, float) for x in v):
                    raise ValueError(f"details: {name} {v!r} is not a point")
                v = tuple(float(x) for x in v)
            elif not _is(v, kind):
                raise ValueError(f"details: {name} {v!r} is not {NOUNS[kind]}")
            kw[name] = float(v) if kind is float else v
        return cls(**kw)


_KIND = {"str": str, "float": float, "int": int, "bool": bool, "tuple[float, ...]": tuple}
KINDS: dict[str, type] = {f.name: _KIND[f.type.removesuffix(" | None")] for f in fields(Details)}
"""The kind of each field's value, as read back from JSON (from its annotation)."""
NOUNS = {str: "text", float: "a number", int: "a count", bool: "true or false", tuple: "a point"}


def _is(v: Any, kind: type) -> bool:
    """Is ``v`` of ``kind`` as JSON gives it (an int is a float; a bool is neither)?"""
    if isinstance(v, bool):
        return kind is bool
    if kind is float:
        return isinstance(v, int | float)
    return isinstance(v, kind)
