"""Every verdict of the reproduction as data: one dict per (claim, metric, reading, family).

Keys of every verdict: ``section`` ("5.1", "5.2", "5.3"), ``claim``, ``metric``,
``reading`` (the overrides that differ from the defaults) with its ``reading_name``,
``kind`` ("reading", "ablation" or "published"), ``family`` (None for 5.1 and 5.2),
``n_seeds`` (runs per scenario), ``n_scenarios``, ``paper``, ``estimate``, ``ci`` [lo, hi],
``estimand`` (what was compared, and what a failed run counts as), ``method``,
``verdict`` and ``why`` (the rule's reason in words).

The rules, stated once:

* **A published number** (Sec. 5.1's and 5.2's sums) is judged under each reading over
  :data:`~.runs.SEED_STUDY` seeds.  It is *reproduced* when the paper's value, widened by
  its printed precision (``tolerance``: half its last printed digit), overlaps the central
  95 % of our successful runs (our 2.5th to 97.5th percentiles) and at most half our runs
  failed (a distribution of mostly failed runs reproduces nothing); ``failure_share`` is
  beside it.  ``percentile`` is the paper's among ours, a value within the tolerance
  counting as a tie.  ΔX_sum is judged once more with the goal tolerance's slack
  (``verdict_with_slack``: a plan ends anywhere within ``goal_tolerance`` of X_g0).  The
  three sums of one reading get a ``joint`` verdict: reproduced when all three are.  A
  published yes/no outcome (a jump-out or none; the jump-outs at steps 21 and 24) is
  shared by a run that succeeds with it (for the steps: with exactly those extreme points),
  as the paper's run does; it is reproduced when at least 2.5 % of our runs share it and,
  as for the sums, at most half failed (``share_with``: the share with the outcome,
  failed runs included).
* **A claim of Sec. 5.3** is judged on each family's scenarios, the scenario the unit
  (its :data:`~.runs.MULTIVERSE_SEEDS` runs within it), the two arms paired by scenario
  and seed.  Extreme points and failures: the mean over scenarios of the arm judged
  against's rate minus the judged arm's (percentage points; a failure counts as trapped,
  the paper's own rule; the paper's "reduces by 27.78 %" is 5 of 18 scenarios).  Steps,
  angle and distance, over the scenarios of two or more balls (Tables 6 and 7): the
  primary estimate is the paper's own estimand, the mean relative reduction
  1 - judged / against over the pairs both solved (each scenario with a both-solved pair
  weighing one; ``n_dropped`` pairs one planner failed are dropped, a selection on an
  outcome the estimate states).  Beside it, labelled, ``composite``: the failure-aware
  paired score over every run (+1 when the judged arm's run is better, -1 when worse, a
  failed run worse than any solved one, both failed a tie), a composite of success and
  path quality, with its two additive ``parts`` (the pairs one planner failed, the pairs
  both solved); and ``untrapped``, the reduction among pairs where neither was trapped
  (a selection on the treatment's outcome: suggestive only).  Every interval is a 95 %
  bootstrap over scenarios (each resampled with its seeds).
* **The tests.**  Each claim's paired test is the sign test over scenarios of the
  scenario means of the primary estimate (zeros left out), two-sided; its ``p_raw`` is
  adjusted by Holm's rule over every distinct Sec. 5.3 test (``p_adjusted``; comparisons,
  readings or ablations, that give identical values on a claim in a family are one test,
  listed together in ``distinct_readings``).  A claim *holds* when the interval lies above
  zero and the adjusted p is at most :data:`ALPHA`; it is *reversed* when the interval
  lies below zero with the same p; else it is *not shown*, and ``why`` says which of the
  two disagreed.
* **Size beside direction**, against the paper's own uncertainty: its figure comes from
  18 scenarios with one run each (7 both-solved pairs for the paths), so ``size`` sets our
  estimate against the paper's printed figure with both uncertainties
  (:func:`size_against_paper`: "within" when compatible, "above" when the paper claims
  more than we find, "below" when less), with ``size_z``, the paper's resampled interval
  (``paper_ci``) and the figure recomputed from its own tables (``paper_recomputed``; the
  printed 27.37, 31.66 and 28.77 do not follow exactly from Tables 6-7).
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from ...runs.record import Record
from ...studies.stats import cluster_bootstrap, holm, percentile_of, sign_test, wilson
from .. import data as paper
from ..headline import paper_uncertainty
from .runs import SEED_STUDY, Reading

Verdict = dict[str, Any]

SUMS = (
    ("s_sum", "s_sum, steps", 0.5),
    ("dtheta_sum", "Δθ_sum, rad (Eqs. 18-19)", 5e-5),
    ("dx_sum", "ΔX_sum, m (Eqs. 20-21)", 5e-5),
)
"""The published sums of Sec. 5.1 and 5.2: key, label and the printed precision's half
unit (s_sum is a whole number, the others are printed to four decimals)."""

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
MOSTLY_FAILED = 0.5
"""A reading whose runs fail more often than this reproduces no published sum."""
ALPHA = 0.05
"""The familywise level of the Sec. 5.3 tests (Holm)."""
WITHIN, ABOVE, BELOW = "within", "above", "below"


def _verdict(section: str, claim: str, metric: str, **kw: Any) -> Verdict:
    out = {
        "section": section,
        "claim": claim,
        "metric": metric,
        "reading": {},
        "reading_name": "defaults",
        "kind": "published",
        "family": None,
        "n_seeds": 0,
        "n_scenarios": 1,
        "paper": None,
        "estimate": None,
        "ci": None,
        "percentile": None,
        "estimand": "",
        "method": "",
        "verdict": "",
        "why": "",
    }
    out.update(kw)
    return out


def size_of(x: float | None, lo: float, hi: float) -> str | None:
    """Where the paper's ``x`` lies against our interval [lo, hi]."""
    if x is None or not np.isfinite(lo) or not np.isfinite(hi):
        return None
    return WITHIN if lo <= x <= hi else (ABOVE if x > hi else BELOW)


