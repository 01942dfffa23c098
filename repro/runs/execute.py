"""The one runner: tasks in, records out, each finished plan kept at once.

:func:`execute` plans the tasks its store does not hold yet, in this process, in a local
process pool or on a Dask cluster (``distributed.Client``'s ``concurrent.futures``
executor); the results do not depend on where a task ran.  Tasks go to the workers in
small chunks (:func:`chunks`), a few per worker queued at a time, and every finished task
is put into the store as soon as its chunk arrives, so a run killed at any moment loses
only the chunks in flight (at most :data:`CHUNK` finished plans per worker), and running
it again resumes.  A failing task stops the run with
its name, keeping everything already finished; so does an interrupt
(``KeyboardInterrupt``, also when a SIGTERM to the whole process group broke the pool
first): queued tasks are cancelled and the local workers stopped at once
(:func:`repro.runs.workers.stop`).  The store is held for the whole run
(:meth:`Store.hold`), so that two runs cannot write one results file at once.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import numpy as np

from ..errors import ReproError
from ..planners.catalogue import ARM_PLANNERS
from ..planners.catalogue import COMPLETE as ARM_COMPLETE
from ..planners.catalogue import PAPER_PLANNERS as ARM_PAPER
from ..planners.extras import install_command
from ..planners.motion import ArmChecker
from ..planners.plugins import Answer, PluginPlanner, ask_arm, judge_arm
from ..planners.registry import plan_arm, planner, require
from ..planners.result import PlanResult
from ..scenarios.model import Scenario
from ..world import BACKENDS, open_world
from ..world.obstacles import Ball
from .bounds import check_time_limit, pool_size
from .limit import effective_limit, failed_result, run_limited
from .posed import EXACT
from .record import Record
from .store import Store
from .task import Task, arm_planner_code, code_hash, resolve_params
from .warm import plan_warm, warm
from .workers import BROKEN_GRACE, POLL, DeferredStop, process_pool, stop


def run_plan(
    scenario: Scenario,
    planner_name: str = "improved",
    seed: int = 0,
    backend: str = "bullet",
    overrides: dict[str, Any] | None = None,
    time_limit: float = 0.0,
) -> PlanResult:
    """Plan ``scenario`` with the registry's ``planner_name`` on a fresh world, planned
    again when it was the first of its planner and backend in this process or compiled or
    loaded a kernel (:func:`repro.runs.warm.plan_warm`), so that its time holds no compile
    and no start-up; in a child process, after the warm-up's plans here
    (:func:`repro.runs.warm.warm`), which the child inherits.

    With a ``time_limit`` (s; a plug-in always has one, :data:`~.limit.PLUGIN_TIME_LIMIT`
    by default) the plan runs in a child process of its own and is a failure with reason
    "time limit" when it takes longer, or with how the process ended when it dies
    (:func:`~.limit.run_limited`); the built-ins, bounded by their budgets, plan here."""
    spec = planner(planner_name)
    if backend not in BACKENDS:
        raise ReproError(f"unknown backend {backend!r}; use {' or '.join(BACKENDS)}")
    check_time_limit(time_limit)
    params = resolve_params(scenario, overrides)
    plugin = spec.solve if isinstance(spec.solve, PluginPlanner) else None

    def plan() -> Any:  # a plug-in's plan sends back only its answer, judged below
        with open_world(backend, scenario.balls, params.link_radius) as world:
            if plugin is not None:
                return plugin.ask(world, scenario.problem, params, seed)
            return spec.solve(world, scenario.problem, params, seed)

    limit = effective_limit(planner_name, time_limit)
    balls = tuple(Ball(b.center, b.radius) for b in scenario.balls)  # the judge's own
    if not limit:
        answer = plan_warm(plan, planner_name, backend)
        if plugin is None:
            return answer
        return plugin.judge(answer, balls, scenario.problem, params, seed, backend)

    warm(plans=True)  # forked, against the clock: a plan cannot be its own warm-up
    t0 = time.perf_counter()
    failed: list[PlanResult] = []  # this process's own verdicts: the time limit, a death

    def fail(why: str) -> PlanResult:
        result = failed_result(scenario, planner_name, seed, backend, params, why)
        result.timing["plan_s"] = time.perf_counter() - t0  # the time it was given
        failed.append(result)
        return result

    answer = run_limited(plan, limit, fail)
    if plugin is None or any(answer is f for f in failed):
        return answer
    # a plug-in's answer is judged here, on this process's own scenario and parameters
    # (its process may have changed its own copies of them, or what it sends back)
    judged = plugin.judge(answer, balls, scenario.problem, params, seed, backend)
    judged.timing.setdefault("plan_s", time.perf_counter() - t0)
    return judged


def run_task(task: Task) -> Record:
    """Run one task (in whatever process) and return its record."""
    if task.arm:
        return run_arm_task(task)
    spec = planner(task.planner)
    if task.code and task.code != code_hash(spec.sources, spec.version):
        raise ReproError(
            f"{task.describe()}: this worker runs other planning code than the run was "
            "made with; install the same version of repro on every worker"
        )
    result = run_plan(
        task.scenario(),
        task.planner,
        task.seed,
        task.backend,
        dict(task.overrides),
        task.time_limit,
    )
    return Record.of(result, task)


def run_arm_task(task: Task) -> Record:
    """One plan of another arm than the PUMA560 (:mod:`repro.runs.posed`): the arm planner
    on the task's posed scenario, planned again when it was the first of its planner in
    this process or a kernel compiled or loaded meanwhile (:func:`~.warm.plan_warm`), so
    that its time holds no compile; the record re-checks its path densely."""
    if task.code and task.code != arm_planner_code(task.planner):
        raise ReproError(
            f"{task.describe()}: this worker runs other planning code than the run was "
            "made with; install the same version of repro on every worker"
        )
    p = task.posed()
    params = task.params()
    settings = task.settings()
    k = settings.moved(p.chain.name, p.chain.dof)
    if task.planner not in ARM_PLANNERS:  # a plug-in: in a process of its own, judged here
        return Record.of_arm(_arm_plugin(task, p, params, k), task, p, params, k)

    def plan() -> Any:
        return plan_arm(task.planner, p.world, p.problem, params, settings, task.seed)

    answer = plan_warm(plan, task.planner, EXACT)
    return Record.of_arm(answer, task, p, params, k)


def _arm_plugin(task: Task, p: Any, params: Any, k: int) -> Any:
    """A plug-in's plan on another arm: asked in a child process under its time limit
    (:func:`~.limit.run_limited`; the arm's checker kernels loaded here first, so that its
    time holds no compile), its answer judged in this process
    (:func:`~repro.planners.plugins.judge_arm`)."""
    spec = planner(task.planner)
    solve = spec.solve.solve if isinstance(spec.solve, PluginPlanner) else spec.solve
    start = np.asarray(p.problem.start, dtype=float)
    warm_checker = ArmChecker(p.world)
    warm_checker.colliding(start)
    warm_checker.free(start, start)
    limit = effective_limit(task.planner, task.time_limit)

    def ask() -> Answer:
        return ask_arm(task.planner, solve, p.world, p.problem, params, task.seed, k)

    def fail(why: str) -> Answer:
        return Answer(None, why, plan_s=float(limit))

    answer = run_limited(ask, limit, fail)
    return judge_arm(answer, p.world, p.problem, params, k, task.planner)


def executor(workers: int | None, scheduler: str | None) -> tuple[Executor, Any]:
    """A local process pool of ``workers`` (default: the cores), or the executor of the Dask
    scheduler at ``scheduler`` with its client (to close)."""
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise ReproError(
                f"--scheduler needs Dask: {install_command('dask')} (package distributed)"
            ) from None
        try:
            client = Client(scheduler, timeout=10)
        except (OSError, ValueError, TypeError) as exc:
            raise ReproError(f"--scheduler {scheduler}: cannot connect: {exc}") from None
        return client.get_executor(), client
    return process_pool(workers or os.cpu_count() or 1), None


def execute(
    tasks: Iterable[Task],
    store: Store,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    desc: str = "planning",
    notify: Callable[[], None] | None = None,
) -> list[Record]:
    """Every task's record in task order, planning only those ``store`` lacks.

    With tasks to plan here or in a local pool, the kernels are compiled first, in this
    process (:func:`repro.runs.warm.warm`, ``notify`` called if that compiles), so that no
    record's time holds a compile and forked workers start with them compiled."""
    tasks = list(tasks)
    unique = list(dict.fromkeys(tasks))  # targets may share runs
    require(t.planner for t in unique if not t.arm)  # a missing extra: refused before any work
    require(  # another arm's improved-complete falls back to OMPL's RRT-Connect
        "rrtconnect" if t.planner == ARM_COMPLETE else t.planner
        for t in unique
        if t.arm and t.planner not in ARM_PAPER
    )
    with store.hold():
        done = store.load(unique)
        for t in unique:  # a record is its task's answer, or it is planned again
            rec = done.get(t.task_id)
            if rec is not None and not answers(rec, t):
                del done[t.task_id]
                print(
                    f"repro: warning: the stored record of {t.describe()} says it is "
                    f"{rec.scenario}, {rec.planner}, seed {rec.seed}, {rec.backend}; planned again",
                    file=sys.stderr,
                )
        todo = [t for t in unique if t.task_id not in done]
        if todo and not scheduler:  # plans against a clock are forked: warmed by plans
            warm(notify, plans=any(effective_limit(t.planner, t.time_limit) for t in todo))
        bar = None

        def keep(record: Record) -> None:
            done[record.task_id] = store.put(record)
            if bar:
                bar.update()

        try:
            if progress and todo:
                from tqdm import tqdm

                bar = tqdm(
                    total=len(unique),
                    initial=len(unique) - len(todo),
                    desc=desc,
                    unit="plan",
                    file=sys.stderr,
                )
            if not scheduler and (workers == 1 or len(todo) == 1):
                for t in todo:
                    keep(run_task(t))
            elif todo:
                _in_pool(todo, keep, workers, scheduler)
        finally:
            if bar:
                bar.close()  # before anyone prints why the run stopped
    return [done[t.task_id] for t in tasks]


