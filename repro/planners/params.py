"""Planner parameters: Table 3's values and every setting the paper leaves unstated.

One frozen dataclass holds them all with their defaults; a scenario's ``[planner]`` table
and ``repro plan --set KEY=VALUE`` override fields by name, and unknown names are errors.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

from ..errors import ReproError
from ..numbers import read_float, read_int
from ..robot.model import DEFAULT_LINK_RADIUS
from .ranges import RANGES, ZERO_ALLOWED, number_text, ranges_doc

SELECTIONS = ("min_force", "eq17", "potential")
RHO0_FROM = ("surface", "centre")
ASTAR_COSTS = ("dtheta", "steps", "dx")


@dataclass(frozen=True)
class PlannerParams:
    """Parameters of every planner.  Lengths in m, angles in rad.

    Table 3: ``step`` (lambda = 0.01 pi), ``k_att`` (k = 10), ``eta`` (1).  The rest are not
    given by the paper; the defaults and the reasons for them are in REPORT.md.  Every
    numeric field has a valid range (:data:`RANGES`, listed below); the defaults lie in it.

    The budgets have individual maxima that bound their products too: a plan runs at most
    max_steps + max_jumpouts iterations; a jump-out evaluates at most 3 bqga_population
    (bqga_generations + 1) = 30,300 displacements and grows a tree of at most 5,000 nodes
    (1.25e7 distance tests); a step traces at most min(vt_max_points, 10 m / vt_point_step +
    2) points.  Memory: under 10 MB per jump-out.  Measured at every budget maximal on a
    trapping scenario (paper-5.2, goal_tolerance 1e-6; 2 shared cores): the improved planner
    5-10 s (100 jump-outs, 3e6 checks), the baseline 5-6 s, peak RSS 180 MB.  The OMPL
    planners stop after ompl_time_guard (at most 15 s) per query and simplification.
    """

    # Table 3 and Sec. 4.1
    step: float = 0.01 * math.pi
    """lambda: the joint increment of the neighbour search, rad (Table 3)."""
    k_att: float = 10.0
    """k: attraction gain, Eq. (6) (Table 3)."""
    eta: float = 1.0
    """eta: repulsion gain, Eq. (12) (Table 3)."""
    b: float = 1.0
    """Sec. 4.2.2: influence distance rho0_i = b * r_i (from where: ``rho0_from``)."""
    rho0_from: str = "surface"
    """Sec. 4.2.2 does not say from where rho0_i = b r_i is measured: 'surface' (the zone
    reaches b r_i beyond the ball's surface) or 'centre' (it reaches b r_i from the centre,
    so the rho0 of Eqs. (12)-(13), measured from the surface point X_ij, is (b - 1) r_i;
    needs b > 1).  The invisible obstacle of Sec. 4.2.3 follows the same rule."""
    link_radius: float = DEFAULT_LINK_RADIUS
    """Radius of the links' enveloping cylinders, m (Sec. 3.2)."""
    goal_tolerance: float = 0.03
    """Sec. 4.3 step (8): the end 'reaches the vicinity' of X_g0 within this distance, m."""
    selection: str = "min_force"
    """Sec. 4.3 step (7): 'min_force' (smallest |F|, literal), 'eq17' (nearest Eq. 17 point)
    or 'potential' (smallest U_att + sum U_rep of Eqs. 6 and 12)."""
    eq17_step: float = 0.025
    """l of Eq. (17) for ``selection = "eq17"``, m (about one step's end displacement)."""
    max_steps: int = 400
    """Budget of executed steps before a plan fails."""
    repeat_tolerance: float = 1e-6
    """Sec. 4.3 step (9): an end position within this distance of a passed one repeats it, m."""
    goal_snap: bool = False
    """Table 4's last row is X_g0 itself: when true, a lattice plan that reaches the goal
    tolerance ends with one more step, to the nearest (L1 in joints 1-3) closed-form IK
    solution of X_g0 whose motion is provably free (none free: no snap)."""
    record_repeat: bool = False
    """Table 4's rows 20-21 and 24-25 repeat: when true, the improved planner records a
    detected repeat (Sec. 4.3 step 9) as a step where the arm stays, before the jump-out's
    move."""
    count_jumpouts: bool = True
    """Sec. 5.2, 'the adjusted information covers the repeated information': when false,
    s_sum, Delta-theta_sum and Delta-X_sum (Eqs. 18-21) leave out the jump-out moves and the
    recorded repeats (the executed path keeps them)."""
    # Sec. 4.2.1, dynamic virtual target
    vt_point_step: float = 0.02
    """l of Eq. (17) for the point APF path that picks X_gg, m."""
    vt_max_points: int = 200
    """Length budget of that point path, in points."""
    vt_threshold: float = 0.15
    """When the point path is shorter than this, X_gg is the goal itself, m."""
    vt_range_min: float = 0.05
    """X_gg is a random point of the point path at arc length in [vt_range_min, vt_range_max], m."""
    vt_range_max: float = 0.15
    """Upper end of that arc-length range, m."""
    # Sec. 4.2.3, invisible obstacle
    invisible_factor: float = 1.5
    """Radius of the invisible obstacle as a multiple of the link radius."""
    # Sec. 4.2.4, extreme-point jump-out
    max_jumpouts: int = 20
    """Budget of jump-outs (improved) or traps (baseline) before a plan fails."""
    bqga_population: int = 10
    """BQGA: chromosomes in the population."""
    bqga_generations: int = 20
    """BQGA: generations (M_g of step 8)."""
    bqga_box: float = 0.05 * math.pi
    """BQGA: each of lambda_1..lambda_3 lies in [-bqga_box, +bqga_box], rad."""
    bqga_rotation: float = 0.05 * math.pi
    """BQGA: rotation angle step towards the global best, rad."""
    bqga_mutation: float = 0.1
    """BQGA: probability of a qubit's mutation per generation."""
    bqga_quantum: float = 0.0
    """Sec. 5.2's jump-outs were lattice moves: when > 0, BQGA's (lambda_1, lambda_2,
    lambda_3) are rounded to whole multiples of this before they are evaluated or tried
    (a zero displacement is infeasible), rad; 0 leaves them continuous."""
    rrt_step: float = 0.05
    """Delta l of the workspace RRT, m."""
    rrt_iterations: int = 60
    """Iteration budget of the workspace RRT."""
    # Sec. 5.3, the commonly used method
    baseline_vt_tolerance: float = 0.03
    """Baseline: the RRT virtual target counts as reached within this distance, m."""
    baseline_vt_steps: int = 40
    """Baseline: steps allowed to reach one RRT virtual target before it is dropped."""
    # OMPL's planners (not in the paper; the benchmark's standard planners)
    ompl_iterations: int = 5000
    """OMPL planners: termination-condition polls per query (about one per iteration), the
    budget."""
    ompl_time_guard: float = 10.0
    """OMPL planners: seconds after which a runaway query stops whatever its poll count."""
    ompl_simplify_checks: int = 500
    """rrtconnect-simplify: termination polls allowed to OMPL's path simplification."""
    # the lattice A* (not in the paper): the optimum on the lambda-lattice, the yardstick
    astar_cost: str = "dtheta"
    """lattice-astar: the path cost minimised, 'dtheta' (Eqs. 18-19), 'steps' (s_sum) or
    'dx' (Eqs. 20-21); also improved-complete's fallback without OMPL."""
    astar_max_expansions: int = 5_000_000
    """lattice-astar: node expansions before the search gives up; the default exceeds the
    4.06e6 nodes of the lattice at Table 3's lambda, so there it ends with the optimum or a
    proof that there is none."""
    # improved-complete (not in the paper): the improved planner with a complete fallback
    complete_escapes: int = 3
    """improved-complete: k, the jump-outs in a row that must fail to escape (each followed
    by an extreme point within ``complete_escape_distance`` of the first one's) before the
    fallback search replaces the next.  3: in a one-off count when the default was chosen
    (the improved planner on 354 head-on runs, Tables 5-7 and 100 generated, seeds 0-2; not
    re-run by the suite), 286 of the 304 successful ones never had 3 failures in a row at
    one place, and all 50 failed ones had 4 or more."""
    complete_escape_distance: float = 0.05
    """improved-complete: a jump-out fails to escape when the next extreme point is within
    this of the trap's first one, m; also the radius of the trap region the fallback path
    must leave before the walk resumes.  0.05 m: about 4 of the wrist's lambda-steps at
    Table 3's lambda (median 0.013 m), and above the 0.01-0.04 m over which the extreme
    points of one trap spread in the same one-off count."""

    def replace(self, **changes: Any) -> PlannerParams:
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes).validated()

    def validated(self, where: str = "planner parameters") -> PlannerParams:
        """Check every field against :data:`RANGES`; raise :class:`ReproError` naming the
        field and its allowed range."""
        for name, (lo, hi, _) in RANGES.items():
            v = getattr(self, name)
            if not lo <= v <= hi and not (name in ZERO_ALLOWED and v == 0):
                zero = "be 0 or " if name in ZERO_ALLOWED else ""
                span = f"[{number_text(lo)}, {number_text(hi)}]"
                raise ReproError(f"{where}: '{name}' must {zero}lie in {span}, got {v!r}")
        if self.vt_range_max < self.vt_range_min:
            raise ReproError(f"{where}: 'vt_range_max' must be >= 'vt_range_min'")
        return self._check_readings(where)

    def _check_readings(self, where: str) -> PlannerParams:
        """The readings given by name and the ranges they need."""
        for name, allowed in (
            ("selection", SELECTIONS),
            ("rho0_from", RHO0_FROM),
            ("astar_cost", ASTAR_COSTS),
        ):
            if getattr(self, name) not in allowed:
                raise ReproError(
                    f"{where}: '{name}' must be one of {', '.join(allowed)}, "
                    f"got {getattr(self, name)!r}"
                )
        if self.rho0_from == "centre" and self.b <= 1:
            raise ReproError(
                f"{where}: 'rho0_from' = 'centre' needs 'b' > 1 (the zone must reach beyond "
                f"the ball's surface), got b = {self.b}"
            )
        for name in ("goal_snap", "record_repeat", "count_jumpouts"):
            if not isinstance(getattr(self, name), bool):
                raise ReproError(f"{where}: '{name}' must be true or false")
        return self

    def as_dict(self) -> dict[str, Any]:
        """Every parameter by name, defaults included."""
        return dataclasses.asdict(self)


