"""The reproduction's verdicts, judged over seeds, readings and scenarios, as data.

:mod:`.runs` names the runs (Sec. 5.1 and 5.2 over 100 seeds; Sec. 5.3's claims under
every reading on 100 scenarios of each family), :mod:`.judge` turns their records into
verdicts (the rules are in its docstring), :mod:`.draw` writes ``figures/verdicts.json``
and the figures, and :mod:`.render` the Markdown that REPORT.md and the README's "What we
find" show, read back from that file.
"""

from __future__ import annotations

from collections.abc import Sequence

from ...runs.record import Record
from ..config import FAMILY_NAMES, PaperConfig
from .draw import draw_verdict_figures, read_verdicts, write_verdicts
from .judge import Verdict, claim_verdicts, published
from .runs import (
    READINGS,
    SEED_STUDY,
    ensure_verdict_scenarios,
    multiverse_layout,
    verdict_tasks,
)


def verdict_size(c: PaperConfig) -> int:
    """How many records :func:`~.runs.verdict_tasks` has (without building its tasks)."""
    return 2 * len(SEED_STUDY) + len(multiverse_layout(c))


def judge(c: PaperConfig, records: Sequence[Record]) -> list[Verdict]:
    """Every verdict from the records of :func:`~.runs.verdict_tasks` (in its order)."""
    n = len(SEED_STUDY)
    out = published("5.1", records[:n]) + published("5.2", records[n : 2 * n])
    runs = records[2 * n :]
    layout = multiverse_layout(c)
    if len(runs) != len(layout):
        raise ValueError(f"{len(runs)} multiverse records for {len(layout)} runs")
    cells: dict[tuple[str, str], dict[int, dict[str, Record]]] = {}
    for (family, i, _path, reading, planner), rec in zip(layout, runs, strict=True):
        cells.setdefault((family, reading.name), {}).setdefault(i, {})[planner] = rec
    for family in FAMILY_NAMES:
        for reading in READINGS:
            pairs = [
                (int(d["improved"].tags["balls"]), d["improved"], d["baseline"])
                for _, d in sorted(cells[(family, reading.name)].items())
            ]
            out += claim_verdicts(family, reading, pairs)
    return out


def write_all(
    c: PaperConfig, records: Sequence[Record], figures: bool = True
) -> tuple[list[Verdict], list]:
    """Judge the records of :func:`~.runs.verdict_tasks`, write ``verdicts.json`` and (with
    ``figures``) its figures into the config's figures folder; returns the verdicts as read
    back from the file (what every rendering shows) and the paths written."""
    n = len(SEED_STUDY)
    path = write_verdicts(c.figures, judge(c, records))
    verdicts = read_verdicts(c.figures)
    out = [path]
    if figures:
        seeds = {"5.1": records[:n], "5.2": records[n : 2 * n]}
        out += draw_verdict_figures(c.figures, seeds, verdicts)
    return verdicts, out


__all__ = [
    "ensure_verdict_scenarios",
    "judge",
    "verdict_size",
    "verdict_tasks",
    "write_all",
]
