"""PUMA560 kinematics: modified (Craig) DH transforms, Eqs. (1)-(2), batched.

Units: metres and radians throughout.  The robot itself is data in :mod:`repro.robot.model`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import Arm, arm_constants
from .chain import Chain
from .model import PUMA560, DHLink, Point, as_batch


def link_transform(link: DHLink, theta: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Eq. (1): the homogeneous transform ^{i-1}T_i for joint angle(s) theta, shape (..., 4, 4)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(link.alpha), np.sin(link.alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st
    T[..., 0, 3] = link.a
    T[..., 1, 0] = st * ca
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -sa
    T[..., 1, 3] = -link.d * sa
    T[..., 2, 0] = st * sa
    T[..., 2, 1] = ct * sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = link.d * ca
    T[..., 3, 3] = 1.0
    return T


def link_frames(q: npt.ArrayLike, robot: Chain = PUMA560) -> npt.NDArray[np.float64]:
    """Eq. (2): the base-frame pose of every link frame 1..6.

    Parameters
    ----------
    q : array_like, shape (6,), (3,), (n, 6) or (n, 3)
        Joint angles, rad; missing wrist joints are zero (Sec. 2.1).

    Returns
    -------
    ndarray, shape (6, 4, 4) or (n, 6, 4, 4)
        ``frames[..., i, :, :]`` is ^0T_{i+1}.
    """
    qb, single = as_batch(q, len(robot.dh))
    frames = np.empty((qb.shape[0], len(robot.dh), 4, 4))
    T = np.broadcast_to(np.eye(4), (qb.shape[0], 4, 4))
    for i, link in enumerate(robot.dh):
        T = T @ link_transform(link, qb[:, i])
        frames[:, i] = T
    return frames[0] if single else frames


def arm_points(q: npt.ArrayLike, robot: Chain = PUMA560) -> Point:
    """The four points that carry the arm: base (frame 1), shoulder-offset end (frame 2),
    elbow (frame 3) and wrist centre (frame 4 = 5 = 6).

    Only the first three joints move them.  Eq. (2) multiplied out for Table 1's structure
    (alpha = 0, -90, 0, -90 deg; a1 = d3 = 0): in the arm plane of joint 1 the elbow sits at
    (r, z) = (a2 c2, -a2 s2) and the wrist at (a2 c2 + a3 c23 - d4 s23,
    -a2 s2 - a3 s23 - d4 c23), offset sideways by d2; joint 1 turns that plane about z.
    Tested against :func:`link_frames` and against PyBullet.  Returns shape (4, 3) or
    (n, 4, 3), m.
    """
    q = np.asarray(q, dtype=float)
    single = q.ndim == 1
    q = np.atleast_2d(q)
    if robot is not PUMA560 and not is_puma_structure(robot):
        return _arm_points_generic(q, robot, single)
    a2, a3, d2, d4 = robot.dh[2].a, robot.dh[3].a, robot.dh[1].d, robot.dh[3].d
    ang = np.empty((q.shape[0], 3))
    ang[:, :2] = q[:, :2]
    ang[:, 2] = q[:, 1] + q[:, 2]
    c, s = np.cos(ang), np.sin(ang)  # columns: joint 1, joint 2, joints 2 + 3
    pts = np.zeros((q.shape[0], 4, 3))
    # (r, z) in the arm plane for frame 2, the elbow and the wrist centre
    r = np.zeros((q.shape[0], 3))
    r[:, 1] = a2 * c[:, 1]
    r[:, 2] = r[:, 1] + a3 * c[:, 2] - d4 * s[:, 2]
    pts[:, 2, 2] = -a2 * s[:, 1]
    pts[:, 3, 2] = pts[:, 2, 2] - a3 * s[:, 2] - d4 * c[:, 2]
    pts[:, 1:, 0] = c[:, :1] * r - s[:, :1] * d2
    pts[:, 1:, 1] = s[:, :1] * r + c[:, :1] * d2
    return pts[0] if single else pts


@functools.lru_cache(maxsize=8)
def is_puma_structure(robot: Chain) -> bool:
    """Does ``robot`` have Table 1's structure (the one the closed forms here assume)?"""
    L = robot.dh
    return (
        np.allclose(
            [L[0].alpha, L[1].alpha, L[2].alpha, L[3].alpha], [0, -np.pi / 2, 0, -np.pi / 2]
        )
        and L[0].a == L[1].a == L[0].d == L[2].d == 0.0
    )


