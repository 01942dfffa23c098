"""The verdicts as Markdown, read from ``figures/verdicts.json``: REPORT.md's abstract and
verdict sections and the README's "What we find" block (between :data:`BEGIN` and
:data:`END`), assembled from :mod:`.tables`."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...atomic import write_text_atomic
from .. import data as paper
from ..config import FAMILY_NAMES
from ..headline import trapped
from .draw import claim_stem
from .judge import ALPHA, CLAIMS, HOLDS, MOSTLY_FAILED, REPRODUCED, REVERSED, WITHIN, Verdict
from .runs import (
    ABLATIONS,
    BEST_READINGS,
    DEFAULT_READING,
    MULTIVERSE_SCENARIOS,
    MULTIVERSE_SEEDS,
    SEED_STUDY,
)
from .tables import (
    ablation_matrix,
    any_readings,
    by_claim,
    cells_of,
    claim_summary,
    claim_table,
    composite_parts,
    contradictions,
    directions,
    is_sum,
    joint_readings,
    paper_value,
    published_groups,
    published_only,
    published_rows,
    reading_matrix,
    reading_names,
    reading_order,
    slack_note,
    subject,
    which,
)

PLAIN = {
    "s_sum": "the steps (s_sum)",
    "dtheta_sum": "the joint-angle change (Δθ_sum)",
    "dx_sum": "the end distance (ΔX_sum)",
    "any jump-out": "whether a jump-out occurs",
}
"""The published numbers in the paper's reader's words."""


def plain(what: str) -> str:
    """A published number's subject in words (:data:`PLAIN`)."""
    return PLAIN.get(what, f"the {what}")


BEGIN = "<!-- verdicts:begin (written by repro report from figures/verdicts.json) -->"
END = "<!-- verdicts:end -->"


def rules_section(verdicts: Sequence[Verdict]) -> list[str]:
    """REPORT.md's "How the verdicts are judged"."""
    n = len(SEED_STUDY)
    tests = [v for v in verdicts if v["section"] == "5.3"]
    rule = tests[0]["adjustment"] if tests else ""
    n_pub = len(reading_names(verdicts))
    return [
        "## How the verdicts are judged",
        "",
        "Every verdict of this report comes from `figures/verdicts.json`, written by the same "
        "run; the rules in full are in `repro/paper/verdicts/judge.py`.",
        "",
        f"- **A published number** of Sec. 5.1 or 5.2 is judged under each of {n_pub} "
        f"readings of what the paper leaves open, over {n} seeds each. It is **reproduced** "
        "when the paper's value, widened by its printed precision (± 0.5 step, ± 0.00005 "
        "rad or m), overlaps the central 95 % of our successful runs, and at most "
        f"{MOSTLY_FAILED:.0%} of the runs failed. A published outcome (a jump-out or none, "
        "the jump-outs at steps 21 and 24) is shared by a run that succeeds with exactly it, "
        "as the paper's run does; it is reproduced when at least 2.5 % of our runs share it, "
        "with the same failure rule. Calibrate's best is fitted to Sec. 5.1's sums and Table "
        "4's rows: its Sec. 5.1 verdicts are in-sample.",
        f"- **A claim of Sec. 5.3** is judged on {MULTIVERSE_SCENARIOS} generated scenarios "
        f"of each family, each planned at {len(MULTIVERSE_SEEDS)} seeds by both planners, "
        "paired by scenario and seed, under every reading and the two that best fit the "
        "paper's own runs (calibrate's and identify's; the baseline shares the part of a "
        "reading it reads); the scenario is the unit, and every interval is a 95 % "
        "bootstrap over scenarios, each resampled with its seeds. Rates keep every run: a "
        "failed run counts as trapped for the extreme-point claim. The path claims' primary "
        "estimate is the paper's own estimand, the mean relative reduction over the pairs "
        "both planners solved, with the pairs it drops (a selection on the planners' "
        "outcome). Beside it, labelled, the *composite* paired score over every run "
        "(P(better) − P(worse), −1 to +1, a failed run worse than any solved one), a "
        "composite of success and path quality, split into what the pairs one planner "
        "failed and the pairs both solved contribute; and the reduction where *neither* "
        "planner was *trapped*, a selection on the outcome again, so suggestive only.",
        f"- **Many tests, corrected.** Each claim's test is the sign test over scenarios; "
        f"its p is adjusted by {rule}. Comparisons whose values are identical on a claim "
        "(readings or ablations) are one test and are listed together. A claim **holds** "
        f"when the interval lies above zero and the adjusted p is at most {ALPHA:g}; "
        "**reversed** when it lies below zero with the same p; otherwise **not shown**.",
        "- **Size beside direction, against the paper's own uncertainty.** The paper's "
        "figures come from 18 scenarios with one run each (7 both-solved pairs for the path "
        "claims); resampling its Tables 5–7 gives each figure an interval. Our estimate is "
        "compatible with the paper's when |z| ≤ 1.96, z = (ours − paper) / √(se_ours² + "
        "se_paper²); otherwise the paper's size is larger (we find less) or smaller (we find "
        "more). The printed path figures do not follow exactly from the paper's own tables: "
        + paper_figures_text(tests)
        + ".",
        "",
    ]


