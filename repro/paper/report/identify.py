"""The identification's files (``figures/identify.md``, ``.csv``), its finding in one
paragraph, and REPORT.md's section on it (:mod:`repro.paper.identify`); the Markdown
tables both show are in :mod:`.identify_tables`."""

from __future__ import annotations

from pathlib import Path

from ...atomic import write_text_atomic
from ...studies.stats import wilson
from ..identify.figure import heatmap
from ..identify.forward import SEEDS, summary
from ..identify.run import RANKED, Identification, Scored
from ..identify.scoring import floor
from ..identify.space import class_text, params_of, text
from ..identify.states import JUMPS, position, table_positions
from .identify_tables import (
    LATTICE_NOTE,
    forward_table,
    jump_table,
    lattice_table,
    per_transition_table,
    top_table,
    unexplained_lines,
)

GOAL_TAKEN = 8
"""The goal: a reading taking at least this many of the nine single steps with p >= 0.5."""
LATTICE_SUFFIX = "lattice-optimum"
"""The CSV's transition suffix for the jump-outs' box optimum (``21->22 lattice-optimum``)."""


def identify_csv(ident: Identification) -> str:
    """``reading,transition,probability,draws``: every reading on the ranked transitions
    (and, without the virtual target, whether each jump-out's lattice move is the box
    optimum: ``21->22 lattice-optimum``, 1 or 0), then the top readings' jump-outs."""
    lines = ["reading,transition,probability,draws"]
    for s in [*ident.ranked, *ident.jumps]:
        for name, o in s.outcomes.items():
            lines.append(f"{text(s.overrides)},{name},{o.probability:.6g},{o.draws}")
        for name, j in s.lattice.items():
            lines.append(f"{text(s.overrides)},{name} {LATTICE_SUFFIX},{float(j.hit):.6g},1")
    return "\n".join(lines) + "\n"


def forward_verdict(ident: Identification) -> str:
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


def identify_lines(ident: Identification) -> list[str]:
    """The tables of ``figures/identify.md``."""
    n_vt = sum(1 for s in ident.ranked if dict(s.overrides).get("virtual_target", True))
    verdict = class_verdict(ident)
    check = max(
        max(abs(float(v)) for v in (pos - ref))
        for pos, ref in [(position(k), table_positions()[k]) for k in table_positions()]
    )
    return [
        f"The class searched (`repro/paper/identify/space.py`): {class_text()}.",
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
        *per_transition_table(ident),
        "",
        "### The most likely readings",
        "",
        *top_table(ident),
        "",
        "### The jump-outs on the lattice, every reading without the virtual target",
        "",
        LATTICE_NOTE,
        "",
        *lattice_table(ident),
        "",
        "### The most likely readings' jump-outs (Sec. 4.2.4), BQGA continuous and on the lattice",
        "",
        *jump_table(ident),
        "",
        f"### Planned forward (improved, analytic, seeds 0-{len(SEEDS) - 1})",
        "",
        "Sums are medians over successful seeds; the row columns the median distance, cm, "
        "from Table 4's row to our matched point (rows 1-26 by step, 64-65 from the end); "
        "a trap near row 20 is an extreme point within 5 cm of row 20's wrist centre.",
        "",
        *forward_table(ident),
        "",
        forward_verdict(ident),
        "",
        "### Transitions no reading explains",
        "",
        *unexplained_lines(ident),
    ]


def never_taken(ident: Identification) -> list[str]:
    """The transitions no reading takes with probability >= 0.5: single steps, the tube,
    and the jump-outs (on the lattice as the box optimum of any deterministic reading, or by
    the top readings' BQGA draws)."""
    out = [
        t.name for t in RANKED if max(x.outcomes[t.name].probability for x in ident.ranked) < 0.5
    ]
    for tr in JUMPS:
        lattice = any(x.lattice[tr.name].hit for x in ident.ranked if x.lattice)
        drawn = any(x.outcomes[tr.name].probability >= 0.5 for x in ident.jumps)
        if not lattice and not drawn:
            out.append(tr.name)
    return out


PAIRS = (("19->20", "20->20"), ("23->24", "24->24"))
"""The moves into the trapped rows and the stays there: the paper's jump-outs at steps 21
and 24 need both of each pair."""


def _taken(s: Scored, name: str) -> bool:
    return s.outcomes[name].probability >= 0.5


def _stayers(ident: Identification, stay: str) -> str:
    """The rules (Eq. 17 with its steps) of the readings that take ``stay``, in words."""
    rules: dict[str, set[float]] = {}
    for s in ident.ranked:
        if _taken(s, stay):
            p = params_of(s.overrides)
            rules.setdefault(p.selection, set()).add(p.eq17_step)
    words = [
        f"eq17 at l = {', '.join(f'{1000 * l:g}' for l in sorted(ls))} mm" if r == "eq17" else r
        for r, ls in sorted(rules.items())
    ]
    return "; ".join(words) or "none"


