"""The verdicts' Markdown tables and phrases, read from ``figures/verdicts.json``: the
published numbers under every reading, the claims of Sec. 5.3 per reading and family, the
ablations, and the summaries REPORT.md's abstract and the README's block are made of.
Every number and every list of names here is computed from that file."""

from __future__ import annotations

from collections.abc import Sequence

from ..config import FAMILY_NAMES
from .judge import (
    ABOVE,
    BELOW,
    CLAIMS,
    HOLDS,
    NOT_SHOWN,
    REPRODUCED,
    REVERSED,
    WITHIN,
    Verdict,
)
from .runs import ABLATIONS, CALIBRATED, DEFAULT_READING

SIZE_WORDS = {
    WITHIN: "size compatible",
    ABOVE: "the paper's size larger",
    BELOW: "the paper's size smaller",
}
"""Our size against the paper's, both with their uncertainty (``size``)."""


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
    an extreme point in most runs (the paper: none); for 5.2, those under which a run
    succeeds with exactly the paper's jump-outs, and those whose runs have them and fail
    ("" when there is nothing to say)."""
    pub = [v for v in published_only(verdicts) if not is_sum(v) and v["section"] == section]
    if section == "5.1":
        trapped = [
            f"{v['reading_name']} ({v['share_with']:.0%}"
            + (f", {v['failure_share']:.0%} fail)" if v["failure_share"] else ")")
            for v in pub
            if v["share_with"] > 0.5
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
    failed = [
        f"{v['reading_name']} ({v['share_with']:.0%})"
        for v in at
        if v["share_with"] and not v["share_as_paper"]
    ]
    steps = at[0]["claim"].removeprefix("Sec. 5.2: jump-outs at steps ")
    text = (
        f"Succeed with exactly Sec. 5.2's jump-outs at steps {steps}, as the paper's run "
        "does, in any run: " + (", ".join(hits) if hits else "no reading")
    )
    if failed:
        text += f"; runs with them that all fail: {', '.join(failed)}"
    return text + f"; under the other readings none of {at[0]['n_seeds']} runs has them."


def published_rows(
    verdicts: Sequence[Verdict], reading: str = DEFAULT_READING, sections=("5.1", "5.2")
) -> list[str]:
    """The table of the published numbers of ``sections`` against our distributions
    under one reading."""
    L = [
        "| section | what | paper | ours: median [central 95 %] or share of runs as the "
        "paper [Wilson 95 %] "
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
    reading named, how our size compares with the paper's, and the defaults' estimate."""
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
    lo, hi = cells[0]["paper_ci"]
    text += (
        f". Size against the paper's {cells[0]['paper']:g} % [{lo:.0f}, {hi:.0f}] (its own "
        f"scenarios resampled): compatible in {sizes.count(WITHIN)}, the paper's larger "
        f"(we find less) in {sizes.count(ABOVE)}, smaller (we find more) in "
        f"{sizes.count(BELOW)}"
    )
    defaults = [v for v in cells if v["reading_name"] == DEFAULT_READING]
    if defaults:
        parts = [f"{interval(v['estimate'], v['ci'], '+.0f')} on {v['family']}" for v in defaults]
        unit = "% where both solved" if is_path(defaults[0]) else "points"
        text += f"; under the defaults we find {' and '.join(parts)} ({unit})"
    return text


def is_path(v: Verdict) -> bool:
    """A path claim's verdict (its primary estimate the both-solved reduction)."""
    return "composite" in v


def interval(est: float | None, ci: Sequence[float], fmt: str) -> str:
    if missing(est) or missing(ci[0]):
        return "–"
    return f"{est:{fmt}} [{ci[0]:{fmt}}, {ci[1]:{fmt}}]"


def composite_text(v: Verdict) -> str:
    """A path claim's failure-aware composite and its two parts, in words."""
    c = v["composite"]
    one, both = c["parts"]["one failed"], c["parts"]["both solved"]
    return (
        f"composite score {interval(c['estimate'], c['ci'], '+.2f')}: "
        f"{signed(one['estimate'])} from pairs one failed, {signed(both['estimate'])} from "
        "pairs both solved"
    )


def reading_order(verdicts: Sequence[Verdict], kind: str = "reading") -> list[str]:
    """The comparisons of ``kind`` in the file, in its order: the readings of
    :data:`~.runs.READINGS` and the best-fitting ones (or the ablations)."""
    return list(
        dict.fromkeys(
            v["reading_name"] for v in verdicts if v["section"] == "5.3" and v["kind"] == kind
        )
    )


