"""The verdicts as Markdown, read from ``figures/verdicts.json``: REPORT.md's verdict
section and the README's "What we find" block (between :data:`BEGIN` and :data:`END`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...atomic import write_text_atomic
from ..config import FAMILY_NAMES
from .draw import claim_stem
from .judge import CLAIMS, HOLDS, REPRODUCED, Verdict
from .runs import DEFAULT_READING, READINGS, SCENARIOS_PER_FAMILY, SEED_STUDY

BEGIN = "<!-- verdicts:begin (written by repro report from figures/verdicts.json) -->"
END = "<!-- verdicts:end -->"


def _num(x: float, metric: str) -> str:
    if "s_sum" in metric and "reduction" not in metric:
        return f"{x:.0f}"
    return f"{x:.4f}" if abs(x) < 20 else f"{x:.1f}"


def published_rows(verdicts: Sequence[Verdict]) -> list[str]:
    """The table of Sec. 5.1's and 5.2's published numbers against our distributions."""
    L = [
        "| section | what | paper | ours: median [central 95 %] or share [Wilson 95 %] "
        "| the paper's percentile among ours | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for v in verdicts:
        if v["section"] not in ("5.1", "5.2"):
            continue
        lo, hi = v["ci"]
        if v["percentile"] is None:  # a yes/no outcome
            paper = "yes" if v["paper"] else "no"
            ours = f"{v['estimate']:.0%} [{lo:.0%}, {hi:.0%}]"
            pct = "–"
        else:
            m = v["metric"]
            paper = _num(v["paper"], m)
            ours = f"{_num(v['estimate'], m)} [{_num(lo, m)}, {_num(hi, m)}]"
            pct = f"{v['percentile']:.0f}"
        L.append(
            f"| {v['section']} | {v['metric']} | {paper} | {ours} | {pct} | **{v['verdict']}** |"
        )
    return L


def _claim_cells(verdicts: Sequence[Verdict], claim: str) -> dict[tuple[str, str], Verdict]:
    return {
        (v["family"], v["reading_name"]): v
        for v in verdicts
        if v["section"] == "5.3" and v["claim"] == claim
    }


def claim_summary(verdicts: Sequence[Verdict], claim: str) -> str:
    """"holds in k of n readings" for one claim, per family, and which readings decide it."""
    cells = _claim_cells(verdicts, claim)
    held = [k for k, v in cells.items() if v["verdict"] == HOLDS]
    per = ", ".join(
        f"{fam} {sum(f == fam for f, _ in held)}/{len(READINGS)}" for fam in FAMILY_NAMES
    )
    text = f"holds in {len(held)} of {len(cells)} readings ({per})"
    majority = len(held) * 2 > len(cells)
    exceptions = sorted(k for k, v in cells.items() if (v["verdict"] == HOLDS) != majority)
    if exceptions:
        which = "; ".join(f"{r} on {f}" for f, r in exceptions)
        text += f"; {'not shown or reversed' if majority else 'holds'} under: {which}"
    return text


def claim_table(verdicts: Sequence[Verdict], claim: str) -> list[str]:
    """One claim's effect, interval and verdict per reading and family."""
    cells = _claim_cells(verdicts, claim)
    L = [
        "| reading | " + " | ".join(FAMILY_NAMES) + " |",
        "|---" * (1 + len(FAMILY_NAMES)) + "|",
    ]
    for r in READINGS:
        row = []
        for fam in FAMILY_NAMES:
            v = cells[(fam, r.name)]
            lo, hi = v["ci"]
            dropped = f", {v['n_dropped']} dropped" if v.get("n_dropped") else ""
            row.append(
                f"{v['estimate']:+.1f} [{lo:+.1f}, {hi:+.1f}] **{v['verdict']}** "
                f"(n = {v['n_scenarios']}{dropped})"
            )
        name = f"**{r.name}**" if r.name == DEFAULT_READING else r.name
        L.append(f"| {name} | " + " | ".join(row) + " |")
    return L


