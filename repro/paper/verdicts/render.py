"""The verdicts as Markdown, read from ``figures/verdicts.json``: REPORT.md's verdict
section and the README's "What we find" block (between :data:`BEGIN` and :data:`END`).
Every number and every list of names here is computed from that file."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...atomic import write_text_atomic
from ..config import FAMILY_NAMES
from .draw import claim_stem
from .judge import (
    ABOVE,
    ALPHA,
    BELOW,
    CLAIMS,
    HOLDS,
    MOSTLY_FAILED,
    REPRODUCED,
    REVERSED,
    WITHIN,
    Verdict,
)
from .runs import (
    ABLATIONS,
    DEFAULT_READING,
    MULTIVERSE_SCENARIOS,
    MULTIVERSE_SEEDS,
    READINGS,
    SEED_STUDY,
)

BEGIN = "<!-- verdicts:begin (written by repro report from figures/verdicts.json) -->"
END = "<!-- verdicts:end -->"
SIZE_WORDS = {WITHIN: "within our interval", ABOVE: "above it", BELOW: "below it"}


def _num(x: float | None, metric: str) -> str:
    if _missing(x):  # no successful run
        return "–"
    if "s_sum" in metric and "score" not in metric:
        return f"{x:.0f}"
    return f"{x:.4f}" if abs(x) < 20 else f"{x:.1f}"


def _published(verdicts: Sequence[Verdict]) -> list[Verdict]:
    return [v for v in verdicts if v["section"] in ("5.1", "5.2")]


def _readings_in_order(verdicts: Sequence[Verdict]) -> list[str]:
    return list(dict.fromkeys(v["reading_name"] for v in _published(verdicts)))


def published_groups(verdicts: Sequence[Verdict]) -> list[list[str]]:
    """The published readings grouped by identical runs on both scenarios, in order."""
    runs: dict[str, list[str]] = {}
    for v in _published(verdicts):
        runs.setdefault(v["reading_name"], [])
        if v["behaviour"] not in runs[v["reading_name"]]:
            runs[v["reading_name"]].append(v["behaviour"])
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, behaviours in runs.items():
        groups.setdefault(tuple(behaviours), []).append(name)
    return list(groups.values())


def contradictions(verdicts: Sequence[Verdict]) -> list[str]:
    """Two sentences on the published outcomes: the readings that meet an extreme point
    in most of Sec. 5.1's runs (the paper: none), and those under which any run meets Sec.
    5.2's jump-outs at the paper's steps."""
    pub = [v for v in _published(verdicts) if not _is_sum(v)]
    trapped = [
        f"{v['reading_name']} ({1 - v['share_as_paper']:.0%}"
        + (f", {v['failure_share']:.0%} fail)" if v["failure_share"] else ")")
        for v in pub
        if v["section"] == "5.1" and v["share_as_paper"] < 0.5
    ]
    at = [v for v in pub if v["section"] == "5.2" and v["claim"].startswith("Sec. 5.2: jump-outs")]
    hits = [f"{v['reading_name']} ({v['share_as_paper']:.0%})" for v in at if v["share_as_paper"]]
    out = []
    if trapped:
        out.append(
            "Meet an extreme point in most of Sec. 5.1's runs, where the paper has none: "
            + ", ".join(trapped)
            + "."
        )
    if at:
        steps = at[0]["claim"].removeprefix("Sec. 5.2: jump-outs at steps ")
        out.append(
            f"Meet Sec. 5.2's jump-outs at steps {steps} in any run: "
            + (", ".join(hits) if hits else "no reading")
            + f"; under the other readings none of {at[0]['n_seeds']} runs does."
        )
    return out


def published_rows(verdicts: Sequence[Verdict], reading: str = DEFAULT_READING) -> list[str]:
    """The table of Sec. 5.1's and 5.2's published numbers against our distributions
    under one reading."""
    L = [
        "| section | what | paper | ours: median [central 95 %] or share [Wilson 95 %] "
        "| the paper's percentile among ours | failed runs | verdict |",
        "|---|---|---|---|---|---|---|",
    ]
    for v in _published(verdicts):
        if v["reading_name"] != reading:
            continue
        lo, hi = v["ci"]
        if not _is_sum(v):  # a yes/no outcome
            paper = "yes" if v["paper"] else "no"
            ours = f"{v['estimate']:.0%} [{lo:.0%}, {hi:.0%}]"
            pct = "–"
        else:
            m = v["metric"]
            paper = f"{_num(v['paper'], m)} ± {v['tolerance']:g}"
            ours = f"{_num(v['estimate'], m)} [{_num(lo, m)}, {_num(hi, m)}]"
            pct = "–" if _missing(v["percentile"]) else f"{v['percentile']:.1f}"
        L.append(
            f"| {v['section']} | {v['metric']} | {paper} | {ours} | {pct} | "
            f"{v['failure_share']:.0%} | **{v['verdict']}** |"
        )
    return L


def _missing(x) -> bool:
    """A number the file holds as null (no run to compute it from) or nan."""
    return x is None or x != x


def _is_sum(v: Verdict) -> bool:
    return "tolerance" in v


def _mark(v: Verdict) -> str:
    ok = "✓" if v["verdict"] == REPRODUCED else "✗"
    if not _is_sum(v):  # the share of our runs with the paper's outcome
        return f"{ok} {v['share_as_paper']:.0%}"
    pct = "–" if _missing(v["percentile"]) else f"p{v['percentile']:.0f}"
    return f"{ok} {pct}"


def reading_matrix(verdicts: Sequence[Verdict]) -> list[str]:
    """One row per reading: which published number it reproduces (✓) and where the
    paper's value lies among our runs (its percentile), the joint verdict of the three
    sums, the failure share and the jump-outs."""
    cols = [
        ("s_sum", "s_sum"),
        ("dtheta_sum", "Δθ"),
        ("dx_sum", "ΔX"),
    ]
    head = "| reading |"
    for sec in ("5.1", "5.2"):
        head += "".join(f" {sec} {c} |" for _, c in cols)
        head += f" {sec} all three | {sec} failed | {sec} jump-outs as the paper |"
    L = [head, "|---" * (1 + 2 * (len(cols) + 3)) + "|"]
    pub = _published(verdicts)
    for names in published_groups(verdicts):
        name = names[0]
        same = f" (same runs: {', '.join(names[1:])})" if len(names) > 1 else ""
        row = f"| {name}{same} |"
        for sec in ("5.1", "5.2"):
            mine = [v for v in pub if v["reading_name"] == name and v["section"] == sec]
            by = {v["claim"]: v for v in mine}
            sums = [by[f"Sec. {sec}'s published {k}"] for k, _ in cols]
            row += "".join(f" {_mark(v)} |" for v in sums)
            row += f" **{sums[0]['joint']}** | {sums[0]['failure_share']:.0%} |"
            outcome = [v for v in mine if not _is_sum(v)][-1]  # the paper's own
            row += f" {_mark(outcome)} |"
        L.append(row)
    return L


def _cells(verdicts: Sequence[Verdict], claim: str, kind: str = "reading") -> list[Verdict]:
    return [
        v for v in verdicts if v["section"] == "5.3" and v["claim"] == claim and v["kind"] == kind
    ]


def distinct(cells: Sequence[Verdict]) -> list[Verdict]:
    """One verdict per distinct test: the first reading of each family's group of
    readings with identical runs on the claim."""
    out, seen = [], set()
    for v in cells:
        if (v["family"], v["behaviour"]) not in seen:
            seen.add((v["family"], v["behaviour"]))
            out.append(v)
    return out


def _names(vs: Sequence[Verdict]) -> str:
    return "; ".join(f"{' = '.join(v['distinct_readings'])} on {v['family']}" for v in vs)


def claim_summary(verdicts: Sequence[Verdict], claim: str) -> str:
    """ "holds in k of n distinct readings" for one claim, per family, every reversed
    reading named, where the paper's size lies, and the defaults' estimate of it."""
    cells = distinct(_cells(verdicts, claim))
    held = [v for v in cells if v["verdict"] == HOLDS]
    rev = [v for v in cells if v["verdict"] == REVERSED]
    per = ", ".join(
        f"{fam} {sum(v['family'] == fam for v in held)}/{sum(v['family'] == fam for v in cells)}"
        for fam in FAMILY_NAMES
    )
    text = f"holds in {len(held)} of {len(cells)} distinct readings ({per})"
    text += f"; **reversed** under {_names(rev)}" if rev else "; reversed under none"
    sizes = [v["size"] for v in cells]
    text += (
        f". Size: the paper's {cells[0]['paper']:g} % lies within our interval in "
        f"{sizes.count(WITHIN)}, above it (we find less) in {sizes.count(ABOVE)}, below it "
        f"(we find more) in {sizes.count(BELOW)}"
    )
    defaults = [v for v in cells if v["reading_name"] == DEFAULT_READING]
    if defaults:
        parts = []
        for v in defaults:
            est, ci = (
                (v["conditional"]["estimate"], v["conditional"]["ci"])
                if v.get("size_basis") == "conditional"
                else (v["estimate"], v["ci"])
            )
            parts.append(f"{_interval(est, ci, '+.0f')} on {v['family']}")
        unit = "% where both solved" if defaults[0].get("size_basis") == "conditional" else "points"
        text += f"; under the defaults we find {' and '.join(parts)} ({unit})"
    return text


def _interval(est: float | None, ci: Sequence[float], fmt: str) -> str:
    if _missing(est) or _missing(ci[0]):
        return "–"
    return f"{est:{fmt}} [{ci[0]:{fmt}}, {ci[1]:{fmt}}]"


def claim_table(verdicts: Sequence[Verdict], claim: str, kind: str = "reading") -> list[str]:
    """One claim's effect, interval, adjusted p and verdict per reading (or ablation) and
    family; for the path claims the conditional and untrapped reductions beside it."""
    cells = {(v["family"], v["reading_name"]): v for v in _cells(verdicts, claim, kind)}
    path = any("conditional" in v for v in cells.values())
    L = [
        "| "
        + ("reading" if kind == "reading" else "mechanism switched off")
        + " | "
        + " | ".join(FAMILY_NAMES)
        + " |",
        "|---" * (1 + len(FAMILY_NAMES)) + "|",
    ]
    for r in READINGS if kind == "reading" else ABLATIONS:
        row = []
        for fam in FAMILY_NAMES:
            v = cells[(fam, r.name)]
            fmt = "+.2f" if path else "+.1f"
            cell = (
                f"{_interval(v['estimate'], v['ci'], fmt)} **{v['verdict']}** "
                f"(p_adj {v['p_adjusted']:.2g})"
            )
            if path:
                c, u = v["conditional"], v["untrapped"]
                cell += (
                    f"; both solved {_interval(c['estimate'], c['ci'], '+.1f')} % "
                    f"(n = {c['n_pairs']}, {c['n_dropped']} dropped); neither trapped "
                    f"{_interval(u['estimate'], u['ci'], '+.1f')} % (n = {u['n_pairs']})"
                )
            if v["size"]:
                cell += f"; paper {SIZE_WORDS[v['size']]}"
            if len(v["distinct_readings"]) > 1 and kind == "reading":
                others = [n for n in v["distinct_readings"] if n != r.name]
                cell += f"; same runs as {', '.join(others)}"
            row.append(cell)
        label = r.name if kind == "reading" else f"{r.name} (Sec. {r.section}, {r.planner})"
        name = f"**{label}**" if label == DEFAULT_READING else label
        L.append(f"| {name} | " + " | ".join(row) + " |")
    return L


def ablation_matrix(verdicts: Sequence[Verdict]) -> list[str]:
    """Which mechanism carries which claim: per ablation and family, each claim's effect
    of the mechanism (the planner with it against the planner without it) and verdict."""
    head = "| mechanism (planner) | family | " + " | ".join(c for _, c, _, _ in CLAIMS) + " |"
    L = [head, "|---" * (2 + len(CLAIMS)) + "|"]
    by = {
        (v["reading_name"], v["family"], v["claim"]): v
        for v in verdicts
        if v["section"] == "5.3" and v["kind"] == "ablation"
    }
    for r in ABLATIONS:
        for fam in FAMILY_NAMES:
            row = []
            for _key, claim, _what, field_ in CLAIMS:
                v = by[(r.name, fam, claim)]
                fmt = "+.2f" if field_ else "+.1f"
                mark = {HOLDS: "**earns it**", REVERSED: "**costs it**"}.get(v["verdict"], "–")
                row.append(f"{v['estimate']:{fmt}} {mark}")
            label = f"{r.name}, Sec. {r.section} ({r.planner})"
            L.append(f"| {label} | {fam} | " + " | ".join(row) + " |")
    return L


def report_section(verdicts: Sequence[Verdict]) -> list[str]:
    """REPORT.md's section "Verdicts"."""
    n = len(SEED_STUDY)
    tests = [v for v in verdicts if v["section"] == "5.3"]
    rule = tests[0]["adjustment"] if tests else ""
    n_pub = len(_readings_in_order(verdicts))
    L = [
        "## Verdicts: over seeds, readings and scenarios",
        "",
        "Every verdict of this report, from `figures/verdicts.json` (written by the same run; "
        "the rules in full are in `repro/paper/verdicts/judge.py`).",
        "",
        f"- **A published number** of Sec. 5.1 or 5.2 is judged under each of {n_pub} "
        f"readings over {n} seeds. It is **reproduced** when the paper's value, widened by "
        "its printed precision (± 0.5 step, ± 0.00005 rad or m), overlaps the central 95 % "
        f"of our successful runs, and at most {MOSTLY_FAILED:.0%} of the runs failed.",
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
        f"### Sec. 5.1 and 5.2 under every reading, {n} seeds each",
        "",
        "✓ reproduced, ✗ not; pNN is the paper's value's percentile among our successful "
        "runs (a run within the printed precision counts as a tie); *all three* is the "
        "joint verdict on the three sums; the jump-out column is the share of our runs with "
        "the paper's outcome (5.1: none; 5.2: at steps 21 and 24).",
        "",
    ]
    L += reading_matrix(verdicts)
    against = contradictions(verdicts)
    if against:
        L += ["", " ".join(against)]
    L += ["", "The defaults in detail:", ""]
    L += published_rows(verdicts)
    L += _slack_note(verdicts)
    L += [
        "",
        "![Sec. 5.1 over seeds](figures/seeds_5.1.png)",
        "![Sec. 5.2 over seeds](figures/seeds_5.2.png)",
        "",
        f"### Sec. 5.3's claims under {len(READINGS)} readings",
        "",
        f"The readings: {', '.join(r.name for r in READINGS)} (`repro/paper/verdicts/runs.py`; "
        "the baseline shares a reading of the selection rule or of b, and keeps its defaults "
        "under a reading of the improved planner's own mechanisms). Scenarios: the first "
        f"{MULTIVERSE_SCENARIOS} of `scenarios/verdicts/FAMILY/` (one to four balls), "
        f"{len(MULTIVERSE_SEEDS)} seeds each.",
        "",
    ]
    for _key, claim, _what, _field in CLAIMS:
        head = f"**{claim}** (paper: {_paper(verdicts, claim)}): "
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


