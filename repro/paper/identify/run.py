"""The identification as one computation: every reading scored on the single steps and the
tube, the jump-outs scored for the most likely readings, and those planned forward.

Readings are ranked by :func:`.scoring.log_score` over the nine single-step transitions and
the tube; the :data:`TOP` most likely distinct ones (distinct probabilities) have their two
jump-outs scored under BQGA continuous and on the lattice (``bqga_quantum`` = lambda), and
are planned forward on Sec. 5.1 and 5.2 (:mod:`.forward`).
"""

from __future__ import annotations

import dataclasses
import multiprocessing
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

from ...runs.record import Record
from .jumps import LatticeJump, lattice_jump, valid_box
from .scoring import DRAWS, SEED, Outcome, Probe, log_score, score_reading
from .space import Overrides, params_of, readings
from .states import JUMPS, LAMBDA, SINGLE, TUBE_WALK, Transition
from .why import Preference, preference

TOP = 10
"""How many of the most likely distinct readings are scored on the jump-outs and planned
forward."""
RANKED = (*SINGLE, TUBE_WALK)
"""The transitions the ranking scores."""
JUMP_READINGS = ((), (("bqga_quantum", LAMBDA),))
"""The jump-out's readings added to each top reading: continuous, on the lattice."""


@dataclass(frozen=True)
class Scored:
    """One reading's outcomes by transition name, and its score over :data:`RANKED`."""

    overrides: Overrides
    outcomes: dict[str, Outcome]
    lattice: dict[str, LatticeJump] = field(default_factory=dict)
    """The jump-outs' box optimum on the lattice (:mod:`.jumps`), for the readings without
    the virtual target (deterministic), by transition name."""

    @property
    def score(self) -> float:
        return log_score([self.outcomes[t.name].probability for t in RANKED])

    @property
    def taken(self) -> int:
        """How many of the nine single-step transitions it takes with probability >= 0.5."""
        return sum(self.outcomes[t.name].probability >= 0.5 for t in SINGLE)

    def key(self) -> tuple[float, ...]:
        return tuple(round(self.outcomes[t.name].probability, 6) for t in RANKED)


@dataclass(frozen=True)
class Identification:
    """Every reading scored (best first), the top ones' jump-outs (one :class:`Scored` per
    top reading and jump-out reading, holding only the jump transitions) and their forward
    records (by reading: 5.1's and 5.2's, seed order)."""

    ranked: list[Scored]
    top: list[Scored]
    jumps: list[Scored]
    forward: dict[Overrides, tuple[list[Record], list[Record]]]
    draws: int
    why: dict[str, list[tuple[str, Scored, Preference]]]
    """For each single-step transition that no reading takes with probability >= 0.5: per
    selection rule, its best-ranked reading and that rule's preference there (heading for
    the goal)."""


RULE_NAMES = ("min_force", "potential", "eq17", "scalar_sum", "scalar_abs")
"""The selection rules compared in :attr:`Identification.why`."""


def unexplained(ranked: list[Scored]) -> list[Transition]:
    """The single-step transitions no reading takes with probability >= 0.5."""
    return [t for t in SINGLE if max(s.outcomes[t.name].probability for s in ranked) < 0.5]


def explain(probe: Probe, ranked: list[Scored]) -> dict[str, list[tuple[str, Scored, Preference]]]:
    """:attr:`Identification.why` for the ranked readings."""
    out: dict[str, list[tuple[str, Scored, Preference]]] = {}
    for tr in unexplained(ranked):
        rows = []
        for rule in RULE_NAMES:
            s = next((x for x in ranked if params_of(x.overrides).selection == rule), None)
            if s is None:
                continue
            rows.append((rule, s, preference(probe.setup(params_of(s.overrides)), tr)))
        out[tr.name] = rows
    return out


def rank(scored: list[Scored]) -> list[Scored]:
    """Best score first; ties keep the space's order."""
    order = sorted(range(len(scored)), key=lambda i: (-round(scored[i].score, 9), i))
    return [scored[i] for i in order]


def distinct_top(ranked: list[Scored], n: int = TOP) -> list[Scored]:
    """The first reading of each of the ``n`` best distinct probability vectors."""
    out, seen = [], set()
    for s in ranked:
        if len(out) == n:
            break
        if s.key() not in seen:
            seen.add(s.key())
            out.append(s)
    return out


CHUNK = 40
"""Readings scored per task of the worker pool."""
_PROBE: list[Probe] = []


def score_one(probe: Probe, over: Overrides, draws: int, seed: int) -> Scored:
    """One reading on :data:`RANKED`, and (without the virtual target) its jump-outs' box
    optimum on the lattice."""
    params = params_of(over)
    outcomes = score_reading(probe, params, RANKED, draws, seed)
    lattice = {}
    if not params.virtual_target:
        st = probe.setup(params)
        for tr in JUMPS:
            key = (tr.a, params.step, params.bqga_box, params.link_radius)
            if key not in probe.boxes:
                probe.boxes[key] = valid_box(st, tr.a)
            lattice[tr.name] = lattice_jump(st, tr, probe.boxes[key])
    return Scored(over, outcomes, lattice)


def _score_chunk(job: tuple[list[Overrides], int, int]) -> list[Scored]:
    space, draws, seed = job
    if not _PROBE:
        _PROBE.append(Probe())
    return [score_one(_PROBE[0], over, draws, seed) for over in space]


def score_space(
    space: list[Overrides], draws: int, seed: int, workers: int = 1
) -> Iterator[list[Scored]]:
    """Every reading of ``space`` scored, in order, in chunks of :data:`CHUNK` (``workers``
    forked processes; each reading's draws are its own streams, so the result does not
    depend on the split)."""
    jobs = [(space[i : i + CHUNK], draws, seed) for i in range(0, len(space), CHUNK)]
    if workers <= 1:
        yield from map(_score_chunk, jobs)
        return
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        yield from pool.map(_score_chunk, jobs)


def identify(
    draws: int = DRAWS,
    seed: int = SEED,
    space: list[Overrides] | None = None,
    tick: Callable[[int], None] | None = None,
    workers: int = 1,
) -> Identification:
    """Score every reading of ``space`` (default :func:`.space.readings`), then the top
    ones' jump-outs (no forward runs: :func:`with_forward`); ``tick`` is called with the
    number of readings scored after each chunk (progress)."""
    probe = Probe()
    scored: list[Scored] = []
    for chunk in score_space(space if space is not None else readings(), draws, seed, workers):
        scored.extend(chunk)
        if tick:
            tick(len(chunk))
    ranked = rank(scored)
    top = distinct_top(ranked)
    jumps = []
    for s in top:
        for extra in JUMP_READINGS:
            over = tuple(sorted({**dict(s.overrides), **dict(extra)}.items()))
            jumps.append(Scored(over, score_reading(probe, params_of(over), JUMPS, draws, seed)))
    return Identification(ranked, top, jumps, {}, draws, explain(probe, ranked))


def with_forward(
    ident: Identification, forward: Callable[[list[Overrides]], dict]
) -> Identification:
    """The identification with its top readings planned forward by ``forward``."""
    return dataclasses.replace(ident, forward=forward([s.overrides for s in ident.top]))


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
