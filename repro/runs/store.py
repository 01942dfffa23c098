"""Where finished plans are kept, so that no run plans anything twice.

Two stores, one interface (``load(tasks)`` and ``put(record)``), both safe against a kill
at any moment:

* :class:`ResultDir`: one JSON file per task, ``ROOT/<scenario folder>/<label>-<id>.json``
  (the folder is :func:`folder_name` of the scenario's name, never the name itself),
  written atomically (a reproduction's cache; figures and tables read it);
* :class:`ResultLines`: one JSON line per task in a single file, flushed at once and
  fsync'ed at most every :data:`SYNC_EVERY` seconds and when the run ends (a sweep's or
  benchmark's results, without the path arrays unless asked to keep
  them, ``repro sweep --keep-paths``).  A line cut short by a
  kill is dropped (the file is truncated back to its last complete line), and so is a
  first line cut short (the file is emptied).  While a run holds the file
  (:meth:`ResultLines.hold`, an advisory lock), another run is refused it.

A file that cannot be read back as a record counts as missing: its task runs again (a
damaged one of :class:`ResultDir` is named on stderr).
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import os
import re
import sys
import time
from collections.abc import Iterable, Iterator
from contextlib import AbstractContextManager
from pathlib import Path
from typing import Any, BinaryIO, Protocol

try:
    import fcntl
except ImportError:  # not POSIX: results files are not locked
    fcntl = None  # type: ignore[assignment]

from ..atomic import finite_json, shown, write_json_atomic
from ..errors import ReproError
from .record import ImpossibleRecord, Record
from .task import Task


class Store(Protocol):
    """Finished plans by task id."""

    def load(self, tasks: Iterable[Task]) -> dict[str, Record]: ...

    def put(self, record: Record) -> Record:
        """Keep ``record``; returns it as the store will give it back."""
        ...

    def hold(self) -> AbstractContextManager[object]:
        """Hold the store for one run (:func:`repro.runs.execute.execute` loads and puts
        inside it); raises :class:`ReproError` when another run holds it."""
        ...


SLUG_CHARS = 40
"""At most this many characters of a scenario's name in its folder's name."""


def folder_name(scenario_name: str) -> str:
    """The results folder of a scenario named ``scenario_name``: the name's ASCII letters,
    digits and ``-_.`` (each run of other characters one ``_``, no leading or trailing
    ``._-``, at most :data:`SLUG_CHARS` of them), then ``-`` and 8 hex digits of the
    SHA-256 of the whole name.  It is one path component whatever the name (``..``, an
    absolute path, 100 "あ"), at most 49 characters, and distinct names get distinct
    folders (up to the hash)."""
    slug = re.sub(r"[^A-Za-z0-9._-]+", "_", scenario_name).strip("._-")[:SLUG_CHARS]
    digest = hashlib.sha256(scenario_name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return f"{slug.rstrip('._-') or 'scenario'}-{digest}"


class ResultDir:
    """One JSON file per task under ``root``."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self._paths: dict[str, Path] = {}

    def path(self, task: Task) -> Path:
        """Where ``task``'s record lives."""
        folder = folder_name(task.scenario_name)
        return self.root / folder / f"{task.label()}-{task.task_id[:16]}.json"

    def load(self, tasks: Iterable[Task]) -> dict[str, Record]:
        """The records of ``tasks`` that have a readable file; a damaged file (cut short,
        or not the record of its task) is named on stderr and its task planned again."""
        done = {}
        for task in tasks:
            path = self.path(task)
            self._paths[task.task_id] = path
            if path.is_file():
                try:
                    rec = Record.from_json(json.loads(path.read_bytes()))
                    if rec.task_id != task.task_id:
                        raise ValueError("the record of another task")
                    done[task.task_id] = rec
                except ImpossibleRecord as exc:
                    print(f"repro: warning: {path}: {exc}; planned again", file=sys.stderr)
                except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
                    print(f"repro: warning: {path}: damaged, planned again", file=sys.stderr)
        return done

    def hold(self) -> AbstractContextManager[object]:
        """Nothing to hold: each file is written atomically (two runs write the same)."""
        return contextlib.nullcontext()

    def put(self, record: Record) -> Record:
        write_json_atomic(self._paths[record.task_id], record.to_json())
        return record


