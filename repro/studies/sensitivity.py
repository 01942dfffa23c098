"""Parameter-sensitivity sweeps (``repro sweep``, ``make sweep``): a grid of planner
parameter values over scenarios and seeds, and the success rate of each setting as a
heatmap, a Markdown table and JSON."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..numbers import read_float, read_int
from ..planners.overrides import field_types, params_from_mapping, split_assignment
from ..runs.bounds import check_distinct
from ..runs.choice import PUMA_CHOICE, ArmChoice
from ..runs.record import Record
from ..runs.task import Task
from ..scenarios.load import check_distinct_scenarios
from ..scenarios.spec import read_spec
from ..viz.style import pyplot, save
from .stats import cluster_rate, wilson

MAX_TASKS = 100_000
"""The most plans one sweep may make (settings x scenarios x seeds): about 7 minutes of
planning on two cores at a few ms a plan, and a task list of a few hundred MB at most;
larger studies are several sweeps into one results file."""


DEFAULTS = "defaults"
"""The one row of a sweep without ``--param``: the scenarios' own parameters."""


def check_size(n_settings: int, n_scenarios: int, n_seeds: int) -> None:
    """Refuse a sweep of more than :data:`MAX_TASKS` plans, before any of it is built."""
    n = n_settings * n_scenarios * n_seeds
    if n > MAX_TASKS:
        raise ReproError(
            f"repro sweep: {n_settings} settings x {n_scenarios} scenarios x {n_seeds} seeds "
            f"= {n} plans, more than {MAX_TASKS}; split it into several sweeps on one --out"
        )


def parse_grid(items: list[str]) -> dict[str, list[Any]]:
    """``KEY=V1,V2,...`` strings to typed value lists (types from PlannerParams), each
    value and each combination validated as planner parameters, so that a bad grid is
    refused before any work; a KEY given twice, or a value given twice, is refused too.
    No items: the empty grid, whose one setting is the scenarios' own parameters."""
    types = field_types()
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, raw = split_assignment(item, "--param", "KEY=V1,V2,...")
        where = f"--param {key}"
        if key in grid:
            raise ReproError(f"{where}: given twice; give all its values in one --param {key}=...")
        values = [read_value(v.strip(), types[key], where) for v in raw.split(",") if v.strip()]
        if not values:
            raise ReproError(f"{where}: no values")
        for v in values:
            if values.count(v) > 1:
                raise ReproError(f"{where}: the value {v} is given twice")
        grid[key] = values
    check_size(settings(grid), 1, 1)  # before the settings are listed and checked
    check_grid(grid)
    return grid


def settings(grid: dict[str, list[Any]]) -> int:
    """How many settings (combinations of values) ``grid`` has."""
    return math.prod(len(v) for v in grid.values())


def setting(over: dict[str, Any]) -> str:
    """A grid setting as the ``--param`` values that make it: ``--param b=1.0, eta=2.0``."""
    if not over:
        return "the scenarios' own parameters"
    return "--param " + ", ".join(f"{k}={v}" for k, v in over.items())


def check_grid(grid: dict[str, list[Any]]) -> None:
    """Raise :class:`ReproError` unless every setting of ``grid`` is valid planner
    parameters.  A value that fails in every setting is named as ``--param KEY``; a
    setting whose values only clash together is named with all of them."""
    keys = list(grid)
    for key in keys:
        check_distinct(grid[key], f"--param {key}")
    cells = list(itertools.product(*(range(len(grid[k])) for k in keys)))  # value indices

    def over(cell: tuple[int, ...]) -> dict[str, Any]:
        return {k: grid[k][i] for k, i in zip(keys, cell, strict=True)}

    failed: dict[tuple[int, ...], None] = {}  # an ordered set
    for cell in cells:
        try:
            params_from_mapping(over(cell), where=setting(over(cell)))
        except ReproError:
            failed[cell] = None
    if not failed:
        return
    for n, key in enumerate(keys):
        for i in range(len(grid[key])):
            if all(cell in failed for cell in cells if cell[n] == i):
                first = next(cell for cell in failed if cell[n] == i)
                params_from_mapping(over(first), where=f"--param {key}")
    first = next(iter(failed))
    params_from_mapping(over(first), where=setting(over(first)))