def claim_table(verdicts: Sequence[Verdict], claim: str, kind: str = "reading") -> list[str]:
    """One claim's effect, interval, adjusted p and verdict per reading (or ablation) and
    family; for the path claims the composite with its parts and the untrapped reduction
    beside it."""
    cells = {(v["family"], v["reading_name"]): v for v in cells_of(verdicts, claim, kind)}
    path = any(is_path(v) for v in cells.values())
    L = [
        "| "
        + ("reading" if kind == "reading" else "mechanism switched off")
        + " | "
        + " | ".join(FAMILY_NAMES)
        + " |",
        "|---" * (1 + len(FAMILY_NAMES)) + "|",
    ]
    ablations = {r.name: r for r in ABLATIONS}
    for name in reading_order(verdicts, kind):
        row = []
        for fam in FAMILY_NAMES:
            v = cells[(fam, name)]
            fmt = "+.1f"
            cell = (
                f"{interval(v['estimate'], v['ci'], fmt)}{' %' if path else ''} "
                f"**{v['verdict']}** (p_adj {v['p_adjusted']:.2g}"
                + (f"; {v['n_pairs']} pairs, {v['n_dropped']} dropped)" if path else ")")
            )
            if path:
                u = v["untrapped"]
                cell += (
                    f"; {composite_text(v)}; neither trapped (suggestive) "
                    f"{interval(u['estimate'], u['ci'], '+.1f')} % ({u['n_scenarios']} "
                    f"scenarios, {u['n_pairs']} pairs)"
                )
            if v["size"]:
                cell += f"; {SIZE_WORDS[v['size']]} (z {v['size_z']:+.1f})"
            if len(v["distinct_readings"]) > 1 and kind == "reading":
                others = [n for n in v["distinct_readings"] if n != name]
                cell += f"; same runs as {', '.join(others)}"
            row.append(cell)
        if kind == "reading":
            label = name
        else:
            r = ablations[name]
            label = f"{r.name} (Sec. {r.section}, {r.planner})"
        label = f"**{label}**" if label == DEFAULT_READING else label
        L.append(f"| {label} | " + " | ".join(row) + " |")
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
                mark = {HOLDS: "**earns it**", REVERSED: "**costs it**"}.get(v["verdict"], "–")
                est = "–" if missing(v["estimate"]) else f"{v['estimate']:+.1f}"
                cell = f"{est}{' %' if field_ else ''} {mark}"
                if field_:
                    parts = v["composite"]["parts"]
                    cell += (
                        f" (composite {signed(v['composite']['estimate'])}: "
                        f"{signed(parts['one failed']['estimate'])} failures, "
                        f"{signed(parts['both solved']['estimate'])} both solved)"
                    )
                row.append(cell)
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


def which(names: Sequence[str], most: int = 3, section: str = "") -> str:
    """ "under a, b" for a few readings, "under k readings" for more, "under no reading";
    on Sec. 5.1, calibrate's best is marked in-sample (it is fitted to 5.1's sums)."""
    if not names:
        return "under no reading"
    if len(names) > most:
        inside = " (one of them calibrate's best, in-sample)" if CALIBRATED in names else ""
        return f"under {len(names)} readings" + (inside if section == "5.1" else "")
    return f"under {', '.join(in_sample(n, section) for n in names)}"


def in_sample(name: str, section: str) -> str:
    """``name``, marked when its verdict on ``section`` is in-sample: calibrate's best is
    fitted to Sec. 5.1's sums (and Table 4's rows), so its Sec. 5.1 verdicts are."""
    return f"{name} (in-sample)" if name == CALIBRATED and section == "5.1" else name


def where_holds(cells: dict[str, Verdict]) -> str:
    """Where one reading's claim holds, from its verdict per family: "holds in both
    families", "holds on head-on, not shown on paper-like", "not shown in either", ..."""
    by: dict[str, list[str]] = {}
    for f in FAMILY_NAMES:
        by.setdefault(cells[f]["verdict"], []).append(f)
    if len(by) == 1:
        (verdict,) = by
        return f"{verdict} in both families" if verdict != NOT_SHOWN else "not shown in either"
    return ", ".join(f"{verdict} on {' and '.join(fams)}" for verdict, fams in by.items())


def directions(verdicts: Sequence[Verdict], claim: str, names: Sequence[str]) -> str:
    """``claim``'s direction under each of ``names`` (those judged), as "a: holds in both
    families; b: not shown in either"."""
    readings: dict[str, dict[str, Verdict]] = {}
    for v in cells_of(verdicts, claim):
        readings.setdefault(v["reading_name"], {})[v["family"]] = v
    return "; ".join(f"{n}: {where_holds(readings[n])}" for n in names if n in readings)


def composite_parts(cells: Sequence[Verdict]) -> str:
    """The ranges, over ``cells``' path claims, of the composite score's two parts."""
    paths = [v for v in cells if is_path(v)]
    if not paths:
        return ""
    fail = [v["composite"]["parts"]["one failed"]["estimate"] for v in paths]
    both = [v["composite"]["parts"]["both solved"]["estimate"] for v in paths]
    return (
        f"its composite path scores take {signed(min(fail))} to {signed(max(fail))} from "
        f"failures and {signed(min(both))} to {signed(max(both))} from the paths both solved"
    )


def signed(x: float, digits: int = 2) -> str:
    """``x`` with its sign, rounded to ``digits`` decimals, a rounded zero as 0."""
    r = round(x, digits) + 0.0
    return f"{r:.{digits}f}" if r == 0 else f"{r:+.{digits}f}"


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
