"""A finished plan as one picture (Figs. 2 and 4 of Sec. 5, and ``repro show``): the balls,
the arm at a few steps, the wrist centre's path, start and goal in a 3-D view with depth
cues, beside two orthographic projections and the arm's clearance from each ball along
the path.

The depth cues: an orthographic 3-D view in which the parts of the path and of the arms
that a ball hides are drawn dashed and pale (:mod:`.depth`), the balls' and the path's
shadows on the floor with drop lines down to it, and the top (x-y) and side (x-z) views.
The closest approach (:mod:`.approach`) is marked in every panel with its clearance,
measured on the densely sampled executed path.
"""

from __future__ import annotations

import numpy as np

from ..robot.kinematics import arm_points
from ..runs.record import Record
from .approach import (
    SHORT_LINK_NAMES,
    PlanPicture,
    picture,
    position_text,
    profile,
    snapshot_indices,
)
from .chain_plan import chain_plan_figure
from .depth import densify, hidden, runs, towards_viewer
from .style import (
    APPROACH_COLOUR,
    APPROACH_POSE_RGBA,
    ARM_LIMITS,
    END_POSE_RGBA,
    GOAL_COLOUR,
    PATH_COLOUR,
    START_COLOUR,
    START_POSE_RGBA,
    arm_axes,
    ball_colour,
    pyplot,
)

__all__ = ["plan_figure", "snapshot_indices"]

GHOST_LINE = "0.62"
"""The arm at intermediate steps in the line drawings."""
HIDDEN = {"ls": (0, (2.0, 1.6)), "alpha": 0.45}
"""How a line is drawn where a ball hides it."""
PROJECTIONS = (
    ("top view (from +z)", (0, 1), np.array([0.0, 0.0, 1.0])),
    ("side view (from -y)", (0, 2), np.array([0.0, -1.0, 0.0])),
)
"""The orthographic projections: title, the two coordinates shown, towards the viewer."""
PUMA_VIEW = (22, -58)
"""The 3-D view of Figs. 2 and 4: elevation and azimuth, deg."""


def _line(ax, pts, balls, towards, colour, lw, zorder, dims=None, **kw) -> None:
    """A polyline (n, 3), solid where seen and dashed and pale where a ball hides it."""
    pts = densify(pts)
    for masked, run in runs(pts, hidden(pts, balls, towards)):
        style = {**kw, **HIDDEN, "alpha": HIDDEN["alpha"] * kw.get("alpha", 1.0)} if masked else kw
        xyz = run.T if dims is None else run[:, dims].T
        ax.plot(*xyz, color=colour, lw=lw, zorder=zorder, solid_capstyle="round", **style)


def _arm_colours(pic: PlanPicture) -> list[tuple[float, object]]:
    """(position along the path, colour) of the drawn arms: the start slate, the end
    orange, the others grey."""
    p = pic.poses
    return [(p[0], START_POSE_RGBA)] + [(i, GHOST_LINE) for i in p[1:-1]] + [(p[-1], END_POSE_RGBA)]


def _ball_surface(ax, center, radius, colour) -> None:
    u, v = np.mgrid[0 : 2 * np.pi : 36j, 0 : np.pi : 18j]
    ax.plot_surface(
        center[0] + radius * np.cos(u) * np.sin(v),
        center[1] + radius * np.sin(u) * np.sin(v),
        center[2] + radius * np.cos(v),
        color=colour,
        alpha=0.28,
        linewidth=0,
        shade=True,
        zorder=2,
    )


def _draw_3d(ax, pic: PlanPicture, view) -> None:
    from matplotlib.patches import Circle
    from mpl_toolkits.mplot3d import art3d

    rec, balls = pic.record, pic.balls
    ends, path, floor = rec.end_points, pic.path, float(ARM_LIMITS[2, 0])
    towards = towards_viewer(*view)
    ax.computed_zorder = False
    for i, b in enumerate(balls):  # shadows on the floor, then the balls
        disc = Circle(b.center[:2], b.radius, color=ball_colour(i), alpha=0.18, lw=0)
        ax.add_patch(disc)
        art3d.pathpatch_2d_to_3d(disc, z=floor, zdir="z")
    ax.plot(path[:, 0], path[:, 1], np.full(len(path), floor), color="0.55", lw=1.2, zorder=1)
    for s in pic.poses:
        x, y, z = arm_points(pic.pose(s)[:3])[3]
        ax.plot([x, x], [y, y], [floor, z], color="0.6", lw=0.7, ls=":", zorder=1)
    for i, b in enumerate(balls):
        _ball_surface(ax, b.center, b.radius, ball_colour(i))
        top = np.asarray(b.center) + [0.0, 0.0, b.radius + 0.03]
        ax.text(
            *top,
            f"ball {i + 1}",
            fontsize=7.5,
            color=ball_colour(i),
            ha="center",
            fontweight="bold",
            zorder=7,
        )
    for s, colour in _arm_colours(pic):
        pts = arm_points(pic.pose(s)[:3])
        _line(ax, pts, balls, towards, colour, 4.5 if s in pic.poses[1:-1] else 5.5, 3)
        ax.text(*(pts[3] + [0.0, 0.0, 0.04]), position_text(s), fontsize=7, color="0.3", zorder=6)
    ax.plot([0, 0], [0, 0], [floor, 0], color="0.55", lw=8, alpha=0.6, zorder=1)  # pedestal
    _line(ax, path, balls, towards, PATH_COLOUR, 1.9, 4)
    if pic.states_marked:
        ax.scatter(*ends.T, color=PATH_COLOUR, s=14, marker="s", depthshade=False, zorder=5)
    _approach_3d(ax, pic, towards)
    ax.scatter(*ends[0], color=START_COLOUR, s=45, depthshade=False, zorder=5)
    ax.scatter(*pic.goal, color=GOAL_COLOUR, s=130, marker="*", depthshade=False, zorder=5)
    ext = [min(e, len(ends) - 1) for e in rec.extreme_points]
    if ext:
        pts = ends[ext]
        ax.scatter(
            pts[:, 0], pts[:, 1], pts[:, 2], color="k", marker="x", s=45, depthshade=False, zorder=5
        )
    arm_axes(ax, view=view)
    ax.set_proj_type("ortho")


