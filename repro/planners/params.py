"""Planner parameters: Table 3's values and every setting the paper leaves unstated.

One frozen dataclass holds them all with their defaults, and each numeric field its valid
range (:func:`valid`, beside the field); a scenario's ``[planner]`` table and ``repro plan
--set KEY=VALUE`` override fields by name (:mod:`.overrides`), and unknown names and values
out of range are errors.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any

from ..errors import ReproError, did_you_mean
from ..robot.model import DEFAULT_LINK_RADIUS

SELECTIONS = ("min_force", "eq17", "potential", "scalar_sum", "scalar_abs")
FORCE_AT = ("wrist", "wrist_elbow", "links")
INVISIBLE_AT = ("base", "start_end", "off")
RHO0_FROM = ("surface", "centre")
ASTAR_COSTS = ("dtheta", "steps", "dx")


def valid(lo: float, hi: float, why: str, or_zero: bool = False) -> dict[str, Any]:
    """A numeric field's metadata: its valid range [lo, hi] with its unit or the reason for
    the bounds, and ``or_zero`` when 0 (off) is valid besides the range."""
    return {"valid": (lo, hi, why), "or_zero": or_zero}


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
    step: float = field(
        default=0.01 * math.pi,
        metadata=valid(
            1e-4, 0.5, "rad; a lattice finer than 1e-4 rad cannot leave a trap in budget"
        ),
    )
    """lambda: the joint increment of the neighbour search, rad (Table 3)."""
    k_att: float = field(
        default=10.0,
        metadata=valid(1e-6, 1e6, "gain; |F|^2 stays below ~1e110 with eta's maximum"),
    )
    """k: attraction gain, Eq. (6) (Table 3)."""
    eta: float = field(
        default=1.0,
        metadata=valid(1e-6, 1e6, "gain; rho >= 1e-12 bounds the repulsion by eta * 1e48 per ball"),
    )
    """eta: repulsion gain, Eq. (12) (Table 3)."""
    b: float = field(default=1.0, metadata=valid(1e-3, 100.0, "multiple of the ball radius"))
    """Sec. 4.2.2: influence distance rho0_i = b * r_i (from where: ``rho0_from``)."""
    rho0_variable: bool = True
    """Sec. 4.2.2's variable rho0: when true (the paper's improvement), each ball's
    rho0_i = b r_i; when false (the "normal case" it replaces, an ablation), every obstacle
    of the field gets the same rho0, that of a ball of the scenario's mean radius (so the
    zones are as large on average and only their dependence on size is removed)."""
    repulse_inflated: bool = False
    """Sec. 3.2 checks collisions against each ball inflated by the link radius; when true,
    the repulsion of Eqs. (12)-(13) is measured from that inflated surface too (rho is the
    distance to a ball of radius r_i + link_radius), a reading of the paper; false: from
    the ball itself.  The invisible obstacle is not inflated."""
    rho0_from: str = "surface"
    """Sec. 4.2.2 does not say from where rho0_i = b r_i is measured: 'surface' (the zone
    reaches b r_i beyond the ball's surface) or 'centre' (it reaches b r_i from the centre,
    so the rho0 of Eqs. (12)-(13), measured from the surface point X_ij, is (b - 1) r_i;
    needs b > 1).  The invisible obstacle of Sec. 4.2.3 follows the same rule."""
    link_radius: float = field(
        default=DEFAULT_LINK_RADIUS,
        metadata=valid(1e-3, 0.5, "m; the arm's links are 0.43 m long"),
    )
    """Radius of the links' enveloping cylinders, m (Sec. 3.2)."""
    goal_tolerance: float = field(
        default=0.03, metadata=valid(1e-6, 2.0, "m; the arm reaches about 0.9 m")
    )
    """Sec. 4.3 step (8): the end 'reaches the vicinity' of X_g0 within this distance, m."""
    selection: str = "min_force"
    """Sec. 4.3 step (7): 'min_force' (smallest |F|, literal), 'eq17' (nearest Eq. 17 point),
    'potential' (smallest U_att + sum U_rep of Eqs. 6 and 12), or Eq. (15) read literally as
    the scalar F_x + F_y + F_z: 'scalar_sum' (smallest signed sum) or 'scalar_abs' (smallest
    |F_x + F_y + F_z|)."""
    force_at: str = "wrist"
    """Where step (7) evaluates the force: 'wrist' (the end, as the paper says), or also the
    repulsion at the elbow ('wrist_elbow') or at the elbow and the two links' midpoints
    ('links', the control points of the manipulator APF literature the paper cites).  The
    keys add up: |F|^2 of each point, the potentials, or the scalar sums.  Not with 'eq17',
    whose point is the end's alone."""
    eq17_step: float = field(default=0.025, metadata=valid(1e-6, 1.0, "m"))
    """l of Eq. (17) for ``selection = "eq17"``, m (about one step's end displacement)."""
    max_steps: int = field(default=400, metadata=valid(1, 10_000, "steps"))
    """Budget of executed steps before a plan fails."""
    repeat_tolerance: float = field(default=1e-6, metadata=valid(1e-12, 0.1, "m"))
    """Sec. 4.3 step (9): an end position within this distance of a passed one repeats it, m."""
    repeat_window: int = field(default=0, metadata=valid(0, 10_000, "positions; 0: all"))
    """Sec. 4.3 step (9)'s 'a position that has passed before': 0 compares with every
    position passed; k > 0 with the last k only (k = 1: the current position)."""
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
    virtual_target: bool = True
    """Sec. 4.2.1's dynamic virtual target X_gg; when false (an ablation, not in the
    paper) every step of the improved planner heads for X_g0 itself, except the one step
    after a jump-out, which heads for the RRT's X_ggg."""
    vt_point_step: float = field(
        default=0.02,
        metadata=valid(1e-3, 1.0, "m; the point path then has at most 10 m / 1e-3 m points"),
    )
    """l of Eq. (17) for the point APF path that picks X_gg, m."""
    vt_max_points: int = field(
        default=200,
        metadata=valid(1, 10_000, "points; a (n + 1, 3) array per step, 240 kB at most"),
    )
    """Length budget of that point path, in points."""
    vt_threshold: float = field(default=0.15, metadata=valid(0.0, 10.0, "m"))
    """When the point path is shorter than this, X_gg is the goal itself, m."""
    vt_range_min: float = field(default=0.05, metadata=valid(0.0, 10.0, "m"))
    """X_gg is a random point of the point path at arc length in [vt_range_min, vt_range_max], m."""
    vt_range_max: float = field(default=0.15, metadata=valid(0.0, 10.0, "m"))
    """Upper end of that arc-length range, m."""
    # Sec. 4.2.3, invisible obstacle
    invisible_factor: float = field(
        default=1.5, metadata=valid(1e-3, 100.0, "multiple of the link radius")
    )
    """Radius of the invisible obstacle as a multiple of the link radius."""
    invisible_at: str = "base"
    """Where Sec. 4.3's 'initial joint angle portion' puts the invisible obstacle: 'base'
    (the arm's first joint, the base origin), 'start_end' (the start's end point, the
    literal alternative) or 'off' (no invisible obstacle: an ablation)."""
    invisible_rho0: float = field(
        default=0.0,
        metadata=valid(1e-3, 2.0, "m, or 0 (b's rule); the arm reaches about 0.9 m", or_zero=True),
    )
    """Sec. 4.2.3 gives the invisible obstacle no influence distance of its own: when > 0,
    its rho0 (from its surface), m, independent of ``b``; 0 gives it the balls' rule
    (``b`` and ``rho0_from``)."""
    # Sec. 4.2.4, extreme-point jump-out
    max_jumpouts: int = field(default=20, metadata=valid(0, 100, "jump-outs or traps"))
    """Budget of jump-outs (improved) or traps (baseline) before a plan fails."""
    bqga_population: int = field(default=10, metadata=valid(1, 100, "chromosomes"))
    """BQGA: chromosomes in the population."""
    bqga_generations: int = field(default=20, metadata=valid(1, 100, "generations"))
    """BQGA: generations (M_g of step 8)."""
    bqga_box: float = field(default=0.05 * math.pi, metadata=valid(1e-6, math.pi, "rad"))
    """BQGA: each of lambda_1..lambda_3 lies in [-bqga_box, +bqga_box], rad."""
    bqga_rotation: float = field(default=0.05 * math.pi, metadata=valid(1e-6, math.pi, "rad"))
    """BQGA: rotation angle step towards the global best, rad."""
    bqga_mutation: float = field(default=0.1, metadata=valid(0.0, 1.0, "probability"))
    """BQGA: probability of a qubit's mutation per generation."""
    bqga_quantum: float = field(
        default=0.0,
        metadata=valid(
            1e-6, math.pi, "rad, or 0 (off); lambda / quantum stays below 4e6", or_zero=True
        ),
    )
    """Sec. 5.2's jump-outs were lattice moves: when > 0, BQGA's (lambda_1, lambda_2,
    lambda_3) are rounded to whole multiples of this before they are evaluated or tried
    (a zero displacement is infeasible), rad; 0 leaves them continuous."""
    rrt_step: float = field(default=0.05, metadata=valid(1e-4, 2.0, "m"))
    """Delta l of the workspace RRT, m."""
    rrt_iterations: int = field(
        default=60, metadata=valid(1, 5_000, "samples; the tree's growth is quadratic in them")
    )
    """Iteration budget of the workspace RRT."""
    # Sec. 5.3, the commonly used method
    baseline_vt_tolerance: float = field(default=0.03, metadata=valid(1e-6, 2.0, "m"))
    """Baseline: the RRT virtual target counts as reached within this distance, m."""
    baseline_vt_steps: int = field(default=40, metadata=valid(1, 10_000, "steps"))
    """Baseline: steps allowed to reach one RRT virtual target before it is dropped."""
    # OMPL's planners (not in the paper; the benchmark's standard planners)
    ompl_iterations: int = field(default=5000, metadata=valid(1, 100_000, "polls"))
    """OMPL planners: termination-condition polls per query (about one per iteration), the
    budget."""
    ompl_time_guard: float = field(
        default=10.0,
        metadata=valid(1e-3, 15.0, "s; the query and the simplification have one each"),
    )
    """OMPL planners: seconds after which a runaway query stops whatever its poll count."""
    ompl_simplify_checks: int = field(default=500, metadata=valid(1, 100_000, "polls"))
    """rrtconnect-simplify: termination polls allowed to OMPL's path simplification."""
    # the lattice A* (not in the paper): the optimum on the lambda-lattice, the yardstick
    astar_cost: str = "dtheta"
    """lattice-astar: the path cost minimised, 'dtheta' (Eqs. 18-19), 'steps' (s_sum) or
    'dx' (Eqs. 20-21); also improved-complete's fallback without OMPL."""
    astar_max_expansions: int = field(
        default=5_000_000, metadata=valid(1, 20_000_000, "expansions; the largest lattice searched")
    )
    """lattice-astar: node expansions before the search gives up; the default exceeds the
    4.06e6 nodes of the lattice at Table 3's lambda, so there it ends with the optimum or a
    proof that there is none."""
    # improved-complete (not in the paper): the improved planner with a complete fallback
    complete_escapes: int = field(
        default=3, metadata=valid(1, 100, "jump-outs; max_jumpouts bounds the fallbacks they start")
    )
    """improved-complete: k, the jump-outs in a row that must fail to escape (each followed
    by an extreme point within ``complete_escape_distance`` of the first one's) before the
    fallback search replaces the next.  3: in a one-off count when the default was chosen
    (the improved planner on 354 head-on runs, Tables 5-7 and 100 generated, seeds 0-2; not
    re-run by the suite), 286 of the 304 successful ones never had 3 failures in a row at
    one place, and all 50 failed ones had 4 or more."""
    complete_escape_distance: float = field(
        default=0.05, metadata=valid(1e-4, 2.0, "m; the arm reaches about 0.9 m")
    )
    """improved-complete: a jump-out fails to escape when the next extreme point is within
    this of the trap's first one, m; also, on the PUMA560, the radius of the trap region
    the fallback path must leave before the walk resumes.  0.05 m: about 4 of the wrist's
    lambda-steps at Table 3's lambda (median 0.013 m), and above the 0.01-0.04 m over which
    the extreme points of one trap spread in the same one-off count."""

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
            ("force_at", FORCE_AT),
            ("invisible_at", INVISIBLE_AT),
            ("rho0_from", RHO0_FROM),
            ("astar_cost", ASTAR_COSTS),
        ):
            if getattr(self, name) not in allowed:
                got = getattr(self, name)
                hint = did_you_mean(got, allowed) if isinstance(got, str) else ""
                raise ReproError(
                    f"{where}: '{name}' must be one of {', '.join(allowed)}, got {got!r}"
                    + (f"; {hint.strip()}" if hint else "")
                )
        if self.rho0_from == "centre" and self.b <= 1:
            raise ReproError(
                f"{where}: 'rho0_from' = 'centre' needs 'b' > 1 (the zone must reach beyond "
                f"the ball's surface), got b = {self.b}"
            )
        if self.force_at != "wrist" and self.selection == "eq17":
            raise ReproError(
                f"{where}: 'force_at' = {self.force_at!r} needs a 'selection' that evaluates the "
                "candidates (min_force, potential, scalar_sum or scalar_abs); Eq. (17)'s point is "
                "the end's alone"
            )
        for name in (
            "goal_snap", "record_repeat", "count_jumpouts", "rho0_variable", "repulse_inflated"
        ):
            if not isinstance(getattr(self, name), bool):
                raise ReproError(f"{where}: '{name}' must be true or false")
        return self

    def as_dict(self) -> dict[str, Any]:
        """Every parameter by name, defaults included (all are plain numbers, flags and
        names, so no copy is needed)."""
        return {f.name: getattr(self, f.name) for f in _FIELDS}


