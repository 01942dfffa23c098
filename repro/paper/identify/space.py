"""The reading space of ``repro identify``: what the paper leaves open, as planner parameters.

A reading is a set of :class:`~repro.planners.params.PlannerParams` overrides, plus two
keys of this package's own for the Jacobian readings (:data:`IDENTIFY_ONLY`,
:mod:`.jacobian`).  It varies b (Sec. 4.2.2) on a grid from 0.3 to 3 from the surface and
from the centre; the selection rule of Sec. 4.3 step (7) (``min_force``, ``eq17`` with its
step l, ``potential``, and Eq. (15) read as the scalar F_x + F_y + F_z, signed
``scalar_sum`` and absolute ``scalar_abs``, or the force mapped to the joints through the
Jacobian); where the force acts (the wrist, also the elbow, also the links' midpoints);
the invisible obstacle of Sec. 4.2.3 (at the base with its own influence distance and
radius, at the start's end point, or off); eta / k; the repeat test of step (9); the
repulsion measured from the ball or from the ball inflated by the link radius (Sec. 3.2);
and the dynamic virtual target of Sec. 4.2.1 on or off, over the same grid.  Two smaller
grids add the virtual target's shorter arc-length range and one fixed rho0 for every
obstacle (the "normal case" Sec. 4.2.2 replaces).

A reading splits into the parts that act on different things (:func:`split`): the field,
step (7)'s rule, the judgement of step (9), and the target; :mod:`.batch` scores every
reading of one field together.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable
from types import SimpleNamespace
from typing import Any, NamedTuple

from ...planners.params import PlannerParams
from . import jacobian

Overrides = tuple[tuple[str, Any], ...]

B_SURFACE = (0.3, 0.4, 0.5, 0.6, 2 / 3, 0.8, 1.0, 1.5, 2.0, 3.0)
"""b from the surface (rho0 = b r)."""
B_CENTRE = (1.5, 5 / 3, 2.0, 3.0)
"""b from the centre (rho0 = (b - 1) r)."""
EQ17_STEPS = (0.005, 0.0075, 0.0085, 0.0087, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.05)
"""Eq. (17)'s step l, m.  Below about 8.7 mm staying ranks first under Eq. 17 at the rows
near ball 1 (the current end is l from the Eq. 17 point; a neighbour about 13 mm away must
come closer), so the short steps are searched finely there."""
IDENTIFY_ONLY = ("jacobian", "jacobian_at")
"""Override keys that are no planner parameter: the Jacobian rule and where its force acts
(:mod:`.jacobian`); a reading with them is scored but cannot be planned."""
FIELD_KEYS = (
    "b",
    "rho0_from",
    "rho0_variable",
    "repulse_inflated",
    "invisible_at",
    "invisible_rho0",
    "invisible_factor",
    "eta",
    "k_att",
    "link_radius",
)
"""The parameters that make the potential field (Sec. 4.1, 4.2.2, 4.2.3, 3.2)."""
RULE_KEYS = ("selection", "eq17_step", "force_at", *IDENTIFY_ONLY)
"""Step (7)'s rule and where it takes the force."""
JUDGE_KEYS = ("repeat_tolerance", "repeat_window", "goal_tolerance")
"""Step (9)'s repeat test (and step 8's goal vicinity, which it excepts)."""
TARGET_KEYS = (
    "virtual_target",
    "vt_range_min",
    "vt_range_max",
    "vt_point_step",
    "vt_threshold",
    "vt_max_points",
)
"""Step (3)'s target: the dynamic virtual target of Sec. 4.2.1 and its settings."""


def _eq17(l: float) -> dict[str, Any]:
    return {"selection": "eq17"} if l == 0.025 else {"selection": "eq17", "eq17_step": l}


