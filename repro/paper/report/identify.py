"""The identification's tables (``figures/identify.md``, ``.csv``) and REPORT.md's pointer
to them (:mod:`repro.paper.identify`; too costly to run with every report)."""

from __future__ import annotations

import math

from ..calibrate import T4_ROWS
from ..identify.forward import SEEDS, summary
from ..identify.run import RANKED, Identification, Scored
from ..identify.scoring import floor
from ..identify.space import text
from ..identify.states import JUMPS, TRANSITIONS, position, table_positions

GOAL_TAKEN = 8
"""The goal: a reading taking at least this many of the nine single steps with p >= 0.5."""


def identify_csv(ident: Identification) -> str:
    """``reading,transition,probability,draws``: every reading on the ranked transitions,
    then the top readings' jump-outs."""
    lines = ["reading,transition,probability,draws"]
    for s in [*ident.ranked, *ident.jumps]:
        for name, o in s.outcomes.items():
            lines.append(f"{text(s.overrides)},{name},{o.probability:.6g},{o.draws}")
    return "\n".join(lines) + "\n"


def _p(s: Scored, name: str) -> str:
    o = s.outcomes[name]
    p, lo, hi = o.interval()
    return f"{p:.2f}" if o.draws == 1 else f"{p:.2f} [{lo:.2f}, {hi:.2f}]"


def _per_transition(ident: Identification) -> list[str]:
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
    return out


def _top_table(ident: Identification) -> list[str]:
    names = [t.name for t in RANKED]
    out = [
        "| # | reading | score | taken | " + " | ".join(names) + " |",
        "|---|---|---|---|" + "---|" * len(names),
    ]
    for i, s in enumerate(ident.top, 1):
        cells = " | ".join(_p(s, n) for n in names)
        out.append(f"| {i} | `{text(s.overrides)}` | {s.score:.1f} | {s.taken}/9 | {cells} |")
    return out


def _jump_table(ident: Identification) -> list[str]:
    out = ["| reading | " + " | ".join(t.name for t in JUMPS) + " | chosen (most often) |"]
    out.append("|---|" + "---|" * (len(JUMPS) + 1))
    for s in ident.jumps:
        common = "; ".join(
            f"{t.name}: {s.outcomes[t.name].chosen.most_common(1)[0][0]}" for t in JUMPS
        )
        cells = " | ".join(_p(s, t.name) for t in JUMPS)
        out.append(f"| `{text(s.overrides)}` | {cells} | {common} |")
    return out


def _forward_table(ident: Identification) -> list[str]:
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


def _forward_verdict(ident: Identification) -> str:
    """What the forward runs show, in one paragraph."""
    ms = [summary(*ident.forward[s.overrides]) for s in ident.top if s.overrides in ident.forward]
    if not ms:
        return "No forward check was run (`--no-forward`)."
    n = sum(int(m["runs"]) for m in ms)  # type: ignore[call-overload]
    paper_jumps = sum(int(m["paper_jumps"]) for m in ms)  # type: ignore[call-overload]
    trap = sum(int(m["trap20"]) for m in ms)  # type: ignore[call-overload]
    ok51 = sum(int(m["ok51"]) > 0 for m in ms)  # type: ignore[call-overload]
    return (
        f"Of the {n} forward runs of 5.2 under these {len(ms)} readings, {paper_jumps} have "
        f"the paper's jump-outs at steps 21 and 24 and {trap} a trap near row 20; "
        f"{len(ms) - ok51} of the readings fail 5.1 in every seed."
    )