def paper_figures_text(tests: Sequence[Verdict]) -> str:
    """The paper's printed figures against the same figures recomputed from its tables,
    with their resampled intervals."""
    out = []
    for _key, claim, _what, _field in CLAIMS:
        v = next((t for t in tests if t["claim"] == claim and t.get("paper") is not None), None)
        if v is None:
            continue
        lo, hi = v["paper_ci"]
        out.append(
            f"{claim} printed {v['paper']:g} %, recomputed {v['paper_recomputed']:.2f} % "
            f"[{lo:.1f}, {hi:.1f}]"
        )
    return "; ".join(out)


def published_section(verdicts: Sequence[Verdict], section: str) -> list[str]:
    """Sec. ``section``'s published numbers under every reading, the defaults in detail,
    and the seed study's figure."""
    n = len(SEED_STUDY)
    paper = "none" if section == "5.1" else "at steps 21 and 24"
    L = [
        f"### Over {n} seeds under every reading",
        "",
        "✓ reproduced, ✗ not; pNN is the paper's value's percentile among our successful "
        "runs (a run within the printed precision counts as a tie); *all three* is the joint "
        "verdict on the three sums; the last column is the share of our runs with the "
        f"paper's jump-outs ({paper}). Readings whose runs are identical share a row.",
        "",
    ]
    L += reading_matrix(verdicts, (section,))
    note = contradictions(verdicts, section)
    L += ["", note] if note else []
    L += ["", "The defaults in detail:", ""]
    L += published_rows(verdicts, DEFAULT_READING, (section,))
    L += slack_note(verdicts, (section,))
    return L + ["", f"![Sec. {section} over seeds](figures/seeds_{section}.png)", ""]