def report_section(verdicts: Sequence[Verdict]) -> list[str]:
    """REPORT.md's section "Verdicts"."""
    n = len(SEED_STUDY)
    L = [
        "## Verdicts: over seeds, readings and scenarios",
        "",
        "Every verdict of this report, from `figures/verdicts.json` (written by the same run; "
        "the rules are in `repro/paper/verdicts/judge.py`). A published number is "
        f"**reproduced** when it lies within the central 95 % of our {n} seeded runs of its "
        "scenario (a yes/no outcome: when at least 2.5 % of our runs share it). A claim of "
        "Sec. 5.3 **holds** on a family under a reading when the 95 % cluster-bootstrap "
        "interval of its effect over the family's scenarios (the scenario the unit, the two "
        "planners paired by scenario) lies above zero; **reversed** below zero; **not "
        "shown** otherwise.",
        "",
        f"### Sec. 5.1 and 5.2 over {n} seeds",
        "",
    ]
    L += published_rows(verdicts)
    L += [
        "",
        "![Sec. 5.1 over seeds](figures/seeds_5.1.png)",
        "![Sec. 5.2 over seeds](figures/seeds_5.2.png)",
        "",
        f"### Sec. 5.3's claims under {len(READINGS)} readings on "
        f"{SCENARIOS_PER_FAMILY} scenarios of each family",
        "",
        f"The readings: {', '.join(r.name for r in READINGS)} (`repro/paper/verdicts/runs.py`; "
        "the baseline shares a reading of the selection rule or of b, and keeps its defaults "
        "under a reading of the improved planner's own mechanisms). Scenarios: "
        f"`scenarios/verdicts/FAMILY/`, {SCENARIOS_PER_FAMILY} per family with one to four "
        "balls, one seed each. Extreme points and failures are percentage points of the "
        "baseline's rate above the improved planner's (a failure counts as trapped, the "
        "paper's rule); steps, angle and distance are the mean relative reduction over the "
        "scenarios of two or more balls that both planners solved (n; the others dropped).",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        head = f"**{claim}** (paper: {_paper(verdicts, claim)}): "
        L += [head + claim_summary(verdicts, claim) + ".", ""]
        L += claim_table(verdicts, claim)
        L += ["", f"![{claim}](figures/{claim_stem(claim)}.png)", ""]
    return L


def _paper(verdicts: Sequence[Verdict], claim: str) -> str:
    v = next(v for v in verdicts if v.get("claim") == claim)
    return f"{v['paper']:g} %"


def _subject(v: Verdict) -> str:
    """A published verdict's subject: ``s_sum``, ``any jump-out``, ..."""
    return v["claim"].split(": ", 1)[-1].replace(f"Sec. {v['section']}'s published ", "")


def readme_block(verdicts: Sequence[Verdict]) -> list[str]:
    """The README's "What we find": the verdicts in a few lines, from the same file."""
    pub = [v for v in verdicts if v["section"] in ("5.1", "5.2")]
    L = [
        BEGIN,
        f"From `make reproduce` (`figures/verdicts.json`; the rules and every interval in "
        f"`REPORT.md`). Published numbers against our {len(SEED_STUDY)} seeded runs:",
        "",
    ]
    for section in ("5.1", "5.2"):
        mine = [v for v in pub if v["section"] == section]
        ok = [_subject(v) for v in mine if v["verdict"] == REPRODUCED]
        bad = [_subject(v) for v in mine if v["verdict"] != REPRODUCED]
        L.append(
            f"- Sec. {section}: reproduced: {', '.join(ok) or 'nothing'}; not reproduced: "
            f"{', '.join(bad) or 'nothing'}."
        )
    L += [
        "",
        f"Sec. 5.3's claims on {SCENARIOS_PER_FAMILY} scenarios of each family, under "
        f"{len(READINGS)} readings of what the paper leaves open:",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        L.append(f"- {claim}: {claim_summary(verdicts, claim)}.")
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
