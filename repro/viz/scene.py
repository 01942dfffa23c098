"""A finished plan as PyBullet pictures: smooth coloured balls, arms posed along the path,
the wrist centre's path as a tube, and cameras that frame it all and project points into
their images (for labels drawn on top).

For figures only: the balls here are visual shapes without collision shapes, added to a
:class:`~repro.world.bullet.BulletWorld` opened without balls, and every call passes the
world's client id.  PyBullet's TinyRenderer (``getCameraImage`` in DIRECT mode) draws the
images: headless, on the CPU, the same pixels for the same scene.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ..robot.model import as_batch
from ..world.bullet import BulletWorld, urdf_file
from ..world.obstacles import Ball
from .style import ball_colour

Array = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]

LIGHT = (0.6, -0.9, 2.5)
"""Towards the light: from above, a little to the front."""
MAX_TUBE_POINTS = 48
"""Path points per tube mesh (PyBullet caps a mesh's vertices)."""


def rgba(colour: str, alpha: float = 1.0) -> RGBA:
    """A Matplotlib colour as PyBullet's RGBA list."""
    from matplotlib.colors import to_rgba

    r, g, b, _ = to_rgba(colour)
    return (r, g, b, alpha)


@functools.lru_cache(maxsize=1)
def _unit_sphere(subdivisions: int = 3) -> tuple[Array, npt.NDArray[np.int64]]:
    """An icosphere: vertices on the unit sphere (v, 3) and triangles (f, 3)."""
    g = (1 + 5**0.5) / 2
    v = [
        [-1, g, 0],
        [1, g, 0],
        [-1, -g, 0],
        [1, -g, 0],
        [0, -1, g],
        [0, 1, g],
        [0, -1, -g],
        [0, 1, -g],
        [g, 0, -1],
        [g, 0, 1],
        [-g, 0, -1],
        [-g, 0, 1],
    ]
    f = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ]
    verts = [np.array(p, dtype=float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        mids: dict[tuple[int, int], int] = {}
        split = []
        for tri in f:
            m = []
            for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
                key = (min(a, b), max(a, b))
                if key not in mids:
                    mid = verts[a] + verts[b]
                    verts.append(mid / np.linalg.norm(mid))
                    mids[key] = len(verts) - 1
                m.append(mids[key])
            a, b, c = tri
            split += [[a, m[0], m[2]], [b, m[1], m[0]], [c, m[2], m[1]], m]
        f = split
    return np.array(verts), np.array(f, dtype=np.int64)


def _mesh_body(world: BulletWorld, verts: Array, normals: Array, tris, colour: RGBA) -> int:
    p, cid = world.pybullet, world.client
    vis = p.createVisualShape(
        p.GEOM_MESH,
        vertices=verts.tolist(),
        indices=np.asarray(tris).ravel().tolist(),
        normals=normals.tolist(),
        rgbaColor=list(colour),
        specularColor=[0.25, 0.25, 0.25],
        physicsClientId=cid,
    )
    return p.createMultiBody(baseMass=0, baseVisualShapeIndex=vis, physicsClientId=cid)


def add_sphere(world: BulletWorld, center: npt.ArrayLike, radius: float, colour: RGBA) -> int:
    """A smooth visual-only sphere (an icosphere mesh, no collision shape)."""
    unit, tris = _unit_sphere()
    return _mesh_body(world, np.asarray(center, float) + radius * unit, unit, tris, colour)


def add_tube(world: BulletWorld, points: npt.ArrayLike, radius: float, colour: RGBA) -> list[int]:
    """A tube of ``radius`` (m) along the polyline ``points`` (n, 3), with round ends."""
    pts = np.asarray(points, dtype=float)
    keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-6]
    pts = pts[keep]
    bodies = [add_sphere(world, pts[0], radius, colour), add_sphere(world, pts[-1], radius, colour)]
    if len(pts) < 2:
        return bodies
    k = 10
    ang = 2 * np.pi * np.arange(k) / k
    tangent = np.gradient(pts, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.cross(tangent[0], [0.0, 0.0, 1.0] if abs(tangent[0][2]) < 0.9 else [1.0, 0, 0])
    rings = []
    for t in tangent:  # a frame carried along the curve without twisting
        normal = normal - (normal @ t) * t
        normal /= np.linalg.norm(normal)
        binormal = np.cross(t, normal)
        rings.append(np.cos(ang)[:, None] * normal + np.sin(ang)[:, None] * binormal)
    ring = np.array(rings)  # (n, k, 3) unit normals
    for lo in range(0, len(pts) - 1, MAX_TUBE_POINTS - 1):
        hi = min(lo + MAX_TUBE_POINTS, len(pts))
        nrm = ring[lo:hi].reshape(-1, 3)
        verts = (pts[lo:hi, None, :] + radius * ring[lo:hi]).reshape(-1, 3)
        tris = []
        for i in range(hi - lo - 1):
            for j in range(k):
                a, b = i * k + j, i * k + (j + 1) % k
                tris += [[a, b, a + k], [b, b + k, a + k]]
        bodies.append(_mesh_body(world, verts, nrm, tris, colour))
    return bodies


def add_arm(
    world: BulletWorld,
    q: npt.ArrayLike,
    colour: RGBA | None = None,
    links: Sequence[int] | None = None,
) -> int:
    """Another copy of the arm posed at ``q`` that collides with nothing, in one ``colour``
    (None: the URDF's own), showing only PyBullet links ``links`` (None: all), and never
    the pedestal and the shoulder's column on it: the world's arm has them, and two copies
    in one place would flicker."""
    p, cid = world.pybullet, world.client
    with urdf_file(world.link_radius) as path:
        body = p.loadURDF(str(path), useFixedBase=True, physicsClientId=cid)
    qb, _ = as_batch(q, world.n_joints)
    hidden = [0.0, 0.0, 0.0, 0.0]  # fully transparent: the TinyRenderer leaves it out
    for j in range(-1, world.n_joints):
        p.setCollisionFilterGroupMask(body, j, 0, 0, physicsClientId=cid)
        if j == -1 or (links is not None and j not in links):
            p.changeVisualShape(body, j, rgbaColor=hidden, physicsClientId=cid)
            continue
        if colour is not None:
            p.changeVisualShape(body, j, rgbaColor=list(colour), physicsClientId=cid)
        if j == 0:  # link1: the shoulder offset, then the column
            p.changeVisualShape(body, j, shapeIndex=1, rgbaColor=hidden, physicsClientId=cid)
    for j, angle in enumerate(qb[0]):
        p.resetJointState(body, j, float(angle), physicsClientId=cid)
    return body


def add_balls(world: BulletWorld, balls: Sequence[Ball]) -> list[int]:
    """The obstacle balls, smooth and each in its colour (:func:`ball_colour`)."""
    return [
        add_sphere(world, b.center, b.radius, rgba(ball_colour(i))) for i, b in enumerate(balls)
    ]


@dataclass(frozen=True)
class Camera:
    """A PyBullet camera: it looks at ``target`` (m) from ``distance`` (m), turned by
    ``yaw`` about z and tilted by ``pitch`` (deg, negative: from above), with a vertical
    field of view ``fov`` (deg), into an image of ``width`` x ``height`` pixels."""

    target: tuple[float, float, float]
    distance: float
    yaw: float
    pitch: float
    width: int = 800
    height: int = 600
    fov: float = 30.0

    def view(self) -> Array:
        """The view matrix (4, 4), world to camera (OpenGL: the camera looks along -z)."""
        y, p = np.radians(self.yaw), np.radians(self.pitch)
        # PyBullet's computeViewMatrixFromYawPitchRoll with z up, done in numpy
        back = np.array([np.sin(y) * np.cos(p), -np.cos(y) * np.cos(p), -np.sin(p)])
        eye = np.asarray(self.target) + self.distance * back
        fwd = -back
        right = np.cross(fwd, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, fwd)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, -fwd
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def towards(self) -> Array:
        """The unit vector from the target towards the camera."""
        return self.view()[2, :3]

    def projection(self) -> Array:
        """The perspective projection matrix (4, 4)."""
        f = 1.0 / np.tan(np.radians(self.fov) / 2)
        near, far = 0.05, 20.0
        return np.array(
            [
                [f * self.height / self.width, 0, 0, 0],
                [0, f, 0, 0],
                [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                [0, 0, -1, 0],
            ]
        )

    def project(self, points: npt.ArrayLike) -> Array:
        """Pixel coordinates (column, row from the top) of ``points`` (n, 3), shape (n, 2)."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        h = np.c_[pts, np.ones(len(pts))] @ (self.projection() @ self.view()).T
        ndc = h[:, :2] / h[:, 3:4]
        return np.c_[(ndc[:, 0] + 1) / 2 * self.width, (1 - ndc[:, 1]) / 2 * self.height]

    def framing(self, points: npt.ArrayLike, margin: float = 0.06) -> Camera:
        """This camera moved along its line of sight and re-aimed so that ``points`` (n, 3)
        fill the image but for ``margin`` (a fraction of it) on every side."""
        pts = np.asarray(points, dtype=float)
        cam = replace(self, target=tuple(0.5 * (pts.min(axis=0) + pts.max(axis=0))))
        for _ in range(6):  # aim at the middle of the projected extent, then fit it
            px = cam.project(pts)
            lo, hi = px.min(axis=0), px.max(axis=0)
            fill = max((hi[0] - lo[0]) / cam.width, (hi[1] - lo[1]) / cam.height)
            mid = 0.5 * (lo + hi) - [cam.width / 2, cam.height / 2]
            v = cam.view()
            per_px = 2 * cam.distance * np.tan(np.radians(cam.fov) / 2) / cam.height
            shift = per_px * (mid[0] * v[0, :3] - mid[1] * v[1, :3])
            cam = replace(
                cam,
                target=tuple(np.asarray(cam.target) + shift),
                distance=cam.distance * fill / (1 - 2 * margin),
            )
        return cam

    def image(self, world: BulletWorld) -> npt.NDArray[np.uint8]:
        """The TinyRenderer's RGB image of the world, shape (height, width, 3), without
        shadows (its shadow map streaks the arm)."""
        p = world.pybullet
        img = p.getCameraImage(
            self.width,
            self.height,
            viewMatrix=self.view().T.ravel().tolist(),
            projectionMatrix=self.projection().T.ravel().tolist(),
            renderer=p.ER_TINY_RENDERER,
            shadow=0,
            lightDirection=list(LIGHT),
            lightAmbientCoeff=0.6,
            lightDiffuseCoeff=0.45,
            lightSpecularCoeff=0.15,
            physicsClientId=world.client,
        )
        rgba_img = np.reshape(np.asarray(img[2], dtype=np.uint8), (self.height, self.width, 4))
        return np.ascontiguousarray(rgba_img[:, :, :3])
