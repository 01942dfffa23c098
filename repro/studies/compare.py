"""``repro compare``: several planners on the same scenarios and seeds, side by side.

Every (scenario, planner, seed) is one :class:`~repro.runs.task.Task` run by the one runner
(cached, parallel, resumable).  :class:`Comparison` summarises the records per scenario and
pooled: success with its 95 % interval; the medians [IQR] over successful runs of s_sum,
Delta-theta_sum (Eqs. 18-19), Delta-X_sum (Eqs. 20-21, along the executed motion:
:attr:`~repro.runs.record.Record.dx_executed`), the smallest clearance, the planning time
and the configuration checks and motion validations; and every planner's paired
differences against the first one over the runs (scenario, seed) both solved, with a 95 %
interval, the sign test and how many runs each comparison dropped.

The unit of inference is named on the page.  Within one scenario it is the run (its
seed): Wilson intervals, t intervals and the sign test over runs.  Pooled over several
scenarios it is the scenario, since a scenario's seeds are not independent of one
another (a lattice planner may give one path for every seed): each scenario's success
share and mean paired difference weighs one, the intervals are 95 % cluster-bootstrap
percentile intervals resampling whole scenarios (:func:`~.stats.cluster_bootstrap`), and
the sign test counts scenarios.
:func:`write_markdown` writes them as ``compare.md``
(:func:`repro.studies.compare_figure.write_figure`: ``compare.png``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..planners.registry import require
from ..runs.bounds import MAX_PLANS
from ..runs.choice import PUMA_CHOICE, ArmChoice
from ..runs.execute import execute
from ..runs.record import Record
from ..runs.store import Store
from ..runs.task import Task
from ..scenarios.load import check_distinct_scenarios, expand_specs
from .benchmark import metric
from .stats import (
    BOOTSTRAP_REPS,
    BOOTSTRAP_SEED,
    FEW_CLUSTERS,
    by_clusters,
    cluster_rate,
    quartiles,
    sign_test,
    t_interval,
    wilson,
)
from .tables import interval_cell, markdown_table, pair_runs

POOLED = "pooled"
"""The name of the group of every scenario's runs together."""




@dataclass(frozen=True)
class Metric:
    """A compared quantity: its record field (:func:`repro.studies.benchmark.metric`, or
    ``min_clearance``), its label with the unit, and the factor to that unit."""

    name: str
    label: str
    scale: float = 1.0

    def of(self, r: Record) -> float:
        """The quantity of record ``r`` in the label's unit (nan where it has none)."""
        if self.name in OPTIONAL:
            v = getattr(r, self.name)
            return np.nan if v is None else self.scale * v
        return self.scale * metric(r, self.name)


OPTIONAL = ("min_clearance", "joint_length", "tip_travel")
"""The record fields a plan may lack (no obstacles; not measured on the PUMA560)."""


METRICS: tuple[Metric, ...] = (
    Metric("s_sum", "s_sum [steps]"),
    Metric("dtheta_sum", "Δθ_sum [rad]"),
    Metric("dx_sum", "ΔX_sum [m]"),
    Metric("joint_length", "joint path [rad, L2]"),
    Metric("tip_travel", "tip travel [m]"),
    Metric("min_clearance", "min clearance [mm]", 1e3),
    Metric("plan_s", "time [ms]", 1e3),
    Metric("checks", "checks [configurations]"),
    Metric("motion_checks", "motions [validations]"),
)
"""The quantities of every table and panel, in order."""
PAIRED: tuple[Metric, ...] = tuple(m for m in METRICS if m.name != "motion_checks")
"""The quantities of the paired differences."""


def compare_tasks(
    scenarios: Sequence[tuple[str, str, str]],
    planners: Sequence[str],
    seeds: Sequence[int],
    backend: str = "analytic",
    overrides: dict[str, Any] | None = None,
    time_limit: float = 0.0,
    arm: ArmChoice = PUMA_CHOICE,
) -> list[Task]:
    """Every (scenario, planner, seed) as a task, ``scenarios`` as
    :func:`repro.scenarios.load.expand_specs` gives them; two scenarios of one name are
    refused (the name pairs the runs), as is a comparison of more than :data:`MAX_PLANS`."""
    n = len(scenarios) * len(planners) * len(seeds)
    if n > MAX_PLANS:
        raise ReproError(
            f"repro compare: {len(scenarios)} scenarios x {len(planners)} planners x "
            f"{len(seeds)} seeds = {n} plans, more than {MAX_PLANS}; compare fewer"
        )
    check_distinct_scenarios(list(scenarios))
    return [
        Task.make(spec, p, s, backend, overrides, text=text, time_limit=time_limit, **kw)
        for spec, _, text in scenarios
        for p in planners
        for kw in arm.readings(text, p)
        for s in seeds
    ]


