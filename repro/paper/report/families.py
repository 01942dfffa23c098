"""REPORT.md: the paper's claims of Sec. 5.3 on each generated scenario family, and the
families' features beside the two published scenarios (:mod:`repro.scenarios.features`)."""

from __future__ import annotations

import numpy as np

from ...planners.registry import PAPER_PLANNERS
from ...runs.record import Record
from ...scenarios.families import FAMILIES, TABLE_FAMILY
from ...scenarios.features import Features, features
from ...scenarios.load import load_scenario
from ...studies.stats import t_interval, wilson
from ..config import FAMILY_NAMES, PAPER_SCENARIOS, SEEDS, TABLES, PaperConfig, scenario_name
from .sections import headline_rows

CLAIMS = (
    ("extreme", "fewer extreme points"),
    ("failure", "fewer failures"),
    ("steps", "fewer steps"),
    ("angle", "smaller angle change"),
    ("distance", "shorter end distance"),
)


def family_features(c: PaperConfig, family: str) -> list[Features]:
    """The features of the table scenarios of ``family``."""
    return [features(load_scenario(s)) for t in TABLES for s in c.table_scenarios(t, family)]


def _spread(values: list[float], digits: int) -> str:
    lo, med, hi = np.min(values), np.median(values), np.max(values)
    return f"{lo:.{digits}f} – {hi:.{digits}f} ({med:.{digits}f})"


def feature_table(c: PaperConfig) -> list[str]:
    """Each feature for Sec. 5.1, Sec. 5.2 and every family (min – max (median))."""
    published = [features(load_scenario(s)) for s in PAPER_SCENARIOS]
    fams = {f: family_features(c, f) for f in FAMILY_NAMES}
    rows = (
        ("start-goal length, m", lambda f: [f.length], 3),
        ("ball radius, m", lambda f: list(f.radius), 3),
        ("closest approach of the line / radius", lambda f: list(f.ratio), 2),
        ("where along the line (0 start, 1 goal)", lambda f: list(f.along), 2),
        ("goal to the nearest influence zone, m", lambda f: [f.goal_gap], 3),
    )
    head = "| feature | Sec. 5.1 | Sec. 5.2 | " + " | ".join(fams) + " |"
    L = [head, "|---" * (3 + len(fams)) + "|"]
    for label, get, d in rows:
        pub = [", ".join(f"{v:.{d}f}" for v in get(f)) for f in published]
        ours = [_spread([v for f in fs for v in get(f)], d) for fs in fams.values()]
        L.append(f"| {label} | " + " | ".join(pub + ours) + " |")
    thr = [f"{f.through}/{len(f.ratio)}" for f in published]
    for fs in fams.values():
        n, k, m = sum(len(f.ratio) for f in fs), sum(f.through for f in fs), len(fs)
        thr.append(f"{k}/{n} balls, in {sum(f.through > 0 for f in fs)}/{m} scenarios")
    return L + ["| balls the straight line passes through | " + " | ".join(thr) + " |"]


def family_runs(
    c: PaperConfig, results: list[Record], family: str, planner: str, tables=TABLES
) -> list[Record]:
    """One planner's runs (default selection rule) on a family's table scenarios."""
    names = {
        scenario_name(t, i, family)
        for t in tables
        for i in range(1, len(c.table_scenarios(t, family)) + 1)
    }
    return [
        r
        for r in results
        if r.scenario in names and r.planner == planner and r.selection == "min_force"
    ]


def _rate(k: int, n: int) -> str:
    p, lo, hi = wilson(k, n)
    return f"{k}/{n} = {p:.0%} [{lo:.0%}, {hi:.0%}]"


def _compare(better: tuple[int, int], worse: tuple[int, int]) -> str:
    """Whether rate ``better`` (k, n) lies below ``worse`` with Wilson intervals apart."""
    _, lo_b, hi_b = wilson(*better)
    _, lo_w, hi_w = wilson(*worse)
    if hi_b < lo_w:
        return "holds"
    if hi_w < lo_b:
        return "reversed"
    return "not resolved (intervals overlap)"