def _arm_points_generic(qb: np.ndarray, robot: Chain, single: bool) -> Point:
    qb, _ = as_batch(qb, len(robot.dh))
    frames = link_frames(qb[:, :3], robot)  # wrist joints do not move frames 1-4
    pts = np.empty((qb.shape[0], 4, 3))
    pts[:, :3] = frames[:, :3, :3, 3]
    l4 = robot.dh[3]
    p4_in_3 = np.array([l4.a, -l4.d * np.sin(l4.alpha), l4.d * np.cos(l4.alpha), 1.0])
    pts[:, 3] = (frames[:, 2] @ p4_in_3)[:, :3]
    return pts[0] if single else pts


def wrist_centre(q: npt.ArrayLike, robot: Chain = PUMA560) -> Point:
    """The end point the paper plans for: the origin of frame 4, m, shape (3,) or (n, 3)."""
    return arm_points(q, robot)[..., 3, :]


@functools.lru_cache(maxsize=16)
def reach_shell(robot: Chain = PUMA560, samples: int = 3601) -> tuple[float, float]:
    """The least and greatest distance of the wrist centre from the base origin (the
    shoulder), m, over joint 3's range of Table 1 (``samples`` angles, its limits included,
    then as many about the nearest and the farthest).  Joints 1 and 2 turn the wrist centre
    about axes through the origin, so only joint 3 changes that distance: every reachable
    goal lies in this shell."""

    def radii(q3: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        q = np.zeros((len(q3), 6))
        q[:, 2] = q3
        return np.linalg.norm(wrist_centre(q, robot), axis=1)

    q3 = np.linspace(robot.lower[2], robot.upper[2], samples)
    r = radii(q3)
    out = []
    for i in (int(np.argmin(r)), int(np.argmax(r))):  # refined about the best sample
        near = np.linspace(q3[max(i - 1, 0)], q3[min(i + 1, samples - 1)], samples)
        out.append(radii(near))
    return float(out[0].min()), float(out[1].max())


def link_sweep_bounds(robot: Chain = PUMA560) -> npt.NDArray[np.float64]:
    """Per-link lever arms L_ki, m, shape (3 links, 3 joints): no point of link k (shoulder
    offset, upper arm, forearm) is farther than L_ki from the axis of joint i while joint i
    moves it, so along a straight joint motion dq every point of link k travels at most
    sum_i |dq_i| L_ki (Schwarzer, Saha & Latombe's bound).

    Table 1's structure: the shoulder offset lies on joint 2's axis and turns with joint 1
    only (at most d2 from its axis); the upper arm turns with joints 1 and 2 (at most
    |(a2, d2)| and a2 from their axes); the forearm with all three (the reach, a2 + f and
    f, with f = |(a3, d4)|).
    """
    a2, d2 = robot.dh[2].a, robot.dh[1].d
    forearm = float(np.hypot(robot.dh[3].a, robot.dh[3].d))
    return np.array(
        [
            [d2, 0.0, 0.0],
            [float(np.hypot(a2, d2)), a2, 0.0],
            [robot.reach, a2 + forearm, forearm],
        ]
    )


class NeighbourKinematics:
    """Arm points of the 27 neighbours T + lambda * offsets in a handful of numpy calls.

    The neighbours differ from T by 0 or +-lambda per joint, so the cosines and sines of
    (theta1, theta2, theta2 + theta3) for all of them follow from those of T by angle
    addition: one (27, 6) x (6, 6) product gives, per candidate, cos and sin of joint 1
    and the arm-plane coordinates (r, z) of the elbow and the wrist centre (see
    :func:`arm_points`).  Valid for Table 1's structure only.
    """

    def __init__(self, offsets: npt.ArrayLike, robot: Chain = PUMA560) -> None:
        if not is_puma_structure(robot):
            raise ValueError("NeighbourKinematics needs the PUMA560 structure of Table 1")
        d = np.asarray(offsets, dtype=float)
        self.offsets = d
        delta = np.stack([d[:, 0], d[:, 1], d[:, 1] + d[:, 2]], axis=1)
        self.K = np.concatenate([np.cos(delta), np.sin(delta)], axis=1)  # (n, 6)
        self.a2, self.a3 = robot.dh[2].a, robot.dh[3].a
        self.d2, self.d4 = robot.dh[1].d, robot.dh[3].d
        self.n = len(d)
        self._W = np.zeros((6, 8))
        # the non-zero entries of W, row-major, in the order points() fills them
        self._slots = np.ravel_multi_index(
            (
                [0, 0, 1, 1, 1, 1, 2, 2, 3, 3, 4, 4, 4, 4, 5, 5],
                [0, 1, 3, 4, 6, 7, 4, 7, 0, 1, 3, 4, 6, 7, 4, 7],
            ),
            (6, 8),
        )

    def points(self, T: npt.ArrayLike) -> Point:
        """Arm points of the neighbours of T (3 joints), shape (n, 4, 3), m (a new array)."""
        t1, t2, t23 = float(T[0]), float(T[1]), float(T[1]) + float(T[2])
        c1, c2, c3 = math.cos(t1), math.cos(t2), math.cos(t23)
        s1, s2, s3 = math.sin(t1), math.sin(t2), math.sin(t23)
        a2, a3, d4 = self.a2, self.a3, self.d4
        # Rows multiply K = [cos d1, cos d2, cos d23, sin d1, sin d2, sin d23].  By angle
        # addition C_j = c_j cos d_j - s_j sin d_j, S_j = s_j cos d_j + c_j sin d_j, so the
        # columns are C1, S1, 0, r_elbow = a2 C2, r_wrist = a2 C2 + a3 C23 - d4 S23,
        # 0, z_elbow = -a2 S2, z_wrist = -a2 S2 - a3 S23 - d4 C23.
        rw3, zw3 = a3 * c3 - d4 * s3, -a3 * s3 - d4 * c3  # coefficients of cos d23
        rw6, zw6 = -a3 * s3 - d4 * c3, -a3 * c3 + d4 * s3  # coefficients of sin d23
        W = self._W
        W.flat[self._slots] = (
            c1,
            s1,
            a2 * c2,
            a2 * c2,
            -a2 * s2,
            -a2 * s2,
            rw3,
            zw3,
            -s1,
            c1,
            -a2 * s2,
            -a2 * s2,
            -a2 * c2,
            -a2 * c2,
            rw6,
            zw6,
        )
        G = self.K @ W
        C1, S1 = G[:, 0:1], G[:, 1:2]
        R = G[:, 2:5]  # r of shoulder-offset end (0), elbow, wrist
        pts = np.empty((self.n, 4, 3))
        pts[:, 0] = 0.0
        pts[:, 1:, 0] = C1 * R - self.d2 * S1
        pts[:, 1:, 1] = S1 * R + self.d2 * C1
        pts[:, 1:, 2] = G[:, 5:8]
        return pts


@functools.lru_cache(maxsize=8)
def arm_arrays(robot: Chain = PUMA560) -> Arm:
    """The arm as the compiled kernels take it (:class:`repro.kernels.geometry.Arm`): Table
    1's (a2, a3, d2, d4), the lever arms of :func:`link_sweep_bounds` and the limits of
    joints 1-3.  Computed once per robot and shared: the kernels only read it."""
    return Arm(
        arm_constants(robot),
        link_sweep_bounds(robot),
        np.ascontiguousarray(robot.lower[:3], dtype=float),
        np.ascontiguousarray(robot.upper[:3], dtype=float),
    )
