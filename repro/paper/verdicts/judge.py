"""Every verdict of the reproduction as data: one dict per (claim, metric, reading, family).

Keys of every verdict: ``section`` ("5.1", "5.2", "5.3"), ``claim``, ``metric``,
``reading`` (the improved planner's parameters that differ from the defaults, ``{}`` for
none) with its ``reading_name``, ``family`` (None for 5.1 and 5.2), ``n_seeds`` (per
scenario), ``n_scenarios``, ``paper``, ``estimate``, ``ci`` [lo, hi], ``percentile`` (the
paper's, for a published number; else None), ``method`` and ``verdict``; a Sec. 5.3
verdict adds ``n_dropped`` (runs a reduction could not use: not solved by both planners)
and ``sign`` ([scenarios favouring the improved planner, favouring the baseline, the sign
test's p]).

The rules, stated once:

* **A published number** (Sec. 5.1's and 5.2's sums) is *reproduced* when it lies within
  the central 95 % of our runs over :data:`~.runs.SEED_STUDY` seeds (between our 2.5th and
  97.5th percentiles); ``estimate`` is our median and ``ci`` that central range.  A
  published yes/no outcome (a jump-out, jump-outs at steps 21 and 24) is reproduced when at
  least 2.5 % of our runs share it; ``ci`` is the Wilson interval of our share.
* **A claim of Sec. 5.3** is judged on each family's scenarios, the scenario the unit, the
  two planners paired by scenario.  Extreme points and failures: the mean over scenarios of
  the baseline's rate minus the improved planner's (a failure counts as trapped, the
  paper's own rule; percentage points, the paper's "reduces by 27.78 %" is 5 of 18
  scenarios), with a 95 % cluster bootstrap over scenarios and the sign test.  Steps, angle
  and distance: over the scenarios with two or more balls (the paper's formula, Tables 6
  and 7), the mean of each scenario's relative reduction 1 - sum(improved) / sum(baseline)
  over the runs both solved, with the same bootstrap.  It *holds* when the interval lies
  above zero, is *reversed* when it lies below, and is *not shown* otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ...runs.record import Record
from ...studies.stats import cluster_bootstrap, percentile_of, sign_test, wilson
from .. import data as paper
from .runs import SEED_STUDY, Reading

Verdict = dict[str, Any]

SUMS = (
    ("s_sum", "s_sum, steps"),
    ("dtheta_sum", "Δθ_sum, rad (Eqs. 18-19)"),
    ("dx_sum", "ΔX_sum, m (Eqs. 20-21)"),
)
"""The published sums of Sec. 5.1 and 5.2, with their labels."""

CLAIMS = (
    ("extreme", "fewer extreme points", "runs trapped (extreme point met or failed)", None),
    ("failure", "fewer failures", "runs failed", None),
    ("steps", "fewer steps", "s_sum", "s_sum"),
    ("angle", "smaller angle change", "Δθ_sum", "dtheta_sum"),
    ("distance", "shorter end distance", "ΔX_sum", "dx_sum"),
)
"""Sec. 5.3's five claims: key, claim, what is compared, and the record field of a path
metric (None for a rate)."""
HOLDS, REVERSED, NOT_SHOWN = "holds", "reversed", "not shown"
REPRODUCED, NOT_REPRODUCED = "reproduced", "not reproduced"
CENTRAL = (2.5, 97.5)
"""The central range of our runs a published number must lie in, percentiles."""


def _verdict(section: str, claim: str, metric: str, **kw: Any) -> Verdict:
    out = {
        "section": section,
        "claim": claim,
        "metric": metric,
        "reading": {},
        "reading_name": "defaults",
        "family": None,
        "n_seeds": 0,
        "n_scenarios": 1,
        "paper": None,
        "estimate": None,
        "ci": None,
        "percentile": None,
        "method": "",
        "verdict": "",
    }
    out.update(kw)
    return out


def published(section: str, runs: Sequence[Record]) -> list[Verdict]:
    """The verdicts on the published numbers of Sec. ``section`` ("5.1" or "5.2") from our
    runs of its scenario over the seed study."""
    data = paper.SEC51 if section == "5.1" else paper.SEC52
    ok = [r for r in runs if r.success]
    failed = len(runs) - len(ok)
    note = f"; {failed} of {len(runs)} runs failed and are left out" if failed else ""
    out = []
    for key, label in SUMS:
        vals = [float(getattr(r, key)) for r in ok]
        lo, hi = (float(v) for v in np.percentile(vals, CENTRAL))
        x = float(data[key])
        out.append(
            _verdict(
                section, f"Sec. {section}'s published {key}", label,
                n_seeds=len(runs), paper=x, estimate=float(np.median(vals)), ci=[lo, hi],
                percentile=percentile_of(vals, x),
                method=f"the paper's value against the central 95 % of our {len(ok)} runs "
                f"(seeds {SEED_STUDY[0]}-{SEED_STUDY[-1]}){note}",
                verdict=REPRODUCED if lo <= x <= hi else NOT_REPRODUCED,
            )
        )
    steps = tuple(data["extreme_points"])
    outcomes = [("any jump-out", lambda r: bool(r.extreme_points), bool(steps))]
    if steps:
        at = ", ".join(map(str, steps))
        outcomes.append(
            (f"jump-outs at steps {at}", lambda r: set(steps) <= set(r.extreme_points), True)
        )
    for what, has, theirs in outcomes:
        k = sum(has(r) for r in runs)
        share, lo, hi = wilson(k, len(runs))
        same = share if theirs else 1.0 - share
        out.append(
            _verdict(
                section, f"Sec. {section}: {what}", f"share of runs with {what}",
                n_seeds=len(runs), paper=1.0 if theirs else 0.0, estimate=share, ci=[lo, hi],
                method=f"the paper's outcome ({'yes' if theirs else 'no'}) against our "
                f"{len(runs)} runs: reproduced when at least 2.5 % share it (Wilson 95 %)",
                verdict=REPRODUCED if same >= 0.025 else NOT_REPRODUCED,
            )
        )
    return out


def _trapped(r: Record) -> bool:
    return (not r.success) or bool(r.extreme_points)


def claim_verdicts(
    family: str, reading: Reading, pairs: Sequence[tuple[int, Record, Record]]
) -> list[Verdict]:
    """Sec. 5.3's five claims on one family under one reading, from (ball count, improved
    run, baseline run) of each scenario (one seed each)."""
    out = []
    n = len(pairs)
    base_kw = dict(
        reading=dict(reading.improved), reading_name=reading.name, family=family, n_seeds=1
    )
    for key, claim, what, field_ in CLAIMS:
        x = float(paper.HEADLINE[key])
        if field_ is None:
            rate = _trapped if key == "extreme" else (lambda r: not r.success)
            d = [100.0 * (rate(b) - rate(i)) for _, i, b in pairs]
            used, dropped = n, 0
            metric = f"{what}: baseline minus improved, percentage points"
        else:
            multi = [(i, b) for balls, i, b in pairs if balls >= 2]
            both = [(i, b) for i, b in multi if i.success and b.success]
            d = [
                100.0 * (1.0 - getattr(i, field_) / getattr(b, field_))
                for i, b in both
                if getattr(b, field_) > 0
            ]
            used, dropped = len(d), len(multi) - len(d)
            metric = f"{what} reduction over scenarios of two or more balls, %"
        est, lo, hi = cluster_bootstrap([[v] for v in d])
        up, down, p = sign_test(d)
        if used and lo > 0:
            verdict = HOLDS
        elif used and hi < 0:
            verdict = REVERSED
        else:
            verdict = NOT_SHOWN
        method = (
            f"paired by scenario over {used} scenarios: mean difference with a 95 % cluster "
            f"bootstrap over scenarios; sign test {up} for the improved planner, {down} for "
            f"the baseline, p = {p:.2g}"
        )
        if dropped:
            method += f"; {dropped} scenarios not solved by both planners left out"
        out.append(
            _verdict(
                "5.3", claim, metric, **base_kw, n_scenarios=used, paper=x,
                estimate=est, ci=[lo, hi], method=method, verdict=verdict,
                n_dropped=dropped, sign=[up, down, p],
            )
        )
    return out