def _why(ident: Identification) -> list[str]:
    if not ident.why:
        return ["Every single-step transition is taken with probability >= 0.5 by some reading."]
    out = [
        "For each single-step transition that no reading takes with probability ≥ 0.5, each "
        "rule's best-ranked reading, at the paper's state heading for the goal: the neighbour "
        "the rule prefers, the paper's (for a repeat: the best-ranked neighbour back on a "
        "passed row, `(0, 0, 0)` staying), the paper's rank among the valid neighbours and its "
        "key over the preferred one's (|F|² for `min_force`, the potential, the squared "
        "distance to Eq. 17's point); the last column is what the draws chose most often.",
        "",
        "| transition | rule | reading | preferred | paper's | rank | key ratio | chosen most often |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, rows in ident.why.items():
        for rule, s, pref in rows:
            ratio = pref.key_paper / pref.key_preferred if pref.key_preferred > 0 else math.inf
            chosen, k = s.outcomes[name].chosen.most_common(1)[0]
            out.append(
                f"| {name} | {rule} | `{text(s.overrides)}` | {pref.preferred} | {pref.paper} "
                f"| {pref.rank}/{pref.valid} | {ratio:.3g} | {chosen} ({k}/{s.outcomes[name].draws}) |"
            )
    out += [
        "",
        "What would have to differ: at each of these states the paper's neighbour would "
        "have to rank first, i.e. its key fall by the ratio shown relative to the preferred "
        "one; within the space searched no b, rule, invisible ball, gain or virtual target "
        "does that.",
    ]
    return out


def identify_lines(ident: Identification) -> list[str]:
    """The tables of ``figures/identify.md``."""
    best = ident.ranked[0]
    goal = [s for s in ident.ranked if s.taken >= GOAL_TAKEN]
    n_vt = sum(1 for s in ident.ranked if dict(s.overrides).get("virtual_target", True))
    verdict = (
        f"{len(goal)} readings take at least {GOAL_TAKEN} of the nine single steps with "
        f"probability ≥ 0.5; the best is `{text(goal[0].overrides)}`."
        if goal
        else f"No reading takes {GOAL_TAKEN} of the nine single steps with probability ≥ 0.5: "
        f"the most any takes is {max(s.taken for s in ident.ranked)} "
        f"(the best-scored, `{text(best.overrides)}`, takes {best.taken})."
    )
    check = max(
        max(abs(float(v)) for v in (pos - ref))
        for pos, ref in [(position(k), table_positions()[k]) for k in table_positions()]
    )
    return [
        "The class searched (`repro/paper/identify/space.py`): the improved planner of "
        "Sec. 4.3 with the force at the wrist centre only, the repeat test on the exact "
        "position, the invisible ball at the base; b from 0.3 to 3 from the surface and 1.5 "
        "to 3 from the centre; step (7) by |F|, by the potential or by Eq. 17's point (l = "
        "12.5, 25, 50 mm); the invisible ball's reach by b's rule or 0.3-1 m, its radius 1.5 "
        "or 3 link radii; eta/k = 0.1 or 1; the virtual target on (two arc-length ranges) or "
        "off.  Not searched: Eq. 15's scalar sum as a rule, forces on the elbow or along "
        "the links, a repeat tolerance or window, the invisible ball elsewhere.",
        "",
        f"{len(ident.ranked)} readings ({n_vt} with the virtual target, {ident.draws} draws "
        "of it per transition; the rest deterministic, evaluated once), each put at Table 4's "
        f"states (decoded from the lattice joints; largest coordinate difference to the printed "
        f"rows {1000 * check:.2f} mm) and asked for its next move.  Score: the sum of "
        f"log max(p, {floor(ident.draws):.4g}) over the nine single steps and the tube "
        "3->19.  Probabilities with their Wilson 95 % interval.  "
        "All readings are in `figures/identify.csv`.",
        "",
        verdict,
        "",
        "### Transition by transition",
        "",
        *_per_transition(ident),
        "",
        "### The most likely readings",
        "",
        *_top_table(ident),
        "",
        "### Their jump-outs (Sec. 4.2.4), BQGA continuous and on the lattice",
        "",
        *_jump_table(ident),
        "",
        f"### Planned forward (improved, analytic, seeds 0-{len(SEEDS) - 1})",
        "",
        "Sums are medians over successful seeds; the row columns the median distance, cm, "
        "from Table 4's row to our matched point (rows 1-26 by step, 64-65 from the end); "
        "a trap near row 20 is an extreme point within 5 cm of row 20's wrist centre.",
        "",
        *_forward_table(ident),
        "",
        _forward_verdict(ident),
        "",
        "### Transitions no reading explains",
        "",
        *_why(ident),
    ]


def report_lines() -> list[str]:
    """REPORT.md's pointer to the identification (``make identify``)."""
    return [
        "`repro identify` (`make identify`, about 3 min; `repro/paper/identify/`) puts the arm "
        "at Table 4's own states and asks each of several hundred readings for its next "
        "move; its findings are in `figures/identify.md` and `figures/identify.csv`, the heat "
        "map in `figures/identify.png`.",
    ]
