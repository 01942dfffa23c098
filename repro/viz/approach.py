"""How close an executed path passes the balls, for the pictures: the clearance of Sec. 3.2's
link capsules from every ball along the densely sampled path, and the closest approach.

The path ``joints`` is sampled as :func:`repro.planners.result.min_clearance` samples it
(the straight joint motions between its configurations, at most
:data:`~repro.planners.result.CLEARANCE_STEP` rad apart in every joint), so the closest
approach drawn is the ``min_clearance`` a record carries, measured again, never typed.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..planners.motion import motion_steps
from ..planners.result import CLEARANCE_STEP, replay_path
from ..robot.kinematics import arm_points, wrist_centre
from ..runs.record import Record
from ..world.collision import LINK_NAMES, arm_segments, pair_clearance, segment_closest
from ..world.obstacles import Ball, ball_arrays

Array = npt.NDArray[np.float64]

SHORT_LINK_NAMES = ("shoulder offset", "upper arm", "forearm")
"""The three link capsules of :data:`repro.world.collision.LINK_NAMES`, as legends name them."""
assert len(SHORT_LINK_NAMES) == len(LINK_NAMES)


@dataclass(frozen=True)
class Profile:
    """The clearance of the arm from each ball along a path.

    ``s`` (k,) is where each sample lies along the path in steps (sample i of the move from
    configuration j - 1 to j lies between j - 1 and j), ``q`` (k, 6) the sampled
    configurations, rad, and ``clearance`` (k, m) the smallest clearance of the three link
    capsules from ball b's surface, m (negative inside)."""

    s: Array
    q: Array
    clearance: Array


@dataclass(frozen=True)
class Approach:
    """The closest approach of a path to the balls: its ``clearance`` (m), where along the
    path it lies (``s``, steps), the configuration there (``q``, rad), the ``link`` (index
    into :data:`SHORT_LINK_NAMES`) and ``ball`` (index into the scenario's balls) that meet
    there, and the two surface points that bound the gap, on the link's capsule and on the
    ball (``on_link``, ``on_ball``, m, shape (3,))."""

    clearance: float
    s: float
    q: Array
    link: int
    ball: int
    on_link: Array
    on_ball: Array

    def text(self) -> str:
        """The closest approach in words with its unit, e.g. ``58.9 mm (forearm, ball 2,
        step 41.3)``, or ``step 41`` at a configuration (not ``41.0``)."""
        return (
            f"{1e3 * self.clearance:.1f} mm ({SHORT_LINK_NAMES[self.link]}, "
            f"ball {self.ball + 1}, step {position_text(self.s)})"
        )


def profile(joints: npt.ArrayLike, balls: tuple[Ball, ...], link_radius: float) -> Profile:
    """The clearance of every ball along the path ``joints`` (n, 6), sampled densely."""
    q = np.asarray(joints, dtype=float)
    parts, where = [q[:1]], [np.zeros(1)]
    for j in range(1, len(q)):
        step = motion_steps(q[j - 1], q[j], CLEARANCE_STEP)
        parts.append(step)
        where.append(j - 1 + np.arange(1, len(step) + 1) / len(step))
    qs, s = np.concatenate(parts), np.concatenate(where)
    centers, radii = ball_arrays(balls)
    if len(radii) == 0:
        return Profile(s, qs, np.full((len(qs), 0), np.inf))
    c = pair_clearance(arm_points(qs[:, :3]), centers, radii, link_radius)  # (k, 3, m)
    return Profile(s, qs, c.min(axis=1))


def closest_approach(
    joints: npt.ArrayLike, balls: tuple[Ball, ...], link_radius: float
) -> Approach | None:
    """The closest approach of the path ``joints`` (n, 6) to ``balls`` (None without balls)."""
    if not balls:
        return None
    prof = profile(joints, balls, link_radius)
    k, ball = np.unravel_index(int(np.argmin(prof.clearance)), prof.clearance.shape)
    q = prof.q[k]
    centers, radii = ball_arrays(balls)
    start, end = arm_segments(arm_points(q[:3]))
    dist, t = segment_closest(start, end, centers[ball : ball + 1])  # (3, 1)
    link = int(np.argmin(dist[:, 0] - radii[ball]))
    axis_point = start[link] + t[link, 0] * (end[link] - start[link])
    u = centers[ball] - axis_point
    u = u / np.linalg.norm(u)
    return Approach(
        clearance=float(prof.clearance[k, ball]),
        s=float(prof.s[k]),
        q=q,
        link=link,
        ball=int(ball),
        on_link=axis_point + link_radius * u,
        on_ball=centers[ball] - radii[ball] * u,
    )


PEDESTAL_FOOT = -0.68
"""The height of the pedestal's foot (urdf/puma560.urdf: a 0.62 m cylinder ending 0.06 m
below frame 1), m."""


def snapshot_indices(n: int, k: int = 6) -> list[int]:
    """k configuration indices spread over a path of n, first and last included."""
    return sorted(set(np.linspace(0, n - 1, k).round().astype(int).tolist()))


