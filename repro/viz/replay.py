"""A saved plan replayed in PyBullet's GUI window (``repro show --gui``).

The arm moves along its path as :func:`repro.planners.result.replay_path` samples it (every
straight joint motion at 0.01 rad, so a path of two far-apart states plays as the motion it
stands for, not as a jump) among the balls in their colours.  The wrist centre's path is a
red debug line through the same dense configurations, the goal a red sphere, and the
closest approach of the arm to a ball (:func:`repro.viz.approach.closest_approach`) a
magenta gap labelled with its clearance; a status line above the scene gives the planned
state, the clearance there and the playback's state.  Keys and a side panel
(:mod:`.window`) play, pause, step, change the speed and loop (:mod:`.playback`).  It runs
until it is quit or its window closed or, given ``seconds``, for that long, after which it
can save a screenshot (:mod:`.screenshot`).
"""

from __future__ import annotations

import functools
import io
import math
import os
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..atomic import shown, write_bytes_atomic
from ..child import in_child
from ..errors import ReproError
from ..planners.result import replay_path
from ..robot.kinematics import arm_points, wrist_centre
from ..runs.record import Record
from ..world.bullet import BulletWorld
from ..world.collision import arm_clearance
from ..world.obstacles import ball_arrays
from .approach import PlanPicture, picture
from .bullet_plan import cameras
from .chain_replay import ArmWindow, add_scene, gui_urdf, window_aim
from .chain_scene import ChainPicture, chain_picture
from .chain_view import TIP_COLOUR
from .playback import Playback
from .scene import add_balls, add_sphere, rgba
from .screenshot import Line, captioned, floor_and_axes, screenshot
from .style import APPROACH_COLOUR, ARM_LIMITS, GOAL_COLOUR, PATH_COLOUR
from .window import Aim, Controls, Viewer, need_display, pose

Array = npt.NDArray[np.float64]

STARTUP_S = 120.0
"""How long a replay given a time may take beyond it (to open its window and to end), s."""
MAX_PATH_SEGMENTS = 1000
"""At most this many debug-line segments draw the wrist path (a longer path is thinned)."""
WITHOUT = (
    "RENDERING",
    "GUI",
    "KEYBOARD_SHORTCUTS",
    "RGB_BUFFER_PREVIEW",
    "DEPTH_BUFFER_PREVIEW",
    "SEGMENTATION_MARK_PREVIEW",
)
"""What the window starts without (PyBullet's ``COV_ENABLE_`` flags): drawing, until the
scene is in it; the side panel and its grid, until ``g``; PyBullet's own keys, which
would clash with the replay's; and the camera previews."""


def thinned(points: Array, most: int = MAX_PATH_SEGMENTS) -> Array:
    """``points`` (n, 3) with at most ``most`` segments, the first and the last kept."""
    if len(points) <= most + 1:
        return points
    keep = np.unique(np.linspace(0, len(points) - 1, most + 1).round().astype(int))
    return points[keep]


@dataclass(frozen=True)
class ReplayScene:
    """What a replay shows of a record: the ``dense`` path (k, 6), rad, and the index in it
    of each planned state (``states``, :func:`~repro.planners.result.replay_path`), the
    arm's ``clearance`` from the balls at each dense configuration (k,), m (inf without
    balls), the ``picture`` (balls, goal, closest approach) and the debug ``lines``: the
    wrist centre's path through the dense configurations, and the closest approach's gap."""

    dense: Array
    states: npt.NDArray[np.int64]
    clearance: Array
    picture: PlanPicture
    lines: list[Line]


def replay_scene(record: Record) -> ReplayScene:
    """The :class:`ReplayScene` of ``record`` (a record with its path and scenario)."""
    dense, states = replay_path(record.joints)
    centers, radii = ball_arrays(record.scenario_data.balls)
    clear = arm_clearance(arm_points(dense[:, :3]), centers, radii, record.link_radius)
    pic = picture(record)
    lines = [Line(thinned(wrist_centre(dense)), rgba(PATH_COLOUR)[:3])]
    if pic.approach is not None:
        gap = np.array([pic.approach.on_link, pic.approach.on_ball])
        lines.append(Line(gap, rgba(APPROACH_COLOUR)[:3]))
    return ReplayScene(dense, states, clear, pic, lines)


@dataclass(frozen=True)
class ChainReplayScene:
    """What a replay shows of another arm's record: the ``picture``
    (:class:`~.chain_scene.ChainPicture`: the dense path, the index in it of each planned
    state, the arm's clearance from the obstacles at each dense configuration) and the
    debug ``lines``: the tip's path and the control point's."""

    picture: ChainPicture
    lines: list[Line]


def chain_replay_scene(record: Record) -> ChainReplayScene:
    """The :class:`ChainReplayScene` of ``record`` (another arm's, with path and scenario)."""
    pic = chain_picture(record)
    most = MAX_PATH_SEGMENTS // 2  # two lines, as many segments as the PUMA560's one
    lines = [
        Line(thinned(pic.tip_path, most), rgba(TIP_COLOUR)[:3], 2.0),
        Line(thinned(pic.control_path, most), rgba(PATH_COLOUR)[:3]),
    ]
    return ChainReplayScene(pic, lines)


