"""The valid range of every numeric planner parameter, one table for checks and docs.

:data:`RANGES` is what :meth:`repro.planners.params.PlannerParams.validated` checks and
what its docstring lists (:func:`ranges_doc`).
"""

from __future__ import annotations

import math

RANGES: dict[str, tuple[float, float, str]] = {
    # physical magnitudes first, then the budgets (bounded products: see PlannerParams)
    "step": (1e-4, 0.5, "rad; a lattice finer than 1e-4 rad cannot leave a trap in budget"),
    "k_att": (1e-6, 1e6, "gain; |F|^2 stays below ~1e110 with eta's maximum"),
    "eta": (1e-6, 1e6, "gain; rho >= 1e-12 bounds the repulsion by eta * 1e48 per ball"),
    "b": (1e-3, 100.0, "multiple of the ball radius"),
    "link_radius": (1e-3, 0.5, "m; the arm's links are 0.43 m long"),
    "goal_tolerance": (1e-6, 2.0, "m; the arm reaches about 0.9 m"),
    "eq17_step": (1e-6, 1.0, "m"),
    "repeat_tolerance": (1e-12, 0.1, "m"),
    "vt_point_step": (1e-3, 1.0, "m; the point path then has at most 10 m / 1e-3 m points"),
    "vt_threshold": (0.0, 10.0, "m"),
    "vt_range_min": (0.0, 10.0, "m"),
    "vt_range_max": (0.0, 10.0, "m"),
    "invisible_factor": (1e-3, 100.0, "multiple of the link radius"),
    "bqga_box": (1e-6, math.pi, "rad"),
    "bqga_rotation": (1e-6, math.pi, "rad"),
    "bqga_mutation": (0.0, 1.0, "probability"),
    "bqga_quantum": (1e-6, math.pi, "rad, or 0 (off); lambda / quantum stays below 4e6"),
    "rrt_step": (1e-4, 2.0, "m"),
    "baseline_vt_tolerance": (1e-6, 2.0, "m"),
    "complete_escape_distance": (1e-4, 2.0, "m; the arm reaches about 0.9 m"),
    "max_steps": (1, 10_000, "steps"),
    "vt_max_points": (1, 10_000, "points; a (n + 1, 3) array per step, 240 kB at most"),
    "max_jumpouts": (0, 100, "jump-outs or traps"),
    "bqga_population": (1, 100, "chromosomes"),
    "bqga_generations": (1, 100, "generations"),
    "rrt_iterations": (1, 5_000, "samples; the tree's growth is quadratic in them"),
    "baseline_vt_steps": (1, 10_000, "steps"),
    "ompl_iterations": (1, 100_000, "polls"),
    "ompl_time_guard": (1e-3, 15.0, "s; the query and the simplification have one each"),
    "ompl_simplify_checks": (1, 100_000, "polls"),
    "complete_escapes": (1, 100, "jump-outs; max_jumpouts bounds the fallbacks they start"),
    "astar_max_expansions": (1, 20_000_000, "expansions; the largest lattice searched"),
}
"""The valid range [lo, hi] of every numeric parameter with its unit and reason, checked by
:meth:`PlannerParams.validated` and listed in its docstring.  Within it Eqs. (6)-(17) stay
finite without numpy warnings, and a plan's work and memory are bounded (tested)."""
ZERO_ALLOWED = frozenset({"bqga_quantum"})  # 0 (off) is valid besides the range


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