def _approach_3d(ax, pic: PlanPicture, towards) -> None:
    ap = pic.approach
    if ap is None:
        return
    if pic.approach_pose:
        pts = arm_points(ap.q[:3])[ap.link : ap.link + 2]
        _line(ax, pts, pic.balls, towards, APPROACH_POSE_RGBA, 5.5, 3)
    gap = np.array([ap.on_link, ap.on_ball])
    ax.plot(*gap.T, color=APPROACH_COLOUR, lw=2.2, zorder=6)
    ax.scatter(*gap.T, color=APPROACH_COLOUR, s=10, depthshade=False, zorder=6)


def _draw_projection(ax, pic: PlanPicture, title: str, dims, towards) -> None:
    from matplotlib.patches import Circle

    rec, balls = pic.record, pic.balls
    ends = rec.end_points
    for i, b in enumerate(balls):
        c = np.asarray(b.center)[list(dims)]
        ax.add_patch(Circle(c, b.radius, facecolor=ball_colour(i), alpha=0.22, lw=0))
        ax.add_patch(Circle(c, b.radius, fill=False, edgecolor=ball_colour(i), lw=1.0))
    for s, colour in _arm_colours(pic):
        pts = arm_points(pic.pose(s)[:3])
        _line(ax, pts, balls, towards, colour, 3.0 if s in pic.poses[1:-1] else 3.5, 2, dims)
    _line(ax, pic.path, balls, towards, PATH_COLOUR, 1.6, 3, dims)
    if pic.states_marked:
        ax.plot(*ends[:, list(dims)].T, "s", color=PATH_COLOUR, ms=3.5, zorder=4)
    ap = pic.approach
    if ap is not None:
        if pic.approach_pose:
            pts = arm_points(ap.q[:3])[ap.link : ap.link + 2]
            _line(ax, pts, balls, towards, APPROACH_POSE_RGBA, 3.5, 2, dims)
        gap = np.array([ap.on_link, ap.on_ball])[:, list(dims)]
        ax.plot(*gap.T, color=APPROACH_COLOUR, lw=2.0, zorder=4)
    ax.plot(*ends[0, list(dims)], "o", color=START_COLOUR, ms=5, zorder=5)
    ax.plot(*pic.goal[list(dims)], "*", color=GOAL_COLOUR, ms=10, zorder=5)
    names = "xyz"
    ax.set_xlabel(f"{names[dims[0]]} [m]")
    ax.set_ylabel(f"{names[dims[1]]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=8)


def _draw_clearance(ax, pic: PlanPicture) -> None:
    rec = pic.record
    prof = profile(rec.joints, pic.balls, rec.link_radius)
    for i in range(prof.clearance.shape[1]):
        ax.plot(
            prof.s, 1e3 * prof.clearance[:, i], color=ball_colour(i), lw=1.5, label=f"ball {i + 1}"
        )
    n = max(1, len(rec.joints) - 1)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.text(n, 0.0, "contact ", va="bottom", ha="right", fontsize=7.5, color="k")
    ap = pic.approach
    if ap is not None:
        ax.plot(ap.s, 1e3 * ap.clearance, "o", color=APPROACH_COLOUR, ms=6, zorder=5, clip_on=False)
        ax.annotate(
            f"closest: {ap.text()}",
            (ap.s, 1e3 * ap.clearance),
            xytext=(10 if ap.s < 0.6 * n else -10, 10),
            textcoords="offset points",
            fontsize=7.5,
            color=APPROACH_COLOUR,
            fontweight="bold",
            ha="left" if ap.s < 0.6 * n else "right",
            va="bottom",
            arrowprops={"arrowstyle": "-", "color": APPROACH_COLOUR, "lw": 0.8},
        )
    top = float(np.nanmax(1e3 * prof.clearance, initial=100.0))
    ax.set_xlim(0, n)
    ax.set_ylim(-0.06 * top, 1.3 * top)
    ax.set_xlabel("step s")
    ax.set_ylabel("clearance [mm]")
    ax.set_title(
        "the arm's clearance from each ball (link capsules, sampled every 1 mrad)", fontsize=9
    )
    ax.tick_params(labelsize=8)
    if not prof.clearance.shape[1]:
        ax.text(
            0.5,
            0.5,
            "no balls: nothing to keep clear of",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=9,
            color="0.4",
        )
    else:
        ax.legend(fontsize=7.5, ncols=min(6, prof.clearance.shape[1]), loc="upper right")


def _legend_handles(pic: PlanPicture) -> list:
    from matplotlib.lines import Line2D

    poses = pic.poses
    handles = [
        Line2D([], [], color=PATH_COLOUR, lw=1.9, label="wrist centre's path"),
        Line2D([], [], color=PATH_COLOUR, lw=1.9, label="… where a ball hides it", **HIDDEN),
        Line2D([], [], color=START_COLOUR, marker="o", ls="", label="start $X_0$"),
        Line2D([], [], color=GOAL_COLOUR, marker="*", ms=10, ls="", label="goal $X_{g0}$"),
        Line2D([], [], color=START_POSE_RGBA, lw=4, label="arm at the start (step 0)"),
        Line2D([], [], color=GHOST_LINE, lw=4, label="arm at the steps marked"),
        Line2D(
            [],
            [],
            color=END_POSE_RGBA,
            lw=4,
            label=f"arm at the end (step {position_text(poses[-1])})",
        ),
        Line2D([], [], color="0.55", lw=1.2, label="floor shadow of the path, drop lines"),
    ]
    if pic.states_marked:
        states = f"its {len(pic.record.joints)} path states (straight joint moves between)"
        handles.insert(2, Line2D([], [], color=PATH_COLOUR, marker="s", ms=4, ls="", label=states))
    if pic.approach is not None:
        link = SHORT_LINK_NAMES[pic.approach.link]
        gap = f"closest approach ({link} to ball)"
        handles.append(Line2D([], [], color=APPROACH_COLOUR, lw=2.2, label=gap))
        if pic.approach_pose:
            at = f"{link} at the closest approach"
            handles.append(Line2D([], [], color=APPROACH_POSE_RGBA, lw=4, label=at))
    if pic.record.extreme_points:
        handles.append(Line2D([], [], color="k", marker="x", ls="", label="jump-out steps"))
    return handles


def plan_figure(result: Record, title: str, view: tuple[float, float] | None = None):
    """The plan of ``result`` in a 3-D view (``view``: elevation and azimuth, deg; None:
    :data:`PUMA_VIEW`) with depth cues, its top and side views and the clearance from each
    ball along the path; axes in metres.  Returns the Matplotlib figure (to save).

    ``result`` must hold its path (``joints``, ``end_points``) and ``scenario_data``; a
    record of another arm than the PUMA560 (``scenario_data.robot`` given) is drawn by
    :func:`~.chain_plan.chain_plan_figure` (None: a view towards its goal)."""
    if result.scenario_data.robot:
        return chain_plan_figure(result, title, view)
    view = PUMA_VIEW if view is None else view
    plt = pyplot()
    pic = picture(result)
    fig = plt.figure(figsize=(13.5, 7.2))
    grid = fig.add_gridspec(
        2,
        3,
        width_ratios=[1.55, 1, 1],
        height_ratios=[2.1, 1],
        left=0.0,
        right=0.985,
        top=0.88,
        bottom=0.15,
        wspace=0.3,
        hspace=0.42,
    )
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
    _draw_3d(ax3, pic, view)
    for k, (name, dims, towards) in enumerate(PROJECTIONS):
        _draw_projection(fig.add_subplot(grid[0, 1 + k]), pic, name, dims, towards)
    _draw_clearance(fig.add_subplot(grid[1, 1:]), pic)
    status = "reached" if result.success else "FAILED"
    near = "" if pic.approach is None else f"; closest approach {pic.approach.text()}"
    fig.suptitle(
        f"{title}\n{result.planner} planner, seed {result.seed}: {status}, "
        f"$s_{{sum}}$ = {result.s_sum}, arm drawn at steps "
        f"{', '.join(map(position_text, pic.poses))}"
        f"{near}",
        fontsize=10,
    )
    fig.legend(
        handles=_legend_handles(pic),
        loc="lower center",
        ncols=5,
        fontsize=8,
        bbox_to_anchor=(0.5, 0.0),
    )
    return fig
