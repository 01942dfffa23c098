"""The reading space of ``repro identify``: what the paper leaves open, as planner parameters.

A reading is a set of :class:`~repro.planners.params.PlannerParams` overrides.  It varies
b (Sec. 4.2.2) on a grid from 0.3 to 3 from the surface and from the centre; the selection
rule of Sec. 4.3 step (7) (``min_force``, ``eq17`` with its step l, ``potential``, and Eq.
(15) read as the scalar F_x + F_y + F_z, signed ``scalar_sum`` and absolute ``scalar_abs``);
where the force acts (``force_at``: the wrist, also the elbow, also the links' midpoints);
the invisible obstacle of Sec. 4.2.3 (at the base with its own influence distance
``invisible_rho0`` and radius ``invisible_factor``, at the start's end point, or off); eta /
k; the repeat test of step (9) (the exact position, a 5 mm tolerance, or only the last two
positions); the virtual target of Sec. 4.2.1 on or off and its arc-length range.  Without
the virtual target a step is deterministic and costs one evaluation, so that half of the
space is the finer one.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

from ...planners.params import PlannerParams

Overrides = tuple[tuple[str, Any], ...]

B_SURFACE = (0.3, 0.4, 0.5, 0.6, 2 / 3, 0.8, 1.0, 1.5, 2.0, 3.0)
"""b from the surface (rho0 = b r)."""
B_CENTRE = (1.5, 5 / 3, 2.0, 3.0)
"""b from the centre (rho0 = (b - 1) r)."""
EQ17_STEPS = (0.0075, 0.0085, 0.0087, 0.01, 0.0125, 0.025, 0.05)
"""Eq. (17)'s step l, m.  Below about 8.7 mm staying ranks first under Eq. 17 at the rows
near ball 1 (the current end is l from the Eq. 17 point; a neighbour about 13 mm away must
come closer), so the short steps are searched finely there."""
VT_EQ17_STEPS = (0.0125, 0.025, 0.05)
"""Eq. (17)'s steps searched with the virtual target on (200 draws each transition)."""


def _eq17(l: float) -> dict[str, Any]:
    return {"selection": "eq17"} if l == 0.025 else {"selection": "eq17", "eq17_step": l}


def _rules(steps: tuple[float, ...]) -> tuple[dict[str, Any], ...]:
    ends = ({"selection": "scalar_sum"}, {"selection": "scalar_abs"})
    return ({}, {"selection": "potential"}, *map(_eq17, steps), *ends)


