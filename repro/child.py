"""Work in a child process of its own, stopped at a time limit.

Code this package cannot vouch for (a plug-in planner, its import) may loop for ever, call
``os._exit`` or crash the interpreter.  :func:`in_child` forks, runs the work in the child
and reads what it returns back through a pipe (pickled); a child still working at the
limit is killed with its whole process group.  The child dies with its parent
(:func:`die_with_parent`), so killing a run leaves no orphan at work.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import pickle
import select
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

PR_SET_PDEATHSIG = 1
"""Linux's prctl option: the signal a process gets when its parent dies."""


@dataclass(frozen=True)
class Outcome:
    """How a child's work ended: ``value`` what it returned (when ``returned``), or why
    not (``why``: the time limit was reached, or how the process ended)."""

    returned: bool
    value: Any = None
    why: str = ""
    timed_out: bool = False


def die_with_parent() -> bool:
    """Ask the kernel for SIGKILL when the parent dies (Linux); whether that was set."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def in_child(work: Callable[[], Any], limit: float) -> Outcome:
    """``work()`` in a forked child whose stdout goes to this process's stderr, and what
    it returned; a child still working after ``limit`` seconds (s, > 0) is killed, and
    one that ends without returning (it exited, was killed, raised) is said so."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: work, send, and leave without running the parent's exit code
        os.close(read_end)
        code = 0
        try:
            os.setpgid(0, 0)  # a group of its own: its helpers end with it
            die_with_parent()
            signal.signal(signal.SIGINT, signal.SIG_DFL)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            os.dup2(2, 1)  # what it writes to stdout, even below Python, goes to stderr
            data = pickle.dumps(work(), protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write_end, "wb") as out:
                out.write(data)
        except BaseException as exc:  # noqa: BLE001 - the child reports, never raises
            try:
                print(f"repro: the child process failed: {exc!r}", file=sys.stderr)
            finally:
                code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    try:
        chunks, timed_out, status = _collect(pid, read_end, limit)
    finally:  # the child's group (its helpers too) ends with the work, or an interrupt
        with contextlib.suppress(OSError):
            os.killpg(pid, signal.SIGKILL)
        with contextlib.suppress(ChildProcessError):
            os.waitpid(pid, 0)
    if timed_out:
        return Outcome(False, why=f"time limit of {limit:g} s reached", timed_out=True)
    try:
        return Outcome(True, pickle.loads(b"".join(chunks)))
    except Exception:  # noqa: BLE001 - nothing or half a result came back
        if os.WIFSIGNALED(status):
            how = f"was killed by signal {os.WTERMSIG(status)}"
        else:
            how = f"exited with code {os.WEXITSTATUS(status)}"
        return Outcome(False, why=how)


def _collect(pid: int, read_end: int, limit: float) -> tuple[list[bytes], bool, int]:
    """Read the child's result until it closes its end or ends (a helper of its that keeps
    the pipe open does not hold the work), or until ``limit`` s: (the bytes, whether the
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
