"""``repro bench SUITE`` / ``make benchmark``: every registered planner on many generated
scenarios: the improved planner, the baseline and OMPL's planners (RRT-Connect with and
without path simplification, RRT, RRT*, BIT*, KPIECE, FMT*, ...), all on one checker
(:class:`repro.planners.motion.Checker`) with the same exact motion validation.

Suite ``obstacles``: for 1, 2, 3, 4 and 5 balls, N scenarios each from the seeded generator
(:mod:`repro.scenarios.generator`; scenario i of count c from
``SeedSequence([seed, c]).spawn(N)[i]``), every scenario solved by every planner with
planner seed i.  :mod:`.benchmark_report` reports per planner and count: success with a
Wilson 95 % interval; median and interquartile range of s_sum (path states for
the OMPL planners), Delta-theta_sum, Delta-X_sum, planning time and the machine-independent
costs (configurations checked, motions validated); the rate of extreme points; success
against a planning-time budget and a check budget (Planner Arena's curves); and paired
differences on the scenarios both planners of a pair solved, with a 95 % t interval.
"""

from __future__ import annotations

import importlib.metadata as md
from collections.abc import Iterator, Sequence

import numpy as np

from ..planners.lattice_astar import NAME as LATTICE_ASTAR
from ..planners.registry import PLANNERS
from ..runs.record import Record
from ..runs.task import Task
from ..scenarios.generator import generate, to_toml
from .tables import pair_runs

COUNTS = (1, 2, 3, 4, 5)
BENCH_FAMILIES = ("head-on", "paper-like")
"""The generated scenario families the suite runs on (:mod:`repro.scenarios.families`):
head-on's scenarios keep their names and streams; paper-like's are named
``bench-paper-like-...`` and drawn from ``SeedSequence([seed, c, 1])``."""
BENCH_PLANNERS = tuple(PLANNERS)
"""Every built-in planner: the suite's default (an installed plug-in runs when named)."""
RRT_BUDGETED = (*(n for n, s in PLANNERS.items() if s.extra == "ompl"), "improved-complete")
"""The planners that run OMPL's RRT-Connect (improved-complete as its fallback): the
suite's ``rrt`` budget applies to them."""
PAIRS: tuple[tuple[str, str], ...] = (
    ("improved", "baseline"),
    ("improved", "rrtconnect-simplify"),
    ("improved", "rrtconnect"),
    ("improved-complete", "rrtconnect-simplify"),
    ("improved-complete", "rrtconnect"),
)
"""The built-in pairs of planners compared scenario by scenario; :func:`pairs_of` adds
the improved planner against each plug-in that ran."""


def ran(records: list[Record]) -> list[str]:
    """Every planner that ran: the built-in ones in the registry's order, then the others
    (plug-ins) in the order they first appear."""
    seen = dict.fromkeys(r.planner for r in records)
    return [p for p in BENCH_PLANNERS if p in seen] + [p for p in seen if p not in PLANNERS]


def pairs_of(planners: Sequence[str]) -> list[tuple[str, str]]:
    """The pairs of :data:`PAIRS` among ``planners``, then (improved, plug-in) for each
    plug-in among them."""
    out = [(a, b) for a, b in PAIRS if a in planners and b in planners]
    if "improved" in planners:
        out += [("improved", p) for p in planners if p not in PLANNERS]
    return out


def suite_tasks(
    n: int,
    seed: int = 2020,
    counts: Sequence[int] = COUNTS,
    planners: Sequence[str] = BENCH_PLANNERS,
    backend: str = "analytic",
    rrt: dict[str, float] | None = None,
    families: Sequence[str] = BENCH_FAMILIES,
    time_limit: float = 0.0,
    robot: str = "",
    moved_joints: int = 0,
) -> list[Task]:
    """The ``obstacles`` suite on each of ``families``, on the PUMA560 or posed to the arm
    ``robot`` (:func:`~repro.scenarios.arm.paper_scene_for`, its lattice moving
    ``moved_joints``, 0: its default; ``backend`` is then its one world); ``rrt``
    overrides the OMPL planners' parameters (``ompl_iterations``, ``ompl_time_guard``) for
    the tasks of :data:`RRT_BUDGETED` only.  The scenario's index is its seed.  Tags: the
    obstacle count and the family."""
    tasks = []
    arm = robot not in ("", "puma560")
    for fam, c, i, name, text in suite_scenarios(n, seed, counts, families):
        for p in planners:
            over = dict(rrt or {}) if p in RRT_BUDGETED else {}
            tags = {"obstacles": c, "family": fam}
            where = {"robot": robot, "moved_joints": moved_joints} if arm else {}
            tasks.append(
                Task.make(
                    name,
                    p,
                    i,
                    None if arm else backend,
                    over,
                    tags,
                    text=text,
                    time_limit=time_limit,
                    **where,
                )
            )
    return tasks