def snapshot_positions(n: int, k: int = 6) -> list[float]:
    """k positions s (steps) spread over a path of n configurations, first and last
    included: the configurations themselves (:func:`snapshot_indices`) when there are k or
    more, else points along the moves between them (a path of two far-apart states is
    drawn moving, not as its two ends)."""
    if n >= k or n < 2:
        return [float(i) for i in snapshot_indices(n, k)]
    return [round(float(s), 2) for s in np.linspace(0, n - 1, k)]


def position_text(s: float) -> str:
    """A position along a path in steps, as a label gives it: ``41`` at a configuration,
    ``0.4`` between two."""
    return f"{round(s)}" if abs(s - round(s)) < 1e-9 else f"{s:.2f}".rstrip("0").rstrip(".")


@dataclass(frozen=True)
class PlanPicture:
    """What a rendering of a plan shows, beyond the record: the poses drawn (``poses``,
    positions s along the path in steps: whole numbers are its configurations), the
    closest approach (None without balls) and the goal, m.

    The path is drawn as the arm moves along it: every straight joint-space move sampled
    at :data:`~repro.planners.result.REPLAY_STEP` rad (:attr:`replay`), so the wrist
    centre's drawn path (:attr:`path`) is the one it travels, not the chords between the
    configurations."""

    record: Record
    poses: list[float]
    approach: Approach | None

    @functools.cached_property
    def replay(self) -> tuple[Array, Array]:
        """The densely sampled path (m, 6), rad, and each sample's position s, steps."""
        q, where = replay_path(self.record.joints)
        s = np.zeros(len(q))
        for j in range(1, len(where)):
            a, b = where[j - 1], where[j]
            s[a + 1 : b + 1] = j - 1 + np.arange(1, b - a + 1) / (b - a)
        return q, s

    @functools.cached_property
    def path(self) -> Array:
        """The wrist centre's path as travelled (m, 3), m."""
        return wrist_centre(self.replay[0][:, :3])

    def pose(self, s: float) -> Array:
        """The configuration (6,) rad at position ``s`` (steps) along the path."""
        q = self.record.joints
        j = int(min(max(np.floor(s), 0), len(q) - 1))
        f = float(s) - j
        if j + 1 >= len(q) or f <= 0:
            return np.asarray(q[j], dtype=float)
        return q[j] + f * (q[j + 1] - q[j])

    def path_to(self, s: float) -> Array:
        """The wrist centre's path travelled up to position ``s`` (k, 3), m."""
        k = int(np.searchsorted(self.replay[1], s, side="right"))
        return np.vstack([self.path[:k], wrist_centre(self.pose(s)[None, :3])])

    @property
    def states_marked(self) -> bool:
        """Whether the path's configurations are marked on it: a path of a few states
        joined by long straight joint-space moves (a sampling planner's, a plug-in's)."""
        return self.record.details.path_states is not None and len(self.record.joints) > 1

    @property
    def approach_pose(self) -> bool:
        """Whether the closest approach gets a pose of its own (it is not one of ``poses``)."""
        ap = self.approach
        return ap is not None and min(abs(ap.s - i) for i in self.poses) > 0.5

    @property
    def balls(self) -> tuple[Ball, ...]:
        return self.record.scenario_data.balls

    @property
    def goal(self) -> Array:
        return np.asarray(self.record.scenario_data.goal, dtype=float)

    def arm_samples(self) -> Array:
        """Points along the link axes of the drawn arms, m, shape (n, 3)."""
        qs = [self.pose(s) for s in self.poses]
        if self.approach_pose:
            qs.append(self.approach.q)
        pts = arm_points(np.asarray(qs)[:, :3])  # (k, 4, 3)
        t = np.linspace(0, 1, 6)[:, None, None, None]
        return (pts[:, :-1] + t * (pts[:, 1:] - pts[:, :-1])).reshape(-1, 3)

    def extent_points(self) -> Array:
        """Points that must be in view: the balls, the path, the drawn arms, the pedestal."""
        rec = self.record
        unit = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
        ring = np.array([[np.cos(a), np.sin(a), 0] for a in np.linspace(0, 2 * np.pi, 16)])
        pts = [self.path, self.goal[None], np.array([[0.0, 0.0, PEDESTAL_FOOT]])]
        pts += [np.asarray(b.center) + b.radius * np.r_[unit, ring] for b in self.balls]
        arms = arm_points(np.asarray([self.pose(s) for s in self.poses])[:, :3]).reshape(-1, 3)
        pts.append(np.r_[arms + [0, 0, rec.link_radius], arms - [0, 0, rec.link_radius]])
        return np.vstack(pts)


def picture(record: Record) -> PlanPicture:
    """The poses and the closest approach of ``record`` (a record with its path)."""
    sd = record.scenario_data
    ap = closest_approach(record.joints, sd.balls, record.link_radius)
    return PlanPicture(record, snapshot_positions(len(record.joints)), ap)
