"""A saved plan of any serial arm (:class:`~repro.robot.chain.Chain`: the UR5, the Panda,
the iiwa, a user's URDF or DH table) among its exact obstacle primitives, as the pictures
of ``repro show`` draw it: the geometry (the arm as a stick figure through its joint
frames' origins, the obstacles as polygons, the control point's and the tip's paths as
they are travelled) and the 3-D view that :mod:`.chain_plan` puts in its figure and its
animation frames.

The path is drawn as the arm moves along it: each straight joint-space move between the
record's states sampled at :data:`~repro.planners.result.REPLAY_STEP` rad
(:func:`~repro.planners.result.replay_path`), so a sampling planner's few far-apart
states show the motion they stand for, not chords between their end points.  The PUMA560
of the paper is drawn by :mod:`.plan` and :mod:`.animate`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..planners.result import replay_path
from ..robot.arms import robot_of
from ..robot.chain import Chain
from ..runs.record import Record
from ..world.arm_world import ArmWorld
from ..world.primitives import Primitive, rotation_of

Array = npt.NDArray[np.float64]

POSES = 6
"""How many poses of the arm a picture draws, the start and the end among them."""
VIEW_MARGIN = 0.12
"""The room a view leaves about the arm's swept room, a share of its largest side."""
VIEW_AZIMUTH = -58.0
"""A view's azimuth from the arm's reach towards its goal, deg (the PUMA560's view)."""
VIEW_ELEVATION = 22.0
"""A view's elevation, deg."""
SPARSE_RAD = 0.1
"""A path whose median move turns some joint further than this, rad, has its states
marked (a sampling planner's few far-apart states, not a lattice walk's small steps)."""
MATCH_M = 1e-6
"""How close, m, a frame origin must follow the record's end points to be its control
point."""


def chain_of(record: Record) -> Chain:
    """The arm of ``record`` (``scenario_data.robot``, as
    :func:`~repro.robot.arms.robot_of` reads it)."""
    return robot_of(record.scenario_data.robot)


def stick_points(chain: Chain, q: npt.ArrayLike) -> Array:
    """The arm's stick figure at ``q`` ((n, dof) or (dof,), rad): the origins of the root
    link's frame and of each joint's link frame (:meth:`~repro.robot.chain.Chain.frames`),
    then the tip's, m, shape (n, dof + 2, 3) (or (dof + 2, 3))."""
    frames = chain.frames(q)
    tip = frames[..., -1, :, :] @ chain.tip_offset
    return np.concatenate([frames[..., :, :3, 3], tip[..., None, :3, 3]], axis=-2)


def control_index(chain: Chain, joints: npt.ArrayLike, end_points: npt.ArrayLike) -> int | None:
    """Which point of :func:`stick_points` the record's ``end_points`` (n, 3) follow at
    its ``joints`` (n, dof): the control point the planner steered (the origin of link
    k + 1 for a lattice walk of k joints), or None when no point does within
    :data:`MATCH_M` (a plug-in's own point)."""
    pts = stick_points(chain, np.atleast_2d(joints))
    miss = np.linalg.norm(pts - np.asarray(end_points, dtype=float)[:, None, :], axis=2)
    worst = miss.max(axis=0)
    best = int(np.argmin(worst))  # ties (origins that coincide): the innermost, link k + 1
    return best if worst[best] <= MATCH_M else None