def read_value(raw: str, kind: type, where: str) -> Any:
    """One typed value of a planner parameter, numbers read strictly (:mod:`repro.numbers`)."""
    try:
        if kind is float:
            return read_float(raw)
        if kind is int:
            return read_int(raw)
        if kind is bool:
            if raw.lower() not in ("true", "false"):
                raise ValueError(raw)
            return raw.lower() == "true"
        return raw
    except ValueError:
        raise ReproError(f"{where}: cannot read {raw!r} as {kind.__name__}") from None


def grid_tasks(
    scenarios: list[tuple[str, str, str]],
    grid: dict[str, list[Any]],
    seeds: list[int],
    planner: str,
    backend: str | None,
    time_limit: float = 0.0,
    arm: ArmChoice = PUMA_CHOICE,
) -> list[Task]:
    """Every (setting, scenario, seed) of the grid as a task; ``scenarios`` as given by
    :func:`repro.scenarios.load.expand_specs` (each once)."""
    check_distinct_scenarios(scenarios)
    keys = list(grid)
    tasks = []
    for combo in itertools.product(*(grid[k] for k in keys)):
        over = dict(zip(keys, combo, strict=True))
        where = setting(over)
        for spec, _, text in scenarios:
            text = read_spec(spec) if text is None else text
            (kw,) = arm.readings(text, planner)  # one reading of the wrist: a sweep's own
            for s in seeds:
                tasks.append(
                    Task.make(
                        spec,
                        planner,
                        s,
                        backend,
                        over,
                        text=text,
                        where=where,
                        time_limit=time_limit,
                        **kw,
                    )
                )
    return tasks


def grid_cells(
    records: list[Record], grid: dict[str, list[Any]]
) -> tuple[list, list, list[list[list[Record]]]]:
    """The records of every grid cell: rows = first parameter, columns = the others'
    combos (the empty grid: one cell, row :data:`DEFAULTS`)."""
    if not grid:
        return [DEFAULTS], [()], [[list(records)]]
    keys = list(grid)
    rows = grid[keys[0]]
    cols = list(itertools.product(*(grid[k] for k in keys[1:]))) or [()]
    cells = []
    for rv in rows:
        line = []
        for cv in cols:
            want = {keys[0]: rv, **dict(zip(keys[1:], cv, strict=True))}
            line.append([r for r in records if r.overrides == want])
        cells.append(line)
    return rows, cols, cells


def grid_table(
    records: list[Record], grid: dict[str, list[Any]]
) -> tuple[list, list, np.ndarray, np.ndarray]:
    """Success rate and plan count per grid cell (:func:`grid_cells`; nan where a cell
    has no plans)."""
    rows, cols, cells = grid_cells(records, grid)
    count = np.array([[len(c) for c in line] for line in cells], dtype=int)
    rate = np.array(
        [[np.mean([r.success for r in c]) if c else np.nan for c in line] for line in cells]
    )
    return rows, cols, rate, count


def success_rate(rs: list[Record]) -> tuple[float, float, float]:
    """The success rate of a cell's plans and its 95 % interval: Wilson's over the runs of
    one scenario; over several, the mean of the scenarios' success shares with Wilson's
    interval over the scenarios (:func:`~.stats.cluster_rate`: a scenario's seeds are not
    independent draws)."""
    by: dict[str, list[float]] = {}
    for r in rs:
        by.setdefault(r.scenario, []).append(float(r.success))
    if len(by) > 1:
        return cluster_rate(list(by.values()))
    return wilson(sum(r.success for r in rs), len(rs))


def _success_cell(rs: list[Record]) -> str:
    if not rs:
        return "–"
    rate, lo, hi = success_rate(rs)
    return f"{100 * rate:.0f}%\n[{100 * lo:.0f}, {100 * hi:.0f}]"


def _median_dtheta(rs: list[Record]) -> float:
    ok = [r.dtheta_sum for r in rs if r.success]
    return float(np.median(ok)) if ok else np.nan


