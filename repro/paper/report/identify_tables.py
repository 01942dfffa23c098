"""The identification's Markdown tables (:mod:`repro.paper.identify`): transition by
transition, the behaviours by how many single steps they make possible, the most likely
behaviours, the jump-outs on the lattice and by BQGA, the forward runs, and the transitions
no reading explains; shared by ``figures/identify.md`` and REPORT.md's section
(:mod:`.identify`)."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from ...studies.stats import wilson
from ..calibrate import T4_ROWS
from ..identify.batch import RANKED
from ..identify.forward import summary
from ..identify.run import SINGLE_INDEX, TOP, Identification, Scored, forward_readings
from ..identify.space import text
from ..identify.states import JUMPS, SINGLE

LATTICE_NOTE = (
    "BQGA draws continuous displacements, which land on a lattice node with probability 0, "
    "yet the paper's jump-out moves are lattice moves; only a BQGA quantised to λ can make "
    "them, and one that converges returns the box's optimum.  For every reading without the "
    "virtual target (the target is then the goal), every lattice move of BQGA's box (±5λ per "
    "joint) within the limits and out of collision is ranked by the fitness of Sec. 4.2.4 "
    "step (3), |F| at the end, and by the reading's own step-(7) key (Eq. 17 and the "
    "Jacobian rules have none there and use |F|; `repro/paper/identify/jumps.py`)."
)


def _p(hits: int, n: int) -> str:
    p, lo, hi = wilson(hits, n)
    return f"{p:.2f}" if n == 1 else f"{p:.2f} [{lo:.2f}, {hi:.2f}]"


def behaviour_labels(ident: Identification, n: int) -> list[str]:
    """The first ``n`` behaviours in words: what their readings share
    (:meth:`~repro.paper.identify.run.Identification.describe`)."""
    return [ident.describe(b.members) for b in ident.behaviours[:n]]


def per_transition_table(ident: Identification) -> list[str]:
    """Each ranked transition: how many readings and behaviours give the paper's move a
    probability above 0 and at least 0.5, the highest probability and the first reading
    with it, and what the best-scored reading chose most often; then the jump-outs (their
    BQGA draws for the top readings, their box optimum on the lattice for every reading
    without the virtual target)."""
    out = [
        "| transition | readings with p > 0 | behaviours with p > 0 | readings with p ≥ 0.5 "
        "| highest p | the first reading with it | what the best-scored reading chose most often |",
        "|---|---|---|---|---|---|---|",
    ]
    firsts = np.array([b.first for b in ident.behaviours])
    best = ident.top[0]
    for tr in RANKED:
        p = ident.column(tr)
        hi = float(p.max())
        who = int(next(i for i in ident.order if p[i] == hi))
        first = best.outcomes[tr.name].chosen.most_common(1)[0]
        out.append(
            f"| {tr.name} | {int((p > 0).sum())} | {int((p[firsts] > 0).sum())} "
            f"| {int((p >= 0.5).sum())} | {hi:.2f} | "
            f"{f'`{text(ident.readings[who])}`' if hi > 0 else '–'} "
            f"| {first[0]} ({first[1]}/{best.outcomes[tr.name].draws}) |"
        )
    for tr in JUMPS:
        drawn = [x.outcomes[tr.name].probability for x in ident.jumps]
        out.append(
            f"| {tr.name} (BQGA, the top readings) | {sum(v > 0 for v in drawn)} of "
            f"{len(drawn)} | – | {sum(v >= 0.5 for v in drawn)} | {max(drawn):.2f} | – | – |"
        )
    for tr in JUMPS:
        js = [lat[tr.name] for lat in ident.lattice if lat]
        hits = sum(j.hit for j in js)
        chose = ident.top[0].lattice.get(tr.name)
        out.append(
            f"| {tr.name} on the lattice (box optimum) | {hits} of {len(js)} | – | {hits} | "
            f"{1.0 if hits else 0.0:.2f} | – | "
            f"{f'{chose.best_force} (box optimum)' if chose else '–'} |"
        )
    return out


def possible_table(ident: Identification) -> list[str]:
    """How many readings and behaviours give k of the nine single steps a probability
    above 0, for each k."""
    n = len(SINGLE)
    firsts = np.array([b.first for b in ident.behaviours])
    out = [
        f"| single steps with p > 0 (of {n}) | readings | behaviours | of them with the "
        "virtual target | Jacobian |",
        "|---|---|---|---|---|",
    ]
    vt = np.array([dict(o).get("virtual_target", True) for o in ident.readings])
    jac = np.array(["jacobian" in dict(o) for o in ident.readings])
    for k in range(n, -1, -1):
        sel = ident.possible == k
        if not sel.any() and k != n:
            continue
        out.append(
            f"| {k} | {int(sel.sum())} | {int((ident.possible[firsts] == k).sum())} "
            f"| {int((sel & vt).sum())} | {int((sel & jac).sum())} |"
        )
    return out


def top_table(ident: Identification) -> list[str]:
    """The :data:`~repro.paper.identify.run.TOP` most likely behaviours: what their readings
    share, how many they are, the first one, its score and probabilities (Wilson 95 %
    intervals for the drawn ones)."""
    names = [t.name for t in RANKED]
    out = [
        "| # | behaviour (what its readings share) | readings | first reading | score "
        "| p > 0 | " + " | ".join(names) + " |",
        "|---|---|---|---|---|---|" + "---|" * len(names),
    ]
    labels = behaviour_labels(ident, TOP)
    for k, (b, words) in enumerate(zip(ident.behaviours[:TOP], labels, strict=False), 1):
        i = b.first
        cells = " | ".join(
            _p(int(ident.hits[i, t]), int(ident.trials[i, t])) for t in range(len(names))
        )
        out.append(
            f"| {k} | {words} | {len(b.members)} | `{text(ident.readings[i])}` "
            f"| {ident.scores[i]:.1f} | {ident.possible[i]}/{len(SINGLE_INDEX)} | {cells} |"
        )
    return out


def lattice_table(ident: Identification) -> list[str]:
    """The jump-outs' box optimum over every deterministic reading (:mod:`..identify.jumps`)."""
    out = [
        "| jump-out | paper's move, λ | readings | paper's move the optimum (‖F‖ / own key) "
        "| paper's rank under ‖F‖: best, median | valid moves in the box | most common optimum |",
        "|---|---|---|---|---|---|---|",
    ]
    for tr in JUMPS:
        js = [lat[tr.name] for lat in ident.lattice if lat]
        if not js:
            continue
        ranks = [j.rank_force for j in js if j.rank_force > 0]
        best = Counter(j.best_force for j in js).most_common(1)[0]
        out.append(
            f"| {tr.name} | {tr.move} | {len(js)} | {sum(j.rank_force == 1 for j in js)} / "
            f"{sum(j.rank_rule == 1 for j in js)} | {min(ranks) if ranks else '–'}, "
            f"{int(np.median(ranks)) if ranks else '–'} | {int(np.median([j.valid for j in js]))} "
            f"| {best[0]} ({best[1]}) |"
        )
    return out


