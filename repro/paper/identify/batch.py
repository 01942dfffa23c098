"""Every reading of one field scored at once: the teacher-forced scoring of :mod:`.scoring`
with the work that readings share done once (the ranking at one state: :mod:`.ranking`;
the tube: :mod:`.walks`).

A reading splits into its field, its rule, its judgement and its target
(:func:`.space.split`).  At a lattice state the neighbours, their arm points, which of
them are valid and whose motion is free do not depend on the reading (:class:`Nodes`);
the repulsion at them depends on the field alone (:class:`Local`); every target (the
goal, each draw of the virtual target of Sec. 4.2.1, each X_ggg of Sec. 4.2.4) then only
adds the attraction, and every rule ranks from the same arrays; the repeat test of step
(9) only judges the chosen neighbour.  The virtual target's point path (Sec. 4.2.1) is
traced once per field and state, each draw only picks its point on it (the draws are the
reference's: the same streams, the same arc lengths).

The keys, their rounding and the order of operations are those of the planner's compiled
ranking (:func:`repro.kernels.step.rank_neighbours`), so the choices are the planner's;
:func:`repro.paper.identify.scoring.score_reading` is the reference they are tested
against, reading by reading.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ...planners.lattice_walk import Setup
from ...planners.neighbours import OFFSETS
from ...planners.params import PlannerParams
from .jumps import LatticeJump, lattice_jumps, valid_box
from .ranking import (
    Array,
    Bools,
    Local,
    Neighbourhood,
    Node,
    Nodes,
    Rule,
    Towards,
    cached_params,
    choose,
    keys_for,
    vt_targets,
)
from .scoring import Probe, after_targets, passed, stream_uniforms
from .space import Overrides, split
from .states import AFTER, JUMPS, REPEAT, SINGLE, STATES, TUBE_WALK, Transition, position
from .walks import tube_walks

RANKED = (*SINGLE, TUBE_WALK)
"""The transitions scored for every reading (the jump-outs: :mod:`.jumps`, and the top
readings' draws in :mod:`.run`)."""


def hit_table(nb: Neighbourhood, tr: Transition, p: PlannerParams, goal: Array) -> Bools:
    """For each neighbour (27,) and a final slot for "none" (28,): whether choosing it is
    the paper's move at ``tr`` (for a repeat: whether step 9 fires), as
    :func:`.scoring.judge` decides."""
    X = nb.pts[:, 3]
    rows = [position(v) for v in passed(tr, p.repeat_window)]
    near = np.zeros(len(X), dtype=bool)
    for r in rows:
        near |= np.linalg.norm(X - r, axis=1) <= p.repeat_tolerance
    repeat = near & (np.linalg.norm(X - goal, axis=1) > p.goal_tolerance)
    if tr.kind == REPEAT:
        hit = repeat
    else:
        hit = ~repeat & np.all(OFFSETS == np.asarray(tr.move), axis=1)
    return np.append(hit, False)


@dataclass
class FieldJob:
    """The readings of one field (indices into the space, their overrides)."""

    field: Overrides
    index: list[int]
    readings: list[Overrides]


@dataclass
class FieldScores:
    """A :class:`FieldJob` scored: hits and draws per reading and ranked transition, and
    (without the virtual target) the jump-outs' box optimum on the lattice."""

    index: list[int]
    hits: npt.NDArray[np.int64]
    draws: npt.NDArray[np.int64]
    lattice: list[dict[str, LatticeJump]] = field(default_factory=list)


class Batch:
    """The scorer of whole fields: a :class:`~.scoring.Probe`, its :class:`Nodes`, the
    draws' uniforms and the X_ggg draws, shared by every field."""

    def __init__(self, probe: Probe, draws: int, seed: int) -> None:
        self.probe, self.draws, self.seed = probe, draws, seed
        self._nodes: dict[float, Nodes] = {}

    def nodes(self, st: Setup) -> Nodes:
        r = st.params.link_radius
        if r not in self._nodes:
            self._nodes[r] = Nodes(st)
        return self._nodes[r]

    def score(self, job: FieldJob) -> FieldScores:
        """Every reading of ``job``: one set-up for the field, then per target setting and
        rule the choices at every state, judged per repeat test."""
        parts = [split(o) for o in job.readings]
        base = cached_params(job.field)
        st = self.probe.setup(base)
        nodes, f, goal = self.nodes(st), st.search.field, st.goal
        locals_: dict[Node, Local] = {}

        def local(node: Node) -> Local:
            if node not in locals_:
                locals_[node] = Local(nodes(node), f)
            return locals_[node]

        rules = {pt.rule: Rule.of(pt.rule) for pt in parts}
        targets = {pt.target: cached_params(pt.target) for pt in parts}
        judges = {pt.judge: cached_params(pt.judge) for pt in parts}
        n, T = len(parts), len(RANKED)
        hits = np.zeros((n, T), dtype=np.int64)
        draws = np.zeros((n, T), dtype=np.int64)
        for t, tr in enumerate(RANKED):
            if tr is TUBE_WALK:
                continue
            node = STATES[tr.a]
            tables = {j: hit_table(nodes(node), tr, jp, goal) for j, jp in judges.items()}
            groups: dict[Overrides | None, list[int]] = {}
            for i, pt in enumerate(parts):  # the step after a jump-out heads for X_ggg
                groups.setdefault(None if tr.kind == AFTER else pt.target, []).append(i)
            for tk, members in groups.items():
                G = self._targets(st, local(node), tr, None if tk is None else targets[tk], goal)
                rk = list(dict.fromkeys(parts[i].rule for i in members))
                c = choose(nodes(node), keys_for([rules[r] for r in rk], Towards(local(node), G)))
                for i in members:
                    mine = c[rk.index(parts[i].rule)]
                    hits[i, t] = int(tables[parts[i].judge][mine].sum())
                    draws[i, t] = len(mine)
        t = RANKED.index(TUBE_WALK)
        for tk, tp in targets.items():
            group = [i for i, pt in enumerate(parts) if pt.target == tk]
            rk = list(dict.fromkeys(parts[i].rule for i in group))
            k = self.draws if tp.virtual_target else 1
            walks = tube_walks(local, [rules[r] for r in rk], tp, goal, k, self.seed)
            for i in group:
                hits[i, t] = walks.hits(rk.index(parts[i].rule), judges[parts[i].judge])
                draws[i, t] = k
        return FieldScores(job.index, hits, draws, self._lattice(st, parts, rules, targets))

    def _targets(
        self, st: Setup, loc: Local, tr: Transition, tp: PlannerParams | None, goal: Array
    ) -> Array:
        """The step's targets at ``tr``: the X_ggg draws after a jump-out, the virtual
        target's draws, or the goal."""
        if tr.kind == AFTER:
            return np.asarray(after_targets(self.probe, st, tr, self.draws, self.seed))
        if tp is not None and tp.virtual_target:
            u = stream_uniforms(self.draws, self.seed, [tr.a, tr.b], 1)[:, 0]
            return vt_targets(loc, goal, tp, u)
        return goal[None, :]

    def _lattice(self, st: Setup, parts, rules, targets) -> list[dict[str, LatticeJump]]:
        """Each reading's jump-outs on the lattice (without the virtual target; else {})."""
        p = st.params
        det = {pt.rule for pt in parts if not targets[pt.target].virtual_target}
        by_rule: dict[Overrides, dict[str, LatticeJump]] = {r: {} for r in det}
        for tr in JUMPS:
            key = (tr.a, p.step, p.bqga_box, p.link_radius)
            if key not in self.probe.boxes:
                self.probe.boxes[key] = valid_box(st, tr.a)
            got = lattice_jumps(
                st, tr, self.probe.boxes[key], {r: (rules[r].code, rules[r].at) for r in det}
            )
            for r in det:
                by_rule[r][tr.name] = got[r]
        return [by_rule[pt.rule] if not targets[pt.target].virtual_target else {} for pt in parts]
