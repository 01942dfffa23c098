"""Pictures of a PyBullet world: TinyRenderer images (the figures build their scenes in
:mod:`repro.viz.scene`).

For figures only: nothing here takes part in a collision query.  Every function takes the
:class:`~repro.world.bullet.BulletWorld` it draws in and passes its client id on each call.
"""

from __future__ import annotations

import numpy as np

from .bullet import BulletWorld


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
