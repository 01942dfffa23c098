"""What the planning kernels hold in this process, and what numba's on-disk cache holds for
them: the warm-up's record.

A kernel of :mod:`repro.kernels` holds one compiled version per argument types it has
been called with (numba's ``signatures``), each compiled or loaded from numba's cache at
its first call.  :func:`loaded` counts them, so that a plan during which one was added can
be told (:func:`repro.runs.warm.plan_warm`).

The warm-up (:func:`repro.runs.warm.warm`) leaves a record in numba's cache folder of the
kernels: every kernel's argument types it held, keyed by this installation's planning code
and the versions of Python, numpy and numba, which all decide the types the planners pass
(:func:`record_path`).  A later warm-up of the same code loads those (a few milliseconds
each, :func:`load_record`) instead of planning; and a record says the kernels are compiled
on disk (:func:`compiled_on_disk`), so that a command that plans once need not warm up.
"""

from __future__ import annotations

import hashlib
import importlib
import pickle
import pkgutil
import platform
import sys
from collections.abc import Iterable
from pathlib import Path

import numba
import numpy as np

from .. import kernels
from ..atomic import write_bytes_atomic
from ..kernels.jit import cache_off
from .task import code_hash

RECORD = "repro-warm-{key}.pickle"
"""The warm-up's record in numba's cache folder of the kernels (:func:`record_path`)."""


def dispatchers() -> dict[str, object]:
    """Every compiled kernel of :mod:`repro.kernels` by ``module.name``: the objects with
    numba's ``signatures`` (one entry per argument types compiled or loaded so far)."""
    out = {}
    for info in pkgutil.iter_modules(kernels.__path__):
        module = importlib.import_module(f"{kernels.__name__}.{info.name}")
        for name, obj in vars(module).items():
            if hasattr(obj, "signatures") and getattr(obj, "__module__", "") == module.__name__:
                out[f"{module.__name__}.{name}"] = obj
    return out


def imported() -> list:
    """The compiled kernels of the kernel modules imported so far (cheaper than
    :func:`dispatchers`, which imports every one)."""
    prefix = f"{kernels.__name__}."
    return [
        obj
        for name, module in list(sys.modules.items())
        if name.startswith(prefix)
        for obj in list(vars(module).values())
        if hasattr(obj, "signatures") and getattr(obj, "__module__", "") == name
    ]


def loaded() -> int:
    """How many argument types the kernels imported so far hold: one per compile or load
    in this process (a kernel module imported later holds none yet)."""
    return sum(len(d.signatures) for d in imported())


def cache_misses(compiled: Iterable | None = None) -> int:
    """How many compiles the kernels (default: :func:`dispatchers`) have started in this
    process: argument types that missed numba's on-disk cache."""
    compiled = dispatchers().values() if compiled is None else compiled
    return sum(sum(d.stats.cache_misses.values()) for d in compiled)


def record_path() -> Path | None:
    """Where the warm-up's record of this code lives: in numba's cache folder of the
    kernels, named by a hash of the planning code (:func:`~.task.code_hash`: the kernels,
    the planners and the warm-up included) and of the Python, numpy and numba versions;
    None when the kernels compile without numba's cache (``NUMBA_DISABLE_JIT=1``, no
    writable folder)."""
    held = imported() or list(dispatchers().values())
    folder = next((d.stats.cache_path for d in held if d.stats.cache_path), None)
    if folder is None or cache_off():
        return None
    versions = f"{platform.python_version()} {np.__version__} {numba.__version__}"
    key = hashlib.sha256(f"{code_hash()}\n{versions}".encode()).hexdigest()[:24]
    return Path(folder) / RECORD.format(key=key)


def compiled_on_disk() -> bool:
    """Whether a warm-up of this code left its record (:func:`record_path`): numba's cache
    then holds every kernel the planners use, compiled, and each loads at its first call."""
    path = record_path()
    return path is not None and path.is_file()


def recorded() -> tuple[dict[str, list], bool] | None:
    """The record of this code's warm-up: every kernel's (``module.name``) argument types
    (numba's types, pickled), and whether that warm-up compiled (then the kernels also
    held what their compiles asked of the kernels they call, which no later process
    loads); None when there is none or it cannot be read."""
    path = record_path()
    if path is None:
        return None
    try:
        kernels_, compiled = pickle.loads(path.read_bytes())
    except Exception:  # absent, truncated, or of types this numba lacks: plan instead
        return None
    return (kernels_, compiled) if isinstance(kernels_, dict) else None


def load_record(record: dict[str, list]) -> bool:
    """Compile each kernel for the argument types of ``record`` (found in numba's cache:
    loaded); False when it names a kernel this code lacks or types that do not fit."""
    found = dispatchers()
    if not set(record) <= set(found):
        return False
    try:
        for name, signatures in record.items():
            for sig in signatures:
                found[name].compile(sig)
    except Exception:  # numba's errors for types that do not fit are of many classes
        return False
    return True


def write_record(compiled: bool) -> None:
    """Record every kernel's argument types (:func:`recorded`) and whether the warm-up
    ``compiled``, replacing the records of other code; nothing when the kernels compile
    without numba's cache, or the record cannot be written (the next warm-up then plans
    again)."""
    path = record_path()
    if path is None:
        return
    held = {name: list(d.signatures) for name, d in dispatchers().items() if d.signatures}
    try:
        write_bytes_atomic(path, pickle.dumps((held, compiled)))
        for old in path.parent.glob(RECORD.format(key="*")):
            if old != path:
                old.unlink(missing_ok=True)
    except OSError:
        pass
