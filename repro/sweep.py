"""Sweeps: lists of independent plans that stream to a JSON-lines file and resume.

A :class:`SweepTask` is self-contained (it carries its scenario's TOML text), so it can be
shipped to a local process pool or to a Dask cluster.  Each finished task appends one line
``{"task_id", "task", "result"}`` to the sweep's file, flushed and fsync'ed at once.
Re-running the same sweep skips the task ids already in the file; a line cut short by a
kill is dropped (the file is truncated back to its last complete line) before appending.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Iterable
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ReproError

PLANNERS = ("improved", "baseline", "rrtconnect", "rrtconnect-simplify")


@dataclass(frozen=True)
class SweepTask:
    """One plan: scenario (TOML text and name), planner, seed, backend, parameter overrides
    as sorted (key, value) pairs, and free tags (e.g. the obstacle count) for grouping."""

    scenario_toml: str
    scenario_name: str
    planner: str = "improved"
    seed: int = 0
    backend: str = "analytic"
    overrides: tuple[tuple[str, Any], ...] = ()
    tags: tuple[tuple[str, Any], ...] = ()
    time_budget: float = 10.0
    """RRT-Connect only: wall-clock guard per query, s (the budget is ``rrt_iterations``)."""
    rrt_iterations: int = 5000
    code: str = ""
    """Hash of the planning code (:func:`repro.experiments.code_hash`), so that a sweep file
    never serves results of older code; empty for ad-hoc tasks."""

    @property
    def task_id(self) -> str:
        blob = json.dumps(asdict(self), sort_keys=True, default=list)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    def describe(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("scenario_toml")
        d.pop("code")
        d["overrides"] = dict(self.overrides)
        d["tags"] = dict(self.tags)
        return d


def summarise(result) -> dict[str, Any]:
    """The compact per-task record kept in a sweep file."""
    d = result.to_json()
    return {
        "success": d["success"],
        "reason": d["reason"],
        "s_sum": d["s_sum"],
        "dtheta_sum": d["dtheta_sum"],
        "dx_sum": d["extra"].get("dense_dx_sum", d["dx_sum"]),
        "extreme_points": d["extreme_points"],
        "final_distance": d["final_distance"],
        "warnings": d["warnings"],
        "plan_s": d["timing"].get("plan_s"),
        "time_guard_hit": d["extra"].get("time_guard_hit", False),
    }


def run_task(task: SweepTask) -> dict[str, Any]:
    """Run one task (in whatever process) and return its line record."""
    from .experiments import code_hash, resolve_params
    from .scenario import parse_scenario
    from .world import open_world

    if task.code and task.code != code_hash():
        raise ReproError(
            f"task {task.task_id}: this worker runs other planning code than the sweep was "
            "made with; install the same version of repro on every worker"
        )
    sc = parse_scenario(task.scenario_toml, task.scenario_name)
    params = resolve_params(sc, dict(task.overrides))
    with open_world(task.backend, sc.balls, params.link_radius) as world:
        if task.planner in ("rrtconnect", "rrtconnect-simplify"):
            from .planners.rrtconnect import plan_rrtconnect

            result = plan_rrtconnect(
                world,
                sc.goal,
                sc.start,
                params,
                task.seed,
                sc.name,
                simplify=task.planner == "rrtconnect-simplify",
                iterations=task.rrt_iterations,
                time_guard=task.time_budget,
            )
        else:
            from .planners import PLANNERS as OURS

            if task.planner not in OURS:
                raise ReproError(f"unknown planner {task.planner!r}; use {', '.join(PLANNERS)}")
            result = OURS[task.planner](world, sc.goal, sc.start, params, task.seed, sc.name)
    return {"task_id": task.task_id, "task": task.describe(), "result": summarise(result)}


def read_done(path: Path) -> dict[str, dict[str, Any]]:
    """The complete records in a sweep file by task id.

    A last line without its newline (a write cut short by a kill) is cut off the file;
    an unreadable line elsewhere is skipped (its task runs again).  A file that does not
    start with a sweep record is refused rather than touched.
    """
    path = Path(path)
    if not path.exists() or path.stat().st_size == 0:
        return {}
    data = path.read_bytes()
    lines = data.split(b"\n")
    torn = lines.pop()  # b"" when the file ends with a newline
    done: dict[str, dict[str, Any]] = {}
    for n, line in enumerate(lines):
        try:
            rec = json.loads(line)
            done[rec["task_id"]] = rec
        except (ValueError, KeyError, TypeError):
            if n == 0:
                raise ReproError(
                    f"{path}: not a sweep results file (its first line is no sweep record); "
                    "give another --out"
                ) from None
    if torn:
        if not lines:
            raise ReproError(f"{path}: not a sweep results file; give another --out")
        with open(path, "r+b") as fh:
            fh.truncate(len(data) - len(torn))
    return done


def _executor(workers: int | None, scheduler: str | None) -> tuple[Executor, Any]:
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise ReproError(
                "--scheduler needs Dask: pip install 'repro[dask]' (package distributed)"
            ) from None
        try:
            client = Client(scheduler, timeout=10)
        except (OSError, ValueError, TypeError) as exc:
            raise ReproError(f"--scheduler {scheduler}: cannot connect: {exc}") from None
        return client.get_executor(), client
    return ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1), None


def run_sweep(
    tasks: Iterable[SweepTask],
    out: Path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Run the tasks not yet in ``out``, appending a line per finished task; return every
    task's record in task order."""
    tasks = list(tasks)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = read_done(out)
    todo = [t for t in dict.fromkeys(tasks) if t.task_id not in done]
    bar = None
    if progress and todo:
        from tqdm import tqdm

        bar = tqdm(
            total=len(tasks),
            initial=len(tasks) - len(todo),
            desc="sweep",
            unit="plan",
            file=sys.stderr,
        )
    if todo:
        with open(out, "ab") as fh:
            if workers == 1 and not scheduler:
                for t in todo:
                    _append(fh, run_task(t), done)
                    if bar:
                        bar.update()
            else:
                ex, client = _executor(workers, scheduler)
                failure = None
                try:
                    pending = {ex.submit(run_task, t): t for t in todo}
                    while pending and failure is None:
                        finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                        for f in finished:
                            task = pending.pop(f)
                            if f.exception() is not None:
                                failure = (task, f.exception())
                                continue
                            _append(fh, f.result(), done)  # finished work is kept
                            if bar:
                                bar.update()
                    for f in pending:
                        f.cancel()
                finally:
                    ex.shutdown(wait=True)  # pending futures were cancelled above
                    if client is not None:
                        client.close()
                if failure is not None:
                    task, exc = failure
                    if isinstance(exc, ReproError):
                        raise exc
                    raise ReproError(
                        f"task {task.task_id} ({task.scenario_name}, {task.planner}, seed "
                        f"{task.seed}) failed: {type(exc).__name__}: {exc}"
                    ) from exc
    if bar:
        bar.close()
    return [done[t.task_id] for t in tasks]


