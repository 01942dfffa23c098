"""The verdicts' Markdown tables and phrases, read from ``figures/verdicts.json``: the
published numbers under every reading, the claims of Sec. 5.3 per reading and family, the
ablations, and the summaries REPORT.md's abstract and the README's block are made of.
Every number and every list of names here is computed from that file."""

from __future__ import annotations

from collections.abc import Sequence

from ..config import FAMILY_NAMES
from .judge import ABOVE, BELOW, CLAIMS, HOLDS, REPRODUCED, REVERSED, WITHIN, Verdict
from .runs import ABLATIONS, DEFAULT_READING, READINGS

SIZE_WORDS = {WITHIN: "within our interval", ABOVE: "above it", BELOW: "below it"}


def _num(x: float | None, metric: str) -> str:
    if missing(x):  # no successful run
        return "–"
    if "s_sum" in metric and "score" not in metric:
        return f"{x:.0f}"
    return f"{x:.4f}" if abs(x) < 20 else f"{x:.1f}"


def published_only(verdicts: Sequence[Verdict]) -> list[Verdict]:
    return [v for v in verdicts if v["section"] in ("5.1", "5.2")]


def reading_names(verdicts: Sequence[Verdict]) -> list[str]:
    return list(dict.fromkeys(v["reading_name"] for v in published_only(verdicts)))


def published_groups(verdicts: Sequence[Verdict], sections=("5.1", "5.2")) -> list[list[str]]:
    """The published readings grouped by identical runs on the scenarios of ``sections``,
    in order."""
    runs: dict[str, list[str]] = {}
    for v in published_only(verdicts):
        if v["section"] not in sections:
            continue
        runs.setdefault(v["reading_name"], [])
        if v["behaviour"] not in runs[v["reading_name"]]:
            runs[v["reading_name"]].append(v["behaviour"])
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, behaviours in runs.items():
        groups.setdefault(tuple(behaviours), []).append(name)
    return list(groups.values())


def contradictions(verdicts: Sequence[Verdict], section: str) -> str:
    """A sentence on the published outcome of ``section``: for 5.1, the readings that meet
    an extreme point in most runs (the paper: none); for 5.2, those under which any run
    meets the jump-outs at the paper's steps ("" when there is nothing to say)."""
    pub = [v for v in published_only(verdicts) if not is_sum(v) and v["section"] == section]
    if section == "5.1":
        trapped = [
            f"{v['reading_name']} ({1 - v['share_as_paper']:.0%}"
            + (f", {v['failure_share']:.0%} fail)" if v["failure_share"] else ")")
            for v in pub
            if v["share_as_paper"] < 0.5
        ]
        if not trapped:
            return ""
        return (
            "Meet an extreme point in most of Sec. 5.1's runs, where the paper has none: "
            + ", ".join(trapped)
            + "."
        )
    at = [v for v in pub if v["claim"].startswith("Sec. 5.2: jump-outs")]
    if not at:
        return ""
    hits = [f"{v['reading_name']} ({v['share_as_paper']:.0%})" for v in at if v["share_as_paper"]]
    steps = at[0]["claim"].removeprefix("Sec. 5.2: jump-outs at steps ")
    return (
        f"Meet Sec. 5.2's jump-outs at steps {steps} in any run: "
        + (", ".join(hits) if hits else "no reading")
        + f"; under the other readings none of {at[0]['n_seeds']} runs does."
    )


def published_rows(
    verdicts: Sequence[Verdict], reading: str = DEFAULT_READING, sections=("5.1", "5.2")
) -> list[str]:
    """The table of the published numbers of ``sections`` against our distributions
    under one reading."""
    L = [
        "| section | what | paper | ours: median [central 95 %] or share [Wilson 95 %] "
        "| the paper's percentile among ours | failed runs | verdict |",
        "|---|---|---|---|---|---|---|",
    ]
    for v in published_only(verdicts):
        if v["reading_name"] != reading or v["section"] not in sections:
            continue
        lo, hi = v["ci"]
        if not is_sum(v):  # a yes/no outcome
            paper = "yes" if v["paper"] else "no"
            ours = f"{v['estimate']:.0%} [{lo:.0%}, {hi:.0%}]"
            pct = "–"
        else:
            m = v["metric"]
            paper = f"{_num(v['paper'], m)} ± {v['tolerance']:g}"
            ours = f"{_num(v['estimate'], m)} [{_num(lo, m)}, {_num(hi, m)}]"
            pct = "–" if missing(v["percentile"]) else f"{v['percentile']:.1f}"
        L.append(
            f"| {v['section']} | {v['metric']} | {paper} | {ours} | {pct} | "
            f"{v['failure_share']:.0%} | **{v['verdict']}** |"
        )
    return L


def missing(x) -> bool:
    """A number the file holds as null (no run to compute it from) or nan."""
    return x is None or x != x


def is_sum(v: Verdict) -> bool:
    return "tolerance" in v


def mark(v: Verdict) -> str:
    ok = "✓" if v["verdict"] == REPRODUCED else "✗"
    if not is_sum(v):  # the share of our runs with the paper's outcome
        return f"{ok} {v['share_as_paper']:.0%}"
    pct = "–" if missing(v["percentile"]) else f"p{v['percentile']:.0f}"
    return f"{ok} {pct}"


