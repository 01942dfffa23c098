"""The 3-D view of a saved plan of another arm than the PUMA560 (:mod:`.chain_scene`),
in the picture of :func:`~.chain_plan.chain_plan_figure` and frame by frame in an
animation (:func:`chain_frames`, which :func:`repro.viz.animate.animate` writes).

The view is orthographic and at equal scale on its three axes, cut to the room the arm
sweeps (:meth:`~.chain_scene.ChainPicture.view_box`): the obstacles as translucent
polygons, the arm's base as a grey column, the arm as a stick figure through its joint
frames' origins (dots at the joints), its collision spheres shaded, the control point's
path in red and the tip's in purple, the start of the control point (green), its goal
X_g0 (a star) and, for a goal configuration, the tip's goal (a diamond).
"""

from __future__ import annotations

import functools
from collections.abc import Iterator

import numpy as np
import numpy.typing as npt

from ..runs.record import Record
from ..world.primitives import Primitive
from .chain_scene import VIEW_ELEVATION, ChainPicture, chain_picture, primitive_faces, stick_points
from .style import END_POSE_RGBA, GOAL_COLOUR, PATH_COLOUR, START_COLOUR, START_POSE_RGBA, pyplot

Array = npt.NDArray[np.float64]

OBSTACLE_COLOUR = "#4a78c2"
"""The obstacles' faces (translucent) and edges."""
TIP_COLOUR = "#7b3fa0"
"""The tip's path and the tip's goal."""
GHOST_LINE = "0.6"
"""The arm at the poses between the start and the end."""
LABEL_APART = 0.04
"""Poses whose tips are closer than this share of the view's largest side share a label."""
FRAME_PX = (880, 760)
"""An animation frame's width and height, px."""
FRAME_LEGEND = (
    "orange: the arm now (its collision spheres shaded), grey: at the start; red: the "
    "control point's path, purple: the tip's (pale: still ahead); star: the goal"
)
"""What an animation frame shows, in one line below it."""


def scene_axes(ax, lo: Array, hi: Array, view: tuple[float, float]) -> None:
    """Labels in metres, the box ``lo``..``hi`` (m) at equal scale on all three axes, an
    orthographic projection and the ``view`` (elevation, azimuth, deg)."""
    from matplotlib.ticker import MaxNLocator

    for set_lim, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo, hi, strict=True):
        set_lim(a, b)
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(*view)
    ax.set_proj_type("ortho")
    ax.tick_params(labelsize=7.5)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))


def draw_obstacles(ax, pic: ChainPicture) -> None:
    """The obstacles cut to the view (:meth:`ChainPicture.faces`) as translucent
    polygons with darker edges, behind what follows."""
    from matplotlib.colors import to_rgba
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for prim, faces in zip(pic.record.scenario_data.primitives, pic.faces(), strict=True):
        if not faces:
            continue
        coll = Poly3DCollection(
            faces,
            facecolor=to_rgba(OBSTACLE_COLOUR, 0.13),
            edgecolor=to_rgba(OBSTACLE_COLOUR, 0.55 if prim.kind == "box" else 0.15),
            linewidth=0.6,
            zorder=1,
        )
        ax.add_collection3d(coll)


def draw_base(ax, pic: ChainPicture) -> None:
    """The arm's base: the fixed segment from its root frame to joint 1, a grey column."""
    base = pic.sticks[0, :2]
    ax.plot(*base.T, color="0.55", lw=7, alpha=0.7, solid_capstyle="butt", zorder=2)


def draw_spheres(ax, centres: Array, radii: Array, colour, alpha: float = 0.1) -> list:
    """The collision spheres (``centres`` (m, 3), ``radii`` (m,), m) as coarse
    translucent polygons, one collection; the artists drawn."""
    from matplotlib.colors import to_rgba
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    unit = np.array(_unit_quads())  # (f, 4, 3)
    faces = (centres[:, None, None] + radii[:, None, None, None] * unit[None]).reshape(-1, 4, 3)
    coll = Poly3DCollection(
        faces, facecolors=to_rgba(colour, alpha), linewidth=0, shade=True, zorder=2
    )
    ax.add_collection3d(coll)
    return [coll]


@functools.cache
def _unit_quads() -> tuple[Array, ...]:
    """The unit sphere as quads between 12 meridians and 6 parallels."""
    unit = Primitive("sphere", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (1.0,))
    return tuple(primitive_faces(unit, 12))


def draw_arm(ax, points: Array, colour, lw: float, zorder: int = 3, **kw) -> list:
    """The stick figure ``points`` (dof + 2, 3) from joint 1 on (the base is
    :func:`draw_base`'s): its segments, and dots at the joints' frame origins; the
    artists drawn."""
    arm = points[1:]
    line = ax.plot(*arm.T, color=colour, lw=lw, solid_capstyle="round", zorder=zorder, **kw)
    dots = ax.plot(*arm[:-1].T, "o", color=colour, ms=0.9 * lw + 1, zorder=zorder, mec="white")
    return line + dots


def draw_markers(ax, pic: ChainPicture) -> None:
    """The start of the control point's path, its goal X_g0 and, for a goal
    configuration, the tip's goal."""
    start = pic.control_path[0]
    ax.scatter(*start, color=START_COLOUR, s=40, depthshade=False, zorder=6)
    ax.scatter(*pic.goal, color=GOAL_COLOUR, s=150, marker="*", depthshade=False, zorder=6)
    if pic.goal_q is not None:
        tip = stick_points(pic.chain, pic.goal_q)[-1]
        ax.scatter(*tip, color=TIP_COLOUR, s=40, marker="D", depthshade=False, zorder=6)