def _append(fh, record: dict[str, Any], done: dict) -> None:
    fh.write((json.dumps(record, allow_nan=True) + "\n").encode())
    fh.flush()
    os.fsync(fh.fileno())
    done[record["task_id"]] = record


# --------------------------------------------------------------------------------------
# Parameter-sensitivity sweeps (``repro sweep``)


def parse_grid(items: list[str]) -> dict[str, list[Any]]:
    """``KEY=V1,V2,...`` strings to typed value lists (types from PlannerParams)."""
    from .params import field_types, parse_set_option

    grid: dict[str, list[Any]] = {}
    types = field_types()
    for item in items:
        if "=" not in item:
            raise ReproError(f"--param {item!r}: expected KEY=V1,V2,...")
        key, raw = item.split("=", 1)
        key = key.strip()
        if key not in types:
            raise ReproError(f"--param: unknown planner parameter '{key}'")
        values = [v for v in raw.split(",") if v.strip()]
        if not values:
            raise ReproError(f"--param {key}: no values")
        grid[key] = [parse_set_option([f"{key}={v.strip()}"])[key] for v in values]
    if not grid:
        raise ReproError("repro sweep: give at least one --param KEY=V1,V2,...")
    return grid


def parse_seeds(text: str) -> list[int]:
    """``0-9`` or ``0,3,5`` to a list of seeds."""
    try:
        if "-" in text:
            lo, hi = text.split("-", 1)
            seeds = list(range(int(lo), int(hi) + 1))
        else:
            seeds = [int(v) for v in text.split(",")]
    except ValueError:
        raise ReproError(f"--seeds {text!r}: expected A-B or A,B,C") from None
    if not seeds:
        raise ReproError(f"--seeds {text!r}: empty")
    return seeds


