"""The forward check of ``repro identify``: the most likely readings planned on Sec. 5.1 and
5.2 (the improved planner, analytic backend, :data:`SEEDS`) through the one runner, cached,
and what their runs show against the paper: the sums, the distance to each known Table 4 row
(:func:`repro.paper.calibrate.row_residuals`), the jump-out steps, and whether a trap sits
near row 20."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...runs.execute import execute
from ...runs.record import Record
from ...runs.store import ResultDir
from ...runs.task import Task
from .. import data as paper
from ..calibrate import row_residuals, sums_error
from .space import Overrides
from .states import position

SEEDS = tuple(range(10))
BACKEND = "analytic"
SCENARIOS = ("paper-5.1", "paper-5.2")
TRAP_RADIUS = 0.05
"""A jump-out is "near row 20" when the arm was trapped within this of row 20's wrist
centre, m (about four lambda-steps of the wrist)."""


def forward_tasks(readings: list[Overrides]) -> list[Task]:
    """Sec. 5.1 then 5.2 at every seed, for every reading in order."""
    return [
        Task.make(sc, "improved", s, BACKEND, dict(r))
        for r in readings
        for sc in SCENARIOS
        for s in SEEDS
    ]


def plan_forward(
    results: str, workers: int | None, progress: bool, notify: Callable[[], None] | None = None
) -> Callable[[list[Overrides]], dict[Overrides, tuple[list[Record], list[Record]]]]:
    """A planner of the forward check whose plans are cached in ``results``."""

    def run(readings: list[Overrides]) -> dict[Overrides, tuple[list[Record], list[Record]]]:
        tasks = forward_tasks(readings)
        recs = execute(
            tasks, ResultDir(results), workers, progress=progress, desc="identify: forward",
            notify=notify,
        )
        n = len(SEEDS)
        out = {}
        for i, r in enumerate(readings):
            chunk = recs[2 * n * i : 2 * n * (i + 1)]
            out[r] = (chunk[:n], chunk[n:])
        return out

    return run


def trapped_near_row20(rec: Record) -> bool:
    """Whether one of the run's extreme points lies within :data:`TRAP_RADIUS` of row 20."""
    if rec.end_points is None:
        return False
    p20 = position(20)
    pts = np.asarray(rec.end_points)
    return any(
        np.linalg.norm(pts[min(k - 1, len(pts) - 1)] - p20) <= TRAP_RADIUS
        for k in rec.extreme_points
    )


def summary(r51: list[Record], r52: list[Record]) -> dict[str, object]:
    """What the forward runs of one reading show (medians over seeds)."""

    def med(recs: list[Record], key: str) -> float:
        v = [getattr(x, key) for x in recs if x.success]
        return float(np.median(v)) if v else float("nan")

    res = np.array([row_residuals(x) for x in r52])
    return {
        "ok51": sum(x.success for x in r51),
        "ok52": sum(x.success for x in r52),
        "s51": med(r51, "s_sum"),
        "th51": med(r51, "dtheta_sum"),
        "dx51": med(r51, "dx_sum"),
        "s52": med(r52, "s_sum"),
        "th52": med(r52, "dtheta_sum"),
        "dx52": med(r52, "dx_sum"),
        "e51": float(np.median([sums_error(x, paper.SEC51) for x in r51])),
        "rows": np.median(res, axis=0),
        "jumps": [tuple(x.extreme_points) for x in r52],
        "paper_jumps": sum(list(x.extreme_points) == paper.SEC52["extreme_points"] for x in r52),
        "trap20": sum(trapped_near_row20(x) for x in r52),
        "runs": len(r52),
    }
