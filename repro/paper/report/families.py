"""REPORT.md: the paper's claims of Sec. 5.3 on each generated scenario family, and the
families' features beside the two published scenarios (:mod:`repro.scenarios.features`)."""

from __future__ import annotations

import numpy as np

from ...planners.catalogue import PAPER_PLANNERS
from ...runs.record import Record
from ...scenarios.families import FAMILIES, TABLE_FAMILY
from ...scenarios.features import Features, features
from ...scenarios.load import load_scenario
from ..config import FAMILY_NAMES, PAPER_SCENARIOS, SEEDS, TABLES, PaperConfig, scenario_name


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
    return f"{k}/{n} = {k / n:.0%}" if n else "–"


def rates_table(c: PaperConfig, results: list[Record]) -> list[str]:
    """Success and trapped rates per family and planner on the table scenarios (a
    description of these runs; the verdicts are judged on 100 scenarios per family)."""
    L = [
        "| family | planner | "
        + " | ".join(f"success, Table {t}" for t in TABLES)
        + " | success, all | extreme point met or failed, all |",
        "|---" * (4 + len(TABLES)) + "|",
    ]
    for fam in FAMILY_NAMES:
        for p in PAPER_PLANNERS:
            rs = family_runs(c, results, fam, p)
            ok = sum(r.success for r in rs)
            trapped = sum((not r.success) or bool(r.extreme_points) for r in rs)
            per = [family_runs(c, results, fam, p, (t,)) for t in TABLES]
            cells = [_rate(sum(r.success for r in x), len(x)) for x in per]
            cells += [_rate(ok, len(rs)), _rate(trapped, len(rs))]
            L.append(f"| {fam} | {p} | " + " | ".join(cells) + " |")
    return L


def families_section(c: PaperConfig, results: list[Record]) -> list[str]:
    """The section: the families' features beside the published scenarios, and both
    planners' rates on their table scenarios."""
    m = sum(len(c.table_scenarios(t)) for t in TABLES)  # scenarios per family
    n = len(SEEDS) * m
    L = [
        "## The two scenario families",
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
    L += ["", f"Both methods on each family's {m} table scenarios × {len(SEEDS)} seeds ({n} runs):", ""]
    L += rates_table(c, results)
    return L + [
        "",
        f"These {m} scenarios per family describe the tables; the claims of Sec. 5.3 are "
        "judged in the Verdicts section on 100 further scenarios of each family, the "
        "scenario the unit and the planners paired by scenario.",
        "",
    ]