@dataclass(frozen=True)
class Row:
    """One planner in one group (a scenario, or :data:`POOLED`): its runs, how many
    succeeded, the values (:data:`METRICS` order, in their units) of the successful runs,
    and each scenario's runs as successes (1.0) and failures (0.0)."""

    planner: str
    runs: int
    successes: int
    values: tuple[tuple[float, ...], ...]
    outcomes: tuple[tuple[float, ...], ...] = ()

    @property
    def by_scenario(self) -> bool:
        """Whether the row pools several scenarios (its unit is the scenario)."""
        return len(self.outcomes) > 1

    @property
    def rate(self) -> tuple[float, float, float]:
        """The success rate and its 95 % interval: Wilson's over the runs of one scenario;
        pooled, the mean of the scenarios' success shares with Wilson's interval over the
        scenarios (:func:`~.stats.cluster_rate`)."""
        if self.by_scenario:
            return cluster_rate(self.outcomes)
        return wilson(self.successes, self.runs)

    def success_cell(self) -> str:
        """ "k/n = rate [lo, hi]" in whole percent (no interval where there is none)."""
        rate, lo, hi = self.rate
        if not self.runs:
            return "0/0"
        cell = f"{self.successes}/{self.runs} = {rate:.0%}"
        return cell if math.isnan(lo) else f"{cell} [{lo:.0%}, {hi:.0%}]"


@dataclass(frozen=True)
class Difference:
    """``planner`` minus the first planner on one quantity over ``n`` runs both solved;
    ``dropped`` runs both ran but one (or both) failed; ``clusters`` the differences by
    scenario (one cluster within a scenario)."""

    planner: str
    against: str
    metric: Metric
    n: int
    dropped: int
    differences: tuple[float, ...]
    clusters: tuple[tuple[float, ...], ...] = ()

    @property
    def by_scenario(self) -> bool:
        """Whether the unit is the scenario (several scenarios pooled)."""
        return len(self.clusters) > 1

    @property
    def scenarios(self) -> int:
        """How many scenarios have a run both solved."""
        return sum(1 for c in self.clusters if c)

    @property
    def estimate(self) -> tuple[float, float, float]:
        """The mean difference and its 95 % interval: a t interval over the runs of one
        scenario; pooled, the mean of the scenario means with its cluster bootstrap."""
        if self.by_scenario:
            return by_clusters(self.clusters)
        return t_interval(self.differences)

    @property
    def sign(self) -> tuple[int, int, float]:
        """The sign test: over runs within a scenario, over scenario means pooled."""
        if self.by_scenario:
            return sign_test([float(np.mean(c)) for c in self.clusters if c])
        return sign_test(self.differences)


def _run(r: Record) -> tuple[str, int]:
    return (r.scenario, r.seed)


LATTICE_STEPS, PATH_SEGMENTS = "lattice steps", "path segments"
"""What a planner's s_sum counts: moves on the paper's λ-lattice, or the straight
joint-space segments between a continuous planner's path states (OMPL's, a plug-in's)."""


def step_kind(records: Sequence[Record]) -> str:
    """What the s_sum of a planner's ``records`` counts (:data:`LATTICE_STEPS` or
    :data:`PATH_SEGMENTS`)."""
    sampled = any(r.details.path_states is not None for r in records)
    return PATH_SEGMENTS if sampled else LATTICE_STEPS