def primitive_faces(prim: Primitive, segments: int = 24) -> list[Array]:
    """The surface of ``prim`` as polygons (each (k, 3), m, in the world frame): a box's
    six faces, a cylinder's ``segments`` side quads and its two caps, a sphere's quads
    between ``segments`` meridians and half as many parallels."""
    R, c = rotation_of(prim.quat_xyzw), np.asarray(prim.center, dtype=float)
    if prim.kind == "box":
        h = np.asarray(prim.dims) / 2
        corner = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
        quads = [
            [0, 1, 3, 2],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 3, 7, 5],
        ]
        local = [corner[f] for f in quads]
    elif prim.kind == "cylinder":
        length, radius = prim.dims
        a = np.linspace(0, 2 * np.pi, segments + 1)
        ring = np.c_[radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)]
        bottom, top = ring - [0, 0, length / 2], ring + [0, 0, length / 2]
        local = [np.array([bottom[i], bottom[i + 1], top[i + 1], top[i]]) for i in range(segments)]
        local += [bottom[:-1], top[:-1]]
    else:
        r = prim.dims[0]
        lon = np.linspace(0, 2 * np.pi, segments + 1)
        lat = np.linspace(0, np.pi, segments // 2 + 1)
        p = r * np.stack(
            [
                np.cos(lon)[None] * np.sin(lat)[:, None],
                np.sin(lon)[None] * np.sin(lat)[:, None],
                np.broadcast_to(np.cos(lat)[:, None], (len(lat), len(lon))),
            ],
            axis=-1,
        )
        local = [
            np.array([p[i, j], p[i, j + 1], p[i + 1, j + 1], p[i + 1, j]])
            for i in range(len(lat) - 1)
            for j in range(segments)
        ]
    return [c + f @ R.T for f in local]


def clip_polygon(poly: Array, lo: Array, hi: Array) -> Array:
    """The convex polygon ``poly`` (k, 3) cut to the box ``lo``..``hi`` (3,), m
    (Sutherland-Hodgman, one face of the box at a time); (0, 3) when nothing is left."""
    out = np.asarray(poly, dtype=float)
    for axis in range(3):
        for bound, sign in ((lo[axis], 1.0), (hi[axis], -1.0)):
            if len(out) == 0:
                return out.reshape(0, 3)
            d = sign * (out[:, axis] - bound)  # >= 0 inside
            kept = []
            for a, b, da, db in zip(out, np.roll(out, -1, 0), d, np.roll(d, -1), strict=True):
                if da >= 0:
                    kept.append(a)
                if (da >= 0) != (db >= 0):
                    kept.append(a + da / (da - db) * (b - a))
            out = np.array(kept).reshape(-1, 3)
    return out


@dataclass(frozen=True, eq=False)
class ChainPicture:
    """What a picture of an arm's plan shows beyond its ``record``: the ``chain``, the
    path sampled densely (``dense`` (m, dof), rad) with the index in it of each of the
    record's states (``states``), the point of :func:`stick_points` that is the control
    point (``control``, None: the record's end points are drawn as they are) and the
    dense indices of the poses drawn (``poses``)."""

    record: Record
    chain: Chain
    dense: Array
    states: npt.NDArray[np.int64]
    control: int | None
    poses: list[int]

    @functools.cached_property
    def sticks(self) -> Array:
        """The stick figure at every dense configuration (m, dof + 2, 3), m."""
        return stick_points(self.chain, self.dense)

    @property
    def tip_path(self) -> Array:
        """The tip's path as travelled (m, 3), m."""
        return self.sticks[:, -1]

    @functools.cached_property
    def control_path(self) -> Array:
        """The control point's path as travelled (m, 3), m (when no frame origin is the
        control point, the record's end points joined by straight lines)."""
        if self.control is not None:
            return self.sticks[:, self.control]
        ends = np.asarray(self.record.end_points, dtype=float)
        at = np.arange(len(self.dense))
        return np.stack([np.interp(at, self.states, ends[:, d]) for d in range(3)], axis=1)

    @functools.cached_property
    def length(self) -> Array:
        """The joint-space path length (L2) from the start to each dense sample (m,), rad."""
        steps = np.linalg.norm(np.diff(self.dense, axis=0), axis=1)
        return np.r_[0.0, np.cumsum(steps)]

    @functools.cached_property
    def parts(self) -> tuple[Array, Array]:
        """The clearance's two parts at each dense sample, m: from the obstacles (inf
        without them) and from the arm's own links (inf without self-collision pairs)."""
        world = ArmWorld(self.chain, self.record.scenario_data.primitives)
        world_part = world.sphere_clearances(self.dense).min(axis=1)
        own = world.self_clearances(self.dense)
        own_part = own.min(axis=1) if own.shape[1] else np.full(len(self.dense), np.inf)
        return world_part, own_part

    @functools.cached_property
    def clearance(self) -> Array:
        """The arm's clearance at each dense sample (m,), m: its collision spheres against
        the exact primitives and against its own other links (self-collision), as the dense
        re-check measures it (inf with neither)."""
        world = ArmWorld(self.chain, self.record.scenario_data.primitives)
        return world.clearance(self.dense)

    @property
    def goal(self) -> Array:
        """The control point's goal X_g0, m."""
        return np.asarray(self.record.scenario_data.goal, dtype=float)

    @property
    def goal_q(self) -> Array | None:
        """The goal configuration, rad (None for a goal point only)."""
        goal_q = self.record.scenario_data.goal_q
        return None if goal_q is None else np.asarray(goal_q, dtype=float)

    @property
    def goal_missed(self) -> bool:
        """Whether the path ends away from its goal configuration (then drawn apart)."""
        g = self.goal_q
        return g is not None and bool(np.abs(self.dense[-1] - g).max() > 1e-6)

    @property
    def states_marked(self) -> bool:
        """Whether the path's states are marked: far apart (:data:`SPARSE_RAD`)."""
        q = np.asarray(self.record.joints, dtype=float)
        if len(q) < 2:
            return False
        return bool(np.median(np.abs(np.diff(q, axis=0)).max(axis=1)) > SPARSE_RAD)

    def state_at(self, i: int) -> float:
        """Where dense sample ``i`` lies along the path, in states (0 the start)."""
        return float(np.interp(i, self.states, np.arange(len(self.states))))

    def view_box(self, margin: float = VIEW_MARGIN) -> tuple[Array, Array]:
        """The box (its lower and upper corners, m) a view shows: the room the arm sweeps
        along the path (its stick figure at every sample), its collision spheres at the
        end, the goal, and the goal configuration, with ``margin`` (a share of its
        largest side) on every side.  Obstacles are cut to it (:func:`clip_polygon`): a
        table or a wall far larger than the arm does not shrink the arm to a speck."""
        centres = self.chain.sphere_centres(self.dense[-1])
        r = self.chain.radii[:, None]
        pts = [self.sticks.reshape(-1, 3), centres + r, centres - r, self.goal[None]]
        if self.goal_q is not None:
            pts.append(stick_points(self.chain, self.goal_q))
        pts = np.vstack(pts)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = margin * float(np.max(hi - lo)) + 0.02
        return lo - pad, hi + pad

    def faces(self) -> list[list[Array]]:
        """Each obstacle's polygons cut to :meth:`view_box` (an obstacle outside it: none)."""
        lo, hi = self.view_box()
        out = []
        for prim in self.record.scenario_data.primitives:
            cut = [clip_polygon(f, lo, hi) for f in primitive_faces(prim)]
            out.append([f for f in cut if len(f) >= 3])
        return out

    def azimuth(self, relative: float = VIEW_AZIMUTH) -> float:
        """A view's azimuth, deg: ``relative`` to the direction from joint 1 to the goal
        in the x-y plane, as the PUMA560's view (azimuth -58 deg, its reach along +x)."""
        d = self.goal - self.chain.shoulder
        reach = np.degrees(np.arctan2(d[1], d[0])) if np.hypot(d[0], d[1]) > 1e-6 else 0.0
        return float((reach + relative + 180.0) % 360.0 - 180.0)


def even_poses(length: Array, k: int = POSES) -> list[int]:
    """``k`` dense indices spread evenly over the joint-space ``length`` (m,) of a path,
    its first and last among them (fewer on a path that hardly moves)."""
    if len(length) < 2 or length[-1] <= 0:
        return [0] if len(length) < 2 else [0, len(length) - 1]
    at = np.searchsorted(length, np.linspace(0, length[-1], k), side="left")
    return sorted(set(np.clip(at, 0, len(length) - 1).tolist()) | {0, len(length) - 1})


def chain_picture(record: Record, k: int = POSES) -> ChainPicture:
    """The :class:`ChainPicture` of ``record`` (a record of another arm than the PUMA560,
    with its path and scenario), drawing ``k`` poses."""
    chain = chain_of(record)
    joints = np.asarray(record.joints, dtype=float)
    dense, states = replay_path(joints)
    control = control_index(chain, joints, record.end_points)
    length = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))]
    return ChainPicture(record, chain, dense, states, control, even_poses(length, k))