def reading_matrix(verdicts: Sequence[Verdict], sections=("5.1", "5.2")) -> list[str]:
    """One row per distinct reading: which published number of ``sections`` it
    reproduces (✓) and where the paper's value lies among our runs (its percentile), the
    joint verdict of the three sums, the failure share and the paper's jump-outs."""
    cols = [("s_sum", "s_sum"), ("dtheta_sum", "Δθ_sum"), ("dx_sum", "ΔX_sum")]
    one = len(sections) == 1
    head = "| reading |"
    for sec in sections:
        pre = "" if one else f"{sec} "
        head += "".join(f" {pre}{c} |" for _, c in cols)
        head += f" {pre}all three | {pre}failed | {pre}jump-outs as the paper |"
    L = [head, "|---" * (1 + len(sections) * (len(cols) + 3)) + "|"]
    pub = published_only(verdicts)
    for names in published_groups(verdicts, sections):
        name = names[0]
        same = f" (same runs: {', '.join(names[1:])})" if len(names) > 1 else ""
        row = f"| {name}{same} |"
        for sec in sections:
            mine = [v for v in pub if v["reading_name"] == name and v["section"] == sec]
            by = {v["claim"]: v for v in mine}
            sums = [by[f"Sec. {sec}'s published {k}"] for k, _ in cols]
            row += "".join(f" {mark(v)} |" for v in sums)
            row += f" **{sums[0]['joint']}** | {sums[0]['failure_share']:.0%} |"
            outcome = [v for v in mine if not is_sum(v)][-1]  # the paper's own
            row += f" {mark(outcome)} |"
        L.append(row)
    return L


def cells_of(verdicts: Sequence[Verdict], claim: str, kind: str = "reading") -> list[Verdict]:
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


def names_of(vs: Sequence[Verdict]) -> str:
    return "; ".join(f"{' = '.join(v['distinct_readings'])} on {v['family']}" for v in vs)


def claim_summary(verdicts: Sequence[Verdict], claim: str) -> str:
    """ "holds in k of n distinct readings" for one claim, per family, every reversed
    reading named, where the paper's size lies, and the defaults' estimate of it."""
    cells = distinct(cells_of(verdicts, claim))
    held = [v for v in cells if v["verdict"] == HOLDS]
    rev = [v for v in cells if v["verdict"] == REVERSED]
    per = ", ".join(
        f"{fam} {sum(v['family'] == fam for v in held)}/{sum(v['family'] == fam for v in cells)}"
        for fam in FAMILY_NAMES
    )
    text = f"holds in {len(held)} of {len(cells)} distinct readings ({per})"
    text += f"; **reversed** under {names_of(rev)}" if rev else "; reversed under none"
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
            parts.append(f"{interval(est, ci, '+.0f')} on {v['family']}")
        unit = "% where both solved" if defaults[0].get("size_basis") == "conditional" else "points"
        text += f"; under the defaults we find {' and '.join(parts)} ({unit})"
    return text


def interval(est: float | None, ci: Sequence[float], fmt: str) -> str:
    if missing(est) or missing(ci[0]):
        return "–"
    return f"{est:{fmt}} [{ci[0]:{fmt}}, {ci[1]:{fmt}}]"


def claim_table(verdicts: Sequence[Verdict], claim: str, kind: str = "reading") -> list[str]:
    """One claim's effect, interval, adjusted p and verdict per reading (or ablation) and
    family; for the path claims the conditional and untrapped reductions beside it."""
    cells = {(v["family"], v["reading_name"]): v for v in cells_of(verdicts, claim, kind)}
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
                f"{interval(v['estimate'], v['ci'], fmt)} **{v['verdict']}** "
                f"(p_adj {v['p_adjusted']:.2g})"
            )
            if path:
                c, u = v["conditional"], v["untrapped"]
                cell += (
                    f"; both solved {interval(c['estimate'], c['ci'], '+.1f')} % "
                    f"(n = {c['n_pairs']}, {c['n_dropped']} dropped); neither trapped "
                    f"{interval(u['estimate'], u['ci'], '+.1f')} % (n = {u['n_pairs']})"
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


def slack_note(verdicts: Sequence[Verdict], sections=("5.1", "5.2")) -> list[str]:
    """Whether the goal tolerance's slack would change a ΔX_sum verdict of ``sections``."""
    rows = [
        v
        for v in published_only(verdicts)
        if "verdict_with_slack" in v and v["section"] in sections
    ]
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


def paper_value(verdicts: Sequence[Verdict], claim: str) -> str:
    v = next(v for v in verdicts if v.get("claim") == claim and v.get("paper") is not None)
    return f"{v['paper']:g} %"


def subject(v: Verdict) -> str:
    """A published verdict's subject: ``s_sum``, ``any jump-out``, ..."""
    return v["claim"].split(": ", 1)[-1].replace(f"Sec. {v['section']}'s published ", "")


def joint_readings(verdicts: Sequence[Verdict], section: str) -> list[str]:
    """The readings under which all three published sums of ``section`` are reproduced."""
    return [
        v["reading_name"]
        for v in published_only(verdicts)
        if v["section"] == section and v["claim"].endswith("s_sum") and v["joint"] == REPRODUCED
    ]


def any_readings(verdicts: Sequence[Verdict], section: str, what: str) -> list[str]:
    """The readings under which the published ``what`` of ``section`` is reproduced."""
    return [
        v["reading_name"]
        for v in published_only(verdicts)
        if v["section"] == section and subject(v) == what and v["verdict"] == REPRODUCED
    ]


def which(names: Sequence[str], most: int = 3) -> str:
    """ "under a, b" for a few readings, "under k readings" for more, "under no reading"."""
    if not names:
        return "under no reading"
    return f"under {', '.join(names)}" if len(names) <= most else f"under {len(names)} readings"


def by_claim(cells: Sequence[Verdict], verdict: str) -> list[str]:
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
