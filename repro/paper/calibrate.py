"""``repro calibrate``: which readings of the paper's open choices fit what it publishes?

The paper leaves open how step (7) ranks the candidates, from where rho0 = b r is
measured, the virtual target's settings, the goal tolerance, whether the path ends on the
goal, how jump-out steps are recorded and counted, and whether BQGA's move is continuous.
Each is a named planner parameter (:mod:`repro.planners.params`); :data:`GRID` is the full
factorial of the values searched (864 readings; b = 0.3 from the surface joined the grid
after the one-step identification of ``repro identify`` ranked it first).  Every reading
plans Sec. 5.1 and 5.2 with the improved planner at :data:`SEEDS` (analytic backend: its
verdicts are PyBullet's, tested).

Fit (what the ranking uses), on 5.1 and Table 4:
    ``t4_cm``: the RMS distance, cm, between our wrist centre and Table 4's known rows
    (1-3, 19-26, 64, 65; row 66 is the goal with a typo in x, left out): rows 1-26 at the
    same row number of our executed 5.2 path, rows 64-65 the last two points before it
    stopped (:func:`row_points`);
    ``e51``: the mean |relative error| of 5.1's s_sum, Delta-theta_sum, Delta-X_sum, %
    (100 % each for a failed plan);
    ``loss`` = (t4_cm + e51) / 2, the median over seeds.
Held out (reported, never used to rank), for the best :data:`TOP` readings and the defaults:
    ``e52``: the same error for 5.2's sums; the jump-out steps against 21 and 24;
    the lattice structure of Tables 5-7: the share of successful runs of both planners on
    the tables' scenarios (seed 0) whose Delta-theta_sum is a whole multiple of lambda,
    among runs without and with extreme points, against the paper's 18/19 and 10/11.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..planners.applies import read_by
from ..planners.catalogue import PAPER_PLANNERS
from ..planners.lattice_walk import SNAPPED
from ..planners.params import PlannerParams
from ..runs.execute import execute
from ..runs.record import Record
from ..runs.task import Task
from . import data as paper

LAMBDA = PlannerParams().step
GRID: dict[str, list[tuple[str, dict[str, Any]]]] = {
    "selection": [
        ("min_force", {}),
        ("eq17", {"selection": "eq17"}),
        ("potential", {"selection": "potential"}),
    ],
    "influence zone": [
        ("b=1 from surface", {}),
        ("b=0.3 from surface", {"b": 0.3}),
        ("b=0.5 from surface", {"b": 0.5}),
        ("b=2 from surface", {"b": 2.0}),
        ("b=2 from centre", {"b": 2.0, "rho0_from": "centre"}),
        ("b=3 from centre", {"b": 3.0, "rho0_from": "centre"}),
    ],
    "virtual target": [
        ("dynamic", {}),
        ("off (the goal)", {"vt_threshold": 10.0, "vt_max_points": 1000}),
    ],
    "BQGA move": [("continuous", {}), ("on the lattice", {"bqga_quantum": LAMBDA})],
    "goal tolerance": [("0.03 m", {}), ("0.02 m", {"goal_tolerance": 0.02})],
    "goal snap": [("no", {}), ("yes", {"goal_snap": True})],
    "jump-out steps": [
        ("move counted", {}),
        ("repeat and move counted", {"record_repeat": True}),
        ("repeat and move not counted", {"record_repeat": True, "count_jumpouts": False}),
    ],
}
"""Each open choice with the values searched: (label, planner-parameter overrides)."""
SEEDS = (0, 1, 2)
TOP = 10
BACKEND = "analytic"
T4_ROWS = [(k, xyz) for k, xyz in paper.TABLE4 if k != 66]
FIT_SCENARIOS = ("paper-5.1", "paper-5.2")
"""The runs each reading plans, at every seed, in this order."""


@dataclass(frozen=True)
class Reading:
    """One combination of the open choices: a label per choice and the overrides."""

    labels: tuple[str, ...]
    overrides: tuple[tuple[str, Any], ...]

    @property
    def text(self) -> str:
        """The choices that differ from the defaults, or "defaults"."""
        parts = [
            f"{name}: {label}"
            for name, label in zip(GRID, self.labels, strict=True)
            if label != GRID[name][0][0]
        ]
        return "; ".join(parts) or "defaults"


def readings() -> list[Reading]:
    """The full factorial of :data:`GRID`, the defaults first."""
    out = []
    for combo in itertools.product(*GRID.values()):
        over: dict[str, Any] = {}
        for _, o in combo:
            over.update(o)
        out.append(Reading(tuple(lab for lab, _ in combo), tuple(sorted(over.items()))))
    return out


def fit_tasks(rs: list[Reading]) -> list[Task]:
    """Sec. 5.1 and 5.2 for every reading and seed."""
    return [
        Task.make(sc, "improved", s, BACKEND, dict(r.overrides))
        for r in rs
        for sc in FIT_SCENARIOS
        for s in SEEDS
    ]


def fit_size() -> int:
    """How many tasks :func:`fit_tasks` makes for all :func:`readings`."""
    return len(readings()) * len(FIT_SCENARIOS) * len(SEEDS)


def sums_error(rec: Record, ref: dict) -> float:
    """Mean |relative error| of the three sums against ``ref``, % (300/3 when failed)."""
    if not rec.success:
        return 100.0
    keys = ("s_sum", "dtheta_sum", "dx_sum")
    return 100.0 * float(np.mean([abs(getattr(rec, k) / ref[k] - 1) for k in keys]))


LAST_ROW = 65
"""Table 4's last step before the goal row 66: where the paper's path stopped."""


def row_points(rec: Record) -> np.ndarray:
    """Our points matched to Table 4's known rows (T4_ROWS order), m: rows 1-26 by their
    number from the start (our last point past the end), rows 64-65 from the end of the
    path, row 65 being the point where the plan stopped (before a goal snap), so that a
    path shorter or longer than the paper's is not scored against the wrong phase."""
    pts = np.asarray(rec.end_points)
    stop = len(pts) - 1 - (rec.goal_snap == SNAPPED)
    idx = [stop - (LAST_ROW - k) if k >= 64 else min(k, len(pts) - 1) for k, _ in T4_ROWS]
    return pts[np.clip(idx, 0, len(pts) - 1)]