def claims_section(verdicts: Sequence[Verdict]) -> list[str]:
    """Sec. 5.3's claims under every reading, then the ablations."""
    names = reading_order(verdicts)
    L = [
        f"### The claims over {MULTIVERSE_SCENARIOS} scenarios per family and "
        f"{len(MULTIVERSE_SEEDS)} seeds, under {len(names)} readings",
        "",
        f"The readings: {', '.join(names)} (`repro/paper/verdicts/runs.py`; the baseline "
        "shares a reading of the selection rule, of b or of the Eq. 17 step, and keeps its "
        "defaults under a reading of the improved planner's own mechanisms; the last two "
        "are the readings that best fit the paper's own runs). Scenarios: the first "
        f"{MULTIVERSE_SCENARIOS} of `scenarios/verdicts/FAMILY/` (one to four balls), "
        f"{len(MULTIVERSE_SEEDS)} seeds each.",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        head = f"**{claim}** (paper: {paper_value(verdicts, claim)}): "
        L += [head + claim_summary(verdicts, claim) + ".", ""]
        L += claim_table(verdicts, claim)
        L += ["", f"![{claim}](figures/{claim_stem(claim)}.png)", ""]
    L += [
        "### Ablations: which mechanism earns what",
        "",
        "Each of the four mechanisms of Sec. 4.2 switched off alone in the improved planner, "
        "and the variable ρ0 the baseline shares switched off in the baseline; each planner "
        "with the mechanism is judged against itself without it, on the same scenarios and "
        "seeds, with the same estimands, test and correction. A mechanism **earns** a claim "
        "when the planner with it is better (the claim's verdict holds), **costs** it when "
        "worse; – when not shown. Rates in percentage points, path claims as the reduction "
        "where both solved (the paper's estimand), with the composite score's two parts: "
        "what the mechanism earns through failures and through the paths both solved.",
        "",
    ]
    L += ablation_matrix(verdicts)
    L += [""]
    for _key, claim, _what, _field in CLAIMS:
        L += [f"**{claim}**, the mechanisms one by one:", ""]
        L += claim_table(verdicts, claim, "ablation")
        L += [""]
    return L


def plain_sentences(verdicts: Sequence[Verdict]) -> list[str]:
    """Three plain sentences that open "What we find", from the same file: what
    reproduces, what holds in direction and in size, and where the advantage comes from."""
    pub = published_only(verdicts)
    got = []
    for section in ("5.1", "5.2"):
        mine = [v for v in pub if v["section"] == section and v["reading_name"] == DEFAULT_READING]
        ok = [plain(subject(v)) for v in mine if v["verdict"] == REPRODUCED and is_sum(v)]
        got.append(f"{', '.join(ok) or 'none'} of Sec. {section}'s")
    joint = [r for sec in ("5.1", "5.2") for r in joint_readings(verdicts, sec)]
    first = f"**What reproduces:** under the defaults, {' and '.join(got)} published sums; " + (
        "no reading reproduces all three sums of either section."
        if not joint
        else f"all three sums of a section under {', '.join(dict.fromkeys(joint))}."
    )
    claims = [c for _k, c, _w, _f in CLAIMS]

    def both(name: str) -> list[str]:
        return [
            c for c in claims if directions(verdicts, c, (name,)).endswith("holds in both families")
        ]

    held = both(DEFAULT_READING)
    best = [f"{len(both(n))} under {n}" for n in BEST_READINGS]
    sizes = [
        c
        for c in claims
        if all(
            v["size"] == WITHIN
            for v in cells_of(verdicts, c)
            if v["reading_name"] == DEFAULT_READING
        )
    ]
    second = (
        f"**What holds:** {len(held)} of Sec. 5.3's {len(claims)} claims hold in both "
        "families under the literal smallest-|F| rule, the defaults; of the readings that "
        f"best fit the paper's own runs, {' and '.join(best)}. Under the defaults the size is "
        f"compatible with the paper's own uncertainty for {len(sizes)} of {len(claims)} "
        f"({', '.join(sizes) or 'none'})."
    )
    cells = {
        v["family"]: v
        for v in cells_of(verdicts, CLAIMS[0][1])
        if v["reading_name"] == DEFAULT_READING and "one_ball_trapped" in v
    }
    third = ""
    if len(cells) == len(FAMILY_NAMES):
        shares = " / ".join(f"{cells[f]['one_ball_trapped']['against']:.0%}" for f in FAMILY_NAMES)
        table5 = paper.TABLES[5]
        theirs = sum(trapped(b) for _, b in table5)
        third = (
            f"**Where the advantage comes from:** the literal rule's baseline is trapped in "
            f"{shares} of our one-ball runs ({' / '.join(FAMILY_NAMES)}), the paper's Table 5 "
            f"baseline in {theirs} of its {len(table5)}; under the defaults the improved planner "
            "is trapped less often by "
            + " / ".join(f"{cells[f]['estimate']:+.0f}" for f in FAMILY_NAMES)
            + " points (REPORT.md, Sec. 5.3)."
        )
    return [x for x in (first, second, third) if x]


def readme_block(verdicts: Sequence[Verdict]) -> list[str]:
    """The README's "What we find": three plain sentences, then the verdicts in a few
    lines, from the same file."""
    pub = published_only(verdicts)
    n_read = len(reading_names(verdicts))
    L = [
        BEGIN,
        *(x for s in plain_sentences(verdicts) for x in (s, "")),
        f"From `make reproduce` (`figures/verdicts.json`; the rules and every interval in "
        f"`REPORT.md`). Sec. 5.1 and 5.2's published numbers against {len(SEED_STUDY)} "
        f"seeded runs under each of {n_read} readings of what the paper leaves open "
        "(reproduced: within our central 95 %, at its printed precision):",
        "",
    ]
    for section in ("5.1", "5.2"):
        groups = published_groups(verdicts, (section,))
        firsts = {g[0] for g in groups}
        mine = [v for v in pub if v["section"] == section and v["reading_name"] == DEFAULT_READING]
        ok = [plain(subject(v)) for v in mine if v["verdict"] == REPRODUCED]
        subjects = dict.fromkeys(subject(v) for v in pub if v["section"] == section)
        some = [
            f"{plain(s)} "
            + which([r for r in any_readings(verdicts, section, s) if r in firsts], section=section)
            for s in subjects
        ]
        joint = [r for r in joint_readings(verdicts, section) if r in firsts]
        L.append(
            f"- Sec. {section}, under the defaults: {', '.join(ok) or 'nothing'} reproduced. "
            f"Over its {len(groups)} distinct readings: {'; '.join(some)}; all three sums at "
            f"once {which(joint, section=section)}."
        )
    against = [t for t in (contradictions(verdicts, sec) for sec in ("5.1", "5.2")) if t]
    if against:
        L += ["", " ".join(against)]
    names = reading_order(verdicts)
    L += [
        "",
        f"Sec. 5.3's claims on {MULTIVERSE_SCENARIOS} scenarios of each family x "
        f"{len(MULTIVERSE_SEEDS)} seeds, under {len(names)} readings, every run counted, "
        "the path claims on the paper's own estimand (the runs both planners solved) and "
        "the tests Holm-corrected. The defaults use the literal smallest-|F| rule; the "
        "readings that best fit the paper's own runs use Eq. 17's:",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        L.append(
            f"- {claim}: {directions(verdicts, claim, (DEFAULT_READING, *BEST_READINGS))}. "
            f"Over all readings: {claim_summary(verdicts, claim)}."
        )
    L += [
        "",
        "Which mechanism earns what (each switched off alone, its planner against itself; "
        "path claims where both solved):",
        "",
    ]
    for r in ABLATIONS:
        cells = [
            v
            for v in verdicts
            if v["section"] == "5.3" and v["kind"] == "ablation" and v["reading_name"] == r.name
        ]
        earns, costs = by_claim(cells, HOLDS), by_claim(cells, REVERSED)
        parts = composite_parts(cells)
        L.append(
            f"- {r.name} (Sec. {r.section}, {r.planner}): earns "
            f"{', '.join(earns) or 'nothing shown'}; costs {', '.join(costs) or 'nothing shown'}"
            + (f"; {parts}" if parts else "")
            + "."
        )
    return L + ["", END]


def update_readme(readme: Path, verdicts: Sequence[Verdict]) -> Path | None:
    """Replace the block between :data:`BEGIN` and :data:`END` of ``readme`` (None when
    there is no README there, or it has no block)."""
    if not readme.is_file():
        return None
    text = readme.read_text(encoding="utf-8")
    if BEGIN not in text or END not in text:
        return None
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = head + "\n".join(readme_block(verdicts)) + tail
    if new != text:
        write_text_atomic(readme, new)
    return readme