def expand_scenarios(specs: list[str]) -> list[tuple[str, str]]:
    """Scenario names, files or folders of .toml files to (name, TOML text), validated."""
    from importlib import resources

    from .scenario import builtin_names, load_scenario

    out = []
    for spec in specs:
        p = Path(spec)
        files = sorted(p.glob("*.toml")) if p.is_dir() else [p]
        if p.is_dir() and not files:
            raise ReproError(f"{spec}: no .toml files in this folder")
        for f in files:
            if str(f) in builtin_names() and not f.exists():
                text = (resources.files("repro.scenarios") / f"{f}.toml").read_text()
            else:
                load_scenario(str(f))  # validates, with the file named in errors
                text = f.read_text()
            sc = load_scenario(str(f))
            out.append((sc.name, text))
    return out


def grid_tasks(scenarios, grid, seeds, planner, backend) -> list[SweepTask]:
    import itertools

    from .experiments import code_hash

    code = code_hash()
    keys = list(grid)
    tasks = []
    for combo in itertools.product(*(grid[k] for k in keys)):
        over = tuple(sorted(zip(keys, combo, strict=True)))
        for name, text in scenarios:
            for s in seeds:
                tasks.append(SweepTask(text, name, planner, s, backend, over, over, code=code))
    return tasks


def grid_table(
    records: list[dict], grid: dict[str, list[Any]]
) -> tuple[list, list, np.ndarray, np.ndarray]:
    """Success rate per grid cell: rows = first parameter, columns = the others' combos."""
    import itertools

    keys = list(grid)
    rows = grid[keys[0]]
    cols = list(itertools.product(*(grid[k] for k in keys[1:]))) or [()]
    rate = np.full((len(rows), len(cols)), np.nan)
    count = np.zeros((len(rows), len(cols)), dtype=int)
    for i, rv in enumerate(rows):
        for j, cv in enumerate(cols):
            want = {keys[0]: rv, **dict(zip(keys[1:], cv, strict=True))}
            rs = [r for r in records if r["task"]["overrides"] == want]
            if rs:
                rate[i, j] = np.mean([r["result"]["success"] for r in rs])
                count[i, j] = len(rs)
    return rows, cols, rate, count


def write_heatmap(records, grid, stem: Path, title: str) -> list[Path]:
    from .figures import _plt, save

    plt = _plt()
    keys = list(grid)
    rows, cols, rate, count = grid_table(records, grid)
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(cols), 1.4 + 0.6 * len(rows)))
    im = ax.imshow(100 * rate, vmin=0, vmax=100, cmap="viridis", aspect="auto")
    for i in range(len(rows)):
        for j in range(len(cols)):
            v = rate[i, j]
            ax.text(
                j,
                i,
                "–" if np.isnan(v) else f"{100 * v:.0f}%",
                ha="center",
                va="center",
                color="white" if v < 0.6 else "black",
                fontsize=8,
            )
    ax.set_yticks(range(len(rows)), [f"{keys[0]}={v}" for v in rows])
    col_lab = [
        ", ".join(f"{k}={v}" for k, v in zip(keys[1:], c, strict=True)) or "all" for c in cols
    ]
    ax.set_xticks(range(len(cols)), col_lab, rotation=30, ha="right")
    ax.grid(False)
    fig.colorbar(im, ax=ax, label="success rate [%]")
    ax.set_title(title, fontsize=9)
    return save(fig, stem)


def write_sweep_markdown(records, grid, path: Path, command: str) -> Path:
    from .io import write_text_atomic

    keys = list(grid)
    rows, cols, rate, count = grid_table(records, grid)
    col_lab = [
        ", ".join(f"{k}={v}" for k, v in zip(keys[1:], c, strict=True)) or "all" for c in cols
    ]
    L = [
        f"Sweep `{command}`: success rate of each setting ({len(records)} plans; each cell "
        f"pools {int(count.max())} plans).",
        "",
        f"| {keys[0]} | " + " | ".join(col_lab) + " |",
        "|---|" + "---|" * len(cols),
    ]
    for i, rv in enumerate(rows):
        L.append(
            f"| {rv} | "
            + " | ".join("–" if np.isnan(v) else f"{100 * v:.0f} %" for v in rate[i])
            + " |"
        )
    write_text_atomic(Path(path), "\n".join(L) + "\n")
    summary = {
        "command": command,
        "keys": keys,
        "rows": rows,
        "columns": col_lab,
        "success_rate": [[None if np.isnan(v) else float(v) for v in r] for r in rate],
        "plans_per_cell": int(count.max()),
    }
    write_text_atomic(Path(path).with_suffix(".json"), json.dumps(summary, indent=1) + "\n")
    return Path(path)
