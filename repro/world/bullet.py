"""The PyBullet world: a headless client (DIRECT mode, or PyBullet's window with ``gui``)
holding the generated URDF and one sphere body per ball.

It moves the arm only with ``resetJointState`` (no physics stepping) and answers with
``getLinkState``, ``getClosestPoints`` and, for batched collision verdicts, one contact pass
over :data:`BATCH_COPIES` copies of the arm.  Create it with :func:`bullet_world`, a context
manager that disconnects; every call carries the world's ``physicsClientId``.  Pictures of a
world are made in :mod:`repro.world.render`.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..robot.chain import Chain
from ..robot.model import DEFAULT_LINK_RADIUS, PUMA560, Joints, as_batch
from ..robot.urdf import URDF_PATH, link_segments, rpy_z_to, urdf_text
from .obstacles import Ball

ARM_LINKS = (0, 1, 2)
"""PyBullet link indices of link1..link3, the links with collision capsules."""
WRIST_LINK = 3
"""PyBullet link index of link4, whose frame origin is the wrist centre."""
BATCH_COPIES = 27
"""Copies of the arm a :class:`BulletWorld` poses at once for batched collision checks
(PyBullet allows at most 128 links in one body: 27 x 3 = 81)."""
ARM_GROUP, BALL_GROUP = 1, 2
"""Collision filter groups: arms collide with balls only, never with one another."""


@contextlib.contextmanager
def _quiet(*fds: int) -> Iterator[None]:
    """Point file descriptors ``fds`` at /dev/null for the duration (C-level writes too)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(fd) for fd in fds]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(null, fd)
        yield
    finally:
        for fd, old in zip(fds, saved, strict=True):
            os.dup2(old, fd)
            os.close(old)
        os.close(null)