_FIELDS = fields(PlannerParams)

RANGES: dict[str, tuple[float, float, str]] = {
    f.name: f.metadata["valid"] for f in fields(PlannerParams) if "valid" in f.metadata
}
"""The valid range [lo, hi] of every numeric parameter with its unit and reason, in field
order, read from the fields' :func:`valid` metadata; checked by
:meth:`PlannerParams.validated` and listed in its docstring.  Within it Eqs. (6)-(17) stay
finite without numpy warnings, and a plan's work and memory are bounded (tested)."""
ZERO_ALLOWED = frozenset(f.name for f in fields(PlannerParams) if f.metadata.get("or_zero"))
"""The parameters for which 0 (off) is valid besides their range."""


def number_text(x: float) -> str:
    """A bound or value as typed: ``1e-6``, ``1e6``, ``3.14159``, ``10000``."""
    return f"{x:.6g}".replace("e-0", "e-").replace("e+0", "e").replace("e+", "e")


def ranges_doc() -> str:
    """The valid ranges as docstring lines, from :data:`RANGES`."""
    lines = ["", "    Valid ranges (name: [lo, hi] unit or reason):", ""]
    for name, (lo, hi, why) in RANGES.items():
        zero = " or 0" * (name in ZERO_ALLOWED)
        lines.append(f"    * ``{name}``: [{number_text(lo)}, {number_text(hi)}]{zero}, {why}")
    return "\n".join(lines) + "\n"


PlannerParams.__doc__ = (PlannerParams.__doc__ or "") + ranges_doc()
