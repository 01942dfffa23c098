"""What one run may be asked, checked before anything is planned: its seeds, its time
limit, how many plans a comparison makes and the workers of a pool.  Light (the standard
library alone), so that the command line checks its arguments before it imports anything
heavy."""

from __future__ import annotations

import itertools
import numbers
import os
from collections.abc import Sequence
from typing import Any

from ..errors import ReproError
from ..numbers import read_int

SEED_END = 2**31 - 1
"""Every planner takes a seed in ``range(SEED_END)``, 0 <= seed < 2**31 - 1 (one range for
all: OMPL's generator is seeded with seed + 1, a 32-bit integer)."""


def check_seed(seed: Any, where: str = "seed") -> None:
    """Refuse (:class:`ReproError`, naming ``where``) a seed that is not an integer in
    ``range(SEED_END)``."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise ReproError(f"{where} {seed!r}: not an integer")
    if not 0 <= seed < SEED_END:
        raise ReproError(f"{where} {seed}: must be in [0, {SEED_END - 1}]")


MAX_TIME_LIMIT = 3600.0
"""The largest time limit of one plan, s."""


def check_time_limit(seconds: Any, where: str = "time limit") -> None:
    """Refuse a time limit that is not 0 (the default) or a number in (0, 3600] s."""
    if isinstance(seconds, bool) or not isinstance(seconds, numbers.Real):
        raise ReproError(f"{where} {seconds!r}: not a number of seconds")
    if not (seconds == 0 or 0 < seconds <= MAX_TIME_LIMIT):
        raise ReproError(f"{where} {seconds!r}: must lie in (0, {MAX_TIME_LIMIT:g}] s")


def check_distinct(values: Sequence[Any], where: str) -> None:
    """Refuse (:class:`ReproError`, naming ``where``) a list that gives a value twice: a
    repeated seed, planner or grid value would count one plan as several.  Linear in the
    values (a set; an unhashable value, a list, is compared with the others like it)."""
    hashed: set[Any] = set()
    other: list[Any] = []
    for v in values:
        try:
            again = v in hashed
            hashed.add(v)
        except TypeError:
            again = v in other
            other.append(v)
        if again:
            raise ReproError(f"{where}: {v!r} is given twice; give each once")


MAX_SEEDS = 100_000  # as many as one sweep plans (studies.sensitivity.MAX_TASKS)
"""The most seeds one call takes (more would only build a list too large to plan)."""


def check_seeds(seeds: Any, where: str = "seeds") -> list[int]:
    """Every seed valid (:func:`check_seed`) and given once, at most :data:`MAX_SEEDS` of
    them; the seeds as a list."""
    if isinstance(seeds, str | bytes) or not hasattr(seeds, "__iter__"):
        raise ReproError(f"{where}: give a list of integers, e.g. [0, 1, 2], not {seeds!r}")
    if hasattr(seeds, "__len__") and len(seeds) > MAX_SEEDS:
        raise ReproError(f"{where}: {len(seeds):,} seeds, more than {MAX_SEEDS:,}")
    seeds = list(itertools.islice(seeds, MAX_SEEDS + 1))
    if len(seeds) > MAX_SEEDS:
        raise ReproError(f"{where}: more than {MAX_SEEDS:,} seeds")
    for s in seeds:
        check_seed(s, where)
    seeds = [int(s) for s in seeds]  # numpy's integers too, as plain ints
    check_distinct(seeds, where)
    return seeds


def parse_seeds(text: str) -> list[int]:
    """``0-9`` or ``0,3,5`` to a list of seeds (integers >= 0, plain ASCII digits)."""
    try:
        if "-" in text:
            lo, hi = (read_int(v.strip()) for v in text.split("-", 1))
            if hi - lo >= MAX_SEEDS:
                raise ReproError(f"--seeds {text!r}: more than {MAX_SEEDS} seeds")
            seeds = list(range(lo, hi + 1))
        else:
            seeds = [read_int(v.strip()) for v in text.split(",")]
    except ValueError:
        raise ReproError(f"--seeds {text!r}: expected A-B or A,B,C (integers >= 0)") from None
    if not seeds:
        raise ReproError(f"--seeds {text!r}: empty")
    if min(seeds) < 0 or max(seeds) >= SEED_END:
        raise ReproError(f"--seeds {text!r}: a seed is an integer in [0, {SEED_END - 1}]")
    check_distinct(seeds, f"--seeds {text!r}")
    return seeds


MAX_PLANS = 100_000
"""The most plans one comparison may make (scenarios x planners x seeds)."""

WORKERS_PER_CORE = 4
"""A local pool has at most this many workers per core (and never more than tasks): more
only crowd the machine (``--workers`` above it is capped, with a note)."""


def pool_size(workers: int | None, tasks: int) -> int:
    """The local pool's size for ``workers`` asked (None: one per core) and ``tasks`` to
    plan: at most :data:`WORKERS_PER_CORE` per core and one per task."""
    cores = os.cpu_count() or 1
    return max(1, min(workers or cores, WORKERS_PER_CORE * cores, tasks))