RECORD_START = b'{"success": '
"""How every line of a results file begins (:meth:`Record.to_json` in ``json.dumps``)."""


SYNC_EVERY = 1.0
"""s: how long :class:`ResultLines` lets flushed lines wait for an fsync (a line flushed
survives a kill of the run; one not yet synced can be lost with the machine, and its task
then runs again)."""


RECORD_FIELDS = frozenset(f.name for f in dataclasses.fields(Record))
REQUIRED_FIELDS = frozenset(
    f.name
    for f in dataclasses.fields(Record)
    if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
)


def this_version(d: dict[str, Any]) -> bool:
    """Whether the stored dict ``d`` has this version's record fields (every required one
    and no other), so that a record it does not give is damaged, not older."""
    return REQUIRED_FIELDS <= set(d) <= RECORD_FIELDS


def _outcome(record: Record) -> dict[str, Any]:
    """What two records of one plan must agree on: everything but the time it took, the
    machine it ran on and whether the path arrays were kept."""
    d = record.to_json(with_path=False)
    d.pop("timing")
    d.pop("machine")
    return d


class ResultLines:
    """One JSON line per task in the file ``path``; each record's path arrays (``joints``,
    ``end_points``) are written only with ``keep_paths`` (else ``null``)."""

    def __init__(self, path: str | Path, keep_paths: bool = False) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_file():  # a FIFO or device would block
            kind = "a folder" if self.path.is_dir() else "not a regular file (a FIFO or device)"
            raise ReproError(
                f"{shown(str(path))}: {kind}; the results file is read back, so it must be a "
                "regular file: give another --out"
            )
        self.keep_paths = keep_paths
        self._noted = False  # the note on other versions' records is printed once
        self._synced = -math.inf  # when the file was last fsync'ed (time.monotonic)
        self._unsynced = False
        self._fh: BinaryIO | None = None  # open for appending while a run holds the file

    def load(self, tasks: Iterable[Task] = ()) -> dict[str, Record]:
        """The complete records in the file by task id (all of them, not only ``tasks``'s).

        A last line without its newline is cut off the file (when it is the only line, the
        first write of a killed run, only if it begins like a record); an unreadable or
        impossible line elsewhere is skipped with a warning (its task runs again), and so
        are records written by another version of repro (a note on stderr counts them).
        The same plan recorded twice (files joined) is read once; two lines that disagree
        on one plan's outcome, and a file of which no line is a record, are refused rather
        than touched.
        """
        path = self.path
        if not path.exists() or path.stat().st_size == 0:
            return {}
        data = path.read_bytes()
        lines = data.split(b"\n")
        torn = lines.pop()  # b"" when the file ends with a newline
        done: dict[str, Record] = {}
        where: dict[str, int] = {}  # the line each kept record was read from
        stale, damaged, impossible = 0, [], 0
        for n, line in enumerate(lines):
            try:
                d = json.loads(line)
            except (ValueError, RecursionError):
                d = None
            try:
                rec = Record.from_json(d)
            except (ImpossibleRecord, ValueError, KeyError, TypeError, AttributeError) as exc:
                if isinstance(d, dict) and "task_id" in d and "planner" in d:
                    if isinstance(exc, ImpossibleRecord) or this_version(d):
                        impossible += 1
                        why = (
                            exc if isinstance(exc, ImpossibleRecord) else "a value of a wrong type"
                        )
                        print(
                            f"repro: warning: {path}: line {n + 1}: {why}; planned again",
                            file=sys.stderr,
                        )
                    else:
                        stale += 1  # a record of another version: its task runs again
                else:
                    damaged.append(n + 1)
                continue
            first = done.get(rec.task_id)
            if first is not None and _outcome(first) != _outcome(rec):
                raise ReproError(
                    f"{path}: lines {where[rec.task_id]} and {n + 1} hold different records of "
                    f"one plan ({rec.scenario}, {rec.planner}, seed {rec.seed}); delete the "
                    "one not to trust, or give another output file"
                )
            if first is None:  # the same plan twice (files joined): the first is kept
                done[rec.task_id], where[rec.task_id] = rec, n + 1
        if damaged and not (done or stale or impossible):
            raise ReproError(
                f"{path}: not a results file (no line of it is a plan record); "
                "give another output file"
            )
        if damaged:
            shown_lines = ", ".join(map(str, damaged[:5])) + (", ..." if len(damaged) > 5 else "")
            print(
                f"repro: warning: {path}: {len(damaged)} damaged line(s) ({shown_lines}) "
                "skipped (any plan they held is planned again)",
                file=sys.stderr,
            )
        if stale and not self._noted:
            self._noted = True
            print(
                f"{path}: {stale} record(s) written by another version of repro are not "
                "reused (their tasks run again; delete the file to drop them)",
                file=sys.stderr,
            )
        if torn:
            if not lines and not (torn.startswith(RECORD_START) or RECORD_START.startswith(torn)):
                raise ReproError(f"{path}: not a results file; give another output file")
            with open(path, "r+b") as fh:
                fh.truncate(len(data) - len(torn))
        return done

    @contextlib.contextmanager
    def hold(self) -> Iterator[None]:
        """Lock the file for one run (an advisory ``flock``, released when the run ends or
        dies; the file is created empty if need be); raises :class:`ReproError` while
        another run holds it.  While it is held, the lines go through one open handle; they
        are fsync'ed when the run ends.  A file it created that is still empty when the
        run ends (refused before any plan, e.g. by a scheduler it cannot reach) is removed."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        created = not self.path.exists()
        fd = os.open(self.path, os.O_RDONLY | os.O_CREAT, 0o666)
        try:
            if fcntl is not None:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    raise ReproError(
                        f"{self.path}: in use by another run writing to it now; wait for it "
                        "to end or give another output file"
                    ) from None
                except OSError:
                    pass  # a file system without locks: run unlocked
            self._fh = open(self.path, "ab")  # closed below, a refused line's error kept out
            yield
            self.sync()  # the run's last lines, an error named
        finally:
            fh, self._fh = self._fh, None
            if fh is not None:  # closing may retry a line a full disk refused: quietly
                with contextlib.suppress(OSError):
                    fh.close()
            os.close(fd)
            if self._unsynced:  # the run stopped: keep what it wrote, if the disk can
                with contextlib.suppress(OSError):
                    self.sync()
            with contextlib.suppress(OSError):
                if created and self.path.stat().st_size == 0:
                    self.path.unlink()

    def put(self, record: Record) -> Record:
        """Append ``record``'s line; an ``OSError`` (a full disk, ...) names the file."""
        data = finite_json(record.to_json(with_path=self.keep_paths))
        try:
            if self._fh is None:  # not held by a run: every line synced at once
                self.path.parent.mkdir(parents=True, exist_ok=True)
                with open(self.path, "ab") as fh:
                    self._write(fh, data, every=True)
            else:
                self._write(self._fh, data)
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror or str(exc), shown(self.path)) from None
        return Record.from_json(data)  # as a resumed run reads it

    def _write(self, fh: BinaryIO, data: Any, every: bool = False) -> None:
        fh.write((json.dumps(data, allow_nan=False) + "\n").encode())
        fh.flush()
        self._unsynced = True
        if every or time.monotonic() - self._synced >= SYNC_EVERY:
            self._sync(fh.fileno())

    def sync(self) -> None:
        """fsync the lines written since the last one; an ``OSError`` names the file."""
        if not self._unsynced:
            return
        try:
            if self._fh is not None:
                self._sync(self._fh.fileno())
                return
            with open(self.path, "ab") as fh:
                self._sync(fh.fileno())
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror or str(exc), shown(self.path)) from None

    def _sync(self, fd: int) -> None:
        os.fsync(fd)
        self._synced, self._unsynced = time.monotonic(), False