def suite_scenarios(
    n: int,
    seed: int = 2020,
    counts: Sequence[int] = COUNTS,
    families: Sequence[str] = BENCH_FAMILIES,
) -> Iterator[tuple[str, int, int, str, str]]:
    """The ``obstacles`` suite's scenarios: (family, obstacle count, index, name, TOML
    text), ``n`` per count and family, each drawn from its own spawned seed."""
    for fam in families:
        for c in counts:
            head = "bench" if fam == "head-on" else f"bench-{fam}"
            entropy = [seed, c] if fam == "head-on" else [seed, c, 1]
            for i, ss in enumerate(np.random.SeedSequence(entropy).spawn(n)):
                name = f"{head}-{c}b-{i}"
                sc, _ = generate(c, np.random.default_rng(ss), name, fam)
                yield fam, c, i, name, to_toml(sc)


def group(records: list[Record]) -> dict[tuple[str, int], list[Record]]:
    """Records by (planner, obstacle count)."""
    out: dict[tuple[str, int], list[Record]] = {}
    for r in records:
        out.setdefault((r.planner, r.tags["obstacles"]), []).append(r)
    return out


def metric(r: Record, name: str) -> float:
    """``dtheta_sum``, ``dx_sum`` (along the executed motion: :attr:`Record.dx_executed`),
    ``s_sum``, ``checks``, ``motion_checks``, or a timing (``plan_s``, ``solve_s``, ``ik_s``)
    of a record."""
    if name == "dx_sum":
        return r.dx_executed
    if name.endswith("_s"):
        return float(r.timing.get(name, float("nan")))
    return float(getattr(r, name))


OPTIMUM = LATTICE_ASTAR
"""The yardstick: the optimal path on the paper's lambda-lattice (least Delta-theta_sum)."""


def optima(records: list[Record]) -> dict[str, float]:
    """The lattice optimum of Delta-theta_sum (Eqs. 18-19) of each scenario that has one."""
    return {
        r.scenario: r.dtheta_sum
        for r in records
        if r.planner == OPTIMUM and r.success and r.params.astar_cost == "dtheta"
    }


def gap(r: Record, best: dict[str, float]) -> float:
    """How much more a successful plan turns the joints than the lattice optimum, percent
    (nan without an optimum).  Continuous paths (OMPL's) can undercut it: negative."""
    opt = best.get(r.scenario)
    if opt is None or opt <= 0:
        return float("nan")
    return excess(r.dtheta_sum, opt)


def excess(value: float, best: float) -> float:
    """How much longer than the optimum ``best``, in percent."""
    return 100.0 * (value - best) / best


def solved_within(records: list[Record], name: str, budgets: Sequence[float]) -> list[float]:
    """The fraction of ``records`` solved within each budget of metric ``name`` (``plan_s``
    or ``checks``).  Each plan runs once with the full budget; since no planner here
    behaves differently before a smaller budget would stop it, a plan solved at cost c
    counts as solved for every budget >= c (Planner Arena's success against time)."""
    costs = np.sort([metric(r, name) for r in records if r.success])
    n = max(1, len(records))
    return [float(np.searchsorted(costs, b, side="right")) / n for b in budgets]


def paired(records: list[Record], a: str, b: str, name: str, count: int) -> list[float]:
    """Differences a - b of metric ``name`` on scenarios of ``count`` balls both solved."""
    mine = [r for r in records if r.tags["obstacles"] == count]
    return pair_runs(mine, a, b, lambda r: metric(r, name), _scenario)[0]


def _scenario(r: Record) -> str:
    return r.scenario


def unpaired(records: list[Record], a: str, b: str, count: int) -> int:
    """How many scenarios of ``count`` balls that both planners ran a paired comparison of
    them leaves out, because one of the two (or both) did not solve it."""
    mine = [r for r in records if r.tags["obstacles"] == count]
    return pair_runs(mine, a, b, lambda r: 0.0, _scenario)[1]


def versions() -> str:
    """The versions of the packages the results depend on."""
    out = []
    for pkg in ("numpy", "scipy", "pybullet", "matplotlib", "ompl", "distributed"):
        try:
            out.append(f"{pkg} {md.version(pkg)}")
        except md.PackageNotFoundError:
            out.append(f"{pkg} (not installed)")
    return ", ".join(out)