def _slack_note(verdicts: Sequence[Verdict]) -> list[str]:
    rows = [v for v in _published(verdicts) if "verdict_with_slack" in v]
    changed = [v for v in rows if v["verdict_with_slack"] != v["verdict"]]
    if not rows:
        return []
    slack = rows[0]["slack"]
    if not changed:
        return [
            "",
            f"With the goal tolerance's slack (± {slack:g} m: a plan ends anywhere within it "
            "of X_g0) no ΔX_sum verdict changes.",
        ]
    which = "; ".join(f"Sec. {v['section']} under {v['reading_name']}" for v in changed)
    return [
        "",
        f"With the goal tolerance's slack (± {slack:g} m: a plan ends anywhere within it of "
        f"X_g0) ΔX_sum becomes reproduced under: {which}. The verdicts above do not use it.",
    ]


def _paper(verdicts: Sequence[Verdict], claim: str) -> str:
    v = next(v for v in verdicts if v.get("claim") == claim and v.get("paper") is not None)
    return f"{v['paper']:g} %"


def _subject(v: Verdict) -> str:
    """A published verdict's subject: ``s_sum``, ``any jump-out``, ..."""
    return v["claim"].split(": ", 1)[-1].replace(f"Sec. {v['section']}'s published ", "")


def joint_readings(verdicts: Sequence[Verdict], section: str) -> list[str]:
    """The readings under which all three published sums of ``section`` are reproduced."""
    return [
        v["reading_name"]
        for v in _published(verdicts)
        if v["section"] == section and v["claim"].endswith("s_sum") and v["joint"] == REPRODUCED
    ]