class BulletWorld:
    """A PyBullet client holding the arm and the balls; use :func:`bullet_world`.  It is
    headless (DIRECT) unless ``gui``: PyBullet's window (a display, one a process)."""

    name = "bullet"

    def __init__(
        self,
        balls: Sequence[Ball],
        link_radius: float = DEFAULT_LINK_RADIUS,
        robot: Chain = PUMA560,
        *,
        gui: bool = False,
    ) -> None:
        # pybullet writes a build banner when first imported; its GUI, its OpenGL details
        with _quiet(1, 2) if gui else _quiet(2):
            import pybullet

            self.client = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self.client < 0:
            self.client = None
            raise ReproError(
                "PyBullet could not open its GUI window (a process holds one at a time); "
                "close the other one, or run the command again"
            )
        self.gui = gui
        self.pybullet = pybullet
        """The pybullet module, for callers that pose or draw (see repro.world.render)."""
        self.link_radius = float(link_radius)
        self.robot = robot
        cid = self.client
        with urdf_file(link_radius) as path:
            self.arm = pybullet.loadURDF(
                str(path), basePosition=[0, 0, 0], useFixedBase=True, physicsClientId=cid
            )
        self.n_joints = pybullet.getNumJoints(self.arm, physicsClientId=cid)
        self._batch: int | None = None
        self._batch_joints: list[int] = []
        for j in range(-1, self.n_joints):
            pybullet.setCollisionFilterGroupMask(
                self.arm, j, ARM_GROUP, BALL_GROUP, physicsClientId=cid
            )
        self.ball_ids: list[int] = []
        self.set_balls(balls)

    def set_balls(self, balls: Sequence[Ball]) -> None:
        """Replace the obstacle balls (the arm, its URDF and the batch body stay)."""
        p, cid = self.pybullet, self.client
        for body in self.ball_ids:
            p.removeBody(body, physicsClientId=cid)
        self.balls = tuple(balls)
        self.ball_ids = []
        for ball in self.balls:
            shape = p.createCollisionShape(p.GEOM_SPHERE, radius=ball.radius, physicsClientId=cid)
            visual = p.createVisualShape(
                p.GEOM_SPHERE,
                radius=ball.radius,
                rgbaColor=[0.3, 0.5, 0.9, 0.6],
                physicsClientId=cid,
            )
            body = p.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=shape,
                baseVisualShapeIndex=visual,
                basePosition=list(ball.center),
                physicsClientId=cid,
            )
            p.setCollisionFilterGroupMask(body, -1, BALL_GROUP, ARM_GROUP, physicsClientId=cid)
            self.ball_ids.append(body)

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self.client is not None and self.pybullet.isConnected(physicsClientId=self.client):
            with _quiet(1, 2) if self.gui else contextlib.nullcontext():  # the GUI's goodbyes
                self.pybullet.disconnect(physicsClientId=self.client)
        self.client = None

    def set_joints(self, q: npt.ArrayLike) -> None:
        """Move the arm to one configuration by ``resetJointState`` (no physics stepping)."""
        qb, _ = as_batch(q, self.n_joints)
        for j, angle in enumerate(qb[0]):
            self.pybullet.resetJointState(self.arm, j, float(angle), physicsClientId=self.client)

    def joints(self) -> Joints:
        """The arm's current joint angles, rad, shape (6,)."""
        states = self.pybullet.getJointStates(
            self.arm, list(range(self.n_joints)), physicsClientId=self.client
        )
        return np.array([s[0] for s in states])

    def current_link_frames(self) -> npt.NDArray[np.float64]:
        """The URDF link frames 1..6 of the current configuration, shape (6, 4, 4)."""
        out = np.zeros((self.n_joints, 4, 4))
        for j in range(self.n_joints):
            state = self.pybullet.getLinkState(
                self.arm, j, computeForwardKinematics=True, physicsClientId=self.client
            )
            pos, orn = state[4], state[5]  # the link frame, not the centre of mass
            rot = np.array(self.pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)
            out[j, :3, :3] = rot
            out[j, :3, 3] = pos
            out[j, 3, 3] = 1.0
        return out

    def _for_each(self, q: npt.ArrayLike, read) -> np.ndarray:
        qb, single = as_batch(q, self.n_joints)
        before = self.joints()
        try:
            values = []
            for row in qb:
                self.set_joints(row)
                values.append(read())
        finally:
            self.set_joints(before)  # queries leave the arm where they found it
        arr = np.array(values)
        return arr[0] if single else arr

    def link_frames(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Link frames read back from PyBullet, shape (..., 6, 4, 4)."""
        return self._for_each(q, self.current_link_frames)

    def link_points(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Arm points read back from PyBullet, m, shape (..., 4, 3)."""

        def read() -> np.ndarray:
            pts = [(0.0, 0.0, 0.0)]
            for j in (*ARM_LINKS[1:], WRIST_LINK):
                state = self.pybullet.getLinkState(
                    self.arm, j, computeForwardKinematics=True, physicsClientId=self.client
                )
                pts.append(state[4])
            base = self.pybullet.getLinkState(
                self.arm, 0, computeForwardKinematics=True, physicsClientId=self.client
            )
            pts[0] = base[4]
            return np.array(pts)

        return self._for_each(q, read)

    def _current_clearance(self, max_distance: float) -> float:
        best = np.inf
        for body in self.ball_ids:
            pts = self.pybullet.getClosestPoints(
                self.arm, body, distance=max_distance, physicsClientId=self.client
            )
            for p in pts:
                best = min(best, p[8])
        return best

    def in_collision(self, q: npt.ArrayLike, points=None) -> npt.NDArray[np.bool_]:
        """Collision verdict from PyBullet's narrow phase, for many configurations at once.

        PyBullet has no batched closest-point query, so the world keeps one extra body that
        holds :data:`BATCH_COPIES` copies of the arm's three capsule links side by side
        (links of one body never collide with each other): a batch is posed with one
        ``resetJointStatesMultiDof``, checked with one ``performCollisionDetection`` and
        read with one ``getContactPoints`` (a copy collides when one of its contacts has
        negative distance).  The main arm is not moved.  ``points`` is accepted for
        interface parity and ignored.
        """
        qb, single = as_batch(q, self.n_joints)
        p, cid = self.pybullet, self.client
        body = self._batch_body()
        out = np.zeros(len(qb), dtype=bool)
        for start in range(0, len(qb), BATCH_COPIES):
            chunk = qb[start : start + BATCH_COPIES, :3]
            n = 3 * len(chunk)
            p.resetJointStatesMultiDof(
                body,
                self._batch_joints[:n],
                [[float(v)] for v in chunk.ravel()],
                physicsClientId=cid,
            )
            p.performCollisionDetection(physicsClientId=cid)
            for c in p.getContactPoints(bodyA=body, physicsClientId=cid):
                if c[8] < 0.0 and c[3] < n:
                    out[start + c[3] // 3] = True
        return out[0] if single else out

    def colliding(self, q: npt.ArrayLike) -> bool:
        """The verdict for one configuration (PyBullet's narrow phase, as :meth:`in_collision`)."""
        return bool(self.in_collision(np.asarray(q, dtype=float)[None])[0])

    def _batch_body(self) -> int:
        """The body of :data:`BATCH_COPIES` three-link arms used by :meth:`in_collision`."""
        if self._batch is not None:
            return self._batch
        p, cid, r = self.pybullet, self.client, self.link_radius
        shapes = []
        for a, b in (link_segments(self.robot)[i] for i in (1, 2, 3)):
            shapes.append(
                p.createCollisionShape(
                    p.GEOM_CAPSULE,
                    radius=r,
                    height=float(np.linalg.norm(b - a)),
                    collisionFramePosition=(0.5 * (a + b)).tolist(),
                    collisionFrameOrientation=p.getQuaternionFromEuler(rpy_z_to(b - a)),
                    physicsClientId=cid,
                )
            )
        links = self.robot.dh[:3]
        pos = [[lk.a, -lk.d * np.sin(lk.alpha), lk.d * np.cos(lk.alpha)] for lk in links]
        orn = [p.getQuaternionFromEuler([lk.alpha, 0.0, 0.0]) for lk in links]
        k = BATCH_COPIES
        parents = [j for c in range(k) for j in (0, 3 * c + 1, 3 * c + 2)]
        self._batch = p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=-1,
            linkMasses=[1.0] * 3 * k,
            linkCollisionShapeIndices=shapes * k,
            linkVisualShapeIndices=[-1] * 3 * k,
            linkPositions=pos * k,
            linkOrientations=orn * k,
            linkInertialFramePositions=[[0.0, 0.0, 0.0]] * 3 * k,
            linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * 3 * k,
            linkParentIndices=parents,
            linkJointTypes=[p.JOINT_REVOLUTE] * 3 * k,
            linkJointAxis=[[0.0, 0.0, 1.0]] * 3 * k,
            physicsClientId=cid,
        )
        for j in range(-1, 3 * k):
            p.setCollisionFilterGroupMask(
                self._batch, j, ARM_GROUP, BALL_GROUP, physicsClientId=cid
            )
        self._batch_joints = list(range(3 * k))
        return self._batch

    def compiled_balls(self) -> None:
        """None: PyBullet's verdicts are its own, not the compiled Table 2 test."""
        return None

    def clearance(self, q: npt.ArrayLike, max_distance: float = 10.0) -> npt.NDArray[np.float64]:
        """Signed capsule-to-ball distance from ``getClosestPoints``, m (inf beyond max)."""
        return self._for_each(q, lambda: self._current_clearance(max_distance))


@contextlib.contextmanager
def urdf_file(link_radius: float) -> Iterator[Path]:
    """The committed URDF for the default link radius, else a generated temporary one."""
    if link_radius == DEFAULT_LINK_RADIUS and URDF_PATH.is_file():
        yield URDF_PATH
        return
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "puma560.urdf"
        path.write_text(urdf_text(link_radius=link_radius))
        yield path
