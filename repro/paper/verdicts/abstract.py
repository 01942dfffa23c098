"""REPORT.md's abstract: what was reproduced and what was not, in a few lines, read from
``figures/verdicts.json`` (and the identification's finding, given as a sentence).

Each claim gets a ReScience-style tag: ``[Re]`` reproduced, ``[¬Re]`` not; a Sec. 5.3
claim gets one for its direction and one for its size, under the defaults, in both
families."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..config import FAMILY_NAMES
from .judge import ABOVE, BELOW, CLAIMS, HOLDS, REPRODUCED, REVERSED, WITHIN, Verdict
from .runs import ABLATIONS, DEFAULT_READING, MULTIVERSE_SCENARIOS, MULTIVERSE_SEEDS, SEED_STUDY
from .tables import by_claim, cells_of, distinct, published_groups, published_only, subject

RE, NOT_RE = "[Re]", "[¬Re]"


def _published_line(verdicts: Sequence[Verdict], section: str) -> str:
    pub = [v for v in published_only(verdicts) if v["section"] == section]
    mine = [v for v in pub if v["reading_name"] == DEFAULT_READING]
    sums = [v for v in mine if "tolerance" in v]
    joint = sorted(
        {v["reading_name"] for v in pub if "tolerance" in v and v["joint"] == REPRODUCED}
    )
    tag = RE if joint else NOT_RE
    n_groups = len(published_groups(verdicts, (section,)))
    parts = []
    for v in sums:
        lo, hi = v["ci"]
        what = subject(v).replace("dtheta_sum", "Δθ_sum").replace("dx_sum", "ΔX_sum")
        if v["verdict"] == REPRODUCED:
            parts.append(
                f"{what} {v['paper']:g} reproduced (our {v['percentile']:.0f}th percentile)"
            )
        else:
            unit = {"s_sum": "", "Δθ_sum": " rad", "ΔX_sum": " m"}[what]
            parts.append(f"{what} {v['paper']:g} not (ours {lo:.4g}–{hi:.4g}{unit})")
    outcome = [v for v in mine if "tolerance" not in v][-1]
    share = f"{outcome['share_as_paper']:.0%}"
    jumps = (
        f"no extreme point, as in the paper, in {share} of our runs"
        if not outcome["paper"]
        else f"the paper's {subject(outcome)} in {share} of our runs"
    )
    out = (
        f"- **{tag} Sec. {section}** under the defaults, {len(SEED_STUDY)} seeds: "
        f"{'; '.join(parts)}; {jumps}. All three sums at once: under "
        + (", ".join(joint) if joint else f"none of {n_groups} distinct readings")
        + "."
    )
    return out


def _size_words(sizes: list[str | None]) -> str:
    if all(s == WITHIN for s in sizes):
        return f"{RE} size"
    if all(s == BELOW for s in sizes):
        return f"{NOT_RE} size: we find more"
    if all(s == ABOVE for s in sizes):
        return f"{NOT_RE} size: we find less"
    return f"{NOT_RE} size in " + ", ".join(
        f"{f} ({'we find more' if s == BELOW else 'we find less'})"
        for f, s in zip(FAMILY_NAMES, sizes, strict=True)
        if s != WITHIN
    )


def _claim_phrase(verdicts: Sequence[Verdict], key: str, claim: str, path: bool) -> str:
    cells = [v for v in cells_of(verdicts, claim) if v["reading_name"] == DEFAULT_READING]
    by = {v["family"]: v for v in cells}
    held = [f for f in FAMILY_NAMES if by[f]["verdict"] == HOLDS]
    tag = RE if len(held) == len(FAMILY_NAMES) else NOT_RE
    ours = []
    for f in FAMILY_NAMES:
        v = by[f]
        est = v["conditional"]["estimate"] if path else v["estimate"]
        ours.append(f"{est:+.0f}")
    unit = " % where both solved" if path else " points"
    where = "both families" if tag == RE else (", ".join(held) or "neither family")
    size = _size_words([by[f]["size"] for f in FAMILY_NAMES])
    paper = by[FAMILY_NAMES[0]]["paper"]
    return (
        f"  - {claim}: {tag} direction (holds in {where}), {size} "
        f"({' / '.join(ours)}{unit} against the paper's {paper:g} %)"
    )


def table4_finding(counts: dict[str, Any]) -> str:
    """The identification's finding in one sentence, from its counts
    (``figures/identify.json``, :func:`repro.paper.report.identify.counts`)."""
    n, k = counts["single_steps"], counts["best_possible"]
    t4 = counts["table4"]
    head = (
        f"no reading of {counts['readings']:,} ({counts['behaviours']} distinct behaviours) "
        f"gives all {n} single steps of Table 4 a probability above zero (the best gives "
        f"{k}), so Table 4 is a trajectory of none of them"
        if counts["zero_likelihood_everywhere"]
        else f"{counts['readings_at_best']} readings give all {n} single steps a probability "
        "above zero"
    )
    return (
        f"{head}; and it disagrees with the text in {t4['inconsistencies']} ways "
        f"({t4['rows']} rows against s_sum = {t4['s_sum']}, repeated rows the text says "
        "are absent, ...)."
    )


def _untrapped_line(verdicts: Sequence[Verdict]) -> str:
    """Where the path claims' advantage comes from: their reduction under the defaults
    among the pairs where neither planner was trapped, against the reduction where both
    solved."""
    parts, pairs, shrinks = [], [], []
    for _key, claim, _what, field_ in CLAIMS:
        if field_ is None:
            continue
        cells = {
            v["family"]: v
            for v in cells_of(verdicts, claim)
            if v["reading_name"] == DEFAULT_READING
        }
        ests = [cells[f]["untrapped"]["estimate"] for f in FAMILY_NAMES]
        parts.append(f"{claim} {' / '.join('–' if e is None else f'{e:+.0f}' for e in ests)} %")
        pairs = [cells[f]["untrapped"]["n_pairs"] for f in FAMILY_NAMES]
        for f, e in zip(FAMILY_NAMES, ests, strict=True):
            whole = cells[f]["conditional"]["estimate"]
            if e is not None and whole:
                shrinks.append(e < 0.5 * whole)
    where = (
        "most of the path claims' advantage comes from the baseline's detours after a trap"
        if shrinks and all(shrinks)
        else "set them against the reductions where both solved"
    )
    return (
        "  - where neither planner is trapped: "
        + ", ".join(parts)
        + f" ({' / '.join(map(str, pairs))} pairs): {where}"
    )


def abstract(verdicts: Sequence[Verdict], table4: str | None = None) -> list[str]:
    """The abstract's lines (at most 15), ``table4`` the identification's finding."""
    n_fam = len(FAMILY_NAMES)
    L = [
        "## Abstract",
        "",
        "We rerun the paper's improved APF planner and the commonly used APF+RRT method on "
        "the PUMA560 in a headless PyBullet world. Each published number is judged over "
        f"{len(SEED_STUDY)} seeds under every plausible reading of what the paper leaves "
        f"open, and the five claims of Sec. 5.3 on {n_fam} × {MULTIVERSE_SCENARIOS} "
        f"generated scenarios × {len(MULTIVERSE_SEEDS)} seeds, every failed run counted and "
        "the tests Holm-corrected. [Re]: reproduced; [¬Re]: not.",
        "",
        _published_line(verdicts, "5.1"),
        _published_line(verdicts, "5.2"),
    ]
    if table4:
        L.append(f"- **{NOT_RE} Table 4**: {table4}")
    phrases = [
        _claim_phrase(verdicts, key, claim, field_ is not None)
        for key, claim, _what, field_ in CLAIMS
    ]
    L.append(f"- **Sec. 5.3** under the defaults ({' / '.join(FAMILY_NAMES)}):")
    L += phrases
    L.append(_untrapped_line(verdicts))
    reversed_ = distinct([v for c in CLAIMS for v in cells_of(verdicts, c[1])])
    rev = sorted({v["reading_name"] for v in reversed_ if v["verdict"] == REVERSED})
    if rev:
        L.append(
            "- **Reversed** (the baseline better, significantly) under: "
            + ", ".join(rev)
            + "; Sec. 5.3 below names each claim and family."
        )
    why = []
    for r in ABLATIONS:
        cells = [
            v
            for v in verdicts
            if v["section"] == "5.3" and v["kind"] == "ablation" and v["reading_name"] == r.name
        ]
        earns = by_claim(cells, HOLDS)
        if earns:
            why.append(f"the {r.name} (Sec. {r.section}) earns {', '.join(earns)}")
    quiet = [
        f"the {r.name}"
        for r in ABLATIONS
        if not any(
            v["section"] == "5.3"
            and v["kind"] == "ablation"
            and v["reading_name"] == r.name
            and v["verdict"] in (HOLDS, REVERSED)
            for v in verdicts
        )
    ]
    text = "; ".join(why) or "no mechanism earns a claim"
    if quiet:
        text += f"; no effect of {', '.join(quiet)} is shown"
    L.append(f"- **Why**, from the ablations: {text}.")
    return L + [""]