def claims_table(c: PaperConfig, results: list[Record]) -> tuple[list[str], dict]:
    """Success and trapped rates per family and planner, and each claim's verdict."""
    L = [
        "| family | planner | "
        + " | ".join(f"success, Table {t}" for t in TABLES)
        + " | success, all | extreme point met or failed, all |",
        "|---" * (4 + len(TABLES)) + "|",
    ]
    verdicts: dict[str, dict[str, str]] = {}
    for fam in FAMILY_NAMES:
        counts = {}
        for p in PAPER_PLANNERS:
            rs = family_runs(c, results, fam, p)
            ok = sum(r.success for r in rs)
            trapped = sum((not r.success) or bool(r.extreme_points) for r in rs)
            counts[p] = (len(rs) - ok, trapped, len(rs))
            per = [family_runs(c, results, fam, p, (t,)) for t in TABLES]
            cells = [_rate(sum(r.success for r in x), len(x)) for x in per]
            cells += [_rate(ok, len(rs)), _rate(trapped, len(rs))]
            L.append(f"| {fam} | {p} | " + " | ".join(cells) + " |")
        (fi, ei, n), (fb, eb, _) = counts["improved"], counts["baseline"]
        v = {"failure": _compare((fi, n), (fb, n)), "extreme": _compare((ei, n), (eb, n))}
        _, _, by_seed = headline_rows(c, results, fam)
        for key, _label in CLAIMS[2:]:
            vals = [h[key] for h in by_seed if np.isfinite(h[key])]
            m, lo, hi = t_interval(vals)
            v[key] = "holds" if lo > 0 else ("reversed" if hi < 0 else "not resolved")
            v[key + "_text"] = f"{m:.1f} % [{lo:.1f}, {hi:.1f}]"
        verdicts[fam] = v
    return L, verdicts


def families_section(c: PaperConfig, results: list[Record]) -> list[str]:
    """The section: features, rates, the claims on each family and how they depend on it."""
    m = sum(len(c.table_scenarios(t)) for t in TABLES)  # scenarios per family
    n = len(SEEDS) * m
    L = [
        "## The paper's claims on two scenario families",
        "",
        "The paper never gives the scenarios of Tables 5–7. Two generated families stand in "
        "for them (`repro/scenarios/families.py`; neither selects a scenario by any planner's "
        "outcome): " + "; ".join(f"**{k}**: {f.summary}" for k, f in FAMILIES.items()) + ". "
        f"Tables 5–7 above come from `{TABLE_FAMILY}`. Their planner-independent features "
        f"beside the two published scenarios (min – max (median) over the {m} scenarios of "
        "each family):",
        "",
    ]
    L += feature_table(c)
    rates, verdicts = claims_table(c, results)
    L += ["", f"Both methods on each family's {m} scenarios × {len(SEEDS)} seeds ({n} runs):", ""]
    L += rates
    L += [
        "",
        "The claims of Sec. 5.3 on each family: the rates above, compared by their Wilson "
        "intervals, and the three path reductions over the runs of two or more obstacles "
        "where both succeed (the headline formula, mean over seeds with its 95 % t interval):",
        "",
        "| claim | " + " | ".join(FAMILY_NAMES) + " |",
        "|---" * (1 + len(FAMILY_NAMES)) + "|",
    ]
    for key, label in CLAIMS:
        cells = []
        for fam in FAMILY_NAMES:
            v = verdicts[fam]
            cells.append(v[key] + (f": {v[key + '_text']}" if key + "_text" in v else ""))
        L.append(f"| {label} | " + " | ".join(cells) + " |")
    return L + [
        "",
        _dependence(verdicts),
        f"The verdicts hold for these {m} scenarios of each family: the runs of one scenario "
        "share its geometry (a scenario that traps one seed tends to trap them all), so "
        "the intervals, which count runs as independent, are optimistic about the family "
        "as a whole.",
        "",
    ]


def _dependence(verdicts: dict[str, dict[str, str]]) -> str:
    same = [label for key, label in CLAIMS if len({v[key] for v in verdicts.values()}) == 1]
    differ = [label for key, label in CLAIMS if label not in same]
    if not differ:
        return "Every claim gets the same verdict on both families: it does not depend on them."
    return (
        f"The verdict depends on the family for: {', '.join(differ)}; it is the same on both "
        f"for: {', '.join(same) if same else 'none'}."
    )
