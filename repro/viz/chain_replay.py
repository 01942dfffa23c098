"""A saved plan of another arm than the PUMA560 in PyBullet's GUI window (``repro show
--gui``; :func:`repro.viz.replay.replay` dispatches here when the record names its arm).

The window holds the arm's own URDF (a shipped arm's, :func:`repro.robot.arms.arm_path`,
or the user's file; a DH table has none to show and is refused) with its links in the
colours of the pictures, and the scenario's obstacle primitives as bodies
(``GEOM_BOX`` of half extents, ``GEOM_CYLINDER``, ``GEOM_SPHERE``).  The arm plays the
path sampled as :mod:`.chain_scene` samples it, the control point's path and the tip's
as debug lines (:func:`repro.viz.replay.chain_replay_scene`), the goal a red sphere.  The
window loop, keys and screenshot are the PUMA560's (:mod:`.window`, :mod:`.playback`,
:mod:`.screenshot`).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..robot.arms import ARMS, arm_path
from ..robot.chain import Chain
from ..world.primitives import Primitive
from .chain_scene import VIEW_ELEVATION, ChainPicture, stick_points
from .chain_view import OBSTACLE_COLOUR
from .scene import rgba
from .screenshot import Line
from .style import END_POSE_RGBA, GOAL_COLOUR
from .window import Aim

Array = npt.NDArray[np.float64]

ARM_RGBA = END_POSE_RGBA
"""The arm's links in the window: the orange of the pictures' arm at the end."""
BASE_RGBA = (0.55, 0.55, 0.58, 1.0)
"""The arm's root link and base column (which do not move): grey."""
BASE_RADIUS = 0.04
"""The base column's radius, m."""


def gui_urdf(robot: str) -> Path:
    """The URDF the window loads for the arm ``robot`` (``scenario_data.robot``): a
    shipped arm's or the file itself; :class:`ReproError` for a DH table (no URDF)."""
    if robot in ARMS:
        return arm_path(robot)
    path = Path(robot)
    if path.suffix.lower() != ".urdf":
        raise ReproError(
            f"show --gui needs the arm's URDF, and {robot} is a DH table; draw it with "
            "--out FILE.png or FILE.gif instead"
        )
    if not path.is_file():
        raise ReproError(f"show --gui: the arm's URDF {robot} is not there")
    return path


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """stdout and stderr at /dev/null for the duration (the GUI's C-level chatter)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        yield
    finally:
        for fd, old in zip((1, 2), saved, strict=True):
            os.dup2(old, fd)
            os.close(old)
        os.close(null)


class ArmWindow:
    """PyBullet's GUI window (its own client, ``client``) holding the arm's URDF
    (``arm``, with ``joints`` the PyBullet index of each chain joint), a grey column for
    its base (the fixed segment from its root frame to joint 1) and the obstacles.
    Nothing in it collides or is simulated: the arm is posed.  It opens without drawing
    (each change would wait for a frame), until its caller turns rendering on.
    :meth:`close` ends it."""

    def __init__(self, chain: Chain, urdf: Path, primitives: tuple[Primitive, ...]) -> None:
        with _quiet():
            import pybullet

            self.client = pybullet.connect(pybullet.GUI)
        if self.client < 0:
            self.client = None
            raise ReproError(
                "PyBullet could not open its GUI window (a process holds one at a time); "
                "close the other one, or run the command again"
            )
        self.pybullet = pybullet
        p, cid = pybullet, self.client
        p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0, physicsClientId=cid)
        with _quiet():
            self.arm = p.loadURDF(str(urdf), useFixedBase=True, physicsClientId=cid)
        index = {}
        for j in range(p.getNumJoints(self.arm, physicsClientId=cid)):
            info = p.getJointInfo(self.arm, j, physicsClientId=cid)
            index[info[1].decode()] = j
        missing = [joint.name for joint in chain.joints if joint.name not in index]
        if missing:
            self.close()
            raise ReproError(f"{urdf}: PyBullet finds no joint {', '.join(missing)}")
        self.joints = [index[joint.name] for joint in chain.joints]
        for link in range(-1, p.getNumJoints(self.arm, physicsClientId=cid)):
            colour = BASE_RGBA if link == -1 else ARM_RGBA
            p.changeVisualShape(self.arm, link, rgbaColor=list(colour), physicsClientId=cid)
        self.obstacles = [self._add(o) for o in primitives]
        root, joint1 = stick_points(chain, np.zeros(chain.dof))[:2]
        if np.linalg.norm(joint1 - root) > BASE_RADIUS:
            self.obstacles.append(self._column(root, joint1))

    def _column(self, a: Array, b: Array) -> int:
        """A grey cylinder of :data:`BASE_RADIUS` from ``a`` to ``b`` (m), a visual body."""
        p, cid = self.pybullet, self.client
        d = b - a
        length = float(np.linalg.norm(d))
        z = np.array([0.0, 0.0, 1.0])
        axis, c = np.cross(z, d / length), float(d @ z) / length
        s = float(np.linalg.norm(axis))
        if s < 1e-9:  # along z, up or down
            quat = [0.0, 0.0, 0.0, 1.0] if c > 0 else [1.0, 0.0, 0.0, 0.0]
        else:
            half = 0.5 * np.arctan2(s, c)
            quat = [*(np.sin(half) * axis / s), np.cos(half)]
        visual = p.createVisualShape(
            p.GEOM_CYLINDER,
            radius=BASE_RADIUS,
            length=length,
            rgbaColor=list(BASE_RGBA),
            physicsClientId=cid,
        )
        return p.createMultiBody(
            baseMass=0.0,
            baseVisualShapeIndex=visual,
            basePosition=(0.5 * (a + b)).tolist(),
            baseOrientation=[float(v) for v in quat],
            physicsClientId=cid,
        )

    def _add(self, prim: Primitive) -> int:
        """The primitive ``prim`` as a visual body in the obstacles' colour."""
        p, cid = self.pybullet, self.client
        colour = list(rgba(OBSTACLE_COLOUR, 0.55))
        if prim.kind == "box":
            shape = {"halfExtents": [d / 2 for d in prim.dims]}
            kind = p.GEOM_BOX
        elif prim.kind == "cylinder":
            shape = {"radius": prim.dims[1], "length": prim.dims[0]}
            kind = p.GEOM_CYLINDER
        else:
            shape = {"radius": prim.dims[0]}
            kind = p.GEOM_SPHERE
        visual = p.createVisualShape(kind, rgbaColor=colour, physicsClientId=cid, **shape)
        return p.createMultiBody(
            baseMass=0.0,
            baseVisualShapeIndex=visual,
            basePosition=list(prim.center),
            baseOrientation=list(prim.quat_xyzw),
            physicsClientId=cid,
        )

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self.client is not None and self.pybullet.isConnected(physicsClientId=self.client):
            with _quiet():
                self.pybullet.disconnect(physicsClientId=self.client)
        self.client = None


