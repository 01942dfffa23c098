"""The reproduction as a table of targets: what each figure and table needs, and which
function of :mod:`.draw` draws it.

A :class:`Target` names the runs it needs and a ``draw`` function of exactly those runs'
records; :func:`build` collects the runs of every target asked for, plans the missing ones
once with the one runner (:func:`repro.runs.execute.execute`, cached in ``results/``), then
draws each target, unless an earlier build drew it from the same runs with the same code
and its files are still as it wrote them (:func:`drawn_already`).  Nothing here plans on its
own.  Targets: fig02 ... fig14, table4 ... table7, animations, sweep, calibration, verdicts,
identify, report.
"""

from __future__ import annotations

import functools
import hashlib
import json
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..planners.catalogue import PAPER_PLANNERS
from ..planners.extras import ompl_installed
from ..runs.execute import execute
from ..runs.store import ResultDir
from ..runs.task import PACKAGE, Task
from ..scenarios.families import TABLE_FAMILY
from .calibrate import fit_tasks, readings
from .config import (
    EQ17_SEEDS,
    FAMILY_NAMES,
    OMPL_COMPARED,
    PAPER_SCENARIOS,
    SEEDS,
    TABLE_OBSTACLES,
    TABLES,
    PaperConfig,
)
from .draw import (
    Draw,
    draw_animations,
    draw_arm,
    draw_bars,
    draw_calibration,
    draw_identify,
    draw_joints,
    draw_report,
    draw_sweep,
    draw_table,
    draw_table4,
    draw_verdicts,
)
from .figures import METRICS
from .report.complete import complete_tasks
from .report.optimum import optimum_tasks
from .verdicts import ensure_verdict_scenarios, verdict_tasks

Sets = tuple[tuple[str, int], ...]
"""Generated Tables 5-7 scenario sets, as (family, table)."""
TABLE_SETS: Sets = tuple((TABLE_FAMILY, t) for t in TABLES)
EVERY_SET: Sets = tuple((f, t) for f in FAMILY_NAMES for t in TABLES)


@dataclass(frozen=True)
class Target:
    """One output of the reproduction: the runs it needs and how it is drawn from them,
    and the generated scenario files those runs read (``sets``, and the verdicts' set when
    ``verdict_scenarios``), which a build writes first where they are missing."""

    name: str
    needs: Callable[[PaperConfig], list[Task]]
    draw: Draw
    caption: str
    sets: Sets = ()
    verdict_scenarios: bool = False


def paper_run(scenario: str) -> Callable[[PaperConfig], list[Task]]:
    """The improved planner's seed-0 run of a paper scenario."""
    return lambda c: [c.task(scenario)]


def table_runs(table: int) -> Callable[[PaperConfig], list[Task]]:
    """Both planners' seed-0 runs of a table's scenarios, improved then baseline."""
    return lambda c: c.table_tasks(table)


def calibration_runs(c: PaperConfig) -> list[Task]:
    """The calibration's fit: Sec. 5.1 and 5.2 under every reading (:mod:`.calibrate`)."""
    return fit_tasks(readings())


def verdict_runs(c: PaperConfig) -> list[Task]:
    """The verdicts' runs (:func:`.verdicts.verdict_tasks`), then the calibration's fit,
    whose best reading the published numbers are judged under too."""
    return verdict_tasks(c) + calibration_runs(c)