def published(
    section: str, runs: Sequence[Record], name: str = "defaults", over: dict | None = None
) -> list[Verdict]:
    """The verdicts on the published numbers of Sec. ``section`` ("5.1" or "5.2") from our
    runs of its scenario over the seed study under the reading ``name`` (overrides
    ``over``)."""
    data = paper.SEC51 if section == "5.1" else paper.SEC52
    ok = [r for r in runs if r.success]
    n, failed = len(runs), len(runs) - len(ok)
    share = failed / n if n else float("nan")
    mostly = share > MOSTLY_FAILED
    runs_text = ";".join(
        f"{r.success},{r.s_sum},{r.dtheta_sum:.9g},{r.dx_sum:.9g},{tuple(r.extreme_points)}"
        for r in runs
    )
    kw = dict(
        reading=dict(over or {}),
        reading_name=name,
        n_seeds=n,
        failure_share=share,
        behaviour=hashlib.sha1(runs_text.encode()).hexdigest()[:16],
    )
    out = []
    for key, label, tol in SUMS:
        x = float(data[key])
        vals = [float(getattr(r, key)) for r in ok]
        if vals:
            lo, hi = (float(v) for v in np.percentile(vals, CENTRAL))
            est, pct = float(np.median(vals)), percentile_of(vals, x, tol)
        else:
            lo = hi = est = pct = float("nan")
        inside = bool(vals) and x + tol >= lo and x - tol <= hi
        v = _verdict(
            section,
            f"Sec. {section}'s published {key}",
            label,
            **kw,
            paper=x,
            estimate=est,
            ci=[lo, hi],
            percentile=pct,
            tolerance=tol,
            estimand=f"{key} of the successful runs; {failed} of {n} runs failed",
            method=f"the paper's value ± {tol:g} (its printed precision) against the central "
            f"95 % of our {len(ok)} successful runs (seeds {SEED_STUDY[0]}-{SEED_STUDY[-1]}); "
            f"reproduced only when at most {MOSTLY_FAILED:.0%} of the runs failed",
            verdict=REPRODUCED if inside and not mostly else NOT_REPRODUCED,
            why=_published_why(inside, mostly, share, x, tol, lo, hi),
        )
        if key == "dx_sum":
            slack = float(runs[0].goal_tolerance) if runs else 0.0
            near = bool(vals) and x + slack >= lo and x - slack <= hi
            v["slack"] = slack
            v["verdict_with_slack"] = REPRODUCED if near and not mostly else NOT_REPRODUCED
        out.append(v)
    sums = out[:]
    joint = all(v["verdict"] == REPRODUCED for v in sums)
    for v in sums:
        v["joint"] = REPRODUCED if joint else NOT_REPRODUCED
    out += _outcomes(section, runs, data, kw)
    return out


