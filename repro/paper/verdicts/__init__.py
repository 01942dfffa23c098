"""The reproduction's verdicts, judged over seeds, readings and scenarios, as data.

:mod:`.runs` names the runs (Sec. 5.1 and 5.2 over 100 seeds under every reading; Sec.
5.3's claims and the ablations on the multiverse of scenarios and seeds), :mod:`.judge`
turns their records into verdicts (the rules are in its docstring), :mod:`.draw` writes
``figures/verdicts.json`` and the figures, and :mod:`.render` the Markdown that REPORT.md
and the README's "What we find" show, read back from that file.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from ...runs.record import Record
from ...runs.task import Task
from ..config import FAMILY_NAMES, PAPER_SCENARIOS, PaperConfig
from .draw import draw_verdict_figures, read_verdicts, write_verdicts
from .judge import Verdict, adjust, claim_verdicts, published
from .runs import (
    ARMS,
    CALIBRATED,
    COMPARISONS,
    IDENTIFIED,
    MULTIVERSE_SEEDS,
    PUBLISHED_READINGS,
    SEED_STUDY,
    Arm,
    Reading,
    arms_of,
    best_comparisons,
    ensure_verdict_scenarios,
    multiverse_layout,
    multiverse_tasks,
    seed_tasks,
    verdict_tasks,
)

Named = tuple[str, dict[str, Any]]
"""A reading by name: (name, the improved planner's overrides)."""


def verdict_size(c: PaperConfig) -> int:
    """How many records :func:`~.runs.verdict_tasks` has (without building its tasks)."""
    return len(PAPER_SCENARIOS) * len(SEED_STUDY) * len(PUBLISHED_READINGS) + len(
        multiverse_layout(c)
    )


def best_readings(calibrated: dict[str, Any], identified: dict[str, Any]) -> list[Named]:
    """The best readings of ``repro calibrate`` (its best fit) and of ``repro identify``
    (its most likely reading that can be planned), as :func:`judge` takes them."""
    return [(CALIBRATED, dict(calibrated)), (IDENTIFIED, dict(identified))]


def published_verdicts(readings: Sequence[Named], records: Sequence[Record]) -> list[Verdict]:
    """Sec. 5.1's and 5.2's verdicts under each reading, from the records of
    :func:`~.runs.seed_tasks` for ``readings`` (in its order)."""
    n = len(SEED_STUDY)
    if len(records) != len(readings) * len(PAPER_SCENARIOS) * n:
        raise ValueError(f"{len(records)} seed records for {len(readings)} readings")
    out, i = [], 0
    for name, over in readings:
        for scenario in PAPER_SCENARIOS:
            section = scenario.removeprefix("paper-")
            out += published(section, records[i : i + n], name, over)
            i += n
    return out


def multiverse_verdicts(
    c: PaperConfig,
    runs: Sequence[Record],
    comparisons: Sequence[Reading] = COMPARISONS,
    arms: Sequence[Arm] = ARMS,
) -> list[Verdict]:
    """Sec. 5.3's claims under each of ``comparisons`` (default :data:`~.runs.COMPARISONS`)
    on each family, from the records of :func:`~.runs.multiverse_tasks` of ``arms`` (in
    its order)."""
    layout = multiverse_layout(c, arms)
    if len(runs) != len(layout):
        raise ValueError(f"{len(runs)} multiverse records for {len(layout)} runs")
    cells: dict[tuple, Record] = {}
    scenarios: dict[str, list[int]] = {}
    for (family, i, _path, seed, arm), rec in zip(layout, runs, strict=True):
        cells[(family, i, seed, arm)] = rec
        if i not in scenarios.setdefault(family, []):
            scenarios[family].append(i)
    out = []
    for comparison in comparisons:
        judged, against = comparison.arms
        for family in FAMILY_NAMES:
            clusters = []
            for i in scenarios[family]:
                pairs = [
                    (cells[(family, i, s, judged)], cells[(family, i, s, against)])
                    for s in MULTIVERSE_SEEDS
                ]
                clusters.append((int(pairs[0][0].tags["balls"]), pairs))
            out += claim_verdicts(family, comparison, clusters)
    return out


def judge(
    c: PaperConfig, records: Sequence[Record], best: Sequence[Named] = (), best_records=()
) -> list[Verdict]:
    """Every verdict from the records of :func:`~.runs.verdict_tasks` (in its order), and
    of the ``best`` readings' tasks (``best_records``, :func:`best_tasks`' order): their
    seed study, and Sec. 5.3's claims under each of them
    (:func:`~.runs.best_comparisons`), Holm-adjusted with every other Sec. 5.3 test."""
    n = len(PAPER_SCENARIOS) * len(SEED_STUDY) * len(PUBLISHED_READINGS)
    out = published_verdicts(PUBLISHED_READINGS, records[:n])
    claims = multiverse_verdicts(c, records[n:])
    if best:
        k = len(PAPER_SCENARIOS) * len(SEED_STUDY) * len(best)
        out += published_verdicts(best, best_records[:k])
        comparisons = best_comparisons(best)
        claims += multiverse_verdicts(c, best_records[k:], comparisons, arms_of(comparisons))
    return out + adjust(claims)


def best_tasks(c: PaperConfig, best: Sequence[Named]) -> list[Task]:
    """The ``best`` readings' tasks: the seed study's under each, then the multiverse's
    arms of their Sec. 5.3 comparisons (:func:`~.runs.best_comparisons`)."""
    arms = arms_of(best_comparisons(best))
    return seed_tasks(c, tuple(best)) + multiverse_tasks(c, arms)


def write_all(
    c: PaperConfig,
    records: Sequence[Record],
    best: Sequence[Named] = (),
    plan: Callable[[list[Task]], list[Record]] | None = None,
    figures: bool = True,
) -> tuple[list[Verdict], list]:
    """Judge the records of :func:`~.runs.verdict_tasks` (with the ``best`` readings'
    seed study, planned by ``plan``), write ``verdicts.json`` and (with ``figures``) its
    figures into the config's figures folder; returns the verdicts as read back from the
    file (what every rendering shows) and the paths written."""
    best_records = plan(best_tasks(c, best)) if best and plan else []
    path = write_verdicts(c.figures, judge(c, records, best if plan else (), best_records))
    verdicts = read_verdicts(c.figures)
    out = [path]
    if figures:
        n = len(SEED_STUDY)
        seeds = {"5.1": records[:n], "5.2": records[n : 2 * n]}  # the defaults' runs
        out += draw_verdict_figures(c.figures, seeds, verdicts)
    return verdicts, out


__all__ = [
    "best_readings",
    "ensure_verdict_scenarios",
    "judge",
    "verdict_size",
    "verdict_tasks",
    "write_all",
]