def answers(record: Record, task: Task) -> bool:
    """Whether ``record`` says it is the plan of ``task`` (its scenario, planner, seed and
    backend), as every record made since the task decides its identity does."""
    return (record.scenario, record.planner, record.seed, record.backend) == (
        task.scenario_name,
        task.label_planner,
        task.seed,
        task.backend,
    )


def run_tasks(tasks: list[Task]) -> tuple[list[Record], ReproError | None]:
    """:func:`run_task` over a chunk of tasks (one trip to a worker), stopping at the first
    that fails: the records made, and the failure as a :class:`ReproError` naming that task
    (None when all ran), which any worker can send back."""
    out: list[Record] = []
    for t in tasks:
        try:
            out.append(run_task(t))
        except (Exception, SystemExit) as exc:
            return out, exc if isinstance(exc, ReproError) else failed(t, exc)
    return out, None


def failed(task: Task, exc: BaseException) -> ReproError:
    """The run's error for ``task`` failing with ``exc``."""
    if isinstance(exc, BrokenProcessPool):
        return ReproError(
            f"a planning worker died (killed, or out of memory) while {task.describe()} was "
            "planned or queued; the plans finished before are kept: run the command again to "
            "resume"
        )
    return ReproError(f"{task.describe()} failed: {type(exc).__name__}: {exc}")


