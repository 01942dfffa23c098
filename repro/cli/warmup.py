"""The kernels' warm-up before a command plans, and the one line a command says when it
compiles them (once per installation: later runs load them from numba's cache).
"""

from __future__ import annotations

import sys

from ..kernels.jit import cache_off
from ..runs.warm import COMPILE_SECONDS, warm

NOTICE = (
    f"repro: compiling the planning kernels once, about {COMPILE_SECONDS} s; later runs "
    "load them from the cache"
)
NOTICE_NO_CACHE = (
    f"repro: compiling the planning kernels, about {COMPILE_SECONDS} s; without numba's "
    "cache every run compiles them"
)


def warm_kernels() -> None:
    """Compile, or load from the cache, the planning kernels before any plan is timed,
    saying so on stderr (once) when they compile."""
    warm(notify=say_compiling)


def say_compiling() -> None:
    """The ``notify`` of :func:`repro.runs.warm.warm`: :data:`NOTICE` on stderr
    (:data:`NOTICE_NO_CACHE` when numba's cache cannot be used)."""
    print(NOTICE_NO_CACHE if cache_off() else NOTICE, file=sys.stderr, flush=True)
