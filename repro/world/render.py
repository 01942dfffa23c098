"""Pictures of a PyBullet world: ghost arms, markers and TinyRenderer images.

For figures only: nothing here takes part in a collision query.  Every function takes the
:class:`~repro.world.bullet.BulletWorld` it draws in and passes its client id on each call.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..robot.model import as_batch
from .bullet import BulletWorld, urdf_file


def add_ghost(world: BulletWorld, q: npt.ArrayLike) -> int:
    """Load another, non-colliding copy of the arm posed at q (for pictures only)."""
    p, cid = world.pybullet, world.client
    with urdf_file(world.link_radius) as path:
        body = p.loadURDF(str(path), useFixedBase=True, physicsClientId=cid)
    qb, _ = as_batch(q, world.n_joints)
    for j in range(-1, world.n_joints):
        p.setCollisionFilterGroupMask(body, j, 0, 0, physicsClientId=cid)
        p.changeVisualShape(body, j, rgbaColor=[0.7, 0.7, 0.72, 0.45], physicsClientId=cid)
    for j, angle in enumerate(qb[0]):
        p.resetJointState(body, j, float(angle), physicsClientId=cid)
    return body


def add_marker(world: BulletWorld, point: npt.ArrayLike, radius: float, rgba) -> int:
    """A visual-only sphere (no collision shape) at point, for pictures."""
    p, cid = world.pybullet, world.client
    vis = p.createVisualShape(
        p.GEOM_SPHERE, radius=radius, rgbaColor=list(rgba), physicsClientId=cid
    )
    return p.createMultiBody(
        baseMass=0,
        baseVisualShapeIndex=vis,
        basePosition=[float(v) for v in point],
        physicsClientId=cid,
    )


def render(world: BulletWorld, width: int = 640, height: int = 480, **camera) -> np.ndarray:
    """An RGB image of the current scene from PyBullet's TinyRenderer, shape (h, w, 3)."""
    p = world.pybullet
    view = p.computeViewMatrixFromYawPitchRoll(
        cameraTargetPosition=camera.get("target", [0.3, 0.0, 0.0]),
        distance=camera.get("distance", 2.0),
        yaw=camera.get("yaw", 50.0),
        pitch=camera.get("pitch", -25.0),
        roll=0.0,
        upAxisIndex=2,
        physicsClientId=world.client,
    )
    proj = p.computeProjectionMatrixFOV(
        fov=45.0, aspect=width / height, nearVal=0.05, farVal=10.0, physicsClientId=world.client
    )
    img = p.getCameraImage(
        width,
        height,
        viewMatrix=view,
        projectionMatrix=proj,
        renderer=p.ER_TINY_RENDERER,
        physicsClientId=world.client,
    )
    rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))
    return rgba[:, :, :3]