def _published_why(inside, mostly, share, x, tol, lo, hi) -> str:
    if mostly:
        return f"{share:.0%} of the runs failed: more than {MOSTLY_FAILED:.0%}"
    if inside:
        return "within our central 95 %"
    side = "below" if x + tol < lo else "above"
    return f"{side} our central 95 % [{lo:.5g}, {hi:.5g}]"


def _outcomes(section: str, runs: Sequence[Record], data: dict, kw: dict) -> list[Verdict]:
    """The published yes/no outcomes: a jump-out at all, and exactly the paper's jump-outs.
    The paper's run has its outcome and succeeds, so a run of ours shares it only when it
    succeeds with it: for "any jump-out", with (Sec. 5.2) or without (Sec. 5.1) extreme
    points; for the paper's steps, with exactly those extreme points and no other."""
    steps = tuple(data["extreme_points"])
    outcomes = [("any jump-out", lambda r: bool(r.extreme_points), bool(steps))]
    if steps:
        at = ", ".join(map(str, steps))
        outcomes.append(
            (f"jump-outs at steps {at}", lambda r: tuple(r.extreme_points) == steps, True)
        )
    firsts = [r.extreme_points[0] for r in runs if r.extreme_points]
    first = f"; our first extreme point at step {int(np.median(firsts))} (median)" if firsts else ""
    mostly = kw["failure_share"] > MOSTLY_FAILED
    out = []
    for what, has, theirs in outcomes:
        with_it = sum(has(r) for r in runs)
        k = sum(r.success and has(r) == theirs for r in runs)
        share, lo, hi = wilson(k, len(runs))
        kw["share_as_paper"] = share
        kw["share_with"] = with_it / len(runs) if runs else float("nan")
        as_paper = f"succeed with {'' if theirs else 'no '}{what.replace('any ', 'a ')}"
        if mostly:
            why = f"{kw['failure_share']:.0%} of the runs failed: more than {MOSTLY_FAILED:.0%}"
        else:
            why = f"{share:.0%} of our runs {as_paper}"
        out.append(
            _verdict(
                section,
                f"Sec. {section}: {what}",
                f"share of runs that {as_paper}",
                **kw,
                paper=1.0 if theirs else 0.0,
                estimate=share,
                ci=[lo, hi],
                estimand=f"share of all {len(runs)} runs (failed ones included) that "
                f"{as_paper}, as the paper's run does{first}",
                method=f"the paper's outcome ({'yes' if theirs else 'no'}, and a success) "
                f"against our {len(runs)} runs: reproduced when at least 2.5 % of them share "
                f"it (Wilson 95 %) and at most {MOSTLY_FAILED:.0%} of them failed",
                verdict=REPRODUCED if share >= 0.025 and not mostly else NOT_REPRODUCED,
                why=why,
            )
        )
    return out


def _trapped(r: Record) -> bool:
    return (not r.success) or bool(r.extreme_points)


def _score(a: Record, b: Record, field_: str) -> int:
    """+1 when run a is better than b on ``field_`` (smaller), -1 when worse; a failed run
    is worse than any solved one, two failed runs tie."""
    if a.success and b.success:
        return int(np.sign(getattr(b, field_) - getattr(a, field_)))
    return int(a.success) - int(b.success)


Cluster = Sequence[tuple[Record, Record]]
"""One scenario's runs: (judged arm's record, the other arm's record) per seed."""


def _summary(clusters: list[list[float]], n_runs: int) -> dict[str, Any]:
    kept = [c for c in clusters if c]
    est, lo, hi = cluster_bootstrap(kept)
    return {
        "estimate": est,
        "ci": [lo, hi],
        "n_scenarios": len(kept),
        "n_pairs": sum(map(len, kept)),
        "n_dropped": n_runs - sum(map(len, kept)),
    }


def _reductions(clusters: Sequence[Cluster], field_: str, keep) -> list[list[float]]:
    return [
        [
            100.0 * (1.0 - getattr(a, field_) / getattr(b, field_))
            for a, b in c
            if keep(a, b) and getattr(b, field_) > 0
        ]
        for c in clusters
    ]


def _solved(a: Record, b: Record) -> bool:
    return bool(a.success and b.success)


