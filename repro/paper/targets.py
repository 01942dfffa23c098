"""The reproduction as a table of targets: what each figure and table needs, and how it is
drawn.

A :class:`Target` names the runs it needs and a ``draw`` function of exactly those runs'
records; :func:`build` collects the runs of every target asked for, plans the missing ones
once with the one runner (:func:`repro.runs.execute.execute`, cached in ``results/``), then
draws each target, unless an earlier build drew it from the same runs with the same code
and its files are still as it wrote them (:func:`drawn_already`).  Nothing here plans on its
own.  Targets: fig02 ... fig14, table4 ... table7, animations, sweep, calibration, verdicts,
report.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..planners.extras import ompl_installed
from ..planners.registry import PAPER_PLANNERS
from ..runs.execute import execute
from ..runs.record import Record
from ..runs.store import ResultDir
from ..runs.task import PACKAGE, Task
from ..scenarios.families import TABLE_FAMILY
from ..studies.sensitivity import write_heatmap, write_sweep_markdown
from ..viz.animate import animate
from .calibrate import Calibration, calibrate, fit_size, fit_tasks, readings
from .config import (
    EQ17_SEEDS,
    FAMILY_NAMES,
    OMPL_COMPARED,
    PAPER_SCENARIOS,
    SEEDS,
    SWEEP_GRID,
    TABLE_OBSTACLES,
    TABLES,
    PaperConfig,
    pairs,
)
from .figures import METRICS, fig_arm, fig_bars, fig_bullet, fig_joints
from .identify.forward import plan_forward
from .identify.run import Identification, computed, paper_identification, with_forward
from .identify.space import readings as identify_space
from .report import write_report
from .report.complete import complete_tasks
from .report.identifiability import calibration_csv, calibration_lines
from .report.identify import write_identification
from .report.optimum import optimum_tasks
from .tables import comparison_csv, comparison_markdown, table4_csv, table4_markdown, write_table
from .verdicts import ensure_verdict_scenarios, verdict_size, verdict_tasks, write_all

Draw = Callable[[PaperConfig, list[Record]], list[Path]]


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


def draw_arm(number: int, what: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        stem = c.figures / f"fig{number:02d}"
        title = f"Fig. {number}: path plan of {what}"
        return fig_arm(records[0], stem, title) + [
            fig_bullet(records[0], Path(f"{stem}_bullet"), title)
        ]

    return draw


def draw_joints(number: int, section: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        return fig_joints(records[0], c.figures / f"fig{number:02d}", f"Fig. {number} ({section})")

    return draw


def draw_bars(number: int, table: int, metric: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        title = (
            f"Fig. {number}: comparison of {METRICS[metric][0]} with {TABLE_OBSTACLES[table]} "
            f"(Table {table}, seed 0)"
        )
        return fig_bars(pairs(records), metric, c.figures / f"fig{number:02d}", title)

    return draw


def draw_table4(c: PaperConfig, records: list[Record]) -> list[Path]:
    cap = (
        f"Table 4: coordinates of the path points of the end (paper-5.2, improved, seed 0, "
        f"{c.backend}); full path in table4.csv"
    )
    (result,) = records
    return write_table(c.figures / "table4", table4_markdown(result, cap), table4_csv(result))


def draw_table(table: int) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        cap = (
            f"Table {table}: comparison of the two methods with {TABLE_OBSTACLES[table]} "
            "(improved outside the parentheses, baseline inside; ∞: planning failed; seed 0)"
        )
        md, csv = comparison_markdown(pairs(records), cap), comparison_csv(pairs(records))
        return write_table(c.figures / f"table{table}", md, csv)

    return draw


def plan_digest(record: Record) -> str:
    """A hash of what an animation shows: the scenario and the path."""
    blob = json.dumps(
        [record.scenario_data.to_json(), record.planner, record.joints.tolist()], sort_keys=True
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _read_key(path: Path) -> str | None:
    """The digest kept beside a GIF, or None when it is missing or damaged (redrawn)."""
    try:
        return path.read_bytes().decode("ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None


def draw_animations(c: PaperConfig, records: list[Record]) -> list[Path]:
    """figures/anim_paper-5.1.gif and anim_paper-5.2.gif, redrawn only when the plan changed
    (a digest of the plan is kept beside each GIF)."""
    out = []
    for result in records:
        gif = c.figures / f"anim_{result.scenario}.gif"
        key_file = c.figures / f".anim_{result.scenario}.key"
        digest = plan_digest(result)
        if gif.is_file() and _read_key(key_file) == digest:
            continue
        animate(result, gif, max_frames=30)
        write_text_atomic(key_file, digest + "\n")
        out.append(gif)
    return out


def draw_sweep(c: PaperConfig, records: list[Record]) -> list[Path]:
    n = sum(len(c.table_scenarios(t)) for t in TABLES)
    title = f"improved: success rate over {n} scenarios"
    figs = write_heatmap(records, SWEEP_GRID, c.figures / "sweep", title)
    md = write_sweep_markdown(records, SWEEP_GRID, c.figures / "sweep.md", c.sweep_command())
    return figs + [md]


def calibration_runs(c: PaperConfig) -> list[Task]:
    """The calibration's fit: Sec. 5.1 and 5.2 under every reading (:mod:`.calibrate`)."""
    return fit_tasks(readings())


