"""BENCHMARK.md's sections of another arm, between the markers of :mod:`.sections`: its
MotionBenchMaker problems, from the results of :mod:`.mbm`, and the PUMA560's generated
suite posed to it (``repro bench obstacles --robot ARM``, the tasks of
:func:`~.benchmark.suite_tasks`: :func:`suite_markdown`, :func:`suite_summary`)."""

from __future__ import annotations

import dataclasses
import math
from collections import defaultdict
from typing import Any

import numpy as np

from ..planners.catalogue import COMPLETE
from ..runs.record import Record
from .mbm import PAIRS, SCENES, VAMP_ANCHORS, IKResult
from .sections import BEGIN, END, begin, end
from .stats import cluster_bootstrap, holm, quartiles, sign_test, success_text, wilson


def ran(meta: dict[str, Any], results: list[Record]) -> str:
    """How the run went, as the PUMA560's benchmark says it: its plans and their planning
    times' sum, those planned in this run (the others read from its results file, planned
    by an earlier run of the same code), the wall clock and the workers."""
    new = meta.get("new", len(results))
    total = sum(r.plan_s for r in results)
    rest = ", the rest came from the results file" if new < len(results) else ""
    return (
        f"{len(results)} plans whose planning times add up to {total:.0f} s; this run "
        f"planned {new} of them in {meta['wall_s']:.0f} s of wall clock on "
        f"{meta['workers']} worker(s){rest}"
    )


def scene(r: Record) -> str:
    """The scene a record's problem belongs to (its ``scene`` tag: the problem's folder)."""
    return str(r.tags.get("scene", r.scenario))


def _by(results: list[Record], *keys: str) -> dict[tuple, list[Record]]:
    out: dict[tuple, list[Record]] = defaultdict(list)
    for r in results:
        out[tuple(scene(r) if k == "scene" else getattr(r, k) for k in keys)].append(r)
    return out


def _per_problem(results: list[Record], planner: str, value) -> dict[str, float]:
    """The mean of ``value(result)`` over the seeds of each problem of ``planner``."""
    acc: dict[str, list[float]] = defaultdict(list)
    for r in results:
        if r.planner == planner:
            acc[r.scenario].append(float(value(r)))
    return {k: float(np.mean(v)) for k, v in acc.items()}


