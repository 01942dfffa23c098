"""The typed result record: a plan's outcome with the task it answers, read back from JSON.

One record type serves every consumer (figures, tables, the report, sweeps, the benchmark).
It is a :class:`~repro.planners.result.PlanResult` flattened with its metrics of
Eqs. (18)-(21), the scenario it was planned on and the task's id, tags and overrides, built
from the result directly (:meth:`Record.of`) and read back from JSON
(:meth:`Record.from_json`).  Stores may leave out the path arrays (``joints``,
``end_points``) to stay small.
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..machine import machine_line
from ..planners.details import Details
from ..planners.params import PlannerParams
from ..planners.result import Fallbacks, PlanResult, control_points, dense, measure, replay_path
from ..robot.kinematics import link_frames
from ..scenarios.model import Scenario
from ..world.obstacles import Ball
from ..world.primitives import Primitive
from .limit import effective_limit
from .task import Task

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ScenarioData:
    """What a plan depends on in a scenario: name, goal (m: the control point's goal X_g0,
    the PUMA560's wrist centre), start (rad) and the balls after Sec. 3.1; for another arm
    than the PUMA560 also the arm (``robot``: a shipped arm's name or its file, as
    :func:`repro.robot.arms.robot_of` reads it), its exact obstacle ``primitives`` and, for
    a joint-space goal, the goal configuration ``goal_q`` (rad)."""

    name: str
    goal: tuple[float, ...]
    start: tuple[float, ...]
    balls: tuple[Ball, ...]
    robot: str = ""
    primitives: tuple[Primitive, ...] = ()
    goal_q: tuple[float, ...] | None = None

    @classmethod
    def of(cls, scenario: Scenario) -> ScenarioData:
        return cls(scenario.name, scenario.goal, scenario.start, scenario.balls)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "name": self.name,
            "goal": list(self.goal),
            "start": list(self.start),
            "balls": [{"center": list(b.center), "radius": b.radius} for b in self.balls],
        }
        if self.robot:  # the PUMA560's records stay as they were
            out["robot"] = self.robot
            out["primitives"] = [primitive_json(o) for o in self.primitives]
            out["goal_q"] = None if self.goal_q is None else list(self.goal_q)
        return out

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> ScenarioData:
        balls = tuple(Ball(tuple(b["center"]), b["radius"]) for b in d["balls"])
        prims = tuple(primitive_of(o) for o in d.get("primitives", ()))
        goal_q = d.get("goal_q")
        return cls(
            d["name"],
            tuple(d["goal"]),
            tuple(d["start"]),
            balls,
            str(d.get("robot", "")),
            prims,
            None if goal_q is None else tuple(float(x) for x in goal_q),
        )


def primitive_json(o: Primitive) -> dict[str, Any]:
    """An obstacle primitive as JSON (the keys of an arm scenario's ``[[obstacles]]``)."""
    return {
        "kind": o.kind,
        "name": o.name,
        "center": list(o.center),
        "quaternion": list(o.quat_xyzw),
        "dims": list(o.dims),
    }


def primitive_of(d: dict[str, Any]) -> Primitive:
    """:func:`primitive_json` read back."""
    return Primitive(
        str(d["kind"]),
        tuple(float(x) for x in d["center"]),
        tuple(float(x) for x in d["quaternion"]),
        tuple(float(x) for x in d["dims"]),
        str(d.get("name", "")),
    )


class ImpossibleRecord(ValueError):
    """A stored record whose values no plan can produce (hand-edited or damaged)."""


@dataclass(frozen=True, eq=False)
class Record:
    """One finished plan.  ``joints`` (n + 1, 6) rad and ``end_points`` (n + 1, 3) m are the
    n executed moves' path from the start configuration (n = s_sum unless the metrics leave
    out the ``jumpout_moves``, ``params.count_jumpouts`` false); ``None`` where a store left
    them out.  ``machine`` is the CPU and core count of the machine that planned it
    (:func:`repro.machine.machine_line`), ``time_limit`` the limit it ran under (s; 0: a
    built-in planner's own budgets alone)."""

    success: bool
    reason: str
    planner: str
    scenario: str
    seed: int
    backend: str
    s_sum: int
    dtheta_sum: float
    dx_sum: float
    extreme_points: tuple[int, ...]
    link_radius: float
    goal_tolerance: float
    final_distance: float
    warnings: tuple[str, ...]
    params: PlannerParams
    checks: int
    motion_checks: int
    joints: Array | None
    end_points: Array | None
    motion_unproven: int = 0
    checked_by: str = ""
    min_clearance: float | None = None
    goal_snap: str | None = None
    dense_dx_sum: float | None = None
    fallback: Fallbacks | None = None
    details: Details = field(default_factory=Details)
    timing: dict[str, float] = field(default_factory=dict)
    jumpout_moves: tuple[int, ...] = ()
    scenario_data: ScenarioData | None = None
    task_id: str = ""
    tags: dict[str, Any] = field(default_factory=dict)
    overrides: dict[str, Any] = field(default_factory=dict)
    machine: str = ""
    time_limit: float = 0.0
    robot: str = ""
    """The arm: "" for the PUMA560, else a shipped arm's name or its file's name."""
    joint_length: float | None = None
    """rad: the path's length in joint space, the L2 norm of each move summed over every
    joint (as OMPL and VAMP report it); None where not computed (the PUMA560's records)."""
    tip_travel: float | None = None
    """m: the tool frame's travel along the densely sampled path (another arm)."""
    dense_valid: bool | None = None
    """Whether every state of the path sampled every 0.01 rad is free (another arm: the
    numpy reference geometry, apart from the planner's checker); a plan whose path is not
    is a failure."""
    moved_joints: int = 0
    """Another arm: the joints K the paper's lattice moved (Delta-theta_sum is over them)."""
    reached_point: bool | None = None
    """Another arm, the paper's walks: whether the control point reached X_g0 (a goal
    configuration then needs one free last move; None for the other planners)."""

    @classmethod
    def of(
        cls, result: PlanResult, task: Task | None = None, scenario: Scenario | None = None
    ) -> Record:
        """The record of ``result``, the answer to ``task`` (its scenario, id, tags and
        overrides), or to an ad-hoc plan of ``scenario`` (no task)."""
        if scenario is None and task is not None:
            scenario = task.scenario()
        values = {name: _frozen(name, getattr(result, name)) for name in _FROM_RESULT}
        if task is not None:  # the task decides whose record it is, never the planner
            values.update(
                planner=task.planner,
                seed=task.seed,
                backend=task.backend,
                scenario=task.scenario_name,
            )
        return cls(
            **values,
            link_radius=result.params.link_radius,
            goal_tolerance=result.params.goal_tolerance,
            scenario_data=None if scenario is None else ScenarioData.of(scenario),
            task_id="" if task is None else task.task_id,
            tags={} if task is None else dict(task.tags),
            overrides={} if task is None else dict(task.overrides),
            machine=machine_line(),
            time_limit=0.0 if task is None else effective_limit(task.planner, task.time_limit),
            **puma_lengths(values["joints"]),
        )

    @classmethod
    def of_arm(cls, plan: Any, task: Task, posed: Any, params: PlannerParams, k: int) -> Record:
        """The record of the arm plan ``plan`` (:class:`~repro.planners.result.ArmPlan`)
        of ``task`` on its posed scenario, its path re-checked densely
        (:func:`~repro.planners.result.measure`): the same measures as the PUMA560's
        (Eqs. 18-21 over the lattice's ``k`` joints and its control point) with the
        joint-space length and the tip's travel beside them.  A path that fails the dense
        re-check is a failure, saying so."""
        world, problem = posed.world, posed.problem
        m = measure(plan, world, task.planner, problem, task.seed, params, task.settings())
        path = np.asarray(m.path, dtype=float)
        X = control_points(world.chain, path, k)
        if problem.goal is None:
            goal = np.asarray(problem.goal_point, dtype=float)
        else:
            goal = control_points(world.chain, np.asarray(problem.goal, dtype=float), k)[0]
        success, reason = m.success, m.reason
        if success and not m.dense_valid:
            success = False
            reason = (
                f"the path collides on the dense re-check (least clearance "
                f"{m.min_clearance:.4f} m)"
            )
        steps = np.diff(path[:, :k], axis=0)
        dense_x = control_points(world.chain, dense(path), k)
        chain = world.chain
        data = ScenarioData(
            problem.name,
            tuple(float(v) for v in goal),
            tuple(problem.start),
            (),
            task.robot or chain.name,
            tuple(world.obstacles),
            None if problem.goal is None else tuple(problem.goal),
        )
        return cls(
            success=success,
            reason=reason,
            planner=task.label_planner,
            scenario=task.scenario_name,
            seed=task.seed,
            backend=task.backend,
            s_sum=len(path) - 1,
            dtheta_sum=float(np.abs(steps).sum()),
            dx_sum=float(np.linalg.norm(np.diff(X, axis=0), axis=1).sum()),
            extreme_points=tuple(int(e) for e in plan.extreme),
            link_radius=params.link_radius,
            goal_tolerance=params.goal_tolerance,
            final_distance=float(np.linalg.norm(X[-1] - goal)),
            warnings=(),
            params=params,
            checks=m.checks,
            motion_checks=m.motion_checks,
            joints=path,
            end_points=X,
            motion_unproven=m.unproven,
            checked_by=world.name,
            min_clearance=m.min_clearance if np.isfinite(m.min_clearance) else None,
            dense_dx_sum=float(np.linalg.norm(np.diff(dense_x, axis=0), axis=1).sum()),
            details=plan.details,
            timing={"plan_s": float(m.plan_s)},
            scenario_data=data,
            task_id=task.task_id,
            tags=dict(task.tags),
            overrides=dict(task.overrides),
            machine=machine_line(),
            time_limit=task.settings().time_limit,
            robot=Path(task.robot).name if task.robot else chain.name,
            joint_length=m.joint_length,
            tip_travel=m.dx_sum,
            dense_valid=m.dense_valid,
            moved_joints=k,
            reached_point=plan.details.reached_point,
        )

    @property
    def selection(self) -> str:
        """The selection rule of Sec. 4.3 step (7) the plan used."""
        return self.params.selection

    @property
    def plan_s(self) -> float:
        """Planning time, s (not a function of the inputs)."""
        return float(self.timing.get("plan_s", float("nan")))

    @property
    def dx_executed(self) -> float:
        """The wrist's path length along the executed joint-space motion, m: Delta-X_sum of
        Eqs. (20)-(21) for the lattice planners, whose steps are short; the densely sampled
        length for RRT-Connect, whose path states are far apart."""
        return self.dx_sum if self.dense_dx_sum is None else self.dense_dx_sum

    def to_json(self, with_path: bool = True) -> dict[str, Any]:
        """A JSON-ready dict (without the path arrays unless ``with_path``)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "params":
                v = v.as_dict()
            elif f.name in ("scenario_data", "fallback", "details"):
                v = None if v is None else v.to_json()
            elif f.name in ("joints", "end_points"):
                v = None if v is None or not with_path else v.tolist()
            elif isinstance(v, tuple):
                v = list(v)
            elif isinstance(v, dict):
                v = dict(v)
            out[f.name] = v
        return out

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Record:
        """Read a record back; raises ``KeyError``, ``TypeError`` or ``ValueError`` when
        ``d`` is not one.  A ``null`` where a number was (how a non-finite float is
        written, :func:`repro.atomic.finite_json`) reads as NaN: in a float field, in
        ``timing`` and ``details``, and in the path arrays; an optional field
        (``min_clearance``, ...) keeps ``None``."""
        kw: dict[str, Any] = {}
        for f in fields(cls):
            if f.name not in d:
                if f.default is MISSING and f.default_factory is MISSING:
                    raise KeyError(f.name)
                continue
            v = d[f.name]
            if f.name == "params":
                v = PlannerParams(**v)
            elif f.name == "scenario_data":
                v = None if v is None else ScenarioData.from_json(v)
            elif f.name == "fallback":
                v = None if v is None else Fallbacks.from_json(v)
            elif f.name in ("joints", "end_points"):
                v = None if v is None else np.asarray(v, dtype=float)
            elif f.name in ("extreme_points", "warnings", "jumpout_moves"):
                v = tuple(v)
            elif f.name == "details":
                try:
                    v = Details.from_json(v)
                except ValueError as exc:
                    raise ImpossibleRecord(str(exc)) from None
            elif f.name == "timing" and isinstance(v, dict):
                v = {k: math.nan if x is None else x for k, x in v.items()}
            elif f.type == "float" and v is None:
                v = math.nan
            kw[f.name] = v
        rec = cls(**kw)
        problem = rec.impossible()
        if problem:
            raise ImpossibleRecord(problem)
        return rec

    def impossible(self) -> str:
        """What no plan can produce in this record ("" for nothing): a field of the wrong
        kind; a negative or, for a success, non-finite sum; a success with a negative
        clearance; negative counts; parameters outside their ranges; a path with a
        non-finite or absurd joint angle.  A store reads such a line as damaged and plans
        its task again."""
        if not isinstance(self.success, bool):
            return f"success {self.success!r} is not true or false"
        kinds = _kind_faults(self)
        if kinds:
            return kinds
        if isinstance(self.s_sum, bool) or not isinstance(self.s_sum, int) or self.s_sum < 0:
            return f"s_sum {self.s_sum!r} is not a count of steps"
        if self.success and not self.final_distance <= self.goal_tolerance + 1e-9:
            return (
                f"a success that ends {self.final_distance!r} m from the goal, past its "
                f"tolerance of {self.goal_tolerance!r} m"
            )
        if self.min_clearance is not None and not math.isfinite(self.min_clearance):
            return f"clearance {self.min_clearance!r} m is not a distance"
        for name in ("dtheta_sum", "dx_sum"):
            v = getattr(self, name)
            if not isinstance(v, int | float) or v < 0 or (self.success and not math.isfinite(v)):
                return f"{name} {v!r} is impossible for a {'success' if self.success else 'plan'}"
        if self.success and self.min_clearance is not None and not self.min_clearance >= 0:
            return f"a success with clearance {self.min_clearance!r} m passes through a ball"
        for name in ("checks", "motion_checks", "motion_unproven"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                return f"{name} {v!r} is not a count"
        return _value_faults(self)


def puma_lengths(joints: Array) -> dict[str, float]:
    """The PUMA560 path's joint-space length (rad, L2 over the six joints, move by move)
    and its tool frame's travel along the replayed motion (m, frame 6's origin,
    :func:`~repro.planners.result.replay_path`): the measures every arm's records share."""
    q = np.asarray(joints, dtype=float)
    if q.ndim != 2 or len(q) == 0 or not np.all(np.isfinite(q)):
        return {}
    dense, _ = replay_path(q)
    tips = link_frames(dense)[:, -1, :3, 3] if len(dense) > 1 else np.zeros((1, 3))
    return {
        "joint_length": float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum()),
        "tip_travel": float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum()),
    }