def report_runs(c: PaperConfig) -> list[Task]:
    """Every plan the report needs: both paper scenarios and all table scenarios, both
    planners, every seed, with both selection rules; both planners on the table scenarios
    of the other scenario families; improved-complete on every family's table scenarios
    (and RRT-Connect on the other family's); RRT-Connect with and without simplification on
    the paper's and the tables' scenarios (when OMPL is installed); the lattice optimum of each
    metric on the paper's and the tables' scenarios; then the sensitivity sweep; then the
    calibration's fit; all after the verdicts' runs (:func:`.verdicts.verdict_tasks`)."""
    tasks = verdict_tasks(c)
    for scenario in PAPER_SCENARIOS:
        for p in PAPER_PLANNERS:
            tasks += [c.task(scenario, p, s) for s in SEEDS]
            tasks += [c.task(scenario, p, s, selection="eq17") for s in SEEDS]
    for table in TABLES:
        for scenario in c.table_scenarios(table):
            tasks += [c.task(scenario, p, s) for p in PAPER_PLANNERS for s in SEEDS]
            tasks += [
                c.task(scenario, p, s, selection="eq17") for p in PAPER_PLANNERS for s in EQ17_SEEDS
            ]
    for family in FAMILY_NAMES:
        if family != TABLE_FAMILY:  # the tables' own family is planned above
            tasks += c.family_tasks(family)
    tasks += complete_tasks(c)
    if ompl_installed():  # the comparison with RRT-Connect
        for scenario in [*PAPER_SCENARIOS, *(s for t in TABLES for s in c.table_scenarios(t))]:
            tasks += [c.task(scenario, p, s) for p in OMPL_COMPARED for s in SEEDS]
    return tasks + optimum_tasks(c) + c.sweep_tasks() + calibration_runs(c)


def _figure_targets() -> Iterator[Target]:
    """Figs. 2-5 (the paper's two runs: the arm's path, its joint angles), then Figs. 6-14
    (Tables 5-7's metrics as bars)."""
    for n, sc, what in (
        (2, "paper-5.1", "an obstacle (Sec. 5.1)"),
        (4, "paper-5.2", "three obstacles (Sec. 5.2)"),
    ):
        yield Target(f"fig{n:02d}", paper_run(sc), draw_arm(n, what), f"Fig. {n}: {what}")
        sec = sc.removeprefix("paper-")
        yield Target(
            f"fig{n + 1:02d}",
            paper_run(sc),
            draw_joints(n + 1, f"Sec. {sec}"),
            f"Fig. {n + 1}: joint angles against step, Sec. {sec}",
        )
    for i, table in enumerate(TABLES):
        for j, metric in enumerate(METRICS):
            n = 6 + 3 * i + j
            cap = f"Fig. {n}: {metric} with {TABLE_OBSTACLES[table]} (Table {table})"
            yield Target(
                f"fig{n:02d}",
                table_runs(table),
                draw_bars(n, table, metric),
                cap,
                sets=((TABLE_FAMILY, table),),
            )


def _table_targets() -> Iterator[Target]:
    """Table 4 (the 5.2 path), then Tables 5-7 (the methods compared)."""
    yield Target("table4", paper_run("paper-5.2"), draw_table4, "Table 4: the 5.2 path")
    for table in TABLES:
        cap = f"Table {table}: the methods compared with {TABLE_OBSTACLES[table]}"
        sets = ((TABLE_FAMILY, table),)
        yield Target(f"table{table}", table_runs(table), draw_table(table), cap, sets=sets)


def _beyond_targets() -> Iterator[Target]:
    """What the paper does not print: the animations, the sweep, the calibration, the
    verdicts, the identification, and the report of them all."""
    yield Target(
        "animations",
        lambda c: [c.task(s) for s in PAPER_SCENARIOS],
        draw_animations,
        "the arm moving along the 5.1 and 5.2 paths (GIF)",
    )
    yield Target(
        "sweep",
        PaperConfig.sweep_tasks,
        draw_sweep,
        "success against b and link radius",
        sets=TABLE_SETS,
    )
    yield Target(
        "calibration",
        calibration_runs,
        draw_calibration,
        "the paper's open choices fitted to its published runs (figures/calibration.md)",
        sets=TABLE_SETS,  # the held-out runs
    )
    yield Target(
        "verdicts",
        verdict_runs,
        draw_verdicts,
        "figures/verdicts.json: every verdict over seeds, readings and scenarios, with figures",
        sets=TABLE_SETS,  # the calibration's held-out runs
        verdict_scenarios=True,
    )
    yield Target(
        "identify",
        lambda c: [],
        draw_identify,
        "one-step likelihoods of Table 4's states under every reading (figures/identify.md)",
    )
    yield Target(
        "report",
        report_runs,
        draw_report,
        "REPORT.md, the paper's numbers beside ours",
        sets=EVERY_SET,
        verdict_scenarios=True,
    )


