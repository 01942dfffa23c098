"""REPORT.md's abstract: what was reproduced and what was not, in a few lines, read from
``figures/verdicts.json`` (and the identification's finding, given as a sentence).

Each claim gets a ReScience-style tag: ``[Re]`` reproduced, ``[¬Re]`` not; a Sec. 5.3
claim gets one for its direction and one for its size, under the defaults, in both
families."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .. import data as paper
from ..config import FAMILY_NAMES
from ..headline import trapped
from .judge import ABOVE, BELOW, CLAIMS, HOLDS, REPRODUCED, REVERSED, WITHIN, Verdict
from .runs import (
    ABLATIONS,
    BEST_READINGS,
    DEFAULT_READING,
    MULTIVERSE_SCENARIOS,
    MULTIVERSE_SEEDS,
    SEED_STUDY,
)
from .tables import (
    by_claim,
    cells_of,
    distinct,
    published_groups,
    published_only,
    subject,
    where_holds,
)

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


def _size_words(cells: list[Verdict]) -> str:
    """Our size against the paper's, both uncertain, per family (``size`` and ``size_z``)."""
    sizes = [v["size"] for v in cells]
    z = " / ".join("–" if v["size_z"] is None else f"{v['size_z']:+.1f}" for v in cells)
    if all(s == WITHIN for s in sizes):
        return f"{RE} size (compatible, z {z})"
    words = {BELOW: "we find more", ABOVE: "we find less", WITHIN: "compatible", None: "–"}
    if len(set(sizes)) == 1:
        return f"{NOT_RE} size: {words[sizes[0]]} (z {z})"
    return (
        f"{NOT_RE} size: "
        + ", ".join(f"{words[v['size']]} on {v['family']}" for v in cells)
        + f" (z {z})"
    )


def _claim_phrase(verdicts: Sequence[Verdict], key: str, claim: str, path: bool) -> str:
    """One claim: its direction under the literal rule (the defaults) and under the best
    readings, its size against the paper's own uncertainty."""
    readings: dict[str, dict[str, Verdict]] = {}
    for v in cells_of(verdicts, claim):
        readings.setdefault(v["reading_name"], {})[v["family"]] = v
    by = readings[DEFAULT_READING]
    held = [f for f in FAMILY_NAMES if by[f]["verdict"] == HOLDS]
    tag = RE if len(held) == len(FAMILY_NAMES) else NOT_RE
    best = [n for n in BEST_READINGS if n in readings]
    under = "; ".join(f"{n}: {where_holds(readings[n])}" for n in best)
    ours = " / ".join(f"{by[f]['estimate']:+.0f}" for f in FAMILY_NAMES)
    unit = " % where both solved" if path else " points"
    first = by[FAMILY_NAMES[0]]
    lo, hi = first["paper_ci"]
    recomputed = first["paper_recomputed"]
    off = abs(recomputed - first["paper"]) > 5e-3
    again = f"; {recomputed:.2f} from its own tables" if off else ""
    return (
        f"  - {claim}: {tag} direction under the literal rule ({where_holds(by)})"
        + (f"; under the readings that best fit the paper's runs, {under}" if under else "")
        + f"; {_size_words([by[f] for f in FAMILY_NAMES])}: {ours}{unit} against the paper's "
        f"{first['paper']:g} % ({lo:.0f} to {hi:.0f} over its own scenarios resampled{again})"
    )


def _cause_line(verdicts: Sequence[Verdict]) -> str:
    """Why the literal rule's baseline loses so often: how often it is trapped with one
    ball, against the paper's own Table 5 baseline."""
    cells = {
        v["family"]: v
        for v in cells_of(verdicts, CLAIMS[0][1])
        if v["reading_name"] == DEFAULT_READING and "one_ball_trapped" in v
    }
    if len(cells) != len(FAMILY_NAMES):
        return ""
    shares = " / ".join(f"{cells[f]['one_ball_trapped']['against']:.0%}" for f in FAMILY_NAMES)
    table5 = paper.TABLES[5]
    theirs = sum(trapped(b) for _, b in table5)
    return (
        f"  - a likely cause: the literal rule's baseline is trapped in {shares} of our "
        f"one-ball runs, the paper's Table 5 baseline in {theirs} of its {len(table5)} "
        "one-obstacle scenarios"
    )


