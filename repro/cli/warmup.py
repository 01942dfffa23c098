"""The kernels' warm-up before a command plans, and the one line a command says when it
compiles them (once per installation: later runs load them from numba's cache).
"""

from __future__ import annotations

import sys

from ..kernels.jit import cache_off
from ..runs.kernel_cache import compiled_on_disk
from ..runs.warm import ARM_COMPILE_SECONDS, COMPILE_SECONDS, warm, warm_arms


def notice(kernels: str, seconds: int, cached: bool = True) -> str:
    """The line that says the ``kernels`` compile, in about ``seconds``; and what later
    runs do (load them, or without numba's cache, ``cached`` False, compile them too)."""
    if cached:
        then = "later runs load them from the cache"
        return f"repro: compiling the {kernels} once, about {seconds} s; {then}"
    then = "without numba's cache every run compiles them"
    return f"repro: compiling the {kernels}, about {seconds} s; {then}"


NOTICE = notice("planning kernels", COMPILE_SECONDS)
NOTICE_NO_CACHE = notice("planning kernels", COMPILE_SECONDS, cached=False)
ARM_NOTICE = notice("arm kernels", ARM_COMPILE_SECONDS)
"""What a command that plans another arm than the PUMA560 says when it compiles."""
ARM_NOTICE_NO_CACHE = notice("arm kernels", ARM_COMPILE_SECONDS, cached=False)


def warm_kernels() -> None:
    """Compile, or load from the cache, the planning kernels before any plan is timed,
    saying so on stderr (once) when they compile."""
    warm(notify=say_compiling)


def ready_kernels(arm: bool = False) -> None:
    """Before a command's one plan: nothing when numba's cache holds this code's kernels
    (:func:`repro.runs.kernel_cache.compiled_on_disk`: each loads at its first call, and the plan
    during which one did is planned again before its time is kept,
    :func:`repro.runs.warm.plan_warm`); else :func:`warm_kernels`, which compiles them
    and says so, or for a plan of another arm than the PUMA560 (``arm``) only the arm
    kernels (:func:`repro.runs.warm.warm_arms`), saying so (:data:`ARM_NOTICE`) when they
    compile."""
    if compiled_on_disk():
        return
    if arm:
        warm_arms(notify=say_compiling_arm)
    else:
        warm_kernels()


def say_compiling() -> None:
    """The ``notify`` of :func:`repro.runs.warm.warm`: :data:`NOTICE` on stderr
    (:data:`NOTICE_NO_CACHE` when numba's cache cannot be used)."""
    print(NOTICE_NO_CACHE if cache_off() else NOTICE, file=sys.stderr, flush=True)


def say_compiling_arm() -> None:
    """The ``notify`` of :func:`repro.runs.warm.warm_arms`: :data:`ARM_NOTICE` on stderr
    (:data:`ARM_NOTICE_NO_CACHE` when numba's cache cannot be used)."""
    print(ARM_NOTICE_NO_CACHE if cache_off() else ARM_NOTICE, file=sys.stderr, flush=True)