FORCE_AT: tuple[dict[str, Any], ...] = ({}, {"force_at": "wrist_elbow"}, {"force_at": "links"})
"""Where the force acts: the wrist, also the elbow, also the links' midpoints (not with Eq.
17, whose point is the end's)."""
EVALUATING = (
    {},
    {"selection": "potential"},
    {"selection": "scalar_sum"},
    {"selection": "scalar_abs"},
)
"""The rules that evaluate the candidates (smallest |F|, the potential, Eq. 15's scalar)."""
PLANNER_RULES: tuple[dict[str, Any], ...] = (
    *({**r, **a} for r in EVALUATING for a in FORCE_AT),
    *map(_eq17, EQ17_STEPS),
)
"""Step (7)'s rules of the planner with every place the force acts that they allow."""
JACOBIAN_RULES: tuple[dict[str, Any], ...] = tuple(
    {"jacobian": r, "jacobian_at": a} for r in jacobian.RULES for a in jacobian.AT
)
"""The Jacobian rules (:mod:`.jacobian`) with the force at the wrist or also the links."""
RULE_POINTS = (*PLANNER_RULES, *JACOBIAN_RULES)
"""Every rule with its force points."""
PLACES: tuple[dict[str, Any], ...] = (
    {"invisible_at": "start_end"},
    {"invisible_at": "start_end", "invisible_rho0": 0.5},
    {"invisible_at": "off"},
)
"""The invisible ball elsewhere than at the base: at the start's end point (b's rule, or a
0.5 m reach), or no invisible ball."""
INVISIBLE_AT_BASE: tuple[dict[str, Any], ...] = (
    {},
    {"invisible_rho0": 0.3},
    {"invisible_rho0": 0.5},
    {"invisible_rho0": 0.75},
    {"invisible_rho0": 1.0},
    {"invisible_rho0": 1.5},
    {"invisible_rho0": 0.5, "invisible_factor": 3.0},
)
"""The invisible ball at the base: b's rule (the default), or its own reach (0.3-1.5 m),
and a larger radius.  The base origin is also the shoulder (Table 1's d1 = 0), so "at the
shoulder" is this reading."""
INVISIBLE = (*INVISIBLE_AT_BASE, *PLACES)
"""Every invisible ball searched."""
GAINS: tuple[dict[str, Any], ...] = ({}, {"eta": 10.0})
"""eta / k: Table 3's 1 / 10, and 10 / 10."""
REPEATS: tuple[dict[str, Any], ...] = ({}, {"repeat_tolerance": 0.005}, {"repeat_window": 2})
"""Step (9)'s repeat test: the exact position, within 5 mm, or the last two positions only."""
BALLS: tuple[dict[str, Any], ...] = ({}, {"repulse_inflated": True})
"""The repulsion measured from the ball, or from the ball inflated by the link radius (the
ball Sec. 3.2's collision test uses)."""
TARGETS: tuple[dict[str, Any], ...] = ({}, {"virtual_target": False})
"""Step (3)'s target: the dynamic virtual target of Sec. 4.2.1, or the goal."""
SHORT_RANGE = {"vt_range_min": 0.02, "vt_range_max": 0.06}
"""The virtual target's shorter arc-length range, m (the default is [0.05, 0.15])."""
FIXED_RHO0 = {"rho0_variable": False}
"""One rho0 for every obstacle (Sec. 4.2.2's "normal case")."""


def zones() -> list[dict[str, Any]]:
    """The influence zones: b from the surface, then from the centre."""
    out: list[dict[str, Any]] = [{} if b == 1.0 else {"b": b} for b in B_SURFACE]
    out += [{"b": b, "rho0_from": "centre"} for b in B_CENTRE]
    return out


def _merge(*parts: dict[str, Any]) -> Overrides:
    over: dict[str, Any] = {}
    for p in parts:
        over.update(p)
    return tuple(sorted(over.items()))


def readings() -> list[Overrides]:
    """Every reading, the defaults first, no reading twice.

    The main grid: ball or inflated ball x the virtual target on or off x zones x rules
    with their force points x invisible balls x gains x repeat tests (2 x 2 x 14 x 28 x
    10 x 2 x 3).  Then, over zones x rules at the default invisible ball, gains and repeat
    test: the virtual target's shorter arc-length range (ball or inflated) and one fixed
    rho0 for every obstacle (ball or inflated, the virtual target on or off).
    """
    out: list[Overrides] = [()]
    grid = (BALLS, TARGETS, zones(), RULE_POINTS, INVISIBLE, GAINS, REPEATS)
    out += [_merge(*parts) for parts in itertools.product(*grid)]
    out += [_merge(*p, SHORT_RANGE) for p in itertools.product(BALLS, zones(), RULE_POINTS)]
    out += [_merge(*p, FIXED_RHO0) for p in itertools.product(BALLS, TARGETS, zones(), RULE_POINTS)]
    return list(dict.fromkeys(out))