def summary_table(results: list[Record], planners: list[str]) -> list[str]:
    """Per planner: success, reached X_g0, costs and path quality (medians [IQR])."""
    L = [
        "| planner | solved (Wilson 95 %) | reached X_g0 | time s | checks | motion checks "
        "| path length (L2, rad) | raw path length (L2, rad) | tip travel ΔX (m) "
        "| least clearance (m) | dense re-check |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    g = _by(results, "planner")
    for name in planners:
        rs = g[(name,)]
        ok = [r for r in rs if r.success]
        paper = any(r.reached_point is not None for r in rs) and name != COMPLETE
        reached = str(sum(bool(r.reached_point) for r in rs)) if paper else "–"
        valid = sum(bool(r.dense_valid) for r in ok)
        raw = [r.details.raw_joint_length for r in ok if r.details.raw_joint_length is not None]
        L.append(
            f"| {name} | {success_text(len(ok), len(rs))} | {reached} "
            f"| {quartiles([r.plan_s for r in rs])} | {quartiles([r.checks for r in rs])} "
            f"| {quartiles([r.motion_checks for r in rs])} "
            f"| {quartiles([r.joint_length for r in ok])} | {quartiles(raw) if raw else '–'} "
            f"| {quartiles([r.tip_travel for r in ok])} "
            f"| {quartiles([r.min_clearance for r in ok])} | {valid}/{len(ok)} free |"
        )
    return L


def scene_table(
    results: list[Record], planners: list[str], order: tuple[str, ...] = SCENES
) -> list[str]:
    """Problems solved per planner and scene (the scenes in ``order``, then the others)."""
    g = _by(results, "planner", "scene")
    present = list(dict.fromkeys(scene(r) for r in results))
    scenes = [s for s in order if s in present] + [s for s in present if s not in order]
    L = ["| planner | " + " | ".join(scenes) + " |", "|---|" + "---|" * len(scenes)]
    for name in planners:
        cells = []
        for s in scenes:
            rs = g.get((name, s), [])
            cells.append(f"{sum(r.success for r in rs)}/{len(rs)}")
        L.append(f"| {name} | " + " | ".join(cells) + " |")
    return L


def pairs_table(
    results: list[Record], planners: list[str], pairs: tuple[tuple[str, str], ...] = PAIRS
) -> list[str]:
    """Paired by problem: the difference in success (every problem; a failure is 0) and,
    on the problems both solved, the ratio of checks; sign tests, Holm over the rows."""
    rows = []
    for a, b in pairs:
        if a not in planners or b not in planners:
            continue
        sa = _per_problem(results, a, lambda r: r.success)
        sb = _per_problem(results, b, lambda r: r.success)
        common = sorted(set(sa) & set(sb))
        d = [sa[k] - sb[k] for k in common]
        mean, lo, hi = cluster_bootstrap([[x] for x in d])
        up, down, p = sign_test(d)
        rows.append(
            (f"{a} − {b}", "success rate", f"{mean:+.2f} [{lo:+.2f}, {hi:+.2f}]", up, down, p)
        )
        both = {k for k in common if sa[k] == 1.0 and sb[k] == 1.0}
        ca = _per_problem(results, a, lambda r: math.log(max(r.checks, 1)))
        cb = _per_problem(results, b, lambda r: math.log(max(r.checks, 1)))
        lr = [ca[k] - cb[k] for k in sorted(both)]
        if lr:
            m, lo2, hi2 = cluster_bootstrap([[x] for x in lr])
            up2, down2, p2 = sign_test(lr)
            size = f"×{math.exp(m):.2g} [×{math.exp(lo2):.2g}, ×{math.exp(hi2):.2g}]"
            rows.append((f"{a} / {b}", f"checks, {len(lr)} both solved", size, up2, down2, p2))
    if not rows:
        return []
    adjusted = holm([r[5] for r in rows])
    L = [
        "| comparison | measure | size (95 % bootstrap) | A higher | B higher | p (sign) "
        "| p (Holm) |",
        "|---|---|---|---|---|---|---|",
    ]
    for (name, what, size, up, down, p), q in zip(rows, adjusted, strict=True):
        L.append(f"| {name} | {what} | {size} | {up} | {down} | {p:.2g} | {q:.2g} |")
    return L


def _anchor(robot: str, results: list[Record]) -> list[str]:
    """VAMP's published RRT-Connect figures on all of ``robot``'s problems beside ours on
    the subset: the median plan time without and with simplification, and the initial
    (raw) and simplified path lengths."""
    a = VAMP_ANCHORS.get(robot)
    if a is None:
        return []
    ok = [r for r in results if r.planner == "rrtconnect" and r.success]
    raw = [r.details.raw_joint_length for r in ok if r.details.raw_joint_length is not None]
    initial = quartiles(raw) if raw else "–"
    simp = quartiles([r.joint_length for r in ok]) if ok else "–"
    total = [r.plan_s for r in ok]
    plan = [r.plan_s - (r.details.simplify_s or 0.0) for r in ok]
    med, med_total = (f"{np.median(x) * 1e6:.0f}" if ok else "–" for x in (plan, total))
    return [
        f"Published anchor, VAMP's RRT-Connect on all 700 {robot} problems (KavrakiLab/vamp "
        f"`resources/README.md`, AMD Ryzen 9 7950X, SIMD collision checking in C++): solved "
        f"{a['solved']}; median planning time {a['plan_us']} µs ({a['total_us']} µs with "
        f"simplification); median initial path length {a['cost']} rad (L2).  Ours, OMPL's "
        f"RRT-Connect through Python callbacks on this machine and subset, solved plans: "
        f"median {med} µs ({med_total} µs with simplification), initial path length "
        f"{initial} rad, {simp} after simplification.  The times are not comparable "
        "(hardware, language, checker); the success and path lengths are the like-for-like "
        "part.",
    ]


def _ik(rows: list[IKResult]) -> list[str]:
    """The numeric IK's table: how often it found a collision-free configuration for the
    goal's tip pose, how often that was the goal configuration itself, and its costs."""
    if not rows:
        return []
    found = [r for r in rows if r.found]
    return [
        "### Numeric IK (damped least squares) for the goal's tip pose",
        "",
        "From the start configuration, then seeded random ones (at most 30 starts of 200 "
        "iterations), a solution out of collision; `repro/robot/numeric_ik.py`.",
        "",
        "| found (Wilson 95 %) | the goal configuration itself | time s | starts | checks |",
        "|---|---|---|---|---|",
        f"| {success_text(len(found), len(rows))} | {sum(r.same for r in rows)} "
        f"| {quartiles([r.seconds for r in rows])} | {quartiles([r.starts for r in rows])} "
        f"| {quartiles([r.checks for r in rows])} |",
        "",
    ]


def markdown(results: list[Record], iks: list[IKResult], meta: dict) -> str:
    """The block (markers included) for BENCHMARK.md."""
    planners = list(dict.fromkeys(r.planner for r in results))
    L = [
        BEGIN,
        "",
        "# MotionBenchMaker problems (UR5, Panda)",
        "",
        f"Command: `{meta['command']}`; {meta['machine']}; {ran(meta, results)}.",
        "",
        f"Subset, fixed before any run: the first {meta['per_scene']} problems of each of "
        f"the seven scenes (file order), seeds {meta['seeds']}; `--per-scene 100` runs the "
        "full sets.  Every planner plans on one checker: the arm's collision spheres "
        "(VAMP's spherized URDFs) against the exact boxes, cylinders and spheres, with the "
        "exact adaptive motion test; the paper's planners see the obstacles in their "
        "potential only through the Sec. 3.1 ball cover.  Self-collision is checked, in "
        "configurations and in the motion test, between every pair of the arm's links but "
        "adjacent ones and those its SRDF (VAMP's) disables, as MoveIt and VAMP check it "
        "(docs/arms.md; the spheres being conservative, a goal configuration may "
        "self-collide: such a problem is unsolvable here).  Every path is re-checked at "
        "0.01 rad against the exact primitives and itself (last column).  OMPL's paths are "
        "simplified as OMPL's and VAMP's benchmarks report them (vertices reduced, 30 "
        "random shortcuts, every new move exactly checked; its time and checks counted in "
        "the plan's), the raw path's length beside.  Lattice "
        f"settings: moved joints {meta['moved']}, wrist joints `{meta['wrist']}`, time "
        f"limit {meta['time_limit']:g} s per plan.  Medians [IQR]; times, checks and "
        "motion checks over every plan, path measures over solved plans.",
        "",
        "The paper's planners steer one point (the control point, the docstring of "
        "`ArmSettings` in `repro/planners/problem.py`); MotionBenchMaker's goals are "
        "configurations. "
        "'reached X_g0' counts the plans whose control point reached the goal "
        "configuration's; 'solved' those that then also reached the goal configuration "
        "by a free last move.",
        "",
    ]
    for robot in dict.fromkeys(r.robot for r in results):
        mine = [r for r in results if r.robot == robot]
        L += [f"## {robot}", "", "### Success, costs and path quality", ""]
        L += summary_table(mine, planners) + ["", "### Solved per scene", ""]
        L += scene_table(mine, planners) + [""]
        pairs = pairs_table(mine, planners)
        if pairs:
            L += ["### Paired by problem", ""] + pairs + [""]
        L += _ik([r for r in iks if r.robot == robot])
        L += _anchor(robot, mine) + [""]
    L.append(END)
    return "\n".join(L)


def summary_data(plans: list[Record], meta: dict) -> dict:
    """What REPORT.md quotes of a run (``figures/mbm_summary.json``): per robot and planner,
    the plans, those solved with their Wilson interval and, for the paper's planners,
    those whose control point reached X_g0; and the run's subset and command."""
    out: dict = {
        "command": meta["command"],
        "per_scene": meta["per_scene"],
        "seeds": meta["seeds"],
        "robots": {},
    }
    for robot in dict.fromkeys(r.robot for r in plans):
        rows = {}
        for name in dict.fromkeys(r.planner for r in plans):
            rs = [r for r in plans if r.robot == robot and r.planner == name]
            k = sum(r.success for r in rs)
            rate, lo, hi = wilson(k, len(rs))
            paper = any(r.reached_point is not None for r in rs) and name != COMPLETE
            reached = sum(bool(r.reached_point) for r in rs) if paper else None
            rows[name] = {
                "plans": len(rs),
                "solved": k,
                "rate": rate,
                "lo": lo,
                "hi": hi,
                "reached": reached,
            }
        out["robots"][robot] = rows
    return out


SUITE_PAIRS = (("improved", "baseline"), ("improved", "rrtconnect"), (COMPLETE, "rrtconnect"))
"""The paired comparisons of the generated suite on another arm: the paper's claim
(Sec. 5.3), then each against RRT-Connect."""


def suite_key(robot: str) -> str:
    """The BENCHMARK.md block of the generated suite on ``robot`` (``repro bench --robot``)."""
    return f"arm-{robot}"


def suite_markdown(results: list[Record], robot: str, meta: dict[str, Any]) -> str:
    """The block (markers included) of the generated suite's section on ``robot``: per
    family, success, costs and path quality, solved per obstacle count, and the paper's
    claim of fewer failures paired by scenario (Holm over the rows)."""
    planners = list(dict.fromkeys(r.planner for r in results))
    name = results[0].robot if results else robot
    L = [
        begin(suite_key(robot)),
        "",
        f"# The generated scenarios on the {name}",
        "",
        f"Command: `{meta['command']}`; {meta['machine']}; {ran(meta, results)}.",
        "",
        f"The `obstacles` suite above ({meta['n']} scenarios per obstacle count and family, "
        f"generator seed {meta['seed']}), each posed to the {name}: the scene with its origin "
        "at the arm's joint 1, the balls exact spheres, the goal X_g0 for the arm's control "
        "point, the start its zero configuration or, where that collides with the arm "
        "itself, its SRDF's nearest named one (docs/arms.md).  One checker for all, "
        "self-collision included (the arm's SRDF), every path re-checked at 0.01 rad.  "
        "OMPL's planners plan to a goal configuration found by numeric IK, their paths "
        "simplified (the raw length beside).  Medians [IQR]; times and checks over every "
        "plan, path measures over solved plans.",
        "",
    ]
    for fam in dict.fromkeys(r.tags["family"] for r in results):
        mine = [r for r in results if r.tags["family"] == fam]
        per_count = [
            dataclasses.replace(r, tags={**r.tags, "scene": f"{r.tags['obstacles']} balls"})
            for r in mine
        ]
        L += [f"## Family `{fam}` on the {name}", "", "### Success, costs and path quality", ""]
        L += summary_table(mine, planners) + ["", "### Solved per obstacle count", ""]
        L += scene_table(per_count, planners, ()) + [""]
        table = pairs_table(mine, planners, SUITE_PAIRS)
        if table:
            L += ["### Paired by scenario", ""] + table + [""]
    L.append(end(suite_key(robot)))
    return "\n".join(L)


SUITE_SHOWN = ("improved", "baseline", COMPLETE, "rrtconnect")
"""The planners the summary keeps."""


def suite_summary(results: list[Record], robot: str, meta: dict[str, Any]) -> dict[str, Any]:
    """What REPORT.md quotes of the run (``figures/bench-arm-ROBOT.json``): per family,
    each of :data:`SUITE_SHOWN`'s plans and successes, and the paper's claim of fewer failures
    paired by scenario: the mean difference in success (improved − baseline) with its
    cluster-bootstrap interval and the sign test's p."""
    out: dict[str, Any] = {
        "command": meta["command"],
        "robot": robot,
        "n": meta["n"],
        "seed": meta["seed"],
        "families": {},
    }
    for fam in dict.fromkeys(r.tags["family"] for r in results):
        mine = [r for r in results if r.tags["family"] == fam]
        rows: dict[str, Any] = {}
        for name in SUITE_SHOWN:
            rs = [r for r in mine if r.planner == name]
            if rs:
                rows[name] = {"plans": len(rs), "solved": sum(r.success for r in rs)}
        by = {
            name: {r.scenario: float(r.success) for r in mine if r.planner == name}
            for name in ("improved", "baseline")
        }
        common = sorted(set(by["improved"]) & set(by["baseline"]))
        if common:
            d = [by["improved"][k] - by["baseline"][k] for k in common]
            mean, lo, hi = cluster_bootstrap([[x] for x in d])
            rows["difference"] = {"mean": mean, "lo": lo, "hi": hi, "p": sign_test(d)[2]}
        out["families"][fam] = rows
    return out
