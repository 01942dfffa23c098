"""The identification as one computation: every reading scored on the single steps and the
tube, the jump-outs scored for the most likely readings, and those planned forward.

Readings are ranked by :func:`.scoring.log_score` over the nine single-step transitions and
the tube; the :data:`TOP` most likely distinct ones (distinct probabilities) have their two
jump-outs scored under BQGA continuous and on the lattice (``bqga_quantum`` = lambda), and
are planned forward on Sec. 5.1 and 5.2 (:mod:`.forward`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ...runs.record import Record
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


RULE_NAMES = ("min_force", "potential", "eq17")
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


def identify(
    draws: int = DRAWS,
    seed: int = SEED,
    space: list[Overrides] | None = None,
    forward: Callable[[list[Overrides]], dict] | None = None,
    tick: Callable[[], None] | None = None,
) -> Identification:
    """Score every reading of ``space`` (default :func:`.space.readings`), then the top
    ones' jump-outs; ``forward`` plans the top readings (none when not given); ``tick`` is
    called after each reading (progress)."""
    probe = Probe()
    scored = []
    for over in space if space is not None else readings():
        scored.append(Scored(over, score_reading(probe, params_of(over), RANKED, draws, seed)))
        if tick:
            tick()
    ranked = rank(scored)
    top = distinct_top(ranked)
    jumps = []
    for s in top:
        for extra in JUMP_READINGS:
            over = tuple(sorted({**dict(s.overrides), **dict(extra)}.items()))
            jumps.append(Scored(over, score_reading(probe, params_of(over), JUMPS, draws, seed)))
    runs = forward([s.overrides for s in top]) if forward else {}
    return Identification(ranked, top, jumps, runs, draws, explain(probe, ranked))
