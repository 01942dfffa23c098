"""A finished plan as one picture: the balls, the arm at a few steps, the wrist centre's
path, start and goal (Figs. 2 and 4 of Sec. 5, and ``repro show``)."""

from __future__ import annotations

import numpy as np

from ..robot.kinematics import arm_points
from ..runs.record import Record
from .style import arm_axes, pyplot, sphere


def snapshot_indices(n: int, k: int = 6) -> list[int]:
    """k configuration indices spread over a path of n, first and last included."""
    return sorted(set(np.linspace(0, n - 1, k).round().astype(int).tolist()))


def plan_figure(result: Record, title: str, view=(22, -58)):
    """The arm at the start, intermediate steps and the end, the balls, the end point's
    path, start and goal, axes in metres; returns the Matplotlib figure (to save).

    ``result`` must hold its path (``joints``, ``end_points``) and ``scenario_data``."""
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
    return fig
