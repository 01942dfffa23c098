"""Figures 2-14 of Sec. 5, each a small function of finished plans' records.

:func:`repro.viz.style.save` writes PNG and PDF atomically; Matplotlib runs on the Agg
backend: no display is needed.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..atomic import write_bytes_atomic
from ..robot.kinematics import arm_points
from ..runs.record import Record
from ..viz.style import BASELINE_COLOUR, IMPROVED_COLOUR, arm_axes, pyplot, save, sphere
from ..world.render import add_ghost, add_marker, render
from ..world.sessions import bullet_world

METRICS = {
    "s_sum": ("$s_{sum}$", "steps"),
    "dtheta_sum": (r"$\Delta\theta_{sum}$", "rad"),
    "dx_sum": (r"$\Delta X_{sum}$", "m"),
}


def snapshot_indices(n: int, k: int = 6) -> list[int]:
    """k configuration indices spread over a path of n, first and last included."""
    return sorted(set(np.linspace(0, n - 1, k).round().astype(int).tolist()))


def fig_arm(result: Record, stem: Path, title: str, view=(22, -58)) -> list[Path]:
    """Figs. 2 and 4: the arm at the start, intermediate steps and the end, the balls,
    the end point's path, start and goal, axes in metres."""
    plt = pyplot()
    joints, ends, sd = result.joints, result.end_points, result.scenario_data
    fig = plt.figure(figsize=(7.2, 6.2))
    ax = fig.add_subplot(projection="3d")
    for ball in sd.balls:
        sphere(ax, ball.center, ball.radius)
    idx = snapshot_indices(len(joints))
    cmap = plt.get_cmap("Greys")
    for n, i in enumerate(idx):
        pts = arm_points(joints[i])
        shade = cmap(0.45 + 0.5 * n / max(1, len(idx) - 1))
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color=shade, lw=5, solid_capstyle="round")
        ax.plot(pts[1:3, 0], pts[1:3, 1], pts[1:3, 2], "o", color=shade, ms=4)
        ax.text(*(pts[3] + [0.0, 0.0, 0.03]), f"{i}", fontsize=7, color="0.3")
    ax.plot(
        ends[:, 0], ends[:, 1], ends[:, 2], "-", color="#d62728", lw=1.8, label="end-point path"
    )
    ax.scatter(*ends[0], color="#2ca02c", s=50, marker="o", label="start $X_0$", depthshade=False)
    goal = sd.goal
    ax.scatter(*goal, color="#d62728", s=120, marker="*", label="goal $X_{g0}$", depthshade=False)
    ext = result.extreme_points
    if ext:
        pts = ends[[min(e, len(ends) - 1) for e in ext]]
        ax.scatter(
            pts[:, 0],
            pts[:, 1],
            pts[:, 2],
            color="k",
            marker="x",
            s=50,
            label="jump-out steps",
            depthshade=False,
        )
    ax.plot([0, 0], [0, 0], [-0.7, 0], color="0.55", lw=8, alpha=0.6)  # the pedestal
    arm_axes(ax, view=view)
    status = "reached" if result.success else "FAILED"
    ax.set_title(
        f"{title}\n{result.planner} planner, seed {result.seed}: {status}, "
        f"$s_{{sum}}$ = {result.s_sum}, arm drawn at steps {', '.join(map(str, idx))}",
        fontsize=9,
    )
    ax.legend(loc="upper left", fontsize=8)
    return save(fig, stem)