def class_verdict(ident: Identification) -> str:
    """The identification's finding for the class searched, in one paragraph."""
    goal = [s for s in ident.ranked if s.taken >= GOAL_TAKEN]
    most = max(s.taken for s in ident.ranked)
    missed = never_taken(ident)
    if goal:
        return (
            f"{len(goal)} readings take at least {GOAL_TAKEN} of the nine single steps with "
            f"probability ≥ 0.5; the best is `{text(goal[0].overrides)}`; see its forward "
            "check in `figures/identify.md` before it is called the paper's."
        )
    pairs = []
    for move, stay in PAIRS:
        stays = sum(_taken(s, stay) for s in ident.ranked)
        both = sum(_taken(s, move) and _taken(s, stay) for s in ident.ranked)
        pairs.append(
            f"{stays} readings stay at row {stay.split('->')[0]} ({_stayers(ident, stay)}) and "
            f"{both} of them also make the move {move} into it"
        )
    joint = all(not any(_taken(s, m) and _taken(s, t) for s in ident.ranked) for m, t in PAIRS)
    n_vt = sum(1 for s in ident.ranked if not s.lattice)
    head = (
        "**Within this class the paper's description cannot produce its Sec. 5.2 run.**"
        if joint
        else "**Within this class no reading reproduces the paper's Sec. 5.2 run.**"
    )
    so = (
        " So under no reading do the repeats that trigger the paper's jump-outs at steps 21 "
        "and 24 follow its own path into rows 20 and 24."
        if joint
        else ""
    )
    return (
        f"{head} Of {len(ident.ranked)} readings none takes more than {most} of the nine "
        f"single steps (a reading that explained the run would take at least {GOAL_TAKEN}). "
        f"{'; '.join(pairs)}.{so} The transitions no reading takes with probability ≥ 0.5 "
        f"are {', '.join(missed) or 'none'}. The paper's jump-out moves are never the optimum "
        "of BQGA's fitness on the lattice for any reading without the virtual target (the "
        "box is this package's `bqga_box`, ±5λ; the paper gives none), and a continuous BQGA "
        f"lands on a lattice node with probability 0. The {len(ident.ranked) - n_vt} "
        "readings without the virtual target are deterministic but for the step after a "
        f"jump-out (22->23 heads for the RRT's random X_ggg, {ident.draws} draws); for the "
        f"{n_vt} with it, and for that step, a probability of 0 in {ident.draws} draws "
        f"bounds the true one below {wilson(0, ident.draws)[2]:.3f} (Wilson, 95 %). Outside "
        "this class (forces mapped through the Jacobian, a repeat test on joint angles, "
        "other targets for the attraction, Eq. 17 steps other than those listed) the "
        "question stays open."
    )


def report_lines(ident: Identification) -> list[str]:
    """REPORT.md's section on the one-step identification (the ``identify`` target)."""
    return [
        "### One-step identification on Table 4's own states",
        "",
        "`repro identify` (`make identify`, part of `make reproduce`; "
        "`repro/paper/identify/`) puts the arm exactly at each known state of Table 4 "
        "(decoded as lattice nodes) and asks every reading of a stated class for its next "
        f"move. The class: {class_text()}.",
        "",
        *per_transition_table(ident),
        "",
        "The most likely readings (score: the sum of log max(p, "
        f"{floor(ident.draws):.4g}) over the nine single steps and the tube):",
        "",
        *top_table(ident),
        "",
        LATTICE_NOTE,
        "",
        *lattice_table(ident),
        "",
        *unexplained_lines(ident),
        "",
        "![The 30 most likely readings against the transitions](figures/identify.png)",
        "",
        class_verdict(ident),
        "",
        "Every reading's probabilities are in `figures/identify.csv`; the 10 most likely "
        "readings planned forward on 5.1 and 5.2 (10 seeds) are in `figures/identify.md`.",
    ]


def write_identification(ident: Identification, out: Path) -> list[Path]:
    """``out``/identify.md, identify.csv and the heat map (png, pdf); returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    head = (
        "# One-step identification on Table 4\n\n"
        "_Written by `repro identify` (`make identify`; also a target of `make reproduce`)._\n\n"
    )
    md, csv = out / "identify.md", out / "identify.csv"
    write_text_atomic(md, head + "\n".join(identify_lines(ident)) + "\n")
    write_text_atomic(csv, identify_csv(ident))
    return [md, csv, *heatmap(ident, out / "identify")]
