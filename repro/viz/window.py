"""PyBullet's GUI window for a replay (:mod:`.replay`): whether there is a display to open
it on (:func:`need_display`), its controls (:class:`Controls`: keys read every frame, and a
side panel of buttons and a speed slider) and its frame loop (:class:`Viewer`).

Every call to PyBullet's GUI waits for the window's next frame, so a frame of the replay
makes few: the keys, one button or slider in turn, the pose in one call."""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
import time
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..atomic import shown
from ..errors import ReproError
from ..world.bullet import BulletWorld
from .playback import SPEEDS, Playback

Array = npt.NDArray[np.float64]
Aim = tuple[float, float, float, list[float]]
"""A window camera: distance, m, yaw and pitch, deg, and target, m."""

FRAME_S = 1 / 60
"""The least time between two frames of the replay, s."""
STATUS_S = 0.25
"""The least time between two updates of the status line, s."""
WHY = ("time", "quit", "closed")
"""How a replay ends: its time ran out, it was quit (q or Esc), its window was closed."""

CONTROLS = (
    "space play/pause, right/left arrow a planned state on/back, +/- double/halve the speed, "
    "l loop on/off, r restart, g the side panel (the same as buttons, and a speed "
    "slider), q or Esc (or closing the window) quits"
)
"""The keys of the window, in one line (what ``repro show --gui`` prints)."""
BUTTONS = (
    ("play", "play / pause (space)"),
    ("step", "step (right arrow)"),
    ("back", "step back (left arrow)"),
    ("loop", "loop on / off (l)"),
    ("restart", "restart (r)"),
)
"""The side panel's buttons: each one's action (:meth:`.playback.Playback.act`) and label."""


def _x11() -> ctypes.CDLL | None:
    """The X11 library (the one PyBullet's window uses), or None without one."""
    name = ctypes.util.find_library("X11")
    try:
        return None if name is None else ctypes.CDLL(name)
    except OSError:
        return None


def display_problem() -> str | None:
    """Why PyBullet's GUI cannot open a window here (None: it can): on Linux and the other
    X11 systems, DISPLAY unset, no X11 library, or no X server answering at DISPLAY (which
    PyBullet would answer by ending the process)."""
    if sys.platform in ("darwin", "win32"):
        return None
    display = os.environ.get("DISPLAY", "")
    if not display:
        return "DISPLAY is not set"
    x11 = _x11()
    if x11 is None:
        return "no X11 library (libX11) is installed"
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        return f"no X server answers at DISPLAY={shown(display)}"
    x11.XCloseDisplay(handle)
    return None


def need_display(what: str = "the PyBullet GUI") -> None:
    """Raise :class:`ReproError` naming ``what`` when there is no display to open it on."""
    problem = display_problem()
    if problem is not None:
        raise ReproError(
            f"{what} needs a display ({problem}); run it under xvfb-run or on a desktop"
        )


class Controls:
    """The window's keys, read every frame, and its side panel (hidden until ``g``): the
    :data:`BUTTONS` and a speed slider, one of them read a frame in turn (a button's clicks
    are counted, so none is lost)."""

    def __init__(self, world: BulletWorld, speed: float) -> None:
        p, cid = world.pybullet, world.client
        self.world = world
        self.items = [
            (name, p.addUserDebugParameter(label, 1, 0, 0, physicsClientId=cid))
            for name, label in BUTTONS
        ]
        self.items.append(
            ("speed", p.addUserDebugParameter("speed", *SPEEDS, speed, physicsClientId=cid))
        )
        self.clicks = dict.fromkeys((name for name, _ in self.items), 0)
        self.speed, self.turn, self.panels = speed, 0, False
        self.down: set[int] = set()
        self.keys = {
            ord(" "): "play",
            p.B3G_RIGHT_ARROW: "step",
            p.B3G_LEFT_ARROW: "back",
            ord("+"): "faster",
            ord("="): "faster",
            ord("-"): "slower",
            ord("l"): "loop",
            ord("r"): "restart",
            ord("g"): "panels",
            ord("q"): "quit",
            27: "quit",  # Esc
        }

    def read(self) -> list[str]:
        """The actions asked for since the last read (:meth:`~.playback.Playback.act`, or
        ``quit``);
        ``g`` shows or hides the side panel here.  The slider's value is :attr:`speed`."""
        p, cid = self.world.pybullet, self.world.client
        actions = []
        for key, state in p.getKeyboardEvents(physicsClientId=cid).items():
            if key not in self.keys:
                continue
            if state & p.KEY_WAS_TRIGGERED:
                actions.append(self.keys[key])
                self.down.add(key)
            elif state & p.KEY_WAS_RELEASED:  # a tap between two frames shows only this
                if key not in self.down:
                    actions.append(self.keys[key])
                self.down.discard(key)
        if "panels" in actions:
            self.panels = not self.panels
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, self.panels, physicsClientId=cid)
        if self.panels:
            name, item = self.items[self.turn]
            self.turn = (self.turn + 1) % len(self.items)
            value = p.readUserDebugParameter(item, physicsClientId=cid)
            if name == "speed":
                self.speed = float(value)
            else:
                actions += [name] * (int(value) - self.clicks[name])
                self.clicks[name] = int(value)
        return [a for a in actions if a != "panels"]