def _composite(clusters: Sequence[Cluster], field_: str) -> dict[str, Any]:
    """The failure-aware paired score (+1 better, -1 worse, a failed run worse than any
    solved one) over every run, and its two additive parts: what the pairs where one
    planner failed contribute and what the pairs both solved contribute (each a mean over
    scenarios of the scenario's sum over seeds divided by its seeds, so the parts add up
    to the whole)."""
    score = [[float(_score(a, b, field_)) for a, b in c] for c in clusters]
    fail = [[float(_score(a, b, field_)) * (not _solved(a, b)) for a, b in c] for c in clusters]
    both = [[float(_score(a, b, field_)) * _solved(a, b) for a, b in c] for c in clusters]
    est, lo, hi = cluster_bootstrap(score)
    parts = {}
    for name, values in (("one failed", fail), ("both solved", both)):
        e, pl, ph = cluster_bootstrap(values)
        parts[name] = {"estimate": e, "ci": [pl, ph]}
    return {"estimate": est, "ci": [lo, hi], "parts": parts, "behaviour": _digest(score)}


def _digest(values: list[list[float]]) -> str:
    text = ";".join(",".join(f"{v:.9g}" for v in c) for c in values)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


@functools.cache
def paper_figures() -> dict[str, dict[str, float]]:
    """The paper's own uncertainty on its five figures, from its 18 scenarios resampled
    (:func:`repro.paper.headline.paper_uncertainty`)."""
    return paper_uncertainty(paper.TABLES)


SIZE_Z = 1.959964
"""Two-sided 95 %: |z| above this is a size that differs from the paper's."""


def size_against_paper(key: str, est: float, lo: float, hi: float) -> dict[str, Any]:
    """Our estimate against the paper's printed figure with both uncertainties:
    z = (ours - paper) / sqrt(se_ours^2 + se_paper^2), se_ours from our 95 % interval's
    width / (2 x 1.96), se_paper the standard deviation of the paper's resampled figure
    (:func:`paper_figures`).  ``size`` is "within" (|z| <= 1.96: compatible), "above"
    (the paper claims more than we find) or "below" (we find more)."""
    x = float(paper.HEADLINE[key])
    u = paper_figures()[key]
    out: dict[str, Any] = {
        "paper_recomputed": u["recomputed"],
        "paper_ci": [u["lo"], u["hi"]],
        "paper_se": u["se"],
        "size": None,
        "size_z": None,
    }
    if not (np.isfinite(est) and np.isfinite(lo) and np.isfinite(hi)):
        return out
    se = float(np.hypot((hi - lo) / (2 * SIZE_Z), u["se"]))
    z = (est - x) / se
    out["size_z"] = z
    out["size"] = WITHIN if abs(z) <= SIZE_Z else (ABOVE if z < 0 else BELOW)
    return out


SIZE_METHOD = (
    "ours against the paper's printed figure, both with their uncertainty: the paper's from "
    "its 18 scenarios (Tables 5-7, one run of each method) resampled 4000 times; z = "
    "(ours - paper) / sqrt(se_ours^2 + se_paper^2), compatible when |z| <= 1.96"
)