class Parts(NamedTuple):
    """A reading split by what each part acts on (:func:`split`)."""

    field: Overrides
    rule: Overrides
    judge: Overrides
    target: Overrides


def split(over: Overrides) -> Parts:
    """The reading's field, rule, judgement and target overrides; a key of none of them
    (one :mod:`.batch` cannot score) is an error."""
    known = {"field": FIELD_KEYS, "rule": RULE_KEYS, "judge": JUDGE_KEYS, "target": TARGET_KEYS}
    parts: dict[str, list] = {k: [] for k in known}
    for k, v in over:
        where = next((name for name, keys in known.items() if k in keys), None)
        if where is None:
            raise ValueError(f"identify: the reading's key {k!r} is not one the batch scores")
        parts[where].append((k, v))
    return Parts(*(tuple(parts[k]) for k in known))


def jacobian_of(over: Overrides) -> tuple[str, str] | None:
    """The reading's Jacobian rule and force points, or None for a planner rule."""
    d = dict(over)
    if "jacobian" not in d:
        return None
    return d["jacobian"], d.get("jacobian_at", "wrist")


def plannable(over: Overrides) -> bool:
    """Whether the planner has this reading (a Jacobian reading is scored only)."""
    return jacobian_of(over) is None


def params_of(over: Overrides) -> PlannerParams:
    """The reading's planner parameters (validated; a Jacobian reading's without its
    :data:`IDENTIFY_ONLY` keys)."""
    return PlannerParams().replace(**{k: v for k, v in over if k not in IDENTIFY_ONLY})


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:.4g}" if not math.isclose(v, round(v, 4)) else f"{round(v, 4):g}"
    return str(v)


DEFAULTS = PlannerParams()
"""The defaults every reading overrides."""


def text(over: Overrides) -> str:
    """``key=value;key=value`` for what differs from the defaults, or ``defaults``."""
    parts = [f"{k}={_value(v)}" for k, v in over if k in IDENTIFY_ONLY or getattr(DEFAULTS, k) != v]
    return ";".join(parts) or "defaults"


RULE_WORDS = {
    "min_force": "min |F|",
    "potential": "potential",
    "scalar_sum": "Eq. 15 ΣF",
    "scalar_abs": "Eq. 15 |ΣF|",
}


def factors(over: Overrides) -> dict[str, str]:
    """The reading's value of each open choice, in short words (for labels; read from the
    overrides and the defaults, unvalidated: fast for the whole space)."""
    p = SimpleNamespace(**{**DEFAULTS.as_dict(), **dict(over)})
    jac = jacobian_of(over)
    if jac is not None:
        rule, at = f"Jacobian {jac[0]}", {"wrist": "wrist", "links": "+links"}[jac[1]]
    elif p.selection == "eq17":
        rule, at = f"Eq. 17 l={1000 * p.eq17_step:g} mm", "wrist"
    else:
        rule = RULE_WORDS[p.selection]
        at = {"wrist": "wrist", "wrist_elbow": "+elbow", "links": "+links"}[p.force_at]
    zone = f"b={p.b:.3g}" + (" centre" if p.rho0_from == "centre" else "")
    if p.invisible_at == "off":
        inv = "no invisible ball"
    else:
        inv = "inv. " + ("base" if p.invisible_at == "base" else "start")
        inv += f" {p.invisible_rho0:g} m" if p.invisible_rho0 else ""
        inv += f" r×{p.invisible_factor:g}" if p.invisible_factor != 1.5 else ""
    repeat = (
        "exact repeat" if p.repeat_tolerance < 1e-5 else f"repeat ±{1000 * p.repeat_tolerance:g} mm"
    )
    if p.repeat_window:
        repeat += f" vs last {p.repeat_window}"
    target = "goal (no VT)"
    if p.virtual_target:
        target = f"VT {p.vt_range_min:g}-{p.vt_range_max:g} m"
    return {
        "rule": rule,
        "at": at,
        "zone": zone,
        "invisible": inv,
        "gains": f"η/k={p.eta / p.k_att:g}",
        "repeat": repeat,
        "target": target,
        "balls": "inflated ball" if p.repulse_inflated else "ball",
        "rho0": "ρ0=b r" if p.rho0_variable else "ρ0 fixed",
    }