def any_readings(verdicts: Sequence[Verdict], section: str, subject: str) -> list[str]:
    """The readings under which the published ``subject`` of ``section`` is reproduced."""
    return [
        v["reading_name"]
        for v in _published(verdicts)
        if v["section"] == section and _subject(v) == subject and v["verdict"] == REPRODUCED
    ]


def _which(names: Sequence[str], most: int = 3) -> str:
    """ "under a, b" for a few readings, "under k readings" for more, "under no reading"."""
    if not names:
        return "under no reading"
    return f"under {', '.join(names)}" if len(names) <= most else f"under {len(names)} readings"


def readme_block(verdicts: Sequence[Verdict]) -> list[str]:
    """The README's "What we find": the verdicts in a few lines, from the same file."""
    pub = _published(verdicts)
    n_read = len(_readings_in_order(verdicts))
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
        ok = [_subject(v) for v in mine if v["verdict"] == REPRODUCED]
        subjects = dict.fromkeys(_subject(v) for v in pub if v["section"] == section)
        some = [
            f"{s} {_which([r for r in any_readings(verdicts, section, s) if r in firsts])}"
            for s in subjects
        ]
        joint = [r for r in joint_readings(verdicts, section) if r in firsts]
        L.append(
            f"- Sec. {section}, under the defaults: {', '.join(ok) or 'nothing'} reproduced. "
            f"Over the {len(groups)} distinct readings: {'; '.join(some)}; all three sums at "
            f"once {_which(joint)}."
        )
    against = contradictions(verdicts)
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
        earns, costs = _by_claim(cells, HOLDS), _by_claim(cells, REVERSED)
        L.append(
            f"- {r.name} (Sec. {r.section}, {r.planner}): earns "
            f"{', '.join(earns) or 'nothing shown'}; costs {', '.join(costs) or 'nothing shown'}."
        )
    return L + ["", END]


def _by_claim(cells: Sequence[Verdict], verdict: str) -> list[str]:
    """The claims with ``verdict`` in ``cells``, in the paper's order, each with the
    families it has it in ("both families" when all)."""
    out = []
    for _key, claim, _what, _field in CLAIMS:
        fams = [
            f
            for f in FAMILY_NAMES
            if any(
                v["claim"] == claim and v["family"] == f and v["verdict"] == verdict for v in cells
            )
        ]
        if fams:
            where = "both families" if len(fams) == len(FAMILY_NAMES) else " and ".join(fams)
            out.append(f"{claim} ({where})")
    return out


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