def _coerce(name: str, value: Any, kind: type, where: str) -> Any:
    if kind is bool:
        if not isinstance(value, bool):
            raise ReproError(f"{where}: '{name}' must be true or false, got {value!r}")
        return value
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ReproError(f"{where}: '{name}' must be an integer, got {value!r}")
        return value
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ReproError(f"{where}: '{name}' must be a number, got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise ReproError(f"{where}: '{name}' must be a string, got {value!r}")
    return value


_TYPES = {"float": float, "int": int, "str": str, "bool": bool}


def field_types() -> dict[str, type]:
    """Each parameter's type, by name."""
    return {
        f.name: _TYPES[f.type] if isinstance(f.type, str) else f.type for f in fields(PlannerParams)
    }


def params_from_mapping(
    overrides: dict[str, Any], base: PlannerParams | None = None, where: str = "[planner]"
) -> PlannerParams:
    """Apply a mapping of overrides; unknown keys and wrong types raise :class:`ReproError`."""
    types = field_types()
    clean = {}
    for name, value in overrides.items():
        if name not in types:
            close = [n for n in types if n.startswith(name[:3])]
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise ReproError(f"{where}: unknown planner parameter '{name}'{hint}")
        clean[name] = _coerce(name, value, types[name], where)
    return dataclasses.replace(base or PlannerParams(), **clean).validated(where)


def split_assignment(item: str, flag: str, form: str) -> tuple[str, str]:
    """``KEY=RAW`` of option ``flag`` split into (KEY, RAW); raises :class:`ReproError`
    without a ``=`` (expected ``form``) or for a KEY that is no planner parameter."""
    if "=" not in item:
        raise ReproError(f"{flag} {item!r}: expected {form}")
    key, raw = item.split("=", 1)
    key = key.strip()
    if key not in field_types():
        raise ReproError(f"{flag}: unknown planner parameter '{key}'")
    return key, raw


def parse_set_option(items: list[str]) -> dict[str, Any]:
    """Parse ``--set KEY=VALUE`` strings to typed values using the parameter types; numbers
    are read strictly (:mod:`repro.numbers`: plain ASCII, no ``1_0``, no spaces)."""
    types = field_types()
    out: dict[str, Any] = {}
    for item in items:
        key, raw = split_assignment(item, "--set", "KEY=VALUE")
        if key in out:
            raise ReproError(f"--set: '{key}' given twice")
        kind = types[key]
        try:
            if kind is float:
                out[key] = read_float(raw)
            elif kind is int:
                out[key] = read_int(raw)
            elif kind is bool:
                if raw.lower() not in ("true", "false"):
                    raise ValueError
                out[key] = raw.lower() == "true"
            else:
                out[key] = raw
        except ValueError:
            raise ReproError(f"--set {key}: cannot read {raw!r} as {kind.__name__}") from None
    return out


PlannerParams.__doc__ = (PlannerParams.__doc__ or "") + ranges_doc()