PLURAL = {
    "rule": "rules",
    "at": "force points",
    "zone": "zones",
    "invisible": "invisible balls",
    "repeat": "repeat tests",
    "target": "targets",
}
"""How :func:`label` counts a choice's values."""


def factor_values(space: Iterable[dict[str, str]]) -> dict[str, list[str]]:
    """Each open choice's values over the :func:`factors` of a space, in first-seen order."""
    out: dict[str, dict[str, None]] = {}
    for f in space:
        for k, v in f.items():
            out.setdefault(k, {})[v] = None
    return {k: list(v) for k, v in out.items()}


def label(
    members: Iterable[dict[str, str]],
    values: dict[str, list[str]],
    most: int = 3,
    omit: dict[str, str] | None = None,
) -> str:
    """What a set of readings shares, in short words: each choice whose values among
    ``members`` (their :func:`factors`) are not all of ``values`` (:func:`factor_values` of
    the space), up to
    ``most`` values each (else how many), but for a choice pinned to its value in ``omit``;
    "any reading" when none is pinned."""
    seen: dict[str, dict[str, None]] = {k: {} for k in values}
    for f in members:
        for k, v in f.items():
            seen[k][v] = None
    words = []
    for k, all_values in values.items():
        got = list(seen[k])
        if len(got) == len(all_values) or (omit and got == [omit.get(k)]):
            continue
        eq17 = [v for v in got if v.startswith("Eq. 17 l=")]
        if k == "rule" and len(eq17) > 1:  # Eq. 17's steps as one list, shortest first
            ls = sorted(float(v.removeprefix("Eq. 17 l=").removesuffix(" mm")) for v in eq17)
            steps = ", ".join(f"{v:g}" for v in ls)
            got = [v for v in got if v not in eq17] + [f"Eq. 17 l={steps} mm"]
        many = f"{len(got)} of {len(all_values)} {PLURAL.get(k, k)}"
        words.append(" / ".join(got) if len(got) <= most else many)
    return "; ".join(words) or "any reading"


def class_text() -> str:
    """The class searched, in words (for ``identify.md`` and REPORT.md), from the grids."""
    bs = ", ".join(f"{b:.3g}" for b in B_SURFACE)
    bc = ", ".join(f"{b:.3g}" for b in B_CENTRE)
    ls = ", ".join(f"{1000 * l:g}" for l in EQ17_STEPS)
    reach = ", ".join(f"{d['invisible_rho0']:g}" for d in INVISIBLE_AT_BASE if len(d) == 1)
    return (
        "the improved planner of Sec. 4.3 with, as step (7)'s rule, the smallest |F|, the "
        f"potential, Eq. (17)'s point (l = {ls} mm) or Eq. (15)'s scalar F_x + F_y + F_z "
        "(signed or absolute), the force at the wrist centre, or also at the elbow, or also "
        "at the elbow and the links' midpoints (not with Eq. 17); or the force mapped to the "
        "joints through the Jacobian, tau = J^T F (virtual work; the most work tau·dq, the "
        "move closest to tau's direction, or the node nearest the joint-space gradient step; "
        "the force at the wrist or also the links' repulsion; scored only: the planner has no "
        f"such rule); b from the surface in {{{bs}}} and from the centre in {{{bc}}}; the "
        f"repulsion measured from the ball or from the ball inflated by the link radius "
        f"(Sec. 3.2); the invisible ball at the base (its reach by b's rule or {reach} m, its "
        "radius 1.5 or 3 link radii; the base is also the shoulder, Table 1's d1 = 0), at the "
        "start's end point (b's rule or 0.5 m), or none; eta/k = 0.1 or 1; step (9)'s repeat "
        "test on the exact position, within 5 mm, or against the last two positions only; "
        "the dynamic virtual target on or off over all of that; and, over every rule and b, "
        "the virtual target's arc-length range [0.02, 0.06] m as well as [0.05, 0.15] m, and "
        "one fixed rho0 for every obstacle (Sec. 4.2.2's normal case) as well as rho0 = b r_i"
    )
