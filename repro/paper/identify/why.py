"""Why a transition is missed: at the paper's state, the key each selection rule of Sec. 4.3
step (7) gives every valid neighbour (the same keys :func:`repro.planners.neighbours.select`
ranks by), so that the rule's preferred neighbour can be set beside the paper's and the gap
between them measured."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...planners.lattice_walk import Setup
from ...planners.neighbours import OFFSETS, selection_keys
from ...robot.kinematics import arm_points
from .states import REPEAT, STATES, Transition, joints, position

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Preference:
    """At one state under one reading, heading for ``target``: the rule's preferred move and
    the paper's (in lambda; for a repeat the best-ranked neighbour whose end is a passed row's,
    (0, 0, 0) being the arm staying), the paper's rank among
    the ``valid`` neighbours (1 = preferred; 0 when it is not valid) and the keys of both
    (:func:`repro.planners.neighbours.selection_keys`)."""

    preferred: tuple[int, int, int]
    paper: tuple[int, int, int]
    rank: int
    valid: int
    key_preferred: float
    key_paper: float


def keys(st: Setup, T: Array, x: Array, Xg: Array) -> dict[tuple[int, int, int], float]:
    """Each valid neighbour's key under ``st.params.selection`` and ``force_at``, by its move
    in lambda."""
    p, f = st.params, st.search.field
    q = np.zeros((len(OFFSETS), 6))
    q[:, :3] = T + p.step * OFFSETS
    pts = np.asarray(arm_points(q, st.robot))
    ok = ~st.search.checker.in_collision(q[:, :3], pts)
    ok &= np.all((q[:, :3] >= st.search.lower) & (q[:, :3] <= st.search.upper), axis=1)
    key = selection_keys(f, pts[:, 3], x, Xg, p.selection, p.eq17_step, pts, p.force_at)
    return {
        tuple(int(v) for v in OFFSETS[i]): float(key[i])  # type: ignore[misc]
        for i in range(len(OFFSETS))
        if ok[i]
    }


def preference(st: Setup, tr: Transition, Xg: Array | None = None) -> Preference:
    """The rule's preference at ``tr``'s state heading for ``Xg`` (default the goal)."""
    T, x = joints(tr.a), position(tr.a, st.robot)
    k = keys(st, T, x, st.goal if Xg is None else Xg)
    order = sorted(k, key=lambda m: (k[m], m))
    best = order[0]
    paper = tr.move
    if tr.kind == REPEAT:  # the best-ranked neighbour back onto a passed row, or staying
        back = {tuple(int(v) for v in np.subtract(STATES[r], STATES[tr.a])) for r in tr.visited}
        paper = next((m for m in order if m in back), (0, 0, 0))
    rank = order.index(paper) + 1 if paper in k else 0
    return Preference(best, paper, rank, len(k), k[best], k.get(paper, float("nan")))
