"""The identification as one computation: every reading scored on the single steps and the
tube (:mod:`.batch`, field by field), merged into behaviours, the most likely behaviours
checked against the reference scorer and their jump-outs scored, and planned forward.

Readings are ranked by :func:`.scoring.log_score` over the nine single-step transitions and
the tube.  Readings whose probabilities over those ten transitions are identical are one
*behaviour* (:class:`Behaviour`): they choose alike wherever the paper's run is known, so
Table 4 cannot tell them apart.  The :data:`TOP` most likely behaviours' first readings
are scored again by the reference (:func:`.scoring.score_reading`; a difference is an
error), have their two jump-outs scored under BQGA continuous and on the lattice
(``bqga_quantum`` = lambda), and (those the planner has) are planned forward on Sec. 5.1
and 5.2 (:mod:`.forward`).
"""

from __future__ import annotations

import dataclasses
import multiprocessing
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from ...runs.record import Record
from .batch import RANKED, Batch, FieldJob, FieldScores
from .jumps import LatticeJump
from .scoring import DRAWS, SEED, Outcome, Probe, floor, score_reading
from .space import (
    Overrides,
    factor_values,
    factors,
    jacobian_of,
    label,
    params_of,
    plannable,
    readings,
    split,
)
from .states import JUMPS, LAMBDA, SINGLE, Transition
from .why import Preference, preference

TOP = 10
"""How many of the most likely behaviours are scored on the jump-outs and planned forward."""
JUMP_READINGS = ((), (("bqga_quantum", LAMBDA),))
"""The jump-out's readings added to each top reading: continuous, on the lattice."""
SINGLE_INDEX = [RANKED.index(t) for t in SINGLE]
"""The single steps' columns in :data:`.batch.RANKED`."""


@dataclass(frozen=True)
class Scored:
    """One reading's outcomes by transition name (the reference scorer's, with what was
    chosen), and its jump-outs' box optimum on the lattice (without the virtual target)."""

    overrides: Overrides
    outcomes: dict[str, Outcome]
    lattice: dict[str, LatticeJump] = field(default_factory=dict)


@dataclass(frozen=True)
class Behaviour:
    """Readings with the same probabilities over :data:`.batch.RANKED`: their indices into
    the space (in the space's order; the first is the one shown)."""

    members: npt.NDArray[np.intp]

    @property
    def first(self) -> int:
        return int(self.members[0])


@dataclass(frozen=True)
class Identification:
    """Every reading of the space scored (``hits`` of ``trials`` per reading and ranked
    transition; the jump-outs' box optimum per reading, {} with the virtual target), its
    behaviours (best first), the top behaviours' readings scored by the reference
    (``top``), their jump-outs (one :class:`Scored` per top reading and jump-out reading,
    holding only the jump transitions), their forward records (by reading: 5.1's and
    5.2's, seed order), and ``why``: for each single step no reading takes with p >= 0.5,
    per selection rule its best-ranked reading and that rule's preference there."""

    readings: list[Overrides]
    hits: npt.NDArray[np.int64]
    trials: npt.NDArray[np.int64]
    lattice: list[dict[str, LatticeJump]]
    behaviours: list[Behaviour]
    top: list[Scored]
    jumps: list[Scored]
    forward: dict[Overrides, tuple[list[Record], list[Record]]]
    draws: int
    why: dict[str, list[tuple[str, Scored, Preference]]]

    @cached_property
    def P(self) -> npt.NDArray[np.float64]:
        """The probability of the paper's move (n, len(RANKED))."""
        return self.hits / self.trials

    @cached_property
    def scores(self) -> npt.NDArray[np.float64]:
        """Each reading's score: the sum of log max(p, floor) over the ranked transitions
        (:func:`.scoring.log_score`, its floor at :attr:`draws`)."""
        return np.log(np.maximum(self.P, floor(self.draws))).sum(axis=1)

    @cached_property
    def order(self) -> npt.NDArray[np.intp]:
        """The readings best first; ties keep the space's order."""
        return np.lexsort((np.arange(len(self.readings)), -np.round(self.scores, 9)))

    @cached_property
    def possible(self) -> npt.NDArray[np.int64]:
        """How many of the nine single steps each reading gives a probability above 0."""
        return (self.P[:, SINGLE_INDEX] > 0).sum(axis=1)

    @cached_property
    def taken(self) -> npt.NDArray[np.int64]:
        """How many of the nine single steps each reading takes with probability >= 0.5."""
        return (self.P[:, SINGLE_INDEX] >= 0.5).sum(axis=1)

    @cached_property
    def factors(self) -> list[dict[str, str]]:
        """Each reading's open choices in words (:func:`.space.factors`)."""
        return [factors(o) for o in self.readings]

    @cached_property
    def values(self) -> dict[str, list[str]]:
        """Each open choice's values over the space (:func:`.space.factor_values`)."""
        return factor_values(self.factors)

    def describe(self, members) -> str:
        """What the readings ``members`` (indices) share (:func:`.space.label`)."""
        return label([self.factors[i] for i in members], self.values)

    def column(self, tr: Transition) -> npt.NDArray[np.float64]:
        """Every reading's probability at the ranked transition ``tr``."""
        return self.P[:, RANKED.index(tr)]

    def behaviour_of(self) -> npt.NDArray[np.intp]:
        """Each reading's behaviour (its index in :attr:`behaviours`)."""
        out = np.empty(len(self.readings), dtype=np.intp)
        for b, beh in enumerate(self.behaviours):
            out[beh.members] = b
        return out


