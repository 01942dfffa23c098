"""Intervals and summaries for rates and paired differences."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float, float]:
    """Success rate and its Wilson score interval."""
    if n == 0:
        return (math.nan, math.nan, math.nan)
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return p, max(0.0, centre - half), min(1.0, centre + half)


def t_interval(x: Sequence[float]) -> tuple[float, float, float]:
    """Mean and its 95 % t interval."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return (float(x.mean()) if len(x) else math.nan, math.nan, math.nan)
    m = float(x.mean())
    h = float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    return m, m - h, m + h


def quartiles(v: Sequence[float]) -> str:
    """Median and interquartile range as text, "med [q1, q3]" ("–" when empty)."""
    if not len(v):
        return "–"
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    if max(abs(q1), abs(q3)) >= 1000:  # counts: whole numbers, not 1.2e+03
        return f"{med:.0f} [{q1:.0f}, {q3:.0f}]"
    return f"{med:.3g} [{q1:.3g}, {q3:.3g}]"


def success_text(k: int, n: int) -> str:
    """ "k/n = rate [lo, hi]" with the Wilson 95 % interval, in whole percent."""
    rate, lo, hi = wilson(k, n)
    return f"{k}/{n} = {rate:.0%} [{lo:.0%}, {hi:.0%}]"