def fig_bullet(result: Record, stem: Path, title: str) -> Path:
    """The same scene rendered by PyBullet's TinyRenderer (DIRECT mode), with ghost arms
    at the snapshot steps and the end path as small markers; writes ``stem``.png."""
    plt = pyplot()
    joints, ends, sd = result.joints, result.end_points, result.scenario_data
    with bullet_world(sd.balls, result.link_radius) as world:
        idx = snapshot_indices(len(joints))
        world.set_joints(joints[idx[-1]])
        for i in idx[:-1]:
            add_ghost(world, joints[i])
        for x in ends[:: max(1, len(ends) // 40)]:
            add_marker(world, x, 0.012, (0.85, 0.15, 0.15, 1.0))
        add_marker(world, np.asarray(sd.goal), 0.03, (0.1, 0.7, 0.1, 1.0))
        pts = np.vstack(
            [ends, [[0.0, 0.0, -0.3]]]
            + [
                np.asarray(b.center) + b.radius * np.array([[1, 1, 1], [-1, -1, -1]])
                for b in sd.balls
            ]
        )
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        target = (0.5 * (lo + hi)).tolist()
        distance = 1.45 * float(np.max(hi - lo)) + 0.25
        img = render(world, 960, 720, target=target, distance=distance, yaw=0.0, pitch=-15.0)
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.imshow(img)
    ax.set_axis_off()
    ax.set_title(
        f"{title} (PyBullet TinyRenderer): arm at steps {', '.join(map(str, idx))}, "
        "end path in red, goal in green",
        fontsize=9,
    )
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    path = Path(f"{stem}.png")
    write_bytes_atomic(path, buf.getvalue())
    return path


def fig_joints(result: Record, stem: Path, title: str) -> list[Path]:
    """Figs. 3 and 5: theta_1..theta_3 against the step number, jump-out steps marked."""
    plt = pyplot()
    q = result.joints[:, :3]
    steps = np.arange(len(q))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for j, colour in enumerate(("#1f77b4", "#2ca02c", "#d62728")):
        ax.plot(steps, q[:, j], ".-", ms=3, lw=1.2, color=colour, label=rf"$\theta_{j + 1}$")
    for n, e in enumerate(result.extreme_points):
        ax.axvline(e, color="k", ls="--", lw=0.8, label="jump-out" if n == 0 else None)
    ax.set_xlabel("step")
    ax.set_ylabel("joint angle [rad]")
    ax.set_title(
        f"{title}: joint angles ({result.planner}, seed {result.seed}, "
        f"$s_{{sum}}$ = {result.s_sum})",
        fontsize=10,
    )
    ax.legend(ncols=4, loc="best")
    return save(fig, stem)


def fig_bars(
    pairs: Sequence[tuple[Record, Record]], metric: str, stem: Path, title: str
) -> list[Path]:
    """Figs. 6-14: grouped bars per S/N, improved beside baseline; a failed run is a
    hatched bar to the top of the axis marked with infinity."""
    plt = pyplot()
    label, unit = METRICS[metric]
    vals = np.array(
        [[getattr(r, metric) if r.success else np.nan for r in pair] for pair in pairs],
        dtype=float,
    )
    top = np.nanmax(vals) * 1.18 if np.isfinite(vals).any() else 1.0
    x = np.arange(1, len(pairs) + 1)
    w = 0.38
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for k, (name, colour) in enumerate(
        (("improved", IMPROVED_COLOUR), ("baseline", BASELINE_COLOUR))
    ):
        xs = x + (k - 0.5) * w
        ok = np.isfinite(vals[:, k])
        ax.bar(
            xs[ok],
            vals[ok, k],
            w,
            color=colour,
            label=f"{name} (this paper)" if k == 0 else "baseline (commonly used)",
        )
        if (~ok).any():
            ax.bar(
                xs[~ok],
                np.full((~ok).sum(), top),
                w,
                facecolor="white",
                edgecolor=colour,
                hatch="//",
                label=f"{name}: failed (∞)",
            )
            for xf in xs[~ok]:
                ax.text(
                    xf,
                    top * 0.5,
                    r"$\infty$",
                    ha="center",
                    va="center",
                    fontsize=17,
                    color=colour,
                    bbox={"facecolor": "white", "edgecolor": "none", "pad": 1},
                )
        for xi, v in zip(xs[ok], vals[ok, k], strict=True):
            fmt = f"{v:.0f}" if metric == "s_sum" else f"{v:.2f}"
            ax.text(xi, v, fmt, ha="center", va="bottom", fontsize=6.5)
    ax.set_xticks(x)
    ax.set_xlabel("S/N")
    ax.set_ylabel(f"{label} [{unit}]")
    ax.set_ylim(0, top * 1.12)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, ncols=2, loc="upper left")
    return save(fig, stem)
