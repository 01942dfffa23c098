"""The identification's Markdown tables (:mod:`repro.paper.identify`): transition by
transition, the most likely readings, the jump-outs on the lattice and by BQGA, the forward
runs, and the transitions no reading explains; shared by ``figures/identify.md`` and
REPORT.md's section (:mod:`.identify`)."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from ..calibrate import T4_ROWS
from ..identify.forward import summary
from ..identify.run import RANKED, Identification, Scored
from ..identify.space import text
from ..identify.states import JUMPS, TRANSITIONS

LATTICE_NOTE = (
    "BQGA draws continuous displacements, which land on a lattice node with probability 0, "
    "yet the paper's jump-out moves are lattice moves; only a BQGA quantised to λ can make "
    "them, and one that converges returns the box's optimum.  For every reading without the "
    "virtual target (the target is then the goal), every lattice move of BQGA's box (±5λ per "
    "joint) within the limits and out of collision is ranked by the fitness of Sec. 4.2.4 "
    "step (3), |F| at the end, and by the reading's own step-(7) key "
    "(`repro/paper/identify/jumps.py`)."
)


def _p(s: Scored, name: str) -> str:
    o = s.outcomes[name]
    p, lo, hi = o.interval()
    return f"{p:.2f}" if o.draws == 1 else f"{p:.2f} [{lo:.2f}, {hi:.2f}]"


def per_transition_table(ident: Identification) -> list[str]:
    """Each transition: the highest probability any reading gives the paper's move, and how
    many readings give it >= 0.5 (the jump-outs: among the top readings' jump-out readings)."""
    out = [
        "| transition | readings scored | highest p | readings with p ≥ 0.5 | the best one "
        "| what the best-scored reading chose most often |",
        "|---|---|---|---|---|---|",
    ]
    for tr in TRANSITIONS:
        pool = ident.jumps if tr in JUMPS else ident.ranked
        best = max(pool, key=lambda x: x.outcomes[tr.name].probability)
        hi = best.outcomes[tr.name].probability
        n = sum(x.outcomes[tr.name].probability >= 0.5 for x in pool)
        first = pool[0].outcomes[tr.name].chosen.most_common(1)[0]
        who = f"`{text(best.overrides)}`" if hi > 0 else "–"
        out.append(
            f"| {tr.name} | {len(pool)} | {hi:.2f} | {n} | {who} | {first[0]} "
            f"({first[1]}/{pool[0].outcomes[tr.name].draws}) |"
        )
    for tr in JUMPS:
        pool = [x for x in ident.ranked if x.lattice]
        hits = sum(x.lattice[tr.name].hit for x in pool)
        first = ident.ranked[0].lattice.get(tr.name)
        chose = f"{first.best_force} (box optimum)" if first else "–"
        out.append(
            f"| {tr.name} on the lattice (box optimum) | {len(pool)} | "
            f"{1.0 if hits else 0.0:.2f} | {hits} | – | {chose} |"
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
        js = [x.lattice[tr.name] for x in ident.ranked if x.lattice]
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


def top_table(ident: Identification) -> list[str]:
    names = [t.name for t in RANKED]
    out = [
        "| # | reading | score | taken | " + " | ".join(names) + " |",
        "|---|---|---|---|" + "---|" * len(names),
    ]
    for i, s in enumerate(ident.top, 1):
        cells = " | ".join(_p(s, n) for n in names)
        out.append(f"| {i} | `{text(s.overrides)}` | {s.score:.1f} | {s.taken}/9 | {cells} |")
    return out


def jump_table(ident: Identification) -> list[str]:
    out = ["| reading | " + " | ".join(t.name for t in JUMPS) + " | chosen (most often) |"]
    out.append("|---|" + "---|" * (len(JUMPS) + 1))
    for s in ident.jumps:
        common = "; ".join(
            f"{t.name}: {s.outcomes[t.name].chosen.most_common(1)[0][0]}" for t in JUMPS
        )
        cells = " | ".join(_p(s, t.name) for t in JUMPS)
        out.append(f"| `{text(s.overrides)}` | {cells} | {common} |")
    return out


def forward_table(ident: Identification) -> list[str]:
    rows = [k for k, _ in T4_ROWS]
    out = [
        "| # | 5.1 ok | 5.1 s, dθ, dX | 5.1 error % | 5.2 ok | 5.2 s, dθ, dX | jump-outs at 21, 24 "
        "| trap near row 20 | jump-out steps (seeds 0-2) | "
        + " | ".join(f"row {k}" for k in rows)
        + " |",
        "|---|---|---|---|---|---|---|---|---|" + "---|" * len(rows),
    ]
    for i, s in enumerate(ident.top, 1):
        if s.overrides not in ident.forward:
            continue
        m = summary(*ident.forward[s.overrides])
        n = m["runs"]
        dist = " | ".join(f"{100 * d:.1f}" for d in m["rows"])  # type: ignore[union-attr]
        jumps = "; ".join(",".join(map(str, j)) or "–" for j in m["jumps"][:3])  # type: ignore[index]
        out.append(
            f"| {i} | {m['ok51']}/{n} | {m['s51']:.0f}, {m['th51']:.3f}, {m['dx51']:.3f} "
            f"| {m['e51']:.1f} | {m['ok52']}/{n} | {m['s52']:.0f}, {m['th52']:.3f}, "
            f"{m['dx52']:.3f} | {m['paper_jumps']}/{n} | {m['trap20']}/{n} | {jumps} | {dist} |"
        )
    return out


def unexplained_lines(ident: Identification) -> list[str]:
    if not ident.why:
        return ["Every single-step transition is taken with probability >= 0.5 by some reading."]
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