def run_calibration(c: PaperConfig, fit_records: list[Record]) -> Calibration:
    """Rank the readings and plan their held-out runs on the tables' scenarios (cached)."""
    files = [s for t in TABLES for s in c.table_scenarios(t)]
    return calibrate(fit_records, files, ResultDir(c.results), c.workers, c.progress, c.notify)


def draw_calibration(c: PaperConfig, records: list[Record]) -> list[Path]:
    cal = run_calibration(c, records)
    md, csv = c.figures / "calibration.md", c.figures / "calibration.csv"
    head = "# Calibration: the paper's open choices against its published runs\n\n"
    write_text_atomic(md, head + "\n".join(calibration_lines(cal)) + "\n")
    write_text_atomic(csv, calibration_csv(cal))
    return [md, csv]


def draw_verdicts(c: PaperConfig, records: list[Record]) -> list[Path]:
    return write_all(c, records)[1]


def identification(c: PaperConfig) -> Identification:
    """The one-step identification of :mod:`.identify` (computed once per process, with a
    progress bar when ``c.progress``)."""
    from tqdm import tqdm

    if computed():  # the identify target's, in the same process: no second bar
        return paper_identification()
    n = len(identify_space())
    with tqdm(total=n, desc="identify: readings", disable=not c.progress, unit="reading") as bar:
        return paper_identification(c.workers or os.cpu_count() or 1, tick=bar.update)


def draw_identify(c: PaperConfig, records: list[Record]) -> list[Path]:
    """``identify.md``, ``.csv`` and the heat map, the top readings planned forward (cached)."""
    forward = plan_forward(str(c.results), c.workers, c.progress, c.notify)
    return write_identification(with_forward(identification(c), forward), c.figures)


def draw_report(c: PaperConfig, records: list[Record]) -> list[Path]:
    n_fit, n_verdicts = fit_size(), verdict_size(c)
    verdicts, written = write_all(c, records[:n_verdicts], figures=False)  # the target's
    cal = run_calibration(c, records[-n_fit:])
    ident = identification(c)
    return written + write_report(c, records[n_verdicts:-n_fit], cal, verdicts, ident)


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


def _targets() -> Iterator[Target]:
    for n, sc, what in ((2, "paper-5.1", "an obstacle (Sec. 5.1)"),
                        (4, "paper-5.2", "three obstacles (Sec. 5.2)")):  # fmt: skip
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
                f"fig{n:02d}", table_runs(table), draw_bars(n, table, metric), cap,
                sets=((TABLE_FAMILY, table),),
            )  # fmt: skip
    yield Target("table4", paper_run("paper-5.2"), draw_table4, "Table 4: the 5.2 path")
    for table in TABLES:
        cap = f"Table {table}: the methods compared with {TABLE_OBSTACLES[table]}"
        yield Target(
            f"table{table}", table_runs(table), draw_table(table), cap,
            sets=((TABLE_FAMILY, table),),
        )  # fmt: skip
    yield Target(
        "animations",
        lambda c: [c.task(s) for s in PAPER_SCENARIOS],
        draw_animations,
        "the arm moving along the 5.1 and 5.2 paths (GIF)",
    )
    yield Target(
        "sweep", PaperConfig.sweep_tasks, draw_sweep, "success against b and link radius",
        sets=TABLE_SETS,
    )  # fmt: skip
    yield Target(
        "calibration",
        calibration_runs,
        draw_calibration,
        "the paper's open choices fitted to its published runs (figures/calibration.md)",
        sets=TABLE_SETS,  # the held-out runs
    )
    yield Target(
        "verdicts",
        verdict_tasks,
        draw_verdicts,
        "figures/verdicts.json: every verdict over seeds, readings and scenarios, with figures",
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


TARGETS: dict[str, Target] = {t.name: t for t in _targets()}
"""Every target by name, in the order ``repro reproduce`` builds them."""
FIGURES = tuple(t for t in TARGETS if t.startswith("fig"))
TABLE_TARGETS = tuple(t for t in TARGETS if t.startswith("table"))


def build(config: PaperConfig, names: list[str]) -> Iterator[Path]:
    """Plan what the targets ``names`` need (once, cached), then draw each of them."""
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
    records = execute(every, store, config.workers, progress=config.progress, notify=config.notify)
    by_id = {r.task_id: r for r in records}
    for name, tasks in zip(names, needs, strict=True):
        key = draw_key(config, name, tasks)
        if not drawn_already(config, name, key):
            out = list(TARGETS[name].draw(config, [by_id[t.task_id] for t in tasks]))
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