CHUNK = 8
"""At most this many tasks go to a worker at a time (fewer when there are few to share)."""
IN_FLIGHT = 2
"""Chunks queued per worker: enough to keep every worker busy, few enough that waiting on
them stays cheap and an interrupt loses little."""


def chunks(todo: list[Task], workers: int) -> list[list[Task]]:
    """``todo`` in order, in chunks of at most :data:`CHUNK`, small enough that each worker
    gets at least eight of them."""
    size = max(1, min(CHUNK, len(todo) // (8 * workers)))
    return [todo[i : i + size] for i in range(0, len(todo), size)]


def _in_pool(todo: list[Task], keep, workers: int | None, scheduler: str | None) -> None:
    if not scheduler:
        workers = pool_size(workers, len(todo))
    ex, client = executor(workers, scheduler)
    n_workers = workers or os.cpu_count() or 1
    queue = iter(chunks(todo, n_workers))
    failure = None
    pending: dict[Future, list[Task]] = {}
    complete = False

    def refill() -> tuple[Task, BaseException] | None:
        """Queue chunks until the pool holds its share; a pool that broke meanwhile is
        returned with the first task it refused."""
        while len(pending) < IN_FLIGHT * n_workers:
            chunk = next(queue, None)
            if chunk is None:
                return None
            try:
                pending[ex.submit(run_tasks, chunk)] = chunk
            except BrokenProcessPool as exc:
                return chunk[0], exc
        return None

    try:
        with DeferredStop() as stop_asked:
            failure = refill()
            while pending and failure is None:
                stop_asked.check()
                finished, _ = wait(pending, timeout=POLL, return_when=FIRST_COMPLETED)
                for f in finished:
                    chunk = pending.pop(f)
                    if f.exception() is not None:
                        failure = (chunk[0], f.exception())
                        continue
                    records, exc = f.result()
                    for record in records:
                        keep(record)  # finished work is kept
                    if exc is not None:
                        failure = (chunk[len(records)], exc)
                if failure is None:
                    failure = refill()
            if failure is not None and isinstance(failure[1], BrokenProcessPool):
                stop_asked.check_within(BROKEN_GRACE)  # a signal to the group may have broken it
        complete = not pending and failure is None
    finally:
        for f in pending:
            f.cancel()
        if complete:
            ex.shutdown(wait=True)
        else:  # failed or interrupted: what is queued or running now is not kept
            stop(ex)
        if client is not None:
            client.close()
    if failure is not None:
        task, exc = failure
        if isinstance(exc, ReproError):
            raise exc
        raise failed(task, exc) from exc