@dataclass(frozen=True)
class Comparison:
    """The records of a comparison with the planners (the first is the reference of the
    paired differences) and scenarios in the order given."""

    records: tuple[Record, ...]
    planners: tuple[str, ...]
    scenarios: tuple[str, ...]

    def groups(self) -> list[str]:
        """Every scenario, then :data:`POOLED` when there are several."""
        return [*self.scenarios, POOLED] if len(self.scenarios) > 1 else list(self.scenarios)

    def _of(self, group: str) -> list[Record]:
        return [r for r in self.records if group in (POOLED, r.scenario)]

    def rows(self, group: str) -> list[Row]:
        """Each planner's :class:`Row` in ``group``."""
        mine = self._of(group)
        out = []
        for p in self.planners:
            rs = [r for r in mine if r.planner == p]
            ok = [r for r in rs if r.success]
            values = tuple(tuple(m.of(r) for r in ok) for m in METRICS)
            outcomes = ()
            if group == POOLED and len(self.scenarios) > 1:
                each = [[float(r.success) for r in rs if r.scenario == s] for s in self.scenarios]
                outcomes = tuple(tuple(o) for o in each if o)
            out.append(Row(p, len(rs), len(ok), values, outcomes))
        return out

    def step_kinds(self) -> dict[str, str]:
        """What each planner's s_sum counts (:func:`step_kind`)."""
        return {p: step_kind([r for r in self.records if r.planner == p]) for p in self.planners}

    def steps_comparable(self, a: str, b: str) -> bool:
        """Whether planners ``a`` and ``b`` count s_sum in the same unit."""
        kinds = self.step_kinds()
        return kinds[a] == kinds[b]

    def steps_note(self) -> str:
        """Why s_sum is left out of some comparisons ("" when every planner counts it
        alike)."""
        by: dict[str, list[str]] = {}
        for p, kind in self.step_kinds().items():
            by.setdefault(kind, []).append(p)
        if len(by) < 2:
            return ""
        parts = "; ".join(
            f"{', '.join(ps)} {'count' if len(ps) > 1 else 'counts'} {kind}"
            for kind, ps in by.items()
        )
        return f"s_sum is compared only between planners whose steps mean the same: {parts}."

    def differences(self, group: str) -> list[Difference]:
        """Every other planner against the first on each of :data:`PAIRED` in ``group``
        (s_sum left empty, n = 0, between planners that count it in different units)."""
        first = self.planners[0]
        scenarios = self.scenarios if group == POOLED else (group,)
        out = []
        for p in self.planners[1:]:
            for m in PAIRED:
                if m.name == "s_sum" and not self.steps_comparable(p, first):
                    out.append(Difference(p, first, m, 0, 0, ()))
                    continue
                clusters, dropped = [], 0
                for s in scenarios:
                    d, lost = pair_runs(self._of(s), p, first, m.of, _run)
                    clusters.append(tuple(v for v in d if np.isfinite(v)))
                    dropped += lost
                flat = tuple(v for c in clusters for v in c)
                out.append(Difference(p, first, m, len(flat), dropped, flat, tuple(clusters)))
        return out


def _median_cell(values: Sequence[float]) -> str:
    v = [x for x in values if np.isfinite(x)]
    return quartiles(v) if v else "–"


def group_lines(c: Comparison, group: str) -> list[str]:
    """The Markdown of one group: success and medians, then the paired differences."""
    pooled = group == POOLED and len(c.scenarios) > 1
    success = "success [Wilson 95 %, by scenario]" if pooled else "success [Wilson 95 %]"
    head = ["planner", success, *(m.label for m in METRICS)]
    kinds = c.step_kinds()
    mixed = len(set(kinds.values())) > 1
    rows = []
    for r in c.rows(group):
        cells = [*map(_median_cell, r.values)]
        if mixed and kinds[r.planner] == PATH_SEGMENTS and cells[0] != "–":
            cells[0] += " segments"
        rows.append([r.planner, r.success_cell(), *cells])
    title = "All scenarios pooled" if group == POOLED else f"Scenario `{group}`"
    L = [f"## {title}", "", *markdown_table(head, rows), ""]
    diffs = c.differences(group)
    if not diffs:
        return L
    first = c.planners[0]
    by: dict[str, list[Difference]] = {}
    for d in diffs:
        by.setdefault(d.planner, []).append(d)
    unit = "scenarios" if pooled else "runs"
    n_head = "scenarios (runs)" if pooled else "n"
    sign = f"sign test Δθ_sum over {unit} (+/−, p)"
    head = ["pair", n_head, "dropped", *(m.label for m in PAIRED), sign]
    rows = []
    for p, ds in by.items():
        theta = next(d for d in ds if d.metric.name == "dtheta_sum")
        up, down, pv = theta.sign
        n = max(d.n for d in ds)
        rows.append(
            [
                f"{p} − {first}",
                f"{max(d.scenarios for d in ds)} ({n})" if pooled else str(n),
                str(ds[0].dropped),
                *(_difference(c, d) for d in ds),
                f"{up}/{down}, p = {pv:.3g}",
            ]
        )
    how = (
        "each scenario's mean difference weighs one; 95 % cluster-bootstrap intervals "
        "resampling scenarios"
        if pooled
        else "95 % t intervals over the runs (seeds)"
    )
    L += [
        f"Paired differences against `{first}` over the runs (scenario, seed) both solved; "
        f"{how}:",
        "",
        *markdown_table(head, rows),
        "",
    ]
    if pooled and len(c.scenarios) < FEW_CLUSTERS:
        L += [
            f"Only {len(c.scenarios)} scenarios: too few to resample (fewer than "
            f"{FEW_CLUSTERS}), so the pooled differences are given without intervals; "
            "the scenarios' own tables give their uncertainty.",
            "",
        ]
    if c.steps_note():
        L += [c.steps_note(), ""]
    return L


