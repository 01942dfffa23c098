"""The jump-outs of Sec. 4.2.4 on the lattice, exactly: at Table 4's trapped rows, every lattice
move BQGA's box allows, ranked by the fitness BQGA minimises, so that whether the paper's
moves 21 -> 22 = (0, 0, +2) lambda and 25 -> 26 = (0, +1, +2) lambda are the optimum is
decided for every deterministic reading, not sampled.

BQGA draws continuous displacements, which land on a lattice node with probability 0; the
paper's jump-out moves are lattice moves, so only a quantised BQGA (``bqga_quantum`` =
lambda) can make them, and a quantised BQGA that converges returns the box's optimum.  The
fitness is "the resultant force at the end of the manipulator" (Sec. 4.2.4 step 3): |F| at
the end, and, read as consistently as step (7), the reading's own selection key
(:func:`repro.planners.neighbours.selection_keys`; Eq. (17)'s rule has no key of its own
there and uses |F|, as does a Jacobian rule, :mod:`.jacobian`).  The target is the goal
(these readings have no virtual target).
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from ...kernels.jump import force_norms
from ...planners.lattice_walk import Setup
from ...planners.neighbours import control_points, selection_keys
from ...robot.kinematics import arm_points
from .states import Transition, joints, position


@dataclass(frozen=True)
class LatticeJump:
    """At one trapped row under one reading: the box optimum's move (lambda) under |F| and
    under the reading's key, the paper's rank under each (1 = the optimum, 0: not valid),
    and how many moves of the box are valid."""

    best_force: tuple[int, int, int] | None
    best_rule: tuple[int, int, int] | None
    rank_force: int
    rank_rule: int
    valid: int

    @property
    def hit(self) -> bool:
        """Whether the paper's move is the optimum under either fitness."""
        return self.rank_force == 1 or self.rank_rule == 1


def box_moves(half: int) -> np.ndarray:
    """Every lattice move in {-half..half}^3 except staying, (n, 3)."""
    m = np.array(list(itertools.product(range(-half, half + 1), repeat=3)), dtype=float)
    return m[np.any(m != 0, axis=1)]


def _rank(key: np.ndarray, moves: np.ndarray, paper: tuple[int, int, int]) -> tuple:
    order = np.lexsort((np.arange(len(key)), key))
    best = tuple(int(v) for v in moves[order[0]]) if len(order) else None
    hit = np.flatnonzero((moves[order] == np.asarray(paper)).all(axis=1))
    return best, int(hit[0]) + 1 if len(hit) else 0


Box = tuple[np.ndarray, np.ndarray]
"""The valid moves of a box (k, 3) in lambda and their arm points (k, 4, 3)."""


def valid_box(st: Setup, row: int) -> Box:
    """The box's moves at ``row`` within the joint limits and out of collision, with their
    arm points (they depend on the world, the link radius, lambda and the box alone)."""
    p = st.params
    half = max(1, int(np.floor(p.bqga_box / p.step + 1e-9)))
    moves = box_moves(half)
    q = np.zeros((len(moves), 6))
    q[:, :3] = joints(row) + p.step * moves
    ok = np.all((q[:, :3] >= st.search.lower) & (q[:, :3] <= st.search.upper), axis=1)
    pts = np.asarray(arm_points(q, st.robot))
    ok &= ~st.search.checker.in_collision(q[:, :3], pts)
    return moves[ok], pts[ok]


def lattice_jump(st: Setup, tr: Transition, box: Box) -> LatticeJump:
    """The optimum of ``box`` (:func:`valid_box` at ``tr.a``) under the reading ``st`` and
    the paper's rank (``tr.move``)."""
    p = st.params
    return lattice_jumps(st, tr, box, {0: (p.selection, p.force_at)})[0]


def lattice_jumps(
    st: Setup, tr: Transition, box: Box, rules: dict[Hashable, tuple[str, str]]
) -> dict[Hashable, LatticeJump]:
    """:func:`lattice_jump` for several rules (selection, force points) of one field at
    once: |F| is ranked once.  Eq. (17)'s rule and a Jacobian rule (``"jacobian"``) have no
    fitness of their own there and use |F|, as does the smallest |F| at the wrist (its key
    is |F|^2)."""
    moves, pts = box
    if not len(moves):
        return {r: LatticeJump(None, None, 0, 0, 0) for r in rules}
    x, f = position(tr.a, st.robot), st.search.field
    ends = np.ascontiguousarray(pts[:, 3])
    best_f, rank_f = _rank(force_norms(ends, st.goal, f.arrays), moves, tr.move)
    ends_key: dict[str, np.ndarray] = {}
    ctrl_key: dict[tuple[str, int], np.ndarray] = {}
    ctrl = control_points(pts, "links")  # elbow, upper arm's and forearm's midpoints
    out = {}
    for r, (selection, force_at) in rules.items():
        if selection == "jacobian" or (selection in ("min_force", "eq17") and force_at == "wrist"):
            out[r] = LatticeJump(best_f, best_f, rank_f, rank_f, len(moves))
            continue
        if selection not in ends_key:
            ends_key[selection] = selection_keys(f, ends, x, st.goal, selection, 0.0)
        key = ends_key[selection]
        for j in range(control_points(pts[:1], force_at).shape[1]):  # as selection_keys adds
            if (selection, j) not in ctrl_key:
                c = np.ascontiguousarray(ctrl[:, j])
                ctrl_key[(selection, j)] = selection_keys(f, c, x, c, selection, 0.0)
            key = key + ctrl_key[(selection, j)]
        best_r, rank_r = _rank(key, moves, tr.move)
        out[r] = LatticeJump(best_f, best_r, rank_f, rank_r, len(moves))
    return out