def pose_colour(pic: ChainPicture, i: int):
    """The colour of the pose at dense index ``i``: the start slate, the end orange, the
    others grey."""
    if i == pic.poses[0]:
        return START_POSE_RGBA
    return END_POSE_RGBA if i == pic.poses[-1] else GHOST_LINE


def draw_paths(ax, pic: ChainPicture, upto: int | None = None, alpha: float = 1.0) -> list:
    """The control point's and the tip's paths up to dense index ``upto`` (None: all);
    the artists drawn."""
    end = None if upto is None else upto + 1
    out = ax.plot(*pic.tip_path[:end].T, color=TIP_COLOUR, lw=1.4, alpha=alpha, zorder=4)
    out += ax.plot(*pic.control_path[:end].T, color=PATH_COLOUR, lw=2.0, alpha=alpha, zorder=5)
    return out


def draw_view(ax, pic: ChainPicture, view: tuple[float, float]) -> None:
    """The whole 3-D view of ``pic`` in ``ax`` from ``view`` (elevation, azimuth, deg):
    the obstacles, the base, the end pose's collision spheres, the goal configuration
    (dashed, when the path ends away from it), the numbered poses, the paths with their
    states (when few), the start and the goal."""
    from matplotlib import patheffects

    ax.computed_zorder = False
    draw_obstacles(ax, pic)
    draw_base(ax, pic)
    chain = pic.chain
    draw_spheres(ax, chain.sphere_centres(pic.dense[-1]), chain.radii, END_POSE_RGBA, 0.07)
    if pic.goal_missed:
        draw_arm(ax, stick_points(chain, pic.goal_q), GOAL_COLOUR, 1.6, ls="--", alpha=0.8)
    for i in pic.poses:
        ends = i in (pic.poses[0], pic.poses[-1])
        draw_arm(ax, pic.sticks[i], pose_colour(pic, i), 3.6 if ends else 2.2, 3 if ends else 2)
    halo = [patheffects.withStroke(linewidth=2.2, foreground="white")]
    for text, at in pose_labels(pic):
        ax.text(*at, f" {text}", fontsize=8, color="0.2", zorder=7, path_effects=halo)
    draw_paths(ax, pic)
    if pic.states_marked:
        at = pic.control_path[pic.states]
        ax.scatter(*at.T, color=PATH_COLOUR, s=12, marker="s", depthshade=False, zorder=5)
    draw_markers(ax, pic)
    scene_axes(ax, *pic.view_box(), view)


def pose_labels(pic: ChainPicture) -> list[tuple[str, np.ndarray]]:
    """The poses' numbers (1 the start) and where they are written, at their tips: poses
    whose tips lie within :data:`LABEL_APART` of the view of the first of a run share one
    label ("1-3")."""
    out: list[tuple[str, np.ndarray]] = []
    first, tips = 0, pic.sticks[pic.poses, -1]
    lo, hi = pic.view_box()
    apart = LABEL_APART * float(np.max(hi - lo))
    for n in range(1, len(tips) + 1):
        if n < len(tips) and np.linalg.norm(tips[n] - tips[first]) < apart:
            continue
        text = f"{first + 1}" if n - 1 == first else f"{first + 1}-{n}"
        out.append((text, tips[first]))
        first = n
    return out


def chain_frames(record: Record, max_frames: int, dpi: int) -> Iterator[npt.NDArray[np.uint8]]:
    """The RGB frames (h, w, 3) of an animation of ``record`` (another arm's): the 3-D
    view of :func:`~.chain_plan.chain_plan_figure` with the arm at one place along the path, its
    collision spheres shaded, the start pale and the paths travelled so far; at most
    ``max_frames`` of them spread evenly over the joint motion, first and last in."""
    plt = pyplot()
    pic = chain_picture(record)
    n = len(pic.dense)
    steps = sorted(set(np.linspace(0, n - 1, min(max_frames, n)).round().astype(int).tolist()))
    fig = plt.figure(figsize=(FRAME_PX[0] / dpi, FRAME_PX[1] / dpi), dpi=dpi)
    ax = fig.add_axes((0.0, 0.07, 1.0, 0.85), projection="3d")
    ax.computed_zorder = False
    draw_obstacles(ax, pic)
    draw_base(ax, pic)
    draw_paths(ax, pic, alpha=0.22)
    draw_markers(ax, pic)
    scene_axes(ax, *pic.view_box(), (VIEW_ELEVATION, pic.azimuth()))
    title = fig.text(0.5, 0.985, "", ha="center", va="top", fontsize=10.5)
    fig.text(0.5, 0.012, FRAME_LEGEND, ha="center", va="bottom", fontsize=8, color="0.25")
    rec, now = pic.record, []
    try:
        for k, i in enumerate(steps):
            for artist in now:
                artist.remove()
            now = draw_paths(ax, pic, upto=i)
            if k:
                now += draw_arm(ax, pic.sticks[0], GHOST_LINE, 2.0, 2, alpha=0.7)
            centres = pic.chain.sphere_centres(pic.dense[i])
            now += draw_spheres(ax, centres, pic.chain.radii, END_POSE_RGBA, 0.12)
            now += draw_arm(ax, pic.sticks[i], END_POSE_RGBA, 3.6, 3)
            c = float(pic.clearance[i])
            near = f", clearance {1e3 * c:.0f} mm" if np.isfinite(c) else ""
            title.set_text(
                f"{rec.scenario_data.name}, {pic.chain.name}, {rec.planner} planner: state "
                f"{pic.state_at(i):.1f} of {len(pic.states) - 1}{near}"
            )
            fig.canvas.draw()
            yield np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
    finally:
        plt.close(fig)