def jump_table(ident: Identification) -> list[str]:
    out = ["| reading | " + " | ".join(t.name for t in JUMPS) + " | chosen (most often) |"]
    out.append("|---|" + "---|" * (len(JUMPS) + 1))
    for s in ident.jumps:
        common = "; ".join(
            f"{t.name}: {s.outcomes[t.name].chosen.most_common(1)[0][0]}" for t in JUMPS
        )
        cells = " | ".join(_outcome(s, t.name) for t in JUMPS)
        out.append(f"| `{text(s.overrides)}` | {cells} | {common} |")
    return out


def _outcome(s: Scored, name: str) -> str:
    o = s.outcomes[name]
    return _p(o.hits, o.draws)


def forward_table(ident: Identification) -> list[str]:
    rows = [k for k, _ in T4_ROWS]
    out = [
        "| # | reading | 5.1 ok | 5.1 s, dθ, dX | 5.1 error % | 5.2 ok | 5.2 s, dθ, dX "
        "| jump-outs at 21, 24 | trap near row 20 | jump-out steps (seeds 0-2) | "
        + " | ".join(f"row {k}" for k in rows)
        + " |",
        "|---|---|---|---|---|---|---|---|---|---|" + "---|" * len(rows),
    ]
    planned = forward_readings(ident)
    for k, b in enumerate(ident.behaviours[:TOP], 1):
        over = next((o for o in planned if o in {ident.readings[i] for i in b.members}), None)
        if over is None or over not in ident.forward:
            out.append(f"| {k} | – (no reading of it the planner has) |" + " – |" * (8 + len(rows)))
            continue
        m = summary(*ident.forward[over])
        n = m["runs"]
        dist = " | ".join(f"{100 * d:.1f}" for d in m["rows"])  # type: ignore[union-attr]
        jumps = "; ".join(",".join(map(str, j)) or "–" for j in m["jumps"][:3])  # type: ignore[index]
        out.append(
            f"| {k} | `{text(over)}` | {m['ok51']}/{n} | {m['s51']:.0f}, {m['th51']:.3f}, "
            f"{m['dx51']:.3f} | {m['e51']:.1f} | {m['ok52']}/{n} | {m['s52']:.0f}, "
            f"{m['th52']:.3f}, {m['dx52']:.3f} | {m['paper_jumps']}/{n} | {m['trap20']}/{n} "
            f"| {jumps} | {dist} |"
        )
    return out


def unexplained_lines(ident: Identification) -> list[str]:
    if not ident.why:
        return ["Every single-step transition is taken with probability ≥ 0.5 by some reading."]
    out = [
        "For each single-step transition that no reading takes with probability ≥ 0.5, each "
        "rule's best-ranked reading, at the paper's state heading for the goal: the neighbour "
        "the rule prefers, the paper's (for a repeat: the best-ranked neighbour back on a "
        "passed row, `(0, 0, 0)` staying), the paper's rank among the valid neighbours and how "
        "far its key lies above the preferred one's, relative to that key's size (keys: |F|² "
        "for `min_force`, the potential, the squared distance to Eq. 17's point, Eq. 15's "
        "scalar sum or its absolute value, plus the control points' when the force acts "
        "beyond the wrist); the last column is what the draws chose most often.",
        "",
        "| transition | rule | reading | preferred | paper's | rank | key gap | chosen most often |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, rows in ident.why.items():
        for rule, s, pref in rows:
            size = abs(pref.key_preferred)
            gap = (pref.key_paper - pref.key_preferred) / size if size > 0 else math.inf
            chosen, k = s.outcomes[name].chosen.most_common(1)[0]
            out.append(
                f"| {name} | {rule} | `{text(s.overrides)}` | {pref.preferred} | {pref.paper} "
                f"| {pref.rank}/{pref.valid} | {100 * gap:+.3g} % | {chosen} "
                f"({k}/{s.outcomes[name].draws}) |"
            )
    out += [
        "",
        "What would have to differ: at each of these states the paper's neighbour would "
        "have to rank first, i.e. its key fall by the gap shown below the preferred one's; "
        "within the space searched no b, rule, force point, invisible ball, gain, repeat test "
        "or virtual target does that.",
    ]
    return out