MAX_JOINT = 1e3
"""rad: no path a planner returns holds a joint angle this far out (Table 1's limits are
within 2 pi; a plug-in's refused path may lie outside them, not this far)."""


def _kind_faults(r: Record) -> str:
    """A field of the wrong kind (a hand edit): text where text belongs, a seed, the
    tables as tables, the extreme points as step counts."""
    for name in ("reason", "planner", "scenario", "backend", "task_id", "machine"):
        if not isinstance(getattr(r, name), str):
            return f"{name} {getattr(r, name)!r} is not text"
    if isinstance(r.seed, bool) or not isinstance(r.seed, int) or r.seed < 0:
        return f"seed {r.seed!r} is not a seed"
    if not isinstance(r.details, Details):
        return f"details {r.details!r} are not a planner's details"
    for name in ("timing", "tags", "overrides"):
        if not isinstance(getattr(r, name), dict):
            return f"{name} {getattr(r, name)!r} is not a table"
    if not all(isinstance(w, str) for w in r.warnings):
        return "a warning that is not text"
    if not all(isinstance(e, int) and not isinstance(e, bool) and e >= 0 for e in r.extreme_points):
        return f"extreme points {list(r.extreme_points)!r} are not steps"
    if not isinstance(r.params, PlannerParams):
        return "params that are no planner parameters"
    return ""


