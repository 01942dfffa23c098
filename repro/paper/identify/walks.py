"""The tube of Table 4, rows 3 -> 19, walked for many rules and draws at once: the walks of
:func:`repro.paper.identify.scoring.tube_walk`, walkers at the same state ranked together
(:mod:`.ranking`)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ...planners.neighbours import OFFSETS
from ...planners.params import PlannerParams
from .ranking import Array, Rule, Towards, choose, keys_for, vt_targets
from .scoring import stream_uniforms
from .states import STATES, position


class Walks:
    """The tube walks of one field and target setting (:func:`tube_walks`): per walker (a
    rule and a draw) its rule, its end points, and the step at which it got stuck or left
    the tube (0: it stayed in it for 16 steps) and which (:data:`STUCK`, :data:`LEFT`)."""

    def __init__(self, ends: Array, rule: npt.NDArray[np.intp], when, why) -> None:
        self.ends, self.rule, self.when, self.why = ends, rule, when, why

    def _repeat(self, w: int, jp: PlannerParams, steps: int) -> int:
        """The first of the walker's first ``steps`` steps that repeats a passed position
        under ``jp``'s test (rows 0-3 and the walk's own; :func:`.scoring.tube_walk`), or 0."""
        passed_walk = [position(k) for k in (0, 1, 2, 3)]
        for k in range(steps):
            x = self.ends[w, k]
            recent = passed_walk[-jp.repeat_window :] if jp.repeat_window else passed_walk
            if any(np.linalg.norm(x - q) <= jp.repeat_tolerance for q in recent):
                return k + 1
            passed_walk.append(x)
        return 0

    def outcome(self, w: int, jp: PlannerParams) -> str:
        """The reference's label of walker ``w``'s walk under ``jp``: ``tube``, or where
        and why it ended (``stuck@k``, ``repeat@k``, ``left@k``)."""
        when, why = int(self.when[w]), int(self.why[w])
        moved = when - 1 if why == STUCK else (when or 16)  # steps with an end point
        rep = self._repeat(w, jp, moved)
        if rep:
            return f"repeat@{rep}"
        return "tube" if when == 0 else f"{'stuck' if why == STUCK else 'left'}@{when}"

    def hits(self, r: int, jp: PlannerParams) -> int:
        """How many of rule ``r``'s walks stayed in the tube with no repeat of step (9)
        under ``jp``'s test."""
        idx = np.flatnonzero((self.when == 0) & (self.rule == r))
        return sum(not self._repeat(int(w), jp, 16) for w in idx)


STUCK, LEFT = 1, 2
"""Why a tube walk ended before its 16 steps: no valid neighbour, or it left the tube."""


def tube_walks(
    local, rules: list[Rule], tp: PlannerParams, goal: Array, k: int, seed: int
) -> Walks:
    """The walks of :func:`.scoring.tube_walk` for every rule and each of ``k`` draws
    (the goal as target when ``tp`` has no virtual target), walkers at the same state
    ranked together."""
    W = len(rules) * k
    rule = np.repeat(np.arange(len(rules)), k)
    draw = np.tile(np.arange(k), len(rules))
    node = np.tile(np.asarray(STATES[3]), (W, 1))
    when = np.zeros(W, dtype=np.int64)
    why = np.zeros(W, dtype=np.int64)
    ends = np.zeros((W, 16, 3))
    u = stream_uniforms(k, seed, [3, 19], 16) if tp.virtual_target else None
    end19 = np.asarray(STATES[19])
    for i in range(16):
        idx = np.flatnonzero(when == 0)
        if not len(idx):
            break
        code = (node[idx, 0] * 4096 + node[idx, 1]) * 4096 + node[idx, 2]  # one int per state
        order = np.argsort(code, kind="stable")
        cuts = np.flatnonzero(np.diff(code[order])) + 1
        for sub in np.split(idx[order], cuts):
            loc = local(tuple(int(v) for v in node[sub[0]]))
            if u is None:  # one target, the goal
                row = np.zeros(len(sub), dtype=np.intp)
                tw = Towards(loc, goal[None, :])
            else:  # the draws present here, each once
                D, row = np.unique(draw[sub], return_inverse=True)
                tw = Towards(loc, vt_targets(loc, goal, tp, u[D, i]))
            row = row.reshape(-1)
            present = np.unique(rule[sub])
            choice = choose(loc.nb, keys_for([rules[r] for r in present], tw))
            c = choice[np.searchsorted(present, rule[sub]), row]
            stuck = c < 0
            when[sub[stuck]], why[sub[stuck]] = i + 1, STUCK
            w, c = sub[~stuck], c[~stuck]
            move = OFFSETS[c].astype(int)
            node[w] = node[w] + move
            ends[w, i] = loc.nb.pts[c, 3]
            left = 15 - i
            fine = (move[:, 1] == -1) & (np.abs(node[w, 0] - end19[0]) <= left)
            fine &= np.abs(node[w, 2] - end19[2]) <= left
            when[w[~fine]], why[w[~fine]] = i + 1, LEFT
    return Walks(ends, rule, when, why)