def plan_caption(record: Record) -> str:
    """A replay's first caption line: what was planned and how it ended."""
    arm = f" on the {record.scenario_data.robot or 'PUMA560'}"
    status = "reached the goal" if record.success else f"FAILED: {record.reason}"
    return f"{record.scenario}{arm}: {record.planner}, seed {record.seed}; {status}"


def _build(world: BulletWorld, pic: PlanPicture, lines: Sequence[Line]) -> None:
    """Add the balls, the goal, the debug lines and the closest approach's ends and label
    to ``world`` (opened without balls)."""
    p, cid = world.pybullet, world.client
    add_balls(world, pic.balls)
    add_sphere(world, pic.goal, 0.022, rgba(GOAL_COLOUR))
    for line in lines:
        for a, b in zip(line.points, line.points[1:], strict=False):
            p.addUserDebugLine(
                a.tolist(),
                b.tolist(),
                list(line.colour),
                lineWidth=line.width,
                physicsClientId=cid,
            )
    ap = pic.approach
    if ap is not None:
        for x in (ap.on_link, ap.on_ball):
            add_sphere(world, x, 0.009, rgba(APPROACH_COLOUR))
        p.addUserDebugText(
            f"closest {1e3 * ap.clearance:.1f} mm",
            (0.5 * (ap.on_link + ap.on_ball) + [0.0, 0.0, 0.05]).tolist(),
            list(rgba(APPROACH_COLOUR)[:3]),
            textSize=1.1,
            physicsClientId=cid,
        )


def _aim(world: BulletWorld, pic: PlanPicture) -> Aim:
    """The window camera (distance, m, yaw and pitch, deg, target, m) that looks at the
    middle of the scene from the one of :func:`~repro.viz.bullet_plan.cameras`' two views
    that looks across the arm's reach (+x) more, so that its links show their length, far
    enough back that a sphere about the whole scene fits in the window."""
    p, cid = world.pybullet, world.client
    width, height, _, proj = p.getDebugVisualizerCamera(physicsClientId=cid)[:4]
    proj = np.reshape(proj, (4, 4)).T
    view = max(cameras(pic, width, height), key=lambda cam: abs(cam.yaw - 90))
    pts = pic.extent_points()
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    radius = float(np.linalg.norm(pts - centre, axis=1).max())
    half = min(np.arctan(1 / proj[0, 0]), np.arctan(1 / proj[1, 1]))  # the half-angles, rad
    return radius / np.sin(half), view.yaw, view.pitch, centre.tolist()


@dataclass(frozen=True)
class Replayed:
    """How a replay ended (``why``, one of :data:`~repro.viz.window.WHY`), the ``frames``
    drawn and the ``seconds`` it ran (None when its window was closed on X11, which ends
    its process), and the ``screenshot`` written (or None)."""

    why: str
    frames: int | None
    seconds: float | None
    screenshot: Path | None


def replay(
    record: Record,
    *,
    speed: float = 1.0,
    loop: bool = True,
    seconds: float | None = None,
    screenshot_to: Path | None = None,
    opened: Callable[[], None] | None = None,
) -> Replayed:
    """Replay ``record`` (a record with its path and scenario) in PyBullet's GUI window
    until it is quit or closed or, given ``seconds``, for that long, and then write what
    the window shows to ``screenshot_to`` (a PNG) when given.  ``speed`` is a multiple of
    :data:`~repro.viz.playback.RATE` within :data:`~repro.viz.playback.SPEEDS`; ``opened``
    is called once the window shows the scene.  Raises :class:`ReproError` without a
    display (:func:`~repro.viz.window.need_display`), or when the replay ends before its
    screenshot is taken.

    On X11 the window lives in a child process (:func:`repro.child.in_child`; what it
    writes to stdout is dropped): PyBullet's window does not take a window manager's
    request to close, so closing it breaks its X connection and Xlib ends its process at
    once (saying "X connection ... broken"), which this process reports as closed."""
    if record.scenario_data.robot:  # another arm: refused here when it has no URDF
        gui_urdf(record.scenario_data.robot)
    need_display()
    if screenshot_to is not None and seconds is None:
        raise ReproError("a screenshot is taken when the replay's time runs out; give seconds")
    run = functools.partial(_replay_here, record, speed, loop, seconds, screenshot_to, opened)
    if sys.platform in ("darwin", "win32"):
        return run()
    limit = math.inf if seconds is None else seconds + STARTUP_S
    outcome = in_child(functools.partial(_reported, run), limit)
    if outcome.timed_out:
        raise ReproError(
            f"the replay's window was still open {STARTUP_S:g} s after its {seconds:g} s ran "
            "out, and was stopped; run it again"
        )
    if not outcome.returned:  # its process ended with its window
        if screenshot_to is not None:
            raise ReproError(
                f"the window was closed before the replay's time ran out ({outcome.why}); "
                f"{shown(screenshot_to)} was not written"
            )
        return Replayed("closed", None, None, None)
    kind, value = outcome.value
    if kind == "error":
        raise ReproError(value)
    if kind == "crash":
        raise RuntimeError(f"the replay's window process failed:\n{value}")
    return value