def behaviours(P: npt.NDArray[np.float64], order: npt.NDArray[np.intp]) -> list[Behaviour]:
    """The readings grouped by identical rows of ``P`` (n, T), in the order of their first
    member in ``order`` (best first); members in the space's order."""
    _, inverse = np.unique(P, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    by_key = np.argsort(inverse, kind="stable")  # each group's members in the space's order
    cuts = np.flatnonzero(np.diff(inverse[by_key])) + 1
    groups = np.split(by_key, cuts) if len(P) else []
    rank = np.empty(len(P), dtype=np.intp)
    rank[order] = np.arange(len(P))
    groups.sort(key=lambda m: rank[m].min())
    return [Behaviour(m.astype(np.intp)) for m in groups]


RULE_NAMES = ("min_force", "potential", "eq17", "scalar_sum", "scalar_abs")
"""The selection rules compared in :attr:`Identification.why`."""


def unexplained(ident: Identification) -> list[Transition]:
    """The single-step transitions no reading takes with probability >= 0.5."""
    return [t for t in SINGLE if ident.column(t).max() < 0.5]


def explain(probe: Probe, ident: Identification) -> dict[str, list[tuple[str, Scored, Preference]]]:
    """:attr:`Identification.why` (the planner's rules; each rule's best-ranked reading
    scored by the reference)."""
    out: dict[str, list[tuple[str, Scored, Preference]]] = {}
    for tr in unexplained(ident):
        rows = []
        for rule in RULE_NAMES:
            i = next(
                (
                    int(i)
                    for i in ident.order
                    if plannable(ident.readings[i])
                    and params_of(ident.readings[i]).selection == rule
                ),
                None,
            )
            if i is None:
                continue
            s = reference(probe, ident.readings[i], ident.lattice[i], ident.draws, SEED)
            rows.append((rule, s, preference(probe.setup(params_of(s.overrides)), tr)))
        out[tr.name] = rows
    return out


def reference(
    probe: Probe, over: Overrides, lattice: dict[str, LatticeJump], draws: int, seed: int
) -> Scored:
    """The reading scored on :data:`.batch.RANKED` by the reference scorer."""
    outcomes = score_reading(probe, params_of(over), RANKED, draws, seed, jacobian_of(over))
    return Scored(over, outcomes, lattice)


def check(s: Scored, hits: npt.NDArray[np.int64], trials: npt.NDArray[np.int64]) -> None:
    """Raise when the reference's counts of ``s`` differ from the batch's."""
    got = [(s.outcomes[t.name].hits, s.outcomes[t.name].draws) for t in RANKED]
    want = list(zip(hits.tolist(), trials.tolist(), strict=True))
    if got != want:
        raise AssertionError(
            f"identify: the batch and the reference disagree on {s.overrides}: {want} != {got}"
        )


FIELDS_PER_JOB = 6
"""Fields scored per task of the worker pool."""
_BATCH: list[Batch] = []


def field_jobs(space: list[Overrides]) -> list[FieldJob]:
    """The space's readings grouped by field (:func:`.space.split`), in first-seen order."""
    groups: dict[Overrides, FieldJob] = {}
    for i, over in enumerate(space):
        f = split(over).field
        if f not in groups:
            groups[f] = FieldJob(f, [], [])
        groups[f].index.append(i)
        groups[f].readings.append(over)
    return list(groups.values())


def _score_jobs(job: tuple[list[FieldJob], int, int]) -> list[FieldScores]:
    fields, draws, seed = job
    if not _BATCH or (_BATCH[0].draws, _BATCH[0].seed) != (draws, seed):
        _BATCH[:] = [Batch(Probe(), draws, seed)]
    return [_BATCH[0].score(f) for f in fields]


def score_space(
    space: list[Overrides], draws: int, seed: int, workers: int = 1
) -> Iterator[list[FieldScores]]:
    """Every reading of ``space`` scored, field by field, :data:`FIELDS_PER_JOB` fields a
    task (``workers`` forked processes; the draws are the same streams wherever a field is
    scored, so the result does not depend on the split)."""
    fields = field_jobs(space)
    jobs = [
        (fields[i : i + FIELDS_PER_JOB], draws, seed) for i in range(0, len(fields), FIELDS_PER_JOB)
    ]
    if workers <= 1:
        yield from map(_score_jobs, jobs)
        return
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        yield from pool.map(_score_jobs, jobs)


def identify(
    draws: int = DRAWS,
    seed: int = SEED,
    space: list[Overrides] | None = None,
    tick: Callable[[int], None] | None = None,
    workers: int = 1,
) -> Identification:
    """Score every reading of ``space`` (default :func:`.space.readings`), group them into
    behaviours, score the top behaviours' first readings by the reference and their
    jump-outs (no forward runs: :func:`with_forward`); ``tick`` is called with the number
    of readings scored after each task (progress)."""
    space = space if space is not None else readings()
    n = len(space)
    hits = np.zeros((n, len(RANKED)), dtype=np.int64)
    trials = np.zeros((n, len(RANKED)), dtype=np.int64)
    lattice: list[dict[str, LatticeJump]] = [{} for _ in range(n)]
    for chunk in score_space(space, draws, seed, workers):
        for fs in chunk:
            hits[fs.index], trials[fs.index] = fs.hits, fs.draws
            for i, lat in zip(fs.index, fs.lattice, strict=True):
                lattice[i] = lat
            if tick:
                tick(len(fs.index))
    ident = Identification(space, hits, trials, lattice, [], [], [], {}, draws, {})
    beh = behaviours(ident.P, ident.order)
    probe = Probe()
    top = []
    for b in beh[:TOP]:
        s = reference(probe, space[b.first], lattice[b.first], draws, seed)
        check(s, hits[b.first], trials[b.first])
        top.append(s)
    jumps = []
    for s in top:
        for extra in JUMP_READINGS:
            over = tuple(sorted({**dict(s.overrides), **dict(extra)}.items()))
            jumps.append(Scored(over, score_reading(probe, params_of(over), JUMPS, draws, seed)))
    ident = dataclasses.replace(ident, behaviours=beh, top=top, jumps=jumps)
    return dataclasses.replace(ident, why=explain(probe, ident))


def forward_readings(ident: Identification) -> list[Overrides]:
    """The readings planned forward: for each top behaviour its first reading the planner
    has (a Jacobian reading is scored only), if any."""
    out = []
    for b in ident.behaviours[:TOP]:
        first = next((ident.readings[i] for i in b.members if plannable(ident.readings[i])), None)
        if first is not None:
            out.append(first)
    return out


def with_forward(
    ident: Identification, forward: Callable[[list[Overrides]], dict]
) -> Identification:
    """The identification with its top behaviours planned forward by ``forward``."""
    return dataclasses.replace(ident, forward=forward(forward_readings(ident)))


_COMPUTED: dict[tuple[int, int], Identification] = {}


def computed(draws: int = DRAWS, seed: int = SEED) -> bool:
    """Whether :func:`paper_identification` has this identification already."""
    return (draws, seed) in _COMPUTED


def paper_identification(
    workers: int = 1,
    draws: int = DRAWS,
    seed: int = SEED,
    tick: Callable[[int], None] | None = None,
) -> Identification:
    """The whole space's identification, computed once per process (the ``identify``
    target and the report share it; ``workers`` does not change it; ``tick`` as for
    :func:`identify`)."""
    if (draws, seed) not in _COMPUTED:
        _COMPUTED[(draws, seed)] = identify(draws, seed, None, tick, workers)
    return _COMPUTED[(draws, seed)]