def _difference(c: Comparison, d: Difference) -> str:
    if d.metric.name == "s_sum" and not c.steps_comparable(d.planner, d.against):
        return "not comparable"
    if (d.scenarios if d.by_scenario else d.n) < 2:
        return "–"
    return interval_cell(*d.estimate)


def markdown(c: Comparison, command: str) -> list[str]:
    """compare.md's lines: how it was made, what the columns mean, then every group."""
    n = len(c.records)
    seeds = sorted({r.seed for r in c.records})
    L = [
        f"# Comparison of {', '.join(c.planners)}",
        "",
        f"Command: `{command}`: {len(c.scenarios)} scenario(s), {len(c.planners)} planners, "
        f"{len(seeds)} seed(s) ({seeds[0]}–{seeds[-1]}), {n} plans on the "
        f"{c.records[0].backend if n else '?'} backend, arm "
        f"{', '.join(sorted({r.robot or 'puma560' for r in c.records})) or '?'}.",
        "",
        "Success is the share of runs that reached the goal, with its 95 % interval. "
        "The other columns are medians [interquartile range] over the successful runs: "
        "s_sum the steps (path segments for continuous planners, which are not lattice steps: "
        "s_sum is compared only between planners that count the same), Δθ_sum the summed joint "
        "changes of the lattice's joints (Eqs. 18–19; the PUMA560's joints 1–3), ΔX_sum the "
        "control point's path length along the executed motion (Eqs. 20–21; the PUMA560's "
        "wrist centre), the joint path's length (the L2 norm of each move, every joint), the "
        "tool frame's travel, the smallest clearance of the arm's collision model along the "
        "path, the planning time, and the configurations checked and motions validated by "
        "the arm's checker. A paired difference is the mean of (planner − "
        f"`{c.planners[0]}`) over the runs both solved, with its 95 % interval; "
        "`dropped` counts the runs both made that the comparison leaves out because one of "
        "the two failed (a planner that fails more often is compared on the easier runs). "
        "The unit of inference: within a scenario, the run (seed), with Wilson and t "
        "intervals and the sign test over runs; pooled over scenarios, the scenario (its "
        "seeds are not independent draws: a lattice planner may give one path for every "
        "seed), each scenario's success share and mean difference weighing one: a rate's "
        "Wilson interval takes the scenarios as its sample size, a difference's 95 % "
        "cluster-bootstrap percentile interval resamples whole scenarios "
        f"({BOOTSTRAP_REPS} draws, seed {BOOTSTRAP_SEED}) and the sign test over scenario "
        "means.",
        "",
        "![comparison](compare.png)",
        "",
    ]
    for g in c.groups():
        L += group_lines(c, g)
    return L


def write_markdown(c: Comparison, path: Path, command: str) -> Path:
    """compare.md at ``path``."""
    write_text_atomic(Path(path), "\n".join(markdown(c, command)) + "\n")
    return Path(path)


def run_comparison(
    specs: Sequence[str],
    planners: Sequence[str],
    seeds: Sequence[int],
    store: Store,
    backend: str = "analytic",
    overrides: dict[str, Any] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    notify: Callable[[], None] | None = None,
    time_limit: float = 0.0,
    arm: ArmChoice = PUMA_CHOICE,
) -> Comparison:
    """Plan every (scenario, planner, seed) of the scenario names, files or folders
    ``specs`` through the one runner (:func:`repro.runs.execute.execute`: what ``store``
    holds is not planned again) and return the :class:`Comparison`."""
    if not planners:
        raise ReproError("repro compare: give at least one planner")
    require(planners)  # an OMPL planner without OMPL is refused before any work
    scenarios = expand_specs(list(specs))
    tasks = compare_tasks(scenarios, planners, seeds, backend, overrides, time_limit, arm)
    records = execute(tasks, store, workers, scheduler, progress, "compare", notify=notify)
    names = tuple(dict.fromkeys(name for _, name, _ in scenarios))
    labels = tuple(dict.fromkeys(t.label_planner for t in tasks))  # a wrist reading apart
    return Comparison(tuple(records), labels, names)
