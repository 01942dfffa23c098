"""Animations: the arm moving along its planned path among the balls, rendered by PyBullet.

Each frame is two TinyRenderer views (:mod:`.bullet_plan`'s cameras: every ball in view,
90 deg or so apart) of the arm at one step, the balls in their colours, the whole path pale
and the part travelled in red, the closest approach of the whole path marked; a title gives
the step and the clearance there.  Headless: PyBullet in DIRECT mode, Matplotlib on Agg.
A ``.gif`` is written by Pillow with one palette for every frame (the same frames give the
same bytes); an ``.mp4`` by Matplotlib's ffmpeg writer (which needs an ``ffmpeg`` on
PATH).  The file is written atomically: complete or absent.
"""

from __future__ import annotations

import io
import tempfile
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..atomic import write_bytes_atomic
from ..errors import ReproError
from ..robot.kinematics import arm_points
from ..runs.record import Record
from ..world.collision import arm_clearance
from ..world.obstacles import ball_arrays
from ..world.sessions import bullet_world
from .approach import PlanPicture, closest_approach, position_text
from .bullet_plan import PATH_RADIUS, build_scene, cameras, label_scene, supersampled, view_name
from .chain_view import chain_frames
from .scene import add_arm, add_tube, rgba
from .style import GHOST_RGBA, PATH_COLOUR, pyplot

VIEW_SIZE = (560, 470)
"""Each view's width and height, px: two side by side make a frame 1120 px wide."""
TITLE_PX, LEGEND_PX = 44, 30
"""The bands above and below the views, px."""
HOLD_S = 1.2
"""How long the first and the last frame stay, s."""


def frame_steps(n: int, max_frames: int) -> list[int]:
    """At most ``max_frames`` path indices spread over a path of ``n``, first and last in."""
    return sorted(set(np.linspace(0, n - 1, min(max_frames, n)).round().astype(int).tolist()))


def frame_positions(pic: PlanPicture, max_frames: int) -> list[float]:
    """At most ``max_frames`` positions s (steps) along the path, spread evenly over the
    joint motion (the samples of its replay, :attr:`PlanPicture.replay`), first and last
    in: a path of two far-apart states moves through its frames, it does not jump."""
    s = pic.replay[1]
    return [float(s[k]) for k in frame_steps(len(s), max_frames)]


def animate(result: Record, out: Path, fps: int = 12, max_frames: int = 60, dpi: int = 100) -> Path:
    """Write an animation of ``result`` (a record with its path and scenario) to ``out``
    (``.gif`` or ``.mp4``): at most ``max_frames`` frames at ``fps`` frames per second, the
    first and the last held :data:`HOLD_S`; ``dpi`` sets the size of the lettering.  A
    record of another arm than the PUMA560 is drawn frame by frame in the 3-D view of
    :func:`~.chain_view.chain_frames`."""
    from matplotlib import animation

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ReproError(f"{out}: the animation file must end in .gif or .mp4")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ReproError(f"{out}: .mp4 needs ffmpeg on PATH; install it or write a .gif")
    if result.scenario_data.robot:  # another arm than the PUMA560: its own 3-D view
        frames = list(chain_frames(result, max_frames, dpi))
    else:
        frames = list(_frames(result, max_frames, dpi))
    if suffix == ".gif":
        data = _gif(frames, fps)
    else:
        data = _mp4(frames, fps, dpi)
    write_bytes_atomic(out, data)
    return out


