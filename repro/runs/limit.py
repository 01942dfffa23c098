"""One plan in a child process of its own, stopped at a time limit.

A plug-in planner is code this package cannot vouch for: it may loop for ever, call
``os._exit`` or crash the interpreter.  :func:`run_limited` forks, plans in the child and
reads its :class:`~repro.planners.result.PlanResult` back through a pipe; a child still
planning at the limit is killed and the plan is a failure with reason "time limit", and a
child that ends without a result is a failure naming how it ended.  Either way the run of
many plans goes on.  The child dies with its parent (``PR_SET_PDEATHSIG``), so killing a
run leaves no orphan planning.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import select
import signal
import sys
import time
from collections.abc import Callable

import numpy as np

from ..planners.params import PlannerParams
from ..planners.result import PlanResult
from ..robot.kinematics import wrist_centre
from ..scenarios.model import Scenario
from .workers import die_with_parent

PLUGIN_TIME_LIMIT = 60.0
"""Seconds a plug-in's plan may take when no ``--time-limit`` is given."""


def failed_result(
    scenario: Scenario, planner: str, seed: int, backend: str, params: PlannerParams, why: str
) -> PlanResult:
    """A plan that failed before it could say anything: the start alone, ``why`` its
    reason."""
    q = np.zeros((1, 6))
    q[0, : len(scenario.start)] = scenario.start
    end = wrist_centre(q[:, :3])
    return PlanResult(
        success=False,
        reason=why,
        planner=planner,
        seed=seed,
        backend=backend,
        scenario=scenario.name,
        joints=q,
        end_points=end,
        extreme_points=[],
        params=params,
        final_distance=float(np.linalg.norm(end[-1] - np.asarray(scenario.goal, dtype=float))),
    )


def run_limited(
    plan: Callable[[], PlanResult], limit: float, fail: Callable[[str], PlanResult]
) -> PlanResult:
    """``plan()`` in a forked child, its result read back; ``fail(reason)`` when the child
    is still planning after ``limit`` seconds (it is killed) or ends without a result."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: plan, send, and leave without running the parent's exit code
        os.close(read_end)
        code = 0
        try:
            os.setpgid(0, 0)  # a group of its own: its helpers end with it
            die_with_parent()
            signal.signal(signal.SIGINT, signal.SIG_DFL)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            os.dup2(2, 1)  # what it writes to stdout, even below Python, goes to stderr
            data = pickle.dumps(plan(), protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write_end, "wb") as out:
                out.write(data)
        except BaseException as exc:  # noqa: BLE001 - the child reports, never raises
            try:
                print(f"repro: the plan's process failed: {exc!r}", file=sys.stderr)
            finally:
                code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    try:
        chunks, timed_out, status = _collect(pid, read_end, limit)
    finally:  # the child's group (its helpers too) ends with the plan, or an interrupt
        with contextlib.suppress(OSError):
            os.killpg(pid, signal.SIGKILL)
        with contextlib.suppress(ChildProcessError):
            os.waitpid(pid, 0)
    if timed_out:
        return fail(f"time limit of {limit:g} s reached (the plan was stopped)")
    try:
        return pickle.loads(b"".join(chunks))
    except Exception:  # noqa: BLE001 - nothing or half a result came back
        if os.WIFSIGNALED(status):
            how = f"was killed by signal {os.WTERMSIG(status)}"
        else:
            how = f"exited with code {os.WEXITSTATUS(status)}"
        return fail(f"the planner's process {how} before returning a plan")


def _collect(pid: int, read_end: int, limit: float) -> tuple[list[bytes], bool, int]:
    """Read the child's result until it closes its end or ends (a helper of its that keeps
    the pipe open does not hold the plan), or until ``limit`` s: (the bytes, whether the
    limit was reached, the child's wait status, 0 when still running)."""
    chunks: list[bytes] = []
    deadline = time.monotonic() + limit
    status, ended = 0, False
    with os.fdopen(read_end, "rb", buffering=0) as pipe:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return chunks, True, status
            ready, _, _ = select.select([pipe], [], [], 0.0 if ended else min(left, 0.1))
            if ready:
                chunk = pipe.read(1 << 20)
                if not chunk:
                    break  # the child closed its end: done, or dead
                chunks.append(chunk)
                continue
            if ended:
                break  # the child is gone and nothing more is waiting
            done, st = os.waitpid(pid, os.WNOHANG)
            if done:
                status, ended = st, True
    if not ended:
        _, status = os.waitpid(pid, 0)
    return chunks, False, status