def row_residuals(rec: Record) -> np.ndarray:
    """Distance, m, from each known Table 4 row to our matched point (:func:`row_points`)."""
    return np.linalg.norm(row_points(rec) - np.array([xyz for _, xyz in T4_ROWS]), axis=1)


@dataclass(frozen=True)
class Fit:
    """A reading's fit (medians over seeds) and its records, one per seed."""

    reading: Reading
    t4_cm: float
    e51: float
    loss: float
    r51: tuple[Record, ...]
    r52: tuple[Record, ...]

    @property
    def e52(self) -> float:
        """Held out: the median error of 5.2's sums over seeds, %."""
        return float(np.median([sums_error(x, paper.SEC52) for x in self.r52]))

    @property
    def jumpouts(self) -> int:
        """Held out: seeds whose jump-outs are exactly the paper's (steps 21 and 24)."""
        return sum(list(x.extreme_points) == paper.SEC52["extreme_points"] for x in self.r52)


def fits(rs: list[Reading], records: list[Record]) -> list[Fit]:
    """Every reading's fit, best first (ties keep the grid's order)."""
    n = len(SEEDS)
    out = []
    for i, r in enumerate(rs):
        k = len(FIT_SCENARIOS) * n
        recs = records[k * i : k * (i + 1)]
        r51, r52 = recs[:n], recs[n:]
        t4 = [100.0 * math.sqrt(float(np.mean(row_residuals(x) ** 2))) for x in r52]
        e51 = [sums_error(x, paper.SEC51) for x in r51]
        loss = [(a + b) / 2 for a, b in zip(t4, e51, strict=True)]
        med = [float(np.median(v)) for v in (t4, e51, loss)]
        out.append(Fit(r, *med, tuple(r51), tuple(r52)))
    order = sorted(range(len(out)), key=lambda j: (round(out[j].loss, 9), j))
    return [out[j] for j in order]