def table4_finding(counts: dict[str, Any]) -> str:
    """The identification's finding in one sentence, from its counts
    (``figures/identify.json``, :func:`repro.paper.report.identify.counts`)."""
    n, k = counts["single_steps"], counts["best_possible"]
    t4 = counts["table4"]
    vt = counts["readings_with_virtual_target"]
    head = (
        f"within the class searched, no reading of {counts['readings']:,} "
        f"({counts['behaviours']} distinct behaviours) gives all {n} single steps of Table 4 "
        f"a probability above zero (the best gives {k}), so Table 4 is a trajectory of none "
        f"of them (for the {vt:,} readings with the virtual target a zero is 0 of "
        f"{counts['draws']} draws: a probability below about {counts['zero_bound']:.3f})"
        if counts["zero_likelihood_everywhere"]
        else f"{counts['readings_at_best']} readings give all {n} single steps a probability "
        "above zero"
    )
    more = t4.get("inferences", 0)
    return (
        f"{head}; and it disagrees with the text in {t4['inconsistencies']} ways "
        f"({t4['rows']} rows against s_sum = {t4['s_sum']}, repeated rows the text says "
        "are absent, ...)"
        + (f", and under our lattice model of the walk in {more} more (inferences)" if more else "")
        + "."
    )


def _untrapped_line(verdicts: Sequence[Verdict]) -> str:
    """The path claims' reduction under the defaults among the pairs where neither planner
    was trapped: a selection on an outcome of the planners, so suggestive only, with its
    scenarios and pairs."""
    parts, pairs, clusters = [], [], []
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
        clusters = [cells[f]["untrapped"]["n_scenarios"] for f in FAMILY_NAMES]
    return (
        "  - suggestive only (a selection on the planners' outcome): where neither planner "
        "is trapped, "
        + ", ".join(parts)
        + f" ({' / '.join(map(str, clusters))} scenarios, {' / '.join(map(str, pairs))} pairs)"
    )


def abstract(verdicts: Sequence[Verdict], table4: str | None = None) -> list[str]:
    """The abstract's lines (at most 15), ``table4`` the identification's finding."""
    n_fam = len(FAMILY_NAMES)
    n_pub = len({v["reading_name"] for v in published_only(verdicts)})
    n_claim = len({v["reading_name"] for v in cells_of(verdicts, CLAIMS[0][1])})
    L = [
        "## Abstract",
        "",
        "We rerun the paper's improved APF planner and the commonly used APF+RRT method on "
        "the PUMA560 in a headless PyBullet world. Each published number is judged over "
        f"{len(SEED_STUDY)} seeds under each of {n_pub} readings of what the paper leaves "
        "open (those we found plausible, and the two that best fit its own runs), and the "
        f"five claims of Sec. 5.3 under {n_claim} of them on {n_fam} × {MULTIVERSE_SCENARIOS} "
        f"generated scenarios × {len(MULTIVERSE_SEEDS)} seeds, every failed run counted in "
        "the rates, the path claims over the runs both planners solved as the paper's are, "
        "and the tests Holm-corrected. [Re]: reproduced; [¬Re]: not.",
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
    L.append(
        f"- **Sec. 5.3** ({' / '.join(FAMILY_NAMES)}; the paper's own estimands; size against "
        "the paper's own uncertainty, its 18 scenarios resampled):"
    )
    L += phrases
    cause = _cause_line(verdicts)
    L += [cause] if cause else []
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
    text = "(path claims where both solved) " + text
    if quiet:
        text += f"; no effect of {', '.join(quiet)} is shown"
    L.append(f"- **Why**, from the ablations: {text}.")
    return L + [""]