def _finite(v: Any, low: float = 0.0) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) and v >= low


def _value_faults(r: Record) -> str:
    """A value no plan can produce: a non-positive radius or tolerance, a negative or
    non-finite distance or time, parameters outside their ranges, a path with a
    non-finite or absurd joint angle."""
    for name in ("link_radius", "goal_tolerance"):
        if not (_finite(getattr(r, name)) and getattr(r, name) > 0):
            return f"{name} {getattr(r, name)!r} is not a positive length"
    d = r.final_distance
    if not isinstance(d, int | float) or isinstance(d, bool) or d < 0:
        return f"final distance {d!r} m is not a distance"
    if r.dense_dx_sum is not None and not _finite(r.dense_dx_sum):
        return f"dense_dx_sum {r.dense_dx_sum!r} m is not a path length"
    plan_s = r.timing.get("plan_s", math.nan)  # nan: not measured
    if not isinstance(plan_s, int | float) or plan_s == math.inf:
        return f"planning time {plan_s!r} s is not a time"
    if plan_s < 0:
        return f"planning time {plan_s!r} s is negative"
    if not _finite(r.time_limit):
        return f"time limit {r.time_limit!r} s is not a time"
    try:
        r.params.validated("params")
    except ReproError as exc:
        return str(exc)
    except (TypeError, ValueError):
        return "params outside their ranges"
    if r.joints is not None:
        q = np.asarray(r.joints)
        if q.ndim != 2 or not np.all(np.isfinite(q)) or np.any(np.abs(q) > MAX_JOINT):
            return "a path whose joint angles no planner gives (non-finite or absurd)"
    return ""


_FROM_RESULT = tuple(
    f.name
    for f in fields(Record)
    if f.name in {g.name for g in fields(PlanResult)} | {"s_sum", "dtheta_sum", "dx_sum"}
)
"""The record's fields that a :class:`PlanResult` carries (its metrics of Eqs. 18-21
included), copied by :meth:`Record.of`."""


def _frozen(name: str, value: Any) -> Any:
    """A result's value as a record keeps it: the path (``joints``, ``end_points``) as
    float arrays, lists as tuples, dicts and details as copies, the rest as it is."""
    if name in ("joints", "end_points"):
        return np.array(value, dtype=float)
    if isinstance(value, Details):
        return replace(value)
    if isinstance(value, list):
        return tuple(value)
    if isinstance(value, dict):
        return dict(value)
    return value