RULES = _rules(EQ17_STEPS)
"""Step (7)'s rules: smallest |F|, the potential, Eq. (17)'s point at each l of
:data:`EQ17_STEPS`, Eq. (15)'s scalar sum signed and absolute."""
VT_RULES = _rules(VT_EQ17_STEPS)
"""The rules searched with the virtual target on."""
FORCE_AT: tuple[dict[str, Any], ...] = ({}, {"force_at": "wrist_elbow"}, {"force_at": "links"})
"""Where the force acts: the wrist, also the elbow, also the links' midpoints (not with Eq.
17, whose point is the end's)."""
PLACES: tuple[dict[str, Any], ...] = (
    {"invisible_at": "start_end"},
    {"invisible_at": "start_end", "invisible_rho0": 0.5},
    {"invisible_at": "off"},
)
"""The invisible ball elsewhere than at the base: at the start's end point (b's rule, or a
0.5 m reach), or no invisible ball."""
REPEATS: tuple[dict[str, Any], ...] = (
    {},
    {"repeat_tolerance": 0.005},
    {"repeat_window": 2},
)
"""Step (9)'s repeat test: the exact position, within 5 mm, or the last two positions only."""
INVISIBLE_FINE: tuple[dict[str, Any], ...] = (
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
GAINS: tuple[dict[str, Any], ...] = ({}, {"eta": 10.0})
"""eta / k: Table 3's 1 / 10, and 10 / 10."""
VT_OFF = {"virtual_target": False}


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


def rules_and_points() -> list[dict[str, Any]]:
    """Every selection rule with every place the force acts that it allows."""
    return [{**r, **a} for r in RULES for a in FORCE_AT if not a or r.get("selection") != "eq17"]


def readings() -> list[Overrides]:
    """Every reading, the defaults first, no reading twice.

    Without the virtual target (deterministic but for the step after a jump-out, whose
    target is the RRT's X_ggg; cheap): zones x rules with their force
    points x the invisible ball x gains x repeat tests (14 x 19 x 10 x 2 x 3 = 15,960).
    With it (200 draws a transition): b in {0.5, 2/3, 1, 2} from the surface and 5/3 from
    the centre x rules at the wrist x the invisible ball's reach in {b's rule, 0.5 m, 1 m},
    and for Eq. (17) at 25 mm the shorter arc-length range [0.02, 0.06] m as well.
    """
    out: list[Overrides] = [()]
    vt_zones = [{"b": 0.5}, {"b": 2 / 3}, {}, {"b": 2.0}, {"b": 5 / 3, "rho0_from": "centre"}]
    vt_inv = [{}, {"invisible_rho0": 0.5}, {"invisible_rho0": 1.0}]
    for z, r, i in itertools.product(vt_zones, VT_RULES, vt_inv):
        out.append(_merge(z, r, i))
        if r == {"selection": "eq17"}:
            out.append(_merge(z, r, i, {"vt_range_min": 0.02, "vt_range_max": 0.06}))
    invisible = (*INVISIBLE_FINE, *PLACES)
    for z, r, i, g, rep in itertools.product(
        zones(), rules_and_points(), invisible, GAINS, REPEATS
    ):
        out.append(_merge(z, r, i, g, rep, VT_OFF))
    seen: set[Overrides] = set()
    unique = []
    for o in out:
        if o not in seen:
            seen.add(o)
            unique.append(o)
    return unique


def params_of(over: Overrides) -> PlannerParams:
    """The reading's planner parameters (validated)."""
    return PlannerParams().replace(**dict(over))


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:.4g}" if not math.isclose(v, round(v, 4)) else f"{round(v, 4):g}"
    return str(v)


def text(over: Overrides) -> str:
    """``key=value;key=value`` for what differs from the defaults, or ``defaults``."""
    base = PlannerParams()
    parts = [f"{k}={_value(v)}" for k, v in over if getattr(base, k) != v]
    return ";".join(parts) or "defaults"


def class_text() -> str:
    """The class searched, in words (for ``identify.md`` and REPORT.md)."""
    bs = ", ".join(f"{b:.3g}" for b in B_SURFACE)
    bc = ", ".join(f"{b:.3g}" for b in B_CENTRE)
    return (
        "the improved planner of Sec. 4.3 with, as step (7)'s rule, the smallest |F|, the "
        "potential, Eq. (17)'s point (l = 7.5, 8.5, 8.7, 10, 12.5, 25, 50 mm; 12.5, 25 and 50 "
        "mm with the virtual target) or Eq. (15)'s scalar F_x + F_y + F_z (signed or "
        "absolute); the force at the wrist centre, or also at the elbow, or "
        "also at the elbow and the links' midpoints (not with Eq. 17); b from the surface in "
        f"{{{bs}}} and from the centre in {{{bc}}}; the invisible ball at the base (its reach "
        "by b's rule or 0.3-1.5 m, its radius 1.5 or 3 link radii; the base is also the "
        "shoulder, Table 1's d1 = 0), at the start's end point "
        "(b's rule or 0.5 m), or none; eta/k = 0.1 or 1; step (9)'s repeat test on the exact "
        "position, within 5 mm, or against the last two positions only; the virtual target "
        "off (every combination above) or on (b in {0.5, 2/3, 1, 2} from the surface and 5/3 "
        "from the centre, every rule at the wrist, the base ball's reach by b's rule, 0.5 or "
        "1 m, two arc-length ranges for Eq. 17 at 25 mm)"
    )