def _reported(run: Callable[[], Replayed]) -> tuple[str, Any]:
    """In the child: ``run()`` with stdout dropped, as ("done", what it returned),
    ("error", the message of the :class:`ReproError` it raised) or ("crash", the
    traceback of anything else it raised)."""
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)  # PyBullet's and OpenGL's chatter
    os.close(null)
    try:
        return "done", run()
    except ReproError as exc:
        return "error", str(exc)
    except Exception:  # noqa: BLE001 - sent to the parent, which raises it
        return "crash", traceback.format_exc()


def _replay_here(
    record: Record,
    speed: float,
    loop: bool,
    seconds: float | None,
    screenshot_to: Path | None,
    opened: Callable[[], None] | None,
) -> Replayed:
    """:func:`replay` in this process."""
    if record.scenario_data.robot:
        return _replay_chain_here(record, speed, loop, seconds, screenshot_to, opened)
    scene = replay_scene(record)
    floor = float(ARM_LIMITS[2, 0])  # the floor of the figures, under the pedestal
    lines = [*floor_and_axes(scene.picture.extent_points(), floor), *scene.lines]
    world = BulletWorld((), record.link_radius, gui=True)
    try:
        p, cid = world.pybullet, world.client
        for flag in WITHOUT:
            p.configureDebugVisualizer(getattr(p, f"COV_ENABLE_{flag}"), 0, physicsClientId=cid)
        _build(world, scene.picture, lines)
        controls = Controls(world, speed)
        pose(world, scene.dense[0])
        p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1, physicsClientId=cid)
        aim = _aim(world, scene.picture)
        play = Playback(scene.states, len(scene.dense), loop=loop, speed=speed)
        above = [*aim[3][:2], scene.picture.extent_points()[:, 2].max() + 0.08]
        viewer = Viewer(world, controls, play, scene.dense, scene.clearance, above)
        return _watch(world, viewer, aim, lines, seconds, screenshot_to, opened, record)
    finally:
        world.close()


def _replay_chain_here(
    record: Record,
    speed: float,
    loop: bool,
    seconds: float | None,
    screenshot_to: Path | None,
    opened: Callable[[], None] | None,
) -> Replayed:
    """:func:`replay` in this process for another arm than the PUMA560
    (:mod:`.chain_replay`): its URDF and its obstacle primitives in the window."""
    scene = chain_replay_scene(record)
    pic = scene.picture
    low, high = pic.view_box(0.0)
    lines = [*floor_and_axes(np.array([low, high]), min(0.0, low[2])), *scene.lines]
    urdf = gui_urdf(record.scenario_data.robot)
    window = ArmWindow(pic.chain, urdf, record.scenario_data.primitives)
    try:
        p, cid = window.pybullet, window.client
        for flag in WITHOUT:
            p.configureDebugVisualizer(getattr(p, f"COV_ENABLE_{flag}"), 0, physicsClientId=cid)
        add_scene(window, pic, lines)
        controls = Controls(window, speed)
        pose(window, pic.dense[0], window.joints)
        p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1, physicsClientId=cid)
        aim = window_aim(window, pic)
        play = Playback(pic.states, len(pic.dense), loop=loop, speed=speed)
        above = [*aim[3][:2], pic.view_box(0.0)[1][2] + 0.05]
        viewer = Viewer(window, controls, play, pic.dense, pic.clearance, above, window.joints)
        return _watch(window, viewer, aim, lines, seconds, screenshot_to, opened, record)
    finally:
        window.close()


def _watch(
    world,
    viewer: Viewer,
    aim: Aim,
    lines: Sequence[Line],
    seconds: float | None,
    screenshot_to: Path | None,
    opened: Callable[[], None] | None,
    record: Record,
) -> Replayed:
    """Run ``viewer`` in the window of ``world`` from the camera ``aim`` until it ends
    (or ``seconds`` pass), then write the window, with ``lines`` drawn over it and under
    a caption naming ``record``'s plan and the status line, to ``screenshot_to`` when
    given."""
    if opened is not None:
        opened()
    start = time.monotonic()
    why = viewer.run(aim, None if seconds is None else start + seconds)
    elapsed = time.monotonic() - start
    if screenshot_to is None:
        return Replayed(why, viewer.frames, elapsed, None)
    if why != "time":
        raise ReproError(
            f"the replay was {'quit' if why == 'quit' else 'closed'} before its time ran "
            f"out; {shown(screenshot_to)} was not written"
        )
    from PIL import Image

    buf = io.BytesIO()
    image = captioned(screenshot(world, lines), [plan_caption(record), viewer.text])
    Image.fromarray(image).save(buf, format="PNG")
    write_bytes_atomic(screenshot_to, buf.getvalue())
    return Replayed(why, viewer.frames, elapsed, Path(screenshot_to))
