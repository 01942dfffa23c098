"""Markdown table pieces shared by the benchmark report and ``repro compare``: the table
itself, a success cell with its Wilson interval, a paired-difference cell, and the pairing
of two planners' runs."""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence

from ..runs.record import Record
from .stats import t_interval


def markdown_table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """The lines of a Markdown table: the header ``head``, its rule, then ``rows``."""
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def difference_cell(d: Sequence[float]) -> str:
    """A mean paired difference with its 95 % t interval, "+m [+lo, +hi]" ("–" for fewer
    than two differences)."""
    if len(d) < 2:
        return "–"
    return interval_cell(*t_interval(d))


def interval_cell(m: float, lo: float, hi: float) -> str:
    """An estimate and its interval, "+m [+lo, +hi]", to two significant digits of the
    interval's width ("–" when the estimate is not a number)."""
    if not math.isfinite(m):
        return "–"
    if math.isnan(lo):  # an estimate without an interval
        return f"{m:+.{interval_places(0.0, m)}f}"
    places = interval_places(hi - lo, max(abs(m), abs(lo), abs(hi)))
    return f"{m:+.{places}f} [{lo:+.{places}f}, {hi:+.{places}f}]"


NOISE = 1e-9
"""An interval narrower than this share of its largest end, or than this itself when its
ends are smaller than 1, is one number up to rounding (the same difference in every run,
zero included): it is printed as a number without width, to three significant digits,
not to its 17 digits of rounding noise."""


def interval_places(width: float, value: float = 0.0) -> int:
    """The decimal places that give an interval of ``width`` two significant digits (a
    number and its interval printed to the same place); three significant digits of
    ``value`` when the interval has no width (or less than :data:`NOISE` of ``value``)."""
    if width and abs(width) < NOISE * max(abs(value), 1.0):
        width = 0.0
        if abs(value) < NOISE:  # ends that are themselves rounding noise about 0
            return 0
    scale = abs(width) if width and math.isfinite(width) else abs(value)
    if not scale or not math.isfinite(scale):
        return 0
    digits = 2 if width else 3
    return max(0, digits - 1 - math.floor(math.log10(scale)))


def pair_runs(
    records: Sequence[Record],
    a: str,
    b: str,
    value: Callable[[Record], float],
    unit: Callable[[Record], Hashable],
) -> tuple[list[float], int]:
    """The differences a - b of ``value`` over the units (``unit`` of a record: a scenario,
    or a scenario and seed) that both planners solved, in the units' sorted order, and how
    many units both ran that the comparison drops because one of the two (or both) failed."""
    solved: dict[tuple[str, Hashable], float] = {}
    ran: dict[Hashable, dict[str, bool]] = {}
    for r in records:
        if r.planner not in (a, b):
            continue
        ran.setdefault(unit(r), {})[r.planner] = r.success
        if r.success:
            solved[(r.planner, unit(r))] = value(r)
    both = sorted({u for p, u in solved if p == a} & {u for p, u in solved if p == b})
    dropped = sum(len(v) == 2 and not all(v.values()) for v in ran.values())
    return [solved[(a, u)] - solved[(b, u)] for u in both], dropped
