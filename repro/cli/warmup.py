"""The kernels' warm-up before a command plans, and the one line a command says when it
compiles them (once per installation: later runs load them from numba's cache).
"""

from __future__ import annotations

import sys

from ..kernels.jit import cache_off
from ..runs.kernel_cache import compiled_on_disk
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


def ready_kernels() -> None:
    """Before a command's one plan: nothing when numba's cache holds this code's kernels
    (:func:`repro.runs.kernel_cache.compiled_on_disk`: each loads at its first call, and the plan
    during which one did is planned again before its time is kept,
    :func:`repro.runs.warm.plan_warm`); else :func:`warm_kernels`, which compiles them
    and says so."""
    if not compiled_on_disk():
        warm_kernels()


def say_compiling() -> None:
    """The ``notify`` of :func:`repro.runs.warm.warm`: :data:`NOTICE` on stderr
    (:data:`NOTICE_NO_CACHE` when numba's cache cannot be used)."""
    print(NOTICE_NO_CACHE if cache_off() else NOTICE, file=sys.stderr, flush=True)
