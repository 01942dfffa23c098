"""Intervals and summaries for rates and paired differences.  scipy's statistics (half a
second to import) are imported by the two functions that use them, so that a module which
only summarises does not pay for them."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def wilson(k: float, n: float, z: float = 1.959964) -> tuple[float, float, float]:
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
    from scipy import stats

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


BOOTSTRAP_REPS = 4000
"""Resamples of every bootstrap interval."""
BOOTSTRAP_SEED = 2020
"""Every bootstrap draws from ``default_rng(BOOTSTRAP_SEED)``: the same data give the same
interval."""


FEW_CLUSTERS = 10
"""Below this many clusters (scenarios) a cluster bootstrap is not drawn: resampling so
few gives intervals too narrow to trust (two scenarios that agree give a zero-width one),
so a pooled estimate is given without its interval."""


def cluster_bootstrap(
    clusters: Sequence[Sequence[float]], reps: int = BOOTSTRAP_REPS
) -> tuple[float, float, float]:
    """The mean of the cluster means (each cluster, e.g. a scenario's runs, weighs one)
    and its 95 % percentile interval by resampling whole clusters with replacement
    (nan without clusters)."""
    means = np.array([float(np.mean(c)) for c in clusters if len(c)], dtype=float)
    if len(means) == 0:
        return (math.nan, math.nan, math.nan)
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    draws = means[rng.integers(0, len(means), (reps, len(means)))].mean(axis=1)
    lo, hi = np.percentile(draws, [2.5, 97.5])
    return float(means.mean()), float(lo), float(hi)


def cluster_rate(clusters: Sequence[Sequence[float]]) -> tuple[float, float, float]:
    """A success rate over clusters (each a scenario's runs as 1.0 and 0.0): the mean of
    the clusters' shares, each cluster weighing one, with Wilson's interval taking the
    clusters as its sample size (conservative: a cluster's runs are not independent
    draws, and at most as informative as one each when they agree; unlike a bootstrap it
    keeps its width when every cluster succeeds)."""
    shares = [float(np.mean(c)) for c in clusters if len(c)]
    if not shares:
        return (math.nan, math.nan, math.nan)
    return wilson(float(np.mean(shares)) * len(shares), len(shares))


def by_clusters(clusters: Sequence[Sequence[float]]) -> tuple[float, float, float]:
    """:func:`cluster_bootstrap` of ``clusters``, or for fewer than :data:`FEW_CLUSTERS`
    non-empty ones the mean of their means without an interval (nan, nan)."""
    means = [float(np.mean(c)) for c in clusters if len(c)]
    if len(means) < FEW_CLUSTERS:
        return (float(np.mean(means)) if means else math.nan, math.nan, math.nan)
    return cluster_bootstrap(clusters)


def sign_test(differences: Sequence[float]) -> tuple[int, int, float]:
    """The paired sign test over clusters: (how many differences are positive, how many
    negative, the two-sided binomial p-value; zeros are left out)."""
    d = np.asarray(differences, dtype=float)
    up, down = int((d > 0).sum()), int((d < 0).sum())
    if up + down == 0:
        return up, down, 1.0
    from scipy import stats

    return up, down, float(stats.binomtest(up, up + down, 0.5).pvalue)


def percentile_of(values: Sequence[float], x: float, tol: float = 0.0) -> float:
    """Where x lies among ``values``, percent: the share below x - tol plus half the share
    within [x - tol, x + tol] (ties: a value printed to a precision is every value that
    rounds to it; 0: below all, 100: above all)."""
    v = np.asarray(values, dtype=float)
    below = (v < x - tol).sum()
    tied = ((v >= x - tol) & (v <= x + tol)).sum()
    return float(100.0 * (below + 0.5 * tied) / len(v))


def holm(p: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values of the tests ``p`` (in their order): the
    familywise error rate of rejecting every adjusted p <= alpha is at most alpha."""
    p = np.asarray(p, dtype=float)
    m = len(p)
    order = np.argsort(p, kind="stable")
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return [float(a) for a in adjusted]