def lattice_tasks(reading: Reading, table_files: list[str]) -> list[Task]:
    """Both planners on the tables' scenarios at seed 0 under ``reading``: each planner
    with the reading's parameters it reads (the baseline reads no jump-out or repeat
    setting, :func:`~repro.planners.applies.read_by`)."""
    over = dict(reading.overrides)
    return [
        Task.make(f, p, 0, BACKEND, read_by(p, over))
        for f in table_files
        for p in PAPER_PLANNERS
    ]


def whole_share(runs, tol: float) -> dict[str, tuple[int, int]]:
    """(whole multiples, runs) among runs without ("no") and with ("yes") extreme points,
    from (Delta-theta_sum / lambda, met an extreme point) pairs; whole within ``tol``."""
    out = {"no": [0, 0], "yes": [0, 0]}
    for q, extreme in runs:
        key = "yes" if extreme else "no"
        out[key][1] += 1
        out[key][0] += abs(q - round(q)) < tol
    return {k: (a, b) for k, (a, b) in out.items()}


def lattice_share(records: list[Record]) -> dict[str, tuple[int, int]]:
    """(whole multiples of lambda, successful runs) without and with extreme points."""
    runs = [(r.dtheta_sum / r.params.step, bool(r.extreme_points)) for r in records if r.success]
    return whole_share(runs, 1e-3)


LATTICE_PAPER = whole_share(
    [
        (run["dtheta_sum"] / LAMBDA, bool(run["extreme"]))
        for rows in paper.TABLES.values()
        for pair in rows
        for run in pair
        if run["s_sum"] is not None
    ],
    0.01,  # the paper prints 4 decimals of a rad: 5e-5 rad is 0.0016 lambda
)
"""The same shares of the paper's Tables 5-7, both methods (successful runs)."""


@dataclass(frozen=True)
class Calibration:
    """The search's outcome: every reading's fit (best first), and for the best
    :data:`TOP` and the defaults their held-out lattice shares."""

    fits: list[Fit]
    lattice: dict[Reading, dict[str, tuple[int, int]]]

    @property
    def defaults(self) -> Fit:
        return next(f for f in self.fits if not f.reading.overrides)

    @property
    def shown(self) -> list[Fit]:
        """The best :data:`TOP` distinct fits, then the defaults if not among them."""
        return shown_fits(self.fits)

    def ties(self, fit: Fit) -> int:
        """How many readings share ``fit``'s scores (choices that do not act on 5.1, 5.2)."""
        return sum(_key(f) == _key(fit) for f in self.fits)


def _key(f: Fit) -> tuple[float, float]:
    return (round(f.t4_cm, 6), round(f.e51, 6))


def shown_fits(ranked: list[Fit]) -> list[Fit]:
    """The first reading of each of the :data:`TOP` best distinct scores (readings that
    differ only in choices that do not act on 5.1 and 5.2 tie), then the defaults."""
    out, seen = [], set()
    for f in ranked:
        if len(out) == TOP:
            break
        if _key(f) not in seen:
            seen.add(_key(f))
            out.append(f)
    defaults = next(f for f in ranked if not f.reading.overrides)
    return out if defaults in out else [*out, defaults]


def calibrate(
    fit_records: list[Record],
    table_files: list[str],
    store,
    workers: int | None,
    progress: bool,
    notify: Callable[[], None] | None = None,
) -> Calibration:
    """Rank every reading by its fit (``fit_records``: the records of :func:`fit_tasks`
    for :func:`readings`, in order), then plan the held-out tables for the shown ones
    (cached in ``store``; ``notify`` as for :func:`repro.runs.execute.execute`)."""
    ranked = fits(readings(), fit_records)
    shown = shown_fits(ranked)
    tasks = [lattice_tasks(f.reading, table_files) for f in shown]
    flat = [t for ts in tasks for t in ts]
    held = execute(
        flat, store, workers, progress=progress, desc="calibrate: held out", notify=notify
    )
    lattice, i = {}, 0
    for f, ts in zip(shown, tasks, strict=True):
        lattice[f.reading] = lattice_share(held[i : i + len(ts)])
        i += len(ts)
    return Calibration(ranked, lattice)