TARGETS: dict[str, Target] = {
    t.name: t for t in (*_figure_targets(), *_table_targets(), *_beyond_targets())
}
"""Every target by name, in the order ``repro reproduce`` builds them."""
FIGURES = tuple(t for t in TARGETS if t.startswith("fig"))
TABLE_TARGETS = tuple(t for t in TARGETS if t.startswith("table"))


def build(
    config: PaperConfig, names: list[str], spent: dict[str, float] | None = None
) -> Iterator[Path]:
    """Plan what the targets ``names`` need (once, cached), then draw each of them; with
    ``spent``, record the seconds the planning and each drawing took (``"planning"``,
    then each target drawn, by name; its own plans, such as the calibration's held-out
    runs, included)."""
    clock = spent if spent is not None else {}
    for name in names:
        if name not in TARGETS:
            raise ReproError(f"unknown target {name!r}; known: {', '.join(TARGETS)}")
    wanted = [TARGETS[name] for name in names]  # an empty folder gets the sets they read
    yield from config.ensure_scenarios(s for t in wanted for s in t.sets)
    if any(t.verdict_scenarios for t in wanted):
        yield from ensure_verdict_scenarios(config)
    needs = [TARGETS[name].needs(config) for name in names]
    every = [t for tasks in needs for t in tasks]
    store = ResultDir(config.results)
    start = time.perf_counter()
    records = execute(every, store, config.workers, progress=config.progress, notify=config.notify)
    clock["planning"] = time.perf_counter() - start
    by_id = {r.task_id: r for r in records}
    for name, tasks in zip(names, needs, strict=True):
        key = draw_key(config, name, tasks)
        if not drawn_already(config, name, key):
            start = time.perf_counter()
            out = list(TARGETS[name].draw(config, [by_id[t.task_id] for t in tasks]))
            clock[name] = time.perf_counter() - start
            remember_drawn(config, name, key, out)
            yield from out


def draw_key(config: PaperConfig, name: str, tasks: list[Task]) -> str:
    """What a target's outputs depend on: its name, its runs (their ids key the planning
    code), the whole package's sources (the drawing code included) and where it writes."""
    h = hashlib.sha256(name.encode())
    for t in tasks:
        h.update(t.task_id.encode())
    h.update(package_hash().encode())
    for part in (config.figures, config.report, config.scenarios, config.backend):
        h.update(str(part).encode())
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def package_hash() -> str:
    """SHA-256 over every module of the package, the presentation layers included."""
    h = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py")):
        if "__pycache__" not in path.parts:
            h.update(path.relative_to(PACKAGE).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def _drawn_file(config: PaperConfig, name: str) -> Path:
    return Path(config.results) / ".drawn" / f"{name}.json"


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def drawn_already(config: PaperConfig, name: str, key: str) -> bool:
    """Did an earlier build draw target ``name`` with this ``key``, and is every file it
    wrote still there as it wrote it?  (Kept with the results, so ``make clean`` forgets
    it, and a fresh clone draws everything.)"""
    try:
        done = json.loads(_drawn_file(config, name).read_text(encoding="utf-8"))
        return done["key"] == key and all(
            Path(p).is_file() and _digest(Path(p)) == d for p, d in done["outputs"].items()
        )
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return False


def remember_drawn(config: PaperConfig, name: str, key: str, outputs: list[Path]) -> None:
    """Keep ``key`` and the digest of every file target ``name`` just wrote."""
    done = {"key": key, "outputs": {str(p): _digest(Path(p)) for p in outputs}}
    write_text_atomic(_drawn_file(config, name), json.dumps(done, sort_keys=True) + "\n")