def add_scene(window: ArmWindow, pic: ChainPicture, lines: Sequence[Line]) -> None:
    """Add the goal of ``pic`` and the debug ``lines`` to ``window``."""
    p, cid = window.pybullet, window.client
    goal = p.createVisualShape(
        p.GEOM_SPHERE, radius=0.022, rgbaColor=list(rgba(GOAL_COLOUR)), physicsClientId=cid
    )
    p.createMultiBody(
        baseMass=0.0,
        baseVisualShapeIndex=goal,
        basePosition=pic.goal.tolist(),
        physicsClientId=cid,
    )
    for line in lines:
        for a, b in zip(line.points, line.points[1:], strict=False):
            p.addUserDebugLine(
                a.tolist(), b.tolist(), list(line.colour), lineWidth=line.width, physicsClientId=cid
            )


def window_aim(window: ArmWindow, pic: ChainPicture) -> Aim:
    """The window camera (distance, m, yaw and pitch, deg, target, m) that looks at the
    middle of the pictures' view box (:meth:`~.chain_scene.ChainPicture.view_box`) from
    their view's direction, far enough back that a sphere about the box fits."""
    p, cid = window.pybullet, window.client
    proj = np.reshape(p.getDebugVisualizerCamera(physicsClientId=cid)[3], (4, 4)).T
    lo, hi = pic.view_box(0.0)
    centre, radius = 0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo))
    half = min(np.arctan(1 / proj[0, 0]), np.arctan(1 / proj[1, 1]))  # the half-angles, rad
    # Matplotlib's azimuth a looks from (cos a, sin a); PyBullet's yaw y from (sin y, -cos y)
    yaw = pic.azimuth() + 90.0
    return radius / np.sin(half), yaw, -VIEW_ELEVATION, centre.tolist()
