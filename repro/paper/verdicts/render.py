"""The verdicts as Markdown, read from ``figures/verdicts.json``: REPORT.md's abstract and
verdict sections and the README's "What we find" block (between :data:`BEGIN` and
:data:`END`), assembled from :mod:`.tables`."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...atomic import write_text_atomic
from .draw import claim_stem
from .judge import ALPHA, CLAIMS, HOLDS, MOSTLY_FAILED, REPRODUCED, REVERSED, Verdict
from .runs import (
    ABLATIONS,
    DEFAULT_READING,
    MULTIVERSE_SCENARIOS,
    MULTIVERSE_SEEDS,
    READINGS,
    SEED_STUDY,
)
from .tables import (
    ablation_matrix,
    any_readings,
    by_claim,
    claim_summary,
    claim_table,
    contradictions,
    joint_readings,
    paper_value,
    published_groups,
    published_only,
    published_rows,
    reading_matrix,
    reading_names,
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
        f"{MOSTLY_FAILED:.0%} of the runs failed.",
        f"- **A claim of Sec. 5.3** is judged on {MULTIVERSE_SCENARIOS} generated scenarios "
        f"of each family, each planned at {len(MULTIVERSE_SEEDS)} seeds by both planners, "
        "paired by scenario and seed; the scenario is the unit, and every interval is a 95 % "
        "bootstrap over scenarios, each resampled with its seeds. No run is dropped: a "
        "failed run counts as trapped for the extreme-point claim, and as worse than any "
        "solved run for the path claims, whose primary estimate is a paired score "
        "(P(better) − P(worse), from −1 to +1). The paper's own estimand for those, the "
        "mean reduction over the runs both planners solved, stands beside it, labelled "
        "*both solved* with the pairs it drops, and so does the same reduction among pairs "
        "where *neither* planner was *trapped*.",
        f"- **Many tests, corrected.** Each claim's test is the sign test over scenarios; "
        f"its p is adjusted by {rule}. Readings whose runs are identical on a claim are one "
        "test and are listed together. A claim **holds** when the interval lies above zero "
        f"and the adjusted p is at most {ALPHA:g}; **reversed** when it lies below zero with "
        "the same p; otherwise **not shown**.",
        "- **Size beside direction.** Each verdict also says whether the paper's number lies "
        "within our interval of the same estimand, above it or below it (for the path "
        "claims: the both-solved reduction, the paper's estimand).",
        "",
    ]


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
    L = [
        f"### The claims over {MULTIVERSE_SCENARIOS} scenarios per family and "
        f"{len(MULTIVERSE_SEEDS)} seeds, under {len(READINGS)} readings",
        "",
        f"The readings: {', '.join(r.name for r in READINGS)} (`repro/paper/verdicts/runs.py`; "
        "the baseline shares a reading of the selection rule or of b, and keeps its defaults "
        "under a reading of the improved planner's own mechanisms). Scenarios: the first "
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
        "worse; – when not shown. Rates in percentage points, path claims as the paired "
        "score.",
        "",
    ]
    L += ablation_matrix(verdicts)
    L += [""]
    for _key, claim, _what, _field in CLAIMS:
        L += [f"**{claim}**, the mechanisms one by one:", ""]
        L += claim_table(verdicts, claim, "ablation")
        L += [""]
    return L


def readme_block(verdicts: Sequence[Verdict]) -> list[str]:
    """The README's "What we find": the verdicts in a few lines, from the same file."""
    pub = published_only(verdicts)
    n_read = len(reading_names(verdicts))
    L = [
        BEGIN,
        f"From `make reproduce` (`figures/verdicts.json`; the rules and every interval in "
        f"`REPORT.md`). Sec. 5.1 and 5.2's published numbers against {len(SEED_STUDY)} "
        f"seeded runs under each of {n_read} readings of what the paper leaves open "
        "(reproduced: within our central 95 %, at its printed precision):",
        "",
    ]
    groups = published_groups(verdicts)
    firsts = {g[0] for g in groups}
    for section in ("5.1", "5.2"):
        mine = [v for v in pub if v["section"] == section and v["reading_name"] == DEFAULT_READING]
        ok = [plain(subject(v)) for v in mine if v["verdict"] == REPRODUCED]
        subjects = dict.fromkeys(subject(v) for v in pub if v["section"] == section)
        some = [
            f"{plain(s)} {which([r for r in any_readings(verdicts, section, s) if r in firsts])}"
            for s in subjects
        ]
        joint = [r for r in joint_readings(verdicts, section) if r in firsts]
        L.append(
            f"- Sec. {section}, under the defaults: {', '.join(ok) or 'nothing'} reproduced. "
            f"Over the {len(groups)} distinct readings: {'; '.join(some)}; all three sums at "
            f"once {which(joint)}."
        )
    against = [t for t in (contradictions(verdicts, sec) for sec in ("5.1", "5.2")) if t]
    if against:
        L += ["", " ".join(against)]
    L += [
        "",
        f"Sec. 5.3's claims on {MULTIVERSE_SCENARIOS} scenarios of each family x "
        f"{len(MULTIVERSE_SEEDS)} seeds, under {len(READINGS)} readings, every run counted "
        "and the tests Holm-corrected:",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        L.append(f"- {claim}: {claim_summary(verdicts, claim)}.")
    L += [
        "",
        "Which mechanism earns what (each switched off alone, its planner against itself):",
        "",
    ]
    for r in ABLATIONS:
        cells = [
            v
            for v in verdicts
            if v["section"] == "5.3" and v["kind"] == "ablation" and v["reading_name"] == r.name
        ]
        earns, costs = by_claim(cells, HOLDS), by_claim(cells, REVERSED)
        L.append(
            f"- {r.name} (Sec. {r.section}, {r.planner}): earns "
            f"{', '.join(earns) or 'nothing shown'}; costs {', '.join(costs) or 'nothing shown'}."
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
