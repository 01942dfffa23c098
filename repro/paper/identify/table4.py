"""Table 4 against the text of Sec. 5.2: what the table prints that the text contradicts,
computed from the paper's numbers (:mod:`repro.paper.data`), its scenario and the decoded
lattice states (:mod:`.states`), not typed by hand.

* The table has rows up to step 66; the text says s_sum = 59 (Sec. 5.2).
* Consecutive rows repeat (20 = 21, 24 = 25), although the text says "the end position
  information is different" and "the repeated position information does not appear".
* The repeats show at steps 21 and 25; the text puts the extreme points at steps 21 and 24.
* The last row is X_g0 (its x printed 0.2000 for 0.3000), though step (8) of Sec. 4.3 ends
  the walk in its vicinity and X_g0 is no node of the lambda-lattice.  (With the x
  printed, the last step is three times longer than any other between printed rows.)
* The known rows alone need more joint motion (the L1 distance between consecutive known
  states, a lower bound of Eqs. 18-19) than the Delta-theta_sum the text states, unless the
  jump-out moves are left out of the sum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...robot.ik import solutions
from ...scenarios.load import load_scenario
from .. import data as paper
from .scoring import SCENARIO
from .states import JUMPS, LAMBDA, STATES


@dataclass(frozen=True)
class Table4Check:
    """What Table 4 and the text of Sec. 5.2 say, side by side (lengths m, angles rad)."""

    rows: int
    s_sum: int
    repeats: list[tuple[int, int]]
    extreme_points: list[int]
    last_row: tuple[float, float, float]
    goal: tuple[float, float, float]
    last_step: float
    longest_step: float
    goal_off_lattice: float
    dtheta_bound: float
    dtheta_bound_without_jumps: float
    dtheta_sum: float

    @property
    def repeat_steps(self) -> list[int]:
        """The steps at which a row repeats the one before."""
        return [b for _, b in self.repeats]


def table4_check() -> Table4Check:
    """Table 4's numbers against the text's (:class:`Table4Check`)."""
    rows = dict(paper.TABLE4)
    steps = sorted(rows)
    pairs = list(zip(steps, steps[1:], strict=False))
    repeats = [(a, b) for a, b in pairs if b == a + 1 and rows[a] == rows[b]]
    step_len = {(a, b): float(np.linalg.norm(np.subtract(rows[b], rows[a]))) for a, b in pairs}
    goal = tuple(float(v) for v in load_scenario(SCENARIO).problem.goal)
    last = steps[-1]
    longest = max(v for (a, b), v in step_len.items() if b == a + 1 and b != last)
    sols = np.asarray(solutions(np.asarray(goal)))[:, :3] / LAMBDA
    off = float(np.abs(sols - np.rint(sols)).max(axis=1).min()) if len(sols) else float("nan")
    known = sorted(STATES)
    l1 = {
        (a, b): int(np.abs(np.subtract(STATES[b], STATES[a])).sum())
        for a, b in zip(known, known[1:], strict=False)
    }
    jumps = sum(l1[(t.a, t.b)] for t in JUMPS)
    return Table4Check(
        rows=last,
        s_sum=int(paper.SEC52["s_sum"]),
        repeats=repeats,
        extreme_points=list(paper.SEC52["extreme_points"]),
        last_row=tuple(float(v) for v in rows[last]),  # type: ignore[arg-type]
        goal=goal,  # type: ignore[arg-type]
        last_step=step_len[(steps[-2], last)],
        longest_step=longest,
        goal_off_lattice=off,
        dtheta_bound=LAMBDA * sum(l1.values()),
        dtheta_bound_without_jumps=LAMBDA * (sum(l1.values()) - jumps),
        dtheta_sum=float(paper.SEC52["dtheta_sum"]),
    )


def _xyz(v: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in v) + ")"


def inconsistencies(c: Table4Check | None = None) -> list[str]:
    """Table 4's disagreements with the text of Sec. 5.2, one sentence each."""
    c = c or table4_check()
    out = []
    if c.rows != c.s_sum:
        out.append(
            f"Table 4 numbers its rows up to step {c.rows}, the text says s_sum = {c.s_sum} "
            f"({c.rows - len(c.repeats)} even without the {len(c.repeats)} repeated rows)."
        )
    if c.repeats:
        shown = ", ".join(f"{a} = {b}" for a, b in c.repeats)
        out.append(
            f'Rows {shown} are identical, though the text says that in Table 4 "the end '
            'position information is different" and that "the repeated position '
            'information does not appear".'
        )
    if c.repeat_steps != c.extreme_points:
        out.append(
            f"The repeats show at steps {', '.join(map(str, c.repeat_steps))}; the text puts "
            f"the extreme points at steps {', '.join(map(str, c.extreme_points))}."
        )
    if c.last_row != c.goal:
        out.append(
            f"The last row {_xyz(c.last_row)} is X_g0 = {_xyz(c.goal)} but for its x: a last "
            f"step of {c.last_step:.3f} m, {c.last_step / c.longest_step:.1f} times the longest "
            f"step between consecutive printed rows ({c.longest_step:.3f} m)."
        )
    return out


def inferences(c: Table4Check | None = None) -> list[str]:
    """What Table 4 contradicts under our model of the walk (the λ-lattice of Sec. 4.3,
    Eqs. 18-19's sum over its moves), one sentence each: inferences from that model, not
    disagreements with the text itself."""
    c = c or table4_check()
    out = []
    if c.goal_off_lattice > 1e-3:
        out.append(
            "A last row on X_g0 itself is no state of the walk: Sec. 4.3 step (8) ends it in "
            "X_g0's vicinity, and X_g0 is no node of the λ-lattice (the nearest of its inverse "
            f"kinematics solutions is {c.goal_off_lattice:.2f} λ from one)."
        )
    if c.dtheta_bound > c.dtheta_sum:
        out.append(
            f"The known rows alone need Δθ_sum ≥ {c.dtheta_bound:.4f} rad (the L1 joint "
            f"distance between consecutive known states, {c.dtheta_bound / LAMBDA:.0f} λ), "
            f"more than the {c.dtheta_sum:.4f} rad the text states, unless the jump-out "
            f"moves are left out of the sum ({c.dtheta_bound_without_jumps:.4f} rad)."
        )
    return out
