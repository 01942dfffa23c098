"""The identification's files (``figures/identify.md``, ``.csv``, ``.json``), its finding in
one paragraph, and REPORT.md's section on it (:mod:`repro.paper.identify`); the Markdown
tables both show are in :mod:`.identify_tables`.

The finding is worded as what the data support: a reading gives Table 4 likelihood zero as
soon as one of the paper's single steps has probability zero under it, and
:func:`class_verdict` says whether any reading avoids that (:func:`counts` holds the
numbers it uses, ``figures/identify.json`` for other modules: :func:`read_counts`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ...atomic import write_text_atomic
from ...studies.stats import wilson
from ..identify.batch import RANKED
from ..identify.figure import heatmap
from ..identify.forward import SEEDS, summary
from ..identify.run import SINGLE_INDEX, Identification, forward_readings
from ..identify.scoring import floor
from ..identify.space import DEFAULTS, class_text, text
from ..identify.states import JUMPS, REPEAT, SINGLE, position, table_positions
from ..identify.table4 import inconsistencies, inferences, table4_check
from .identify_tables import (
    LATTICE_NOTE,
    forward_table,
    jump_table,
    lattice_table,
    per_transition_table,
    possible_table,
    top_table,
    unexplained_lines,
)

LATTICE_SUFFIX = "lattice-optimum"
"""The CSV's column suffix for the jump-outs' box optimum (``21->22 lattice-optimum``)."""
PAIRS = (("19->20", "20->20"), ("23->24", "24->24"))
"""The moves into the trapped rows and the stays there: the paper's jump-outs at steps 21
and 24 need both of each pair."""
REPEAT_NEAR = 0.005
"""The repeat test whose tolerance lets a row Table 4 omits add a repeat (m)."""


def _col(name: str) -> int:
    return next(i for i, t in enumerate(RANKED) if t.name == name)


def _flags(ident: Identification, key: str, default: Any) -> np.ndarray:
    return np.array([dict(o).get(key, default) for o in ident.readings])


def exact_zero(ident: Identification) -> np.ndarray:
    """Per reading: whether some single step has probability 0 that is no sample (the
    step is deterministic under the reading: one evaluation)."""
    P, n = ident.P[:, SINGLE_INDEX], ident.trials[:, SINGLE_INDEX]
    return ((P == 0) & (n == 1)).any(axis=1)


def robust_zero(ident: Identification) -> np.ndarray:
    """Per reading: whether some single step has probability 0 that the rows Table 4 omits
    cannot raise: a move (the paper's own next row is no repeat of them), or a repeat
    judged by the exact test or against the last positions (the omitted rows 4-18 have
    theta_2 = -4 ... -18 lambda, no neighbour of rows 19-25), not within 5 mm."""
    tol = _flags(ident, "repeat_tolerance", DEFAULTS.repeat_tolerance).astype(float)
    near = tol >= REPEAT_NEAR
    out = np.zeros(len(ident.readings), dtype=bool)
    for t, tr in zip(SINGLE_INDEX, SINGLE, strict=True):
        zero = ident.P[:, t] == 0
        out |= zero & (~near if tr.kind == REPEAT else True)
    return out


def counts(ident: Identification) -> dict[str, Any]:
    """The numbers the wording uses, by name (``figures/identify.json``)."""
    firsts = np.array([b.first for b in ident.behaviours])
    vt = _flags(ident, "virtual_target", True).astype(bool)
    pairs = {
        f"{m} and {s}": int(((ident.P[:, _col(m)] > 0) & (ident.P[:, _col(s)] > 0)).sum())
        for m, s in PAIRS
    }
    best = int(ident.possible.max())
    c = table4_check()
    return {
        "readings": len(ident.readings),
        "behaviours": len(ident.behaviours),
        "single_steps": len(SINGLE),
        "best_possible": best,
        "readings_at_best": int((ident.possible == best).sum()),
        "behaviours_at_best": int((ident.possible[firsts] == best).sum()),
        "zero_likelihood_everywhere": bool(best < len(SINGLE)),
        "readings_without_an_undrawn_zero": int((~exact_zero(ident)).sum()),
        "readings_without_a_zero_the_omitted_rows_cannot_raise": int((~robust_zero(ident)).sum()),
        "most_taken_half": int(ident.taken.max()),
        "both_moves_into_and_stays": pairs,
        "readings_with_virtual_target": int(vt.sum()),
        "readings_jacobian": int(sum("jacobian" in dict(o) for o in ident.readings)),
        "readings_inflated": int(_flags(ident, "repulse_inflated", False).sum()),
        "readings_fixed_rho0": int((~_flags(ident, "rho0_variable", True).astype(bool)).sum()),
        "draws": ident.draws,
        "zero_bound": wilson(0, ident.draws)[2],
        "transitions": {
            t.name: {
                "readings_p_positive": int((ident.P[:, k] > 0).sum()),
                "behaviours_p_positive": int((ident.P[firsts, k] > 0).sum()),
                "readings_p_half": int((ident.P[:, k] >= 0.5).sum()),
                "highest_p": float(ident.P[:, k].max()),
            }
            for k, t in enumerate(RANKED)
        },
        "lattice_optimum_hits": {
            t.name: int(sum(lat[t.name].hit for lat in ident.lattice if lat)) for t in JUMPS
        },
        "table4": {
            "rows": c.rows,
            "s_sum": c.s_sum,
            "repeated_rows": [list(p) for p in c.repeats],
            "extreme_points_text": c.extreme_points,
            "inconsistencies": len(inconsistencies(c)),
            "inferences": len(inferences(c)),
        },
    }


def read_counts(path: Path) -> dict[str, Any]:
    """``identify.json`` as :func:`counts` wrote it."""
    return json.loads(Path(path).read_text())


def identify_csv(ident: Identification) -> str:
    """One line per reading: its overrides, its behaviour (the index in
    :attr:`~repro.paper.identify.run.Identification.behaviours`, best first), the draws of
    the virtual target per transition (1: none, the step is evaluated once; 22->23 always
    has the draws of X_ggg), the probability of the paper's move at each ranked transition
    and, without the virtual target, whether each jump-out's lattice move is the box
    optimum (1 or 0; empty with it)."""
    names = [t.name for t in RANKED]
    lattice = [f"{t.name} {LATTICE_SUFFIX}" for t in JUMPS]
    lines = [",".join(["reading", "behaviour", "vt_draws", *names, *lattice])]
    beh = ident.behaviour_of()
    vt = _flags(ident, "virtual_target", True)
    for i, over in enumerate(ident.readings):
        p = ",".join(f"{v:.6g}" for v in ident.P[i])
        lat = ",".join(
            str(int(ident.lattice[i][t.name].hit)) if ident.lattice[i] else "" for t in JUMPS
        )
        d = ident.draws if vt[i] else 1
        lines.append(f"{text(over)},{beh[i]},{d},{p},{lat}")
    return "\n".join(lines) + "\n"


def forward_verdict(ident: Identification) -> str:
    """What the forward runs show, in one paragraph."""
    ms = [summary(*ident.forward[o]) for o in forward_readings(ident) if o in ident.forward]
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


def _never(ident: Identification) -> list[str]:
    """The ranked transitions no reading gives a probability above 0, then the jump-outs
    that neither the box optimum nor the top readings' BQGA draws ever make."""
    out = [t.name for k, t in enumerate(RANKED) if ident.P[:, k].max() == 0]
    for tr in JUMPS:
        lattice = any(lat[tr.name].hit for lat in ident.lattice if lat)
        drawn = any(x.outcomes[tr.name].probability > 0 for x in ident.jumps)
        if not lattice and not drawn:
            out.append(tr.name)
    return out


def class_verdict(ident: Identification) -> str:
    """The identification's finding for the class searched, in one paragraph."""
    c = counts(ident)
    N, k = c["single_steps"], c["best_possible"]
    n, nb = c["readings"], c["behaviours"]
    share = (
        f"The class holds {nb} distinct behaviours among {n:,} readings (readings whose "
        "probabilities agree at all ten scored transitions, which Table 4 cannot tell apart)"
    )
    if k == N:
        first = ident.readings[int(next(i for i in ident.order if ident.possible[i] == N))]
        return (
            f"**{c['readings_at_best']} readings of the class give all {N} single steps of "
            f"Table 4 a probability above zero**; the best is `{text(first)}`. {share}. See "
            "its forward check in `figures/identify.md` before it is called the paper's."
        )
    both = []
    for m, st in PAIRS:
        sel = np.flatnonzero((ident.P[:, _col(m)] > 0) & (ident.P[:, _col(st)] > 0))
        if not len(sel):
            both.append(f"no reading gives both {m} and {st} a probability above zero")
            continue
        who = ident.describe(sel)
        both.append(
            f"{len(sel)} readings give both {m} and {st} a probability above zero ({who}), "
            f"and they give at most {int(ident.possible[sel].max())} of the {N}"
        )
    draws = ident.draws
    vt_zero = c["readings_without_an_undrawn_zero"]
    omitted = c["readings_without_a_zero_the_omitted_rows_cannot_raise"]
    never = _never(ident)
    no_vt = n - c["readings_with_virtual_target"]
    points = [
        "Why zero: Table 4's likelihood under a reading is the product of the probabilities "
        f"of its steps, each given the run before it; the {N} single steps are {N} of those "
        "factors, computed at the paper's own states (teacher-forced), so one factor of zero "
        "makes the product zero.",
        f"{share}; {c['readings_at_best']:,} readings in {c['behaviours_at_best']} behaviours "
        f"reach {k} of {N}, and none takes more than {c['most_taken_half']} with probability "
        "≥ 0.5.",
        "The moves into the trapped rows and the repeats there that trigger the paper's "
        f"jump-outs at steps 21 and 24: {'; '.join(both)}.",
        f"No reading gives a probability above zero to {', '.join(never) or 'none'} (the "
        "jump-outs: as the box optimum on the lattice for every reading without the virtual "
        "target, in BQGA's draws for the top readings; a continuous BQGA lands on a lattice "
        "node with probability 0).",
        f"Resolution: the {no_vt:,} readings without the virtual target are deterministic but "
        f"for 22->23, whose target is the RRT's random X_ggg. For the "
        f"{c['readings_with_virtual_target']:,} with it, and for 22->23, a probability comes "
        f"from {draws} draws (the same streams for every reading), and a probability below "
        f"about 1/{draws} cannot be told from zero (0 of {draws} bounds it below "
        f"{c['zero_bound']:.3f}, Wilson 95 %): for {vt_zero:,} readings the zero likelihood "
        "holds at that resolution only.",
        "The rows Table 4 omits cannot raise a factor above zero except, under the 5 mm "
        "repeat test, a repeat at 20->20 or 24->24 (an omitted row within 5 mm would add "
        "one): "
        + (
            "every reading has a zero elsewhere."
            if omitted == 0
            else f"{omitted} readings have no zero elsewhere."
        ),
        "Outside this class (a repeat test on joint angles, other targets for the "
        "attraction, other maps of the force to the joints than J^T F such as the "
        "pseudo-inverse, another λ, link radius or BQGA box) the question stays open.",
    ]
    head = (
        f"**No reading of the class gives all {N} single steps of Table 4 a probability "
        f"above zero (the best gives {k}); so Table 4 has likelihood zero under every "
        "reading: it is not a trajectory of any of them.**"
    )
    return "\n".join([head, "", *(f"- {x}" for x in points)])


def _head_lines(ident: Identification) -> list[str]:
    c = counts(ident)
    check = max(
        max(abs(float(v)) for v in (pos - ref))
        for pos, ref in [(position(k), table_positions()[k]) for k in table_positions()]
    )
    return [
        f"{c['behaviours']} distinct behaviours among {c['readings']:,} readings "
        f"({c['readings_with_virtual_target']:,} readings with the virtual target, "
        f"{ident.draws} draws of it per transition; {c['readings_jacobian']:,} Jacobian "
        f"readings, scored only: the planner has no such rule; {c['readings_inflated']:,} with "
        f"the repulsion from the inflated ball; {c['readings_fixed_rho0']:,} with one fixed "
        "rho0), each put at Table 4's states (decoded from the lattice joints; largest "
        f"coordinate difference to the printed rows {1000 * check:.2f} mm) and asked for its "
        "next move.  A behaviour is the readings whose probabilities agree at all ten scored "
        "transitions.  Score: the sum of log max(p, "
        f"{floor(ident.draws):.4g}) over the nine single steps and the tube 3->19.  "
        "Probabilities with their Wilson 95 % interval.  Every reading, with its behaviour, "
        "is in `figures/identify.csv`; the counts below in `figures/identify.json`.",
    ]


def table4_lines() -> list[str]:
    """Table 4's inconsistencies with the text, as a list, then what it contradicts under
    our model of the walk (:mod:`..identify.table4`)."""
    more = inferences()
    tail = [
        "",
        f"{len(more)} more follow from our model of the walk (the λ-lattice of Sec. 4.3): "
        "inferences from that model, not disagreements with the text:",
        "",
    ]
    return [f"- {s}" for s in inconsistencies()] + (tail + [f"- {s}" for s in more] if more else [])


def identify_lines(ident: Identification) -> list[str]:
    """The tables of ``figures/identify.md``."""
    return [
        f"The class searched (`repro/paper/identify/space.py`): {class_text()}.",
        "",
        *_head_lines(ident),
        "",
        class_verdict(ident),
        "",
        "### Table 4 against the text of Sec. 5.2",
        "",
        "Computed from the paper's numbers (`repro/paper/identify/table4.py`):",
        "",
        *table4_lines(),
        "",
        "### Transition by transition",
        "",
        *per_transition_table(ident),
        "",
        "### How many single steps each reading makes possible",
        "",
        *possible_table(ident),
        "",
        "### The most likely behaviours",
        "",
        *top_table(ident),
        "",
        "### The jump-outs on the lattice, every reading without the virtual target",
        "",
        LATTICE_NOTE,
        "",
        *lattice_table(ident),
        "",
        "### The most likely behaviours' jump-outs (Sec. 4.2.4), BQGA continuous and on the lattice",
        "",
        *jump_table(ident),
        "",
        f"### Planned forward (improved, analytic, seeds 0-{len(SEEDS) - 1})",
        "",
        "Each behaviour's first reading the planner has (a Jacobian reading cannot be "
        "planned).  Sums are medians over successful seeds; the row columns the median "
        "distance, cm, from Table 4's row to our matched point (rows 1-26 by step, 64-65 "
        "from the end); a trap near row 20 is an extreme point within 5 cm of row 20's "
        "wrist centre.",
        "",
        *forward_table(ident),
        "",
        forward_verdict(ident),
        "",
        "### Transitions no reading explains",
        "",
        *unexplained_lines(ident),
    ]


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
        *_head_lines(ident),
        "",
        class_verdict(ident),
        "",
        "Table 4 itself disagrees with the text of Sec. 5.2 (`repro/paper/identify/table4.py`):",
        "",
        *table4_lines(),
        "",
        *per_transition_table(ident),
        "",
        *possible_table(ident),
        "",
        "The most likely behaviours (score: the sum of log max(p, "
        f"{floor(ident.draws):.4g}) over the nine single steps and the tube):",
        "",
        *top_table(ident),
        "",
        LATTICE_NOTE,
        "",
        *lattice_table(ident),
        "",
        "![The most likely behaviours against the transitions](figures/identify.png)",
        "",
        "Every reading's probabilities and behaviour are in `figures/identify.csv`, the "
        "counts in `figures/identify.json`; the most likely behaviours planned forward on "
        "5.1 and 5.2 (10 seeds) are in `figures/identify.md`.",
    ]


def write_identification(ident: Identification, out: Path) -> list[Path]:
    """``out``/identify.md, .csv, .json and the heat map (png, pdf); returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    head = (
        "# One-step identification on Table 4\n\n"
        "_Written by `repro identify` (`make identify`; also a target of `make reproduce`)._\n\n"
    )
    md, csv, js = out / "identify.md", out / "identify.csv", out / "identify.json"
    write_text_atomic(md, head + "\n".join(identify_lines(ident)) + "\n")
    write_text_atomic(csv, identify_csv(ident))
    write_text_atomic(js, json.dumps(counts(ident), indent=1, sort_keys=True) + "\n")
    return [md, csv, js, *heatmap(ident, out / "identify")]