def write_heatmap(records: list[Record], grid: dict, stem: Path, title: str) -> list[Path]:
    """Every setting's success rate with its 95 % interval (:func:`success_rate`), and
    beside it the median Δθ_sum (Eq. 19) of its successful plans, pooled over the cell's
    scenarios and seeds, its colour scale from 0 rad (so that a difference looks as large
    as it is against the whole), as two heatmaps, ``stem``.png and .pdf."""
    plt = pyplot()
    keys = list(grid) or [DEFAULTS]
    rows, cols, cells = grid_cells(records, grid)
    rate = grid_table(records, grid)[2]
    dtheta = np.array([[_median_dtheta(c) for c in line] for line in cells])
    width = 1.6 + 1.15 * len(cols)
    fig, axs = plt.subplots(
        1, 2, figsize=(2 * width + 1.6, 1.8 + 0.7 * len(rows)), layout="constrained"
    )
    finite = dtheta[np.isfinite(dtheta)]
    panels = [
        (100 * rate, (0, 100), "viridis", "success rate [%]", _success_cell),
        (
            dtheta,
            (0.0, float(finite.max())) if finite.size else (0, 1),
            "cividis_r",
            "median Δθ_sum [rad]",
            lambda rs: "–" if np.isnan(v := _median_dtheta(rs)) else f"{v:.3g}",
        ),
    ]
    for ax, (values, (lo, hi), cmap, label, text) in zip(axs, panels, strict=True):
        im = ax.imshow(values, vmin=lo, vmax=hi if hi > lo else lo + 1, cmap=cmap, aspect="auto")
        for i in range(len(rows)):
            for j in range(len(cols)):
                v = values[i, j]
                r, g, b, _ = im.cmap(im.norm(v)) if np.isfinite(v) else (1, 1, 1, 1)
                dark = 0.299 * r + 0.587 * g + 0.114 * b < 0.5
                ax.text(
                    j,
                    i,
                    text(cells[i][j]),
                    ha="center",
                    va="center",
                    color="white" if dark else "black",
                    fontsize=7.5,
                )
        ax.set_yticks(range(len(rows)), [f"{keys[0]}={v}" for v in rows] if grid else rows)
        ax.set_xticks(range(len(cols)), column_labels(grid), rotation=30, ha="right")
        ax.grid(False)
        fig.colorbar(im, ax=ax, label=label)
    scenarios = len({r.scenario for r in records})
    seeds = len({r.seed for r in records})
    unit = "over the runs" if scenarios == 1 else f"over the {scenarios} scenarios"
    axs[0].set_title(f"success rate [Wilson 95 % interval {unit}]", fontsize=9)
    axs[1].set_title(
        f"median Δθ_sum (Eq. 19) of the successful plans\n(pooled over {scenarios} "
        f"scenario(s) × {seeds} seed(s); colour from 0 rad)",
        fontsize=9,
    )
    fig.suptitle(title, fontsize=9.5)
    return save(fig, stem)


def column_labels(grid: dict[str, list[Any]]) -> list[str]:
    """The heatmap's column labels: each combination of the parameters after the first."""
    keys = list(grid)
    cols = list(itertools.product(*(grid[k] for k in keys[1:]))) or [()]
    return [", ".join(f"{k}={v}" for k, v in zip(keys[1:], c, strict=True)) or "all" for c in cols]


def sweep_markdown(records: list[Record], grid: dict[str, list[Any]], command: str) -> list[str]:
    """The success rates as the lines of a Markdown table, headed by ``command``."""
    keys = list(grid) or ["setting"]
    rows, cols, rate, count = grid_table(records, grid)
    L = [
        f"Sweep `{command}`: success rate of each setting with its 95 % interval "
        f"({len(records)} plans; each cell pools {int(count.max())} plans of "
        f"{len({r.scenario for r in records})} scenario(s); over several scenarios the "
        "rate is the mean of their success shares and its Wilson interval takes the "
        "scenarios as its sample size, since a scenario's seeds are not independent draws; "
        "for one scenario, Wilson's over its runs).",
        "",
        f"| {keys[0]} | " + " | ".join(column_labels(grid)) + " |",
        "|---|" + "---|" * len(cols),
    ]
    cells = grid_cells(records, grid)[2]
    for rv, line in zip(rows, cells, strict=True):
        L.append(
            f"| {rv} | " + " | ".join(_success_cell(c).replace("\n", " ") for c in line) + " |"
        )
    return L


def write_sweep_markdown(records: list[Record], grid: dict, path: Path, command: str) -> Path:
    """The success rates as a Markdown table at ``path`` and as JSON beside it."""
    rows, cols, rate, count = grid_table(records, grid)
    write_text_atomic(Path(path), "\n".join(sweep_markdown(records, grid, command)) + "\n")
    summary = {
        "command": command,
        "keys": list(grid),
        "rows": rows,
        "columns": column_labels(grid),
        "success_rate": [[None if np.isnan(v) else float(v) for v in r] for r in rate],
        "plans_per_cell": int(count.max()),
    }
    write_text_atomic(Path(path).with_suffix(".json"), json.dumps(summary, indent=1) + "\n")
    return Path(path)
