"""The kernels' decorator: numba's ``njit(cache=True)``, compiling without the on-disk
cache when it cannot be used.

numba refuses to decorate a ``cache=True`` function when it finds no writable cache folder
(``HOME`` unset or ``/``, a read-only ``NUMBA_CACHE_DIR`` or installation), fails a
compile whose cache entry it cannot write (a full disk) and fails every call whose cache
entry is damaged (a truncated ``.nbc`` file).  :func:`kernel` compiles such a kernel
without the cache instead, and recompiles a damaged entry (writing it again), saying why
once per process on stderr.  Imports nothing from the rest of the package.

numba keeps a cached kernel while its own file is unchanged, though the kernels it calls,
compiled into it, may sit in other files: a kernel edited in ``motion.py`` would live on,
stale, in the cached ``walk_steps``.  So every kernel's cache entry is also keyed by the
sources of all of this folder's modules (:func:`kernels_digest`): any change to any of them
recompiles every kernel.
"""

from __future__ import annotations

import functools
import hashlib
import sys
from collections.abc import Callable
from pathlib import Path

from numba import njit
from numba.core.caching import FunctionCache
from numba.core.dispatcher import Dispatcher

_said = False
_off = False


def say(why: str, then: str = "compiling the planning kernels without it") -> None:
    """One line on stderr, the first time numba's cache cannot be used in this process:
    ``why``, then what happens (``then``)."""
    global _said
    if not _said:
        _said = True
        print(f"repro: {why}; {then}", file=sys.stderr)


def cache_off() -> bool:
    """Whether some kernel of this process compiles without numba's cache."""
    return _off


def _give_up(why: str) -> None:
    global _off
    _off = True
    say(why)


@functools.lru_cache(maxsize=4)
def kernels_digest(folder: Path = Path(__file__).parent) -> str:
    """A hash of the sources of every module in ``folder`` (this one: the kernels call only
    each other, numpy and math)."""
    h = hashlib.sha256()
    for path in sorted(folder.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


class ForgivingCache(FunctionCache):
    """numba's per-function cache, with a damaged entry treated as a miss and an entry that
    cannot be written as no cache, keyed by its file's stamp and :func:`kernels_digest`."""

    def __init__(self, py_func):
        super().__init__(py_func)
        file = self._cache_file
        file._source_stamp = (file._source_stamp, kernels_digest())

    def load_overload(self, sig, target_context):
        try:
            return super().load_overload(sig, target_context)
        except Exception as exc:  # unpickling a truncated file raises anything
            name = self._py_func.__name__
            why = f"numba's cache entry of {name} in {self.cache_path} is damaged"
            say(f"{why} ({type(exc).__name__})", "recompiling it")
            return None

    def save_overload(self, sig, data):
        try:
            super().save_overload(sig, data)
        except OSError as exc:  # read-only or full: numba's error names no file
            self.disable()
            _give_up(f"numba's cache {self.cache_path} cannot be written ({exc.strerror or exc})")
        except Exception:  # a damaged index: start it again, once
            try:
                self.flush()
                super().save_overload(sig, data)
            except Exception as exc:
                self.disable()
                why = f"numba's cache {self.cache_path} cannot be written"
                _give_up(f"{why} ({type(exc).__name__})")


def kernel(fn: Callable) -> Callable:
    """``numba.njit(fn, cache=True)``, with a :class:`ForgivingCache`; without a cache
    (after one line on stderr) when no folder numba looks in is writable; ``fn`` itself
    under ``NUMBA_DISABLE_JIT=1``."""
    compiled = njit(fn)
    if isinstance(compiled, Dispatcher):
        try:
            compiled._cache = ForgivingCache(fn)  # what enable_caching() sets, forgiving
        except RuntimeError:  # numba: "cannot cache function ...: no locator available"
            _give_up("no writable folder for numba's cache (set NUMBA_CACHE_DIR to one)")
    return compiled
