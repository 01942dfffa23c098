"""Sec. 5.3's headline figures, computed with one stated formula.

Over the N comparison scenarios of Tables 5-7 (N = 18):

* extreme points: (E_baseline - E_improved) / N, where E counts the runs that met an
  extreme point *or failed* (a failed plan is counted as trapped; this is the reading
  that gives the paper's 27.78 % = 5/18 from its own tables);
* failures: (F_baseline - F_improved) / N, F counting failed runs (22.22 % = 4/18);
* steps, angle, distance: the mean over the scenarios with two or more obstacles where
  both methods succeed of the relative reduction (baseline - improved) / baseline of
  s_sum, dtheta_sum and dx_sum.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..runs.record import Record

Run = Mapping[str, object]
"""A run: s_sum, dtheta_sum, dx_sum (None when failed) and extreme (bool or None)."""


def failed(run: Run) -> bool:
    return run["s_sum"] is None


def trapped(run: Run) -> bool:
    """An extreme point met, or a failure (counted as one)."""
    return failed(run) or bool(run["extreme"])


def headline(tables: Mapping[int, Sequence[tuple[Run, Run]]]) -> dict[str, float]:
    """The five figures in %, from {table number: [(improved, baseline), ...]}; tables
    with number >= 6 are those with two or more obstacles."""
    rows = [(t, imp, base) for t, pairs in tables.items() for imp, base in pairs]
    n = len(rows)
    e = sum(trapped(b) for _, _, b in rows) - sum(trapped(i) for _, i, _ in rows)
    f = sum(failed(b) for _, _, b in rows) - sum(failed(i) for _, i, _ in rows)
    both = [(i, b) for t, i, b in rows if t >= 6 and not failed(i) and not failed(b)]
    out = {
        "extreme": 100.0 * e / n,
        "failure": 100.0 * f / n,
        "n_both": float(len(both)),
        "n": float(n),
        "e_count": float(e),
        "f_count": float(f),
    }
    for name, key in (("steps", "s_sum"), ("angle", "dtheta_sum"), ("distance", "dx_sum")):
        red = [(b[key] - i[key]) / b[key] for i, b in both]
        out[name] = 100.0 * float(np.mean(red)) if red else float("nan")
    return out


def run_from_result(result: Record) -> dict[str, object]:
    """A record as a headline run."""
    if not result.success:
        return {"s_sum": None, "dtheta_sum": None, "dx_sum": None, "extreme": None}
    return {
        "s_sum": result.s_sum,
        "dtheta_sum": result.dtheta_sum,
        "dx_sum": result.dx_sum,
        "extreme": bool(result.extreme_points),
    }


def paper_uncertainty(
    tables: Mapping[int, Sequence[tuple[Run, Run]]], reps: int = 4000, seed: int = 2020
) -> dict[str, dict[str, float]]:
    """The paper's own uncertainty on each of the five figures: its N scenarios (rows of
    Tables 5-7, one run of each method) resampled with replacement ``reps`` times
    (``default_rng(seed)``), each draw's figures by :func:`headline` (a draw without a
    both-solved pair of two or more obstacles has no path figure and is left out of that
    figure's draws).  For each figure: ``recomputed`` (the figure from the tables as
    printed), ``lo`` and ``hi`` (the draws' 2.5th and 97.5th percentiles) and ``se`` (their
    standard deviation)."""
    rows = [(t, pair) for t, pairs in tables.items() for pair in pairs]
    rng = np.random.default_rng(seed)
    draws = rng.integers(0, len(rows), (reps, len(rows)))
    whole = headline(tables)
    samples: dict[str, list[float]] = {k: [] for k in ("extreme", "failure", *PATHS)}
    for idx in draws:
        resampled: dict[int, list[tuple[Run, Run]]] = {}
        for i in idx:
            t, pair = rows[i]
            resampled.setdefault(t, []).append(pair)
        h = headline(resampled)
        for k, xs in samples.items():
            if np.isfinite(h[k]):
                xs.append(h[k])
    out = {}
    for k, xs in samples.items():
        lo, hi = np.percentile(xs, [2.5, 97.5])
        out[k] = {
            "recomputed": whole[k],
            "lo": float(lo),
            "hi": float(hi),
            "se": float(np.std(xs, ddof=1)),
            "draws": float(len(xs)),
        }
    return out


PATHS = ("steps", "angle", "distance")
"""The path figures of :func:`headline`, over the both-solved scenarios of Tables 6-7."""