def _frames(result: Record, max_frames: int, dpi: int):
    """The RGB frames (h, w, 3) of the animation, at most ``max_frames`` of them spread
    over the joint motion (:func:`frame_positions`)."""
    plt = pyplot()
    rec, sd = result, result.scenario_data
    ap = closest_approach(rec.joints, sd.balls, rec.link_radius)
    pic = PlanPicture(rec, [0.0, float(len(rec.joints) - 1)], ap)
    steps = frame_positions(pic, max_frames)
    centers, radii = ball_arrays(sd.balls)
    w, h = VIEW_SIZE
    fig = plt.figure(figsize=(2 * w / dpi, (h + TITLE_PX + LEGEND_PX) / dpi), dpi=dpi)
    total = h + TITLE_PX + LEGEND_PX
    axes = [fig.add_axes((k / 2, LEGEND_PX / total, 0.5, h / total)) for k in range(2)]
    title = fig.text(0.5, 1 - 6 / total, "", ha="center", va="top", fontsize=11)
    fig.text(0.5, 4 / total, _legend_text(ap), ha="center", va="bottom", fontsize=8.5, color="0.25")
    with bullet_world((), rec.link_radius) as world:
        build_scene(world, pic, arms=False)
        add_tube(world, pic.path, 0.004, rgba("#f2b8b8"))  # the whole path, pale
        cams = cameras(pic, w, h)
        shown = []
        travelled = 0.0
        try:
            for k, s in enumerate(steps):
                q = pic.pose(s)
                if k == 1:  # the start, pale, once the arm has left it
                    add_arm(world, rec.joints[0], GHOST_RGBA)
                if s > travelled:  # the path travelled since the last frame, in red
                    done = pic.path_to(s)
                    since = int(np.searchsorted(pic.replay[1], travelled, side="left"))
                    add_tube(world, done[since:], PATH_RADIUS, rgba(PATH_COLOUR))
                    travelled = s
                world.set_joints(q)
                images = [supersampled(world, cam, 1) for cam in cams]
                if k == 0:
                    for ax, cam, img in zip(axes, cams, images, strict=True):
                        shown.append(ax.imshow(img, interpolation="nearest"))
                        label_scene(ax, pic, cam, img, fontsize=8)
                        ax.set_axis_off()
                        ax.text(
                            0.5,
                            0.99,
                            view_name(cam),
                            transform=ax.transAxes,
                            ha="center",
                            va="top",
                            fontsize=8,
                            color="0.35",
                        )
                for artist, img in zip(shown, images, strict=True):
                    artist.set_data(img)
                c = float(
                    arm_clearance(arm_points(q[None, :3]), centers, radii, rec.link_radius)[0]
                )
                now = "" if not np.isfinite(c) else f", clearance {1e3 * c:.0f} mm"
                title.set_text(
                    f"{sd.name}, {rec.planner} planner: step {position_text(round(s, 1))} of "
                    f"{len(rec.joints) - 1}{now}"
                )
                fig.canvas.draw()
                yield np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
        finally:
            plt.close(fig)


def _legend_text(ap) -> str:
    near = "" if ap is None else f"; magenta: the closest approach of the path, {ap.text()}"
    return f"the arm now (orange), at the start (pale), the wrist path travelled (red){near}"


def _gif(frames: list[npt.NDArray[np.uint8]], fps: int) -> bytes:
    """The frames as a looping GIF, quantised to one palette drawn from the first, middle
    and last frames (without dithering: flat colours stay flat and the file small)."""
    from PIL import Image

    picks = [frames[0], frames[len(frames) // 2], frames[-1]]
    palette = Image.fromarray(np.concatenate(picks)).quantize(
        colors=255, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    images = [
        Image.fromarray(f).quantize(palette=palette, dither=Image.Dither.NONE) for f in frames
    ]
    step_ms = int(round(1000 / fps))
    hold_ms = max(step_ms, int(1000 * HOLD_S))
    durations = [step_ms] * len(images)
    durations[0] = durations[-1] = hold_ms
    buf = io.BytesIO()
    images[0].save(
        buf,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=durations,
        loop=0,
        optimize=False,
    )
    return buf.getvalue()


def _mp4(frames: list[npt.NDArray[np.uint8]], fps: int, dpi: int) -> bytes:
    """The frames as an H.264 video through Matplotlib's ffmpeg writer."""
    from matplotlib import animation

    plt = pyplot()
    h, w = frames[0].shape[:2]
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    image = ax.imshow(frames[0], interpolation="nearest")
    writer = animation.FFMpegWriter(fps=fps)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "animation.mp4"
            with writer.saving(fig, str(path), dpi):
                for f in frames:
                    image.set_data(f)
                    writer.grab_frame()
            return path.read_bytes()
    finally:
        plt.close(fig)