def claim_verdicts(
    family: str, reading: Reading, scenarios: Sequence[tuple[int, Cluster]]
) -> list[Verdict]:
    """Sec. 5.3's five claims on one family under one comparison, from (ball count, the
    scenario's (judged, against) record pairs over its seeds) of each scenario.  The
    verdicts carry ``p_raw``; :func:`adjust` sets ``p_adjusted`` and the verdict."""
    out = []
    n_seeds = max((len(c) for _, c in scenarios), default=0)
    one = [(a, b) for balls, c in scenarios if balls == 1 for a, b in c]
    base_kw = dict(
        reading=dict(reading.improved),
        reading_against=dict(reading.baseline),
        reading_name=reading.name,
        kind=reading.kind,
        mechanism=reading.section or None,
        arms=[f"{p} {dict(o)}" for p, o in reading.arms],
        family=family,
        n_seeds=n_seeds,
    )
    judged, against = reading.planner, reading.against
    for key, claim, what, field_ in CLAIMS:
        x = float(paper.HEADLINE[key]) if reading.kind == "reading" else None
        extra: dict[str, Any] = {}
        if field_ is None:
            rate = _trapped if key == "extreme" else (lambda r: not r.success)
            values = [[100.0 * (rate(b) - rate(a)) for a, b in c] for _, c in scenarios]
            metric = f"{what}: {against} minus {judged}, percentage points"
            estimand = (
                f"share of {what} over all {len(values)} scenarios and their seeds "
                "(a failure counts as trapped)"
            )
            if key == "extreme" and one:
                extra["one_ball_trapped"] = {
                    "judged": float(np.mean([_trapped(a) for a, _ in one])),
                    "against": float(np.mean([_trapped(b) for _, b in one])),
                    "n_runs": len(one),
                }
            behaviour = _digest(values)
        else:
            multi = [c for balls, c in scenarios if balls >= 2]
            values = _reductions(multi, field_, _solved)
            n_runs = sum(map(len, multi))
            metric = (
                f"{what}: reduction 1 - {judged}/{against} over the pairs both solved, %, "
                "scenarios of two or more balls"
            )
            kept = sum(map(len, values))
            estimand = (
                f"the paper's estimand: the mean relative reduction of {what} over the "
                f"{kept} pairs (of {n_runs}) both planners solved, in the {len(multi)} "
                "scenarios of two or more balls (each scenario weighing one); the "
                f"{n_runs - kept} pairs one planner failed are dropped, a selection on an "
                "outcome of the planners"
            )
            extra["n_pairs"] = kept
            extra["n_dropped"] = n_runs - kept
            extra["composite"] = _composite(multi, field_)
            calm = _reductions(multi, field_, lambda a, b: not _trapped(a) and not _trapped(b))
            extra["untrapped"] = _summary(calm, n_runs)
            behaviour = _digest(values)
        est, lo, hi = cluster_bootstrap(values)
        means = [float(np.mean(c)) for c in values if c]
        up, down, p = sign_test(means)
        size = size_against_paper(key, est, lo, hi) if x is not None else {"size": None}
        out.append(
            _verdict(
                "5.3",
                claim,
                metric,
                **base_kw,
                n_scenarios=len(means),
                paper=x,
                estimate=est,
                ci=[lo, hi],
                estimand=estimand,
                method=f"paired by scenario and seed over {len(means)} scenarios x "
                f"{n_seeds} seeds: mean of the scenario means with a 95 % bootstrap over "
                f"scenarios (each with its seeds); sign test over scenarios: {up} favour "
                f"{judged}, {down} {against}",
                sign=[up, down],
                p_raw=p,
                p_adjusted=None,
                adjustment="",
                **size,
                size_method=SIZE_METHOD if x is not None else None,
                behaviour=behaviour,
                distinct_readings=[reading.name],
                **extra,
            )
        )
    return out


def adjust(verdicts: list[Verdict], alpha: float = ALPHA) -> list[Verdict]:
    """Merge identical tests, adjust every Sec. 5.3 test by Holm's rule and set each
    verdict (in place; returns ``verdicts``).

    Comparisons whose runs give the same values on a claim in a family (the same
    ``behaviour``) are one test: each lists the others in ``distinct_readings``."""
    tests = [v for v in verdicts if v["section"] == "5.3"]
    groups: dict[tuple, list[Verdict]] = {}
    for v in tests:
        groups.setdefault((v["family"], v["claim"], v["behaviour"]), []).append(v)
    for members in groups.values():
        names = [m["reading_name"] for m in members]
        for m in members:
            m["distinct_readings"] = names
    heads = [members[0] for members in groups.values()]
    adjusted = holm([h["p_raw"] for h in heads])
    rule = f"Holm over the {len(heads)} distinct Sec. 5.3 tests, familywise {alpha:g}"
    for h, pa in zip(heads, adjusted, strict=True):
        for m in groups[(h["family"], h["claim"], h["behaviour"])]:
            m["p_adjusted"] = pa
            m["adjustment"] = rule
            m["verdict"], m["why"] = _direction(m, alpha)
    return verdicts


def _direction(v: Verdict, alpha: float) -> tuple[str, str]:
    """The verdict of one Sec. 5.3 test and its reason: the interval and the adjusted test
    must agree."""
    lo, hi = v["ci"]
    p = v["p_adjusted"]
    if not np.isfinite(lo):
        return NOT_SHOWN, "no scenario to judge"
    up, down = v["sign"]
    if lo > 0 or hi < 0:
        side, sign_ok = (HOLDS, up > down) if lo > 0 else (REVERSED, down > up)
        if p <= alpha and sign_ok:
            return side, f"interval {'above' if lo > 0 else 'below'} 0 and adjusted p = {p:.2g}"
        where = "above" if lo > 0 else "below"
        return NOT_SHOWN, f"interval {where} 0 but the adjusted sign test gives p = {p:.2g}"
    return NOT_SHOWN, f"interval [{lo:+.3g}, {hi:+.3g}] contains 0"
