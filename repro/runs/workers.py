"""Local worker processes that live no longer than the run that started them.

A worker of :func:`process_pool` ignores SIGINT (the run decides when to stop; a Ctrl-C at
the terminal reaches the whole process group) and dies with its parent: on Linux the kernel
sends it SIGKILL when the parent dies (``prctl(PR_SET_PDEATHSIG)``), and everywhere a
watchdog thread ends it once its parent has changed (the parent died and it was reparented).
:func:`stop` ends a pool at once: queued tasks are cancelled, workers still busy after a
short grace are terminated.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import Executor, ProcessPoolExecutor

from ..child import die_with_parent
from .stop import STOP_SIGNALS
from .warm import warm

WATCH_INTERVAL = 0.5
"""How often a worker's watchdog looks at its parent, s."""
STOP_GRACE = 1.0
"""How long :func:`stop` lets busy workers finish before it terminates them, s."""
POLL = 0.2
"""How often a run waiting on its pool looks for a deferred interrupt, s."""
BROKEN_GRACE = 1.0
"""How long a run whose pool broke waits for the stop signal that may have broken it, s."""
"""The signals that stop a run (:class:`DeferredStop` holds them back while it waits)."""


class DeferredStop:
    """While a run waits on its pool, SIGINT and SIGTERM only set :attr:`asked`; the run
    raises ``KeyboardInterrupt`` itself between waits (:meth:`check`).  Raised by a signal
    handler inside ``concurrent.futures.wait``, the interrupt can leave the futures' locks
    held, and the pool's manager thread then deadlocks when the pool shuts down (the
    process never exits).  Outside the main thread it changes nothing."""

    def __init__(self) -> None:
        self.asked = False
        self._before: dict[int, object] = {}

    def __enter__(self) -> DeferredStop:
        if threading.current_thread() is threading.main_thread():
            self._before = {s: signal.signal(s, self._ask) for s in STOP_SIGNALS}
        return self

    def _ask(self, signum, frame) -> None:
        self.asked = True

    def check(self) -> None:
        """Raise the interrupt a signal asked for, at a point where no lock is held."""
        if self.asked:
            raise KeyboardInterrupt

    def check_within(self, seconds: float) -> None:
        """:meth:`check`, after waiting up to ``seconds`` for a signal to ask: a SIGTERM to
        the whole process group ends the workers as it reaches this process, so the pool
        can break before this process's handler has run."""
        deadline = time.monotonic() + seconds
        while not self.asked and time.monotonic() < deadline:
            time.sleep(0.01)
        self.check()

    def __exit__(self, *exc) -> None:
        for s, handler in self._before.items():
            signal.signal(s, signal.SIG_DFL if handler is None else handler)


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` local processes that die with this one."""
    ctx = multiprocessing.get_context()
    # fork and spawn make the workers this process's children; a forkserver is their parent
    parent = os.getpid() if ctx.get_start_method() in ("fork", "spawn") else 0
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=init_worker, initargs=(parent,)
    )


def init_worker(parent: int = 0) -> None:
    """Set up a worker process: SIGINT ignored, SIGTERM fatal, tied to its parent's life,
    its kernels compiled (:func:`repro.runs.warm.warm`: a forked worker of a warm parent
    inherits them, another loads them from the cache).  ``parent`` is the pid the worker's
    parent must have (0: whatever it is now)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the run's handler, inherited by fork
    die_with_parent()
    watched = os.getppid()
    if parent and watched != parent:  # the parent died before the signal was asked for
        os._exit(1)
    threading.Thread(target=_watch, args=(watched,), name="parent-watch", daemon=True).start()
    warm()


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(WATCH_INTERVAL)
    os._exit(1)  # orphaned: nobody will read this worker's results


def stop(ex: Executor, grace: float = STOP_GRACE) -> None:
    """Shut ``ex`` down without waiting for its queued tasks: they are cancelled, and local
    workers still running after ``grace`` seconds are terminated (then killed)."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    results = getattr(ex, "_result_queue", None)  # shutdown forgets these two
    manager = getattr(ex, "_executor_manager_thread", None)
    try:
        ex.shutdown(wait=False, cancel_futures=True)
    except TypeError:  # an executor without cancel_futures (its futures were cancelled)
        ex.shutdown(wait=False)
    for end in (None, "terminate", "kill"):
        if end is not None:
            for p in procs:
                if p.is_alive():
                    getattr(p, end)()
        deadline = time.monotonic() + grace
        while any(p.is_alive() for p in procs) and time.monotonic() < deadline:
            time.sleep(0.02)
    if procs and not any(p.is_alive() for p in procs):
        _unstick(manager, results)


UNSTICK_AFTER = 0.5
"""s: how long a stopped pool's manager thread may take to end once its workers are dead
before :func:`_unstick` takes it for stuck."""


def _unstick(manager: threading.Thread | None, results: object) -> None:
    """End the wait of a stopped pool's manager thread on a half-written result.  A worker
    killed while it wrote a result leaves half a message in the result pipe, and the
    manager thread then waits for the rest for ever (so does the interpreter's exit, which
    joins it).  With every worker dead, this process holds the pipe's last writing end:
    closing it ends that wait, after the thread's own list of unfinished tasks, whose
    futures this run cancelled or gave up, is emptied (it would try to fail them)."""
    if manager is None:
        return
    manager.join(UNSTICK_AFTER)
    if not manager.is_alive():
        return
    items = getattr(manager, "pending_work_items", None)
    if isinstance(items, dict):
        items.clear()
    writer = getattr(results, "_writer", None)
    if writer is not None:
        with contextlib.suppress(OSError):
            writer.close()
