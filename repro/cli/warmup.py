"""The kernels' warm-up before a command plans, and the one line a command says when it
compiles them (once per installation: later runs load them from numba's cache).
"""

from __future__ import annotations

import sys

from ..runs.warm import COMPILE_SECONDS, warm

NOTICE = (
    f"repro: compiling the planning kernels once, about {COMPILE_SECONDS} s; later runs "
    "load them from the cache"
)


def warm_kernels() -> None:
    """Compile, or load from the cache, the planning kernels before any plan is timed,
    saying so on stderr (once) when they compile."""
    warm(notify=say_compiling)


def say_compiling() -> None:
    """The ``notify`` of :func:`repro.runs.warm.warm`: :data:`NOTICE` on stderr."""
    print(NOTICE, file=sys.stderr, flush=True)
