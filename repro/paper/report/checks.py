"""REPORT.md's "How to check each claim": one row per claim of the paper, the command that
regenerates its evidence and the work that command does (plans, seeds, scenarios).

The work is counted from the same task lists the commands plan, so the table is
deterministic and REPORT.md stays byte-identical from run to run; what the work cost on the
machine that ran it (time, disk, CPU) goes to ``figures/resources.md``, which each ``repro
reproduce`` rewrites (:mod:`repro.paper.resources`)."""

from __future__ import annotations

from ..calibrate import FIT_SCENARIOS, SEEDS, readings
from ..config import FAMILY_NAMES, PAPER_SCENARIOS, TABLES, PaperConfig
from ..verdicts.runs import (
    ARMS,
    MULTIVERSE_SCENARIOS,
    MULTIVERSE_SEEDS,
    PUBLISHED_READINGS,
    SEED_STUDY,
)


def how_to_check(c: PaperConfig, n_report: int, n_identify: int) -> list[str]:
    """The table, for ``n_report`` report plans and ``n_identify`` identified readings."""
    n_pub = len(PUBLISHED_READINGS) + 2  # with the calibration's and identification's best
    per_table = len(c.table_tasks(TABLES[0]))
    multiverse = len(FAMILY_NAMES) * MULTIVERSE_SCENARIOS * len(MULTIVERSE_SEEDS) * len(ARMS)
    fit = len(readings()) * len(FIT_SCENARIOS) * len(SEEDS)
    rows = [
        (
            "Sec. 5.1 and 5.2, seed 0 (Figs. 2-5)",
            "`repro figures fig02 fig03 fig04 fig05`",
            f"{len(PAPER_SCENARIOS)} plans on PyBullet",
        ),
        (
            "Sec. 5.1 and 5.2's sums and jump-outs over seeds and readings",
            "`repro reproduce verdicts`",
            f"{n_pub} readings x {len(SEED_STUDY)} seeds x {len(PAPER_SCENARIOS)} scenarios = "
            f"{n_pub * len(SEED_STUDY) * len(PAPER_SCENARIOS):,} plans (analytic backend), "
            "after the calibration's fit (below)",
        ),
        (
            "Table 4, and which readings can take its steps",
            "`repro identify`",
            f"{n_identify:,} readings scored on Table 4's transitions, the most likely "
            "planned forward",
        ),
        (
            "Tables 5-7 (Figs. 6-14), seed 0",
            "`repro tables table5 table6 table7`",
            f"{len(TABLES)} x {per_table} = {len(TABLES) * per_table} plans on PyBullet",
        ),
        (
            "Sec. 5.3's five claims, and the ablations of Sec. 4.2's mechanisms",
            "`repro reproduce verdicts`",
            f"{len(FAMILY_NAMES)} families x {MULTIVERSE_SCENARIOS} scenarios x "
            f"{len(MULTIVERSE_SEEDS)} seeds x {len(ARMS)} planner settings = "
            f"{multiverse:,} plans (analytic backend)",
        ),
        (
            "The open choices fitted to the published runs",
            "`repro calibrate`",
            f"{len(readings())} readings x {len(FIT_SCENARIOS)} scenarios x {len(SEEDS)} "
            f"seeds = {fit:,} plans, and the held-out tables for the best",
        ),
        (
            "Everything above and this report",
            "`make reproduce`",
            f"every plan above (shared plans once), {n_report:,} for the report's own "
            "sections among them",
        ),
    ]
    L = [
        "## How to check each claim",
        "",
        "Each command regenerates the evidence of its row from scratch in an empty results "
        "folder, or reads it from the cache (`results/`); every plan is deterministic, so the "
        "same command gives the same bytes. What the last `make reproduce` cost on its "
        "machine (time per target, disk, CPU) is in "
        "[`figures/resources.md`](figures/resources.md).",
        "",
        "| claim | command | work |",
        "|---|---|---|",
    ]
    L += [f"| {a} | {b} | {w} |" for a, b, w in rows]
    return L + [""]
