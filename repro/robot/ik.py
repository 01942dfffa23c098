"""Closed-form position inverse kinematics of the wrist centre (joints 1-3).

Table 1's arm puts the wrist centre at (see :func:`repro.robot.kinematics.arm_points`)

    x = c1 r - s1 d2,   y = s1 r + c1 d2,
    r = a2 c2 + a3 c23 - d4 s23,   z = -a2 s2 - a3 s23 - d4 c23,

so for a goal (x, y, z):

* joint 1: (x, y) is (r, d2) turned by theta1, hence r = +-sqrt(x^2 + y^2 - d2^2) and
  theta1 = atan2(y, x) - atan2(d2, r) (the shoulder left or right);
* joint 3: r^2 + z^2 = a2^2 + f^2 + 2 a2 (a3 c3 - d4 s3) with f = |(a3, d4)|, and
  a3 c3 - d4 s3 = f cos(theta3 + phi), phi = atan2(d4, a3), hence
  theta3 = +-acos(K / f) - phi with K = (r^2 + z^2 - a2^2 - f^2) / (2 a2) (elbow up or down);
* joint 2: (r, -z) is (A, B) = (a2 + a3 c3 - d4 s3, a3 s3 + d4 c3) turned by theta2.

That is up to four solutions, each shifted by whole turns into Table 1's limits where it
can be and dropped where it cannot.  One routine serves both users: the reach check of
scenario validation (:func:`reach`) and the goal configurations of RRT-Connect
(:func:`goal_configurations`).  Valid for Table 1's structure only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .chain import Chain
from .kinematics import is_puma_structure, reach_shell
from .model import PUMA560, Joints

DUPLICATE = 1e-6
"""Two solutions closer than this in every joint (rad) are one (the branches meet: at a
shoulder singularity rounding leaves them up to about 1e-6 rad apart)."""
LIMIT_TOLERANCE = 1e-9
"""A solution this close outside a joint limit (rad) is put on the limit, not dropped (the
closed form's rounding reaches about 1e-11 rad near a folded elbow)."""


def _arm_constants(robot: Chain) -> tuple[float, float, float, float]:
    if not is_puma_structure(robot):
        raise ValueError("closed-form inverse kinematics needs the PUMA560 structure of Table 1")
    return robot.dh[2].a, robot.dh[3].a, robot.dh[1].d, robot.dh[3].d


def _into_limits(angle: float, lo: float, hi: float) -> float | None:
    """``angle`` shifted by whole turns into [lo, hi] (the nearest such), or None."""
    k_lo, k_hi = (
        math.ceil((lo - angle) / math.tau - 1e-12),
        math.floor((hi - angle) / math.tau + 1e-12),
    )
    if k_lo > k_hi:
        return None
    k = min(max(0, k_lo), k_hi)
    return min(max(angle + k * math.tau, lo), hi)


def branches(goal: npt.ArrayLike, robot: Chain = PUMA560) -> list[tuple[float, float, float]]:
    """All (theta1, theta2, theta3) placing the wrist centre at ``goal`` (m), ignoring the
    joint limits: four, or none (out of reach).  At a shoulder or elbow singularity two
    pairs coincide (up to rounding, or a whole turn); :func:`solutions` merges them."""
    a2, a3, d2, d4 = _arm_constants(robot)
    x, y, z = (float(v) for v in np.asarray(goal, dtype=float).reshape(3))
    rr = x * x + y * y - d2 * d2
    f = math.hypot(a3, d4)
    phi = math.atan2(d4, a3)
    if rr < -1e-15:
        return []
    out = []
    for r in {math.sqrt(max(rr, 0.0)), -math.sqrt(max(rr, 0.0))}:
        t1 = math.atan2(y, x) - math.atan2(d2, r)
        K = (r * r + z * z - a2 * a2 - f * f) / (2.0 * a2)
        if abs(K) > f * (1 + 1e-15):
            continue
        acos = math.acos(max(-1.0, min(1.0, K / f)))
        for t3 in {acos - phi, -acos - phi}:
            c3, s3 = math.cos(t3), math.sin(t3)
            A, B = a2 + a3 * c3 - d4 * s3, a3 * s3 + d4 * c3
            t2 = math.atan2(-z, r) - math.atan2(B, A)
            out.append((t1, t2, t3))
    return out


def solutions(goal: npt.ArrayLike, robot: Chain = PUMA560) -> Joints:
    """Every distinct arm configuration (k, 3), k <= 4, within Table 1's limits whose wrist
    centre is at ``goal``; shape (0, 3) when there is none."""
    lo, hi = robot.lower[:3], robot.upper[:3]
    found: list[tuple[float, ...]] = []
    for sol in branches(goal, robot):
        q = tuple(_into_limits(a, float(lo[i]), float(hi[i])) for i, a in enumerate(sol))
        if any(a is None for a in q):
            continue
        if all(
            max(abs(a - b) for a, b in zip(q, other, strict=True)) > DUPLICATE for other in found
        ):
            found.append(q)  # type: ignore[arg-type]
    return np.array(found, dtype=float).reshape(-1, 3)


@dataclass(frozen=True)
class Reach:
    """Whether the wrist centre can be placed at a goal, and if not, why."""

    solutions: Joints
    reason: str

    @property
    def reachable(self) -> bool:
        return len(self.solutions) > 0


def reach(goal: npt.ArrayLike, robot: Chain = PUMA560) -> Reach:
    """The solutions within the limits for ``goal``, with the reason when there are none."""
    sols = solutions(goal, robot)
    if len(sols):
        return Reach(sols, f"{len(sols)} joint solution(s) within the limits")
    n = len(branches(goal, robot))
    lo, hi = reach_shell(robot)
    distance = float(np.linalg.norm(np.asarray(goal, dtype=float)))
    if not lo <= distance <= hi:
        return Reach(
            sols,
            f"out of the arm's reach: it lies {distance:.3f} m from the shoulder, outside the "
            f"reach shell of {lo:.3f} m to {hi:.3f} m (the wrist centre over joint 3's range, "
            "as `repro check` gives it)",
        )
    if n == 0:
        d2 = _arm_constants(robot)[2]
        return Reach(
            sols,
            f"out of the arm's reach: it is closer than the shoulder offset d2 = {d2:.3f} m "
            "to joint 1's axis",
        )
    return Reach(sols, f"all {n} joint solutions leave Table 1's joint limits")


def goal_configurations(
    goal: npt.ArrayLike, in_collision: Callable[[Joints], bool], robot: Chain = PUMA560
) -> npt.NDArray[np.float64]:
    """The collision-free solutions (k, 3) within the limits whose wrist centre is at ``goal``."""
    sols = solutions(goal, robot)
    return sols[[not in_collision(q) for q in sols]].reshape(-1, 3)
