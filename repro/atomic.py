"""Atomic file output: a file is either absent, the old version, or complete.

Only a regular file is replaced: a symbolic link is followed and its target replaced (the
link stays), and anything else (a device such as ``/dev/null``, a FIFO, the caller's open
files ``/dev/stdout`` and ``/proc/self/fd/N``, ``-`` for standard output) is written
through, as it stands.
"""

from __future__ import annotations

import errno
import json
import math
import os
import re
import stat
import sys
import tempfile
import time
from pathlib import Path
from typing import Any


def shown(path: str | Path) -> str:
    """A path (or any user-supplied text) as a one-line message may show it: as it is when
    every character is printable, else its ``repr``, so that escape sequences and newlines
    are never echoed raw to a terminal."""
    text = str(path)
    return text if text.isprintable() else repr(text)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


STDOUT = "-"
"""The output path that means standard output."""

_OPEN_FILE = re.compile(r"/dev/(stdout|stderr|fd/\d+)|/proc/(self|\d+)/fd/\d+")


def written_through(path: str | Path) -> bool:
    """Whether ``path`` is written as it stands, not replaced by a rename: ``-``, a path
    that names an open file of the process (``/dev/stdout``, ``/dev/fd/N``,
    ``/proc/self/fd/N``), or anything that exists and is neither a regular file nor a
    folder (a device, a FIFO, a socket)."""
    if str(path) == STDOUT or _OPEN_FILE.fullmatch(str(path)):
        return True
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


FIFO_WAIT = 10.0
"""How long a write to a FIFO waits for a process to open it for reading, s."""


def _open_fifo(path: str | Path, wait: float | None = None) -> int:
    """A FIFO opened for writing once a reader holds it open (a plain ``open`` blocks for
    ever without one); ``OSError`` naming the wait when none came within ``wait`` s
    (default :data:`FIFO_WAIT`)."""
    wait = FIFO_WAIT if wait is None else wait
    deadline = time.monotonic() + wait
    while True:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as exc:
            if exc.errno != errno.ENXIO:
                raise
            if time.monotonic() >= deadline:
                why = f"a FIFO that no process opened for reading within {wait:g} s"
                raise OSError(errno.ENXIO, why) from None
            time.sleep(0.05)
            continue
        os.set_blocking(fd, True)
        return fd


def _write_through(path: str | Path, data: bytes) -> None:
    try:
        if str(path) == STDOUT:
            sys.stdout.flush()
            sys.stdout.buffer.write(data)
            sys.stdout.buffer.flush()
            return
        fifo = stat.S_ISFIFO(os.stat(path).st_mode) if os.path.exists(path) else False
        with open(_open_fifo(path), "wb") if fifo else open(path, "wb") as fh:
            fh.write(data)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror or str(exc), shown(path)) from None


def write_bytes_atomic(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename
    (at the target of a symbolic link); what is not a regular file is written through
    (:func:`written_through`).

    An ``OSError`` (no space, no permission, a file where a folder should be) names
    ``path`` itself, not the temporary file."""
    if written_through(path):
        _write_through(path, data)
        return
    given = path
    path = Path(os.path.realpath(path)) if Path(path).is_symlink() else Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        why = f"cannot create its folder {shown(path.parent)}: {exc.strerror or exc}"
        raise OSError(exc.errno, why, shown(given)) from None
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise OSError(exc.errno, exc.strerror or str(exc), shown(given)) from None
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | Path, text: str) -> None:
    """Atomic text write (UTF-8)."""
    write_bytes_atomic(path, text.encode("utf-8"))


def finite_json(obj: Any) -> Any:
    """``obj`` with every non-finite float (NaN, +-inf) replaced by ``None``, in dicts,
    lists and tuples at any depth: strict JSON has no such numbers, a missing one is
    ``null``.  Everything else is returned as it is."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_json(v) for v in obj]
    return obj


def json_text(obj: Any, indent: int | None = None) -> str:
    """``obj`` as strict JSON (non-finite floats as ``null``, :func:`finite_json`)."""
    return json.dumps(finite_json(obj), indent=indent, allow_nan=False)


def write_json_atomic(path: str | Path, obj: Any) -> None:
    """Atomic JSON write, indented, keys in insertion order, trailing newline; a
    non-finite float is written as ``null``."""
    write_text_atomic(path, json_text(obj, indent=1) + "\n")