def pose(world: BulletWorld, q: Array, joints: Sequence[int] | None = None) -> None:
    """Move the window's arm to ``q`` (6,), rad, in one call (the GUI waits a frame for
    each); ``joints`` are the PyBullet joints of ``q``'s angles (None: the first ones,
    the PUMA560's; another arm's URDF has fixed joints among them)."""
    world.pybullet.resetJointStatesMultiDof(
        world.arm,
        list(range(world.n_joints)) if joints is None else list(joints),
        [[float(a)] for a in q],
        physicsClientId=world.client,
    )


class Viewer:
    """A replay's frame loop: read the controls, move the playback on, pose the arm at the
    ``dense`` configuration (k, dof), rad, it has reached (its PyBullet ``joints``,
    :func:`pose`), and redraw the status line at ``status_at`` (m) with the
    ``clearance`` there (k,), m, at most every :data:`STATUS_S`."""

    def __init__(
        self,
        world: BulletWorld,
        controls: Controls,
        play: Playback,
        dense: Array,
        clearance: Array,
        status_at: npt.ArrayLike,
        joints: Sequence[int] | None = None,
    ) -> None:
        self.joints = joints
        self.world, self.controls, self.play = world, controls, play
        self.dense, self.clearance = dense, clearance
        self.status_at = [float(x) for x in status_at]
        self.frames, self.drawn = 0, -1
        self.status, self.text, self.text_time = -1, "", -np.inf

    def run(self, aim: Aim, until: float | None) -> str:
        """Frames until the replay is quit or its window closed, or the clock reaches
        ``until``; which of :data:`WHY` it was."""
        p, cid = self.world.pybullet, self.world.client
        aimed, last = False, time.monotonic()
        while until is None or time.monotonic() < until:
            now = time.monotonic()
            try:
                if not p.isConnected(physicsClientId=cid):
                    return "closed"
                if not aimed:  # the window takes its camera only once it is up
                    p.resetDebugVisualizerCamera(*aim, physicsClientId=cid)
                    at = p.getDebugVisualizerCamera(physicsClientId=cid)[10]
                    aimed = abs(at - aim[0]) < 1e-3
                if self.frame(now - last, now):
                    return "quit"
            except p.error:  # the window was closed between two calls
                return "closed"
            last = now
            self.frames += 1
            time.sleep(max(0.0, FRAME_S - (time.monotonic() - now)))
        return "time"

    def frame(self, dt: float, now: float) -> bool:
        """One frame, ``dt`` s after the last; True when it was asked to quit."""
        play = self.play
        actions = self.controls.read()
        if "quit" in actions:
            return True
        for action in actions:
            play.act(action)
        play.speed = self.controls.speed
        play.advance(dt)
        if play.index != self.drawn:
            self.drawn = play.index
            pose(self.world, self.dense[self.drawn], self.joints)
        c = self.clearance[self.drawn]
        text = f"state {play.state} of {len(play.states) - 1}"
        text += f", clearance {1e3 * c:.0f} mm" if np.isfinite(c) else ""
        text += f"; x{play.multiple:.2g}, {'playing' if play.playing else 'paused'}"
        text += ", loop" if play.loop else ""
        if text != self.text and now - self.text_time >= STATUS_S:
            p, cid = self.world.pybullet, self.world.client
            again = {} if self.status < 0 else {"replaceItemUniqueId": self.status}
            self.status = p.addUserDebugText(
                text,
                self.status_at,
                [0.15, 0.15, 0.2],
                textSize=1.2,
                physicsClientId=cid,
                **again,
            )
            self.text, self.text_time = text, now
        return False
