"""Figs. 2 and 4 as PyBullet renders: two TinyRenderer views of a finished plan
(:mod:`.bullet_plan`) side by side, labelled, with one legend for both and the closest
approach's clearance in the title."""

from __future__ import annotations

from ..runs.record import Record
from ..world.sessions import bullet_world
from .approach import SHORT_LINK_NAMES, PlanPicture, picture, position_text
from .bullet_plan import build_scene, cameras, label_scene, supersampled, view_name
from .style import (
    APPROACH_COLOUR,
    APPROACH_POSE_RGBA,
    END_POSE_RGBA,
    GHOST_RGBA,
    GOAL_COLOUR,
    PATH_COLOUR,
    START_POSE_RGBA,
    pyplot,
)

VIEW_SIZE = (760, 640)
"""Each view's width and height, px (rendered twice as large and averaged down)."""


def bullet_figure(result: Record, title: str):
    """The scene of ``result`` (a record with its path and scenario) rendered by PyBullet's
    TinyRenderer (DIRECT mode) from two cameras (:func:`.bullet_plan.cameras`): the coloured
    balls, the arm solid at the start and the end and pale between, the wrist path in red,
    and the closest approach with its clearance, measured on the densely sampled executed
    path.  Returns the Matplotlib figure (to save)."""
    plt = pyplot()
    pic = picture(result)
    with bullet_world((), result.link_radius) as world:
        build_scene(world, pic)
        cams = cameras(pic, *VIEW_SIZE)
        images = [supersampled(world, cam) for cam in cams]
    fig, axs = plt.subplots(1, 2, figsize=(10.6, 5.1))
    for n, (ax, cam, img) in enumerate(zip(axs, cams, images, strict=True)):
        ax.imshow(img)
        label_scene(ax, pic, cam, img)
        ax.set_axis_off()
        ax.set_title(f"view {'AB'[n]}: from {view_name(cam)}", fontsize=8.5)
    ap = pic.approach
    near = "no balls" if ap is None else f"closest approach {ap.text()}"
    status = "reached" if result.success else "FAILED"
    fig.suptitle(
        f"{title} (PyBullet TinyRenderer)\n{result.planner} planner, seed {result.seed}: "
        f"{status}, $s_{{sum}}$ = {result.s_sum}; {near}",
        fontsize=9.5,
    )
    fig.legend(
        handles=legend_handles(pic),
        loc="lower center",
        ncols=4,
        fontsize=8,
        bbox_to_anchor=(0.5, -0.01),
    )
    fig.subplots_adjust(left=0.01, right=0.99, top=0.88, bottom=0.12, wspace=0.03)
    return fig


def legend_handles(pic: PlanPicture) -> list:
    """Legend handles of the renders, one per kind of thing drawn."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    poses = pic.poses
    between = ", ".join(map(position_text, poses[1:-1]))
    handles = [
        Patch(color=START_POSE_RGBA, label="arm at the start (step 0)"),
        Patch(color=END_POSE_RGBA, label=f"arm at the end (step {position_text(poses[-1])})"),
        Patch(color=GHOST_RGBA, label=f"arm at steps {between}" if between else "arm"),
        Line2D([], [], color=PATH_COLOUR, lw=2.5, label="wrist centre's path"),
        *(
            [Line2D([], [], color=PATH_COLOUR, marker="o", ls="", ms=5, label="path states")]
            if pic.states_marked
            else []
        ),
        Line2D([], [], color=GOAL_COLOUR, marker="o", ls="", ms=7, label="goal $X_{g0}$"),
    ]
    ap = pic.approach
    if ap is not None:
        where = f"step {position_text(ap.s) if pic.approach_pose else round(ap.s)}"
        handles.append(
            Line2D([], [], color=APPROACH_COLOUR, lw=2.5, label=f"closest approach ({where})")
        )
    if pic.approach_pose:
        link = SHORT_LINK_NAMES[pic.approach.link]
        handles.append(Patch(color=APPROACH_POSE_RGBA, label=f"{link} at the closest approach"))
    return handles
