"""Forces mapped to the joints through the Jacobian (virtual work): a reading of Sec. 4.3
step (7) that the planner does not have, scored by ``repro identify`` only.

The manipulator APF literature the paper cites maps a Cartesian force F at a point of the
arm to joint torques by virtual work, tau = J(q)^T F, with J the 3 x 3 Jacobian of the
point with respect to theta_1..3.  Read so, step (7) picks the neighbour T + lambda o
(o in {-1, 0, 1}^3, :data:`~repro.planners.neighbours.OFFSETS`) by tau, under one of three
rules (:data:`RULES`; keys: smaller preferred, :func:`keys`):

* ``work``: the most virtual work tau . o (to first order, the greatest fall of the
  potential, U(T + lambda o) - U(T) ~ -lambda tau . o, since F = -grad U; so "the least
  joint-space potential change to first order" is this rule too);
* ``direction``: the o whose direction is closest to tau's (largest cosine; staying has
  cosine 0, so the arm stays only when every move points more than 90 degrees from tau);
* ``gradient``: the node nearest (Euclidean, in lambda) the joint-space gradient step
  T + lambda tau / |tau|_inf, the lattice's rounding of steepest descent.

tau is the wrist centre's force (``at = "wrist"``), or that plus the repulsion at the
elbow and the links' midpoints, each through its own Jacobian (``"links"``, the control
points of :func:`repro.planners.neighbours.control_points`).  The force is the current
end's, towards the step's target; the neighbours are judged as the planner judges them
(within the limits, out of collision, the motion free: :class:`JacobianSearch`).  Such a
reading has no planner behind it, so it cannot be planned forward.

:func:`arm_jacobians` is the closed form of :func:`repro.robot.kinematics.arm_points`'s
derivative (tested against finite differences).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ...planners.neighbours import CURRENT, FORCE_DIGITS, OFFSETS, NeighbourSearch
from ...robot.chain import Chain
from ...robot.kinematics import arm_points, is_puma_structure
from ...robot.model import PUMA560

Array = npt.NDArray[np.float64]

RULES = ("work", "direction", "gradient")
"""The Jacobian rules of step (7) (see the module docstring)."""
AT = ("wrist", "links")
"""Where the force is taken: the wrist centre, or also the control points' repulsion."""


def arm_jacobians(q: npt.ArrayLike, robot: Chain = PUMA560) -> Array:
    """d(arm point)/d(theta_1..3) of the four arm points of
    :func:`~repro.robot.kinematics.arm_points` (base, shoulder offset, elbow, wrist centre).

    Parameters
    ----------
    q : array_like, shape (3,) or (6,)
        Joint angles, rad (the wrist joints do not move these points).

    Returns
    -------
    ndarray, shape (4, 3, 3)
        ``J[k, i, j]`` = d p_k[i] / d theta_(j+1), m/rad.
    """
    if not is_puma_structure(robot):
        raise ValueError("arm_jacobians needs the PUMA560 structure of Table 1")
    t = np.asarray(q, dtype=float)
    a2, a3, d2, d4 = robot.dh[2].a, robot.dh[3].a, robot.dh[1].d, robot.dh[3].d
    c1, s1 = math.cos(t[0]), math.sin(t[0])
    c2, s2 = math.cos(t[1]), math.sin(t[1])
    c23, s23 = math.cos(t[1] + t[2]), math.sin(t[1] + t[2])
    J = np.zeros((4, 3, 3))
    # (r, dr/dtheta_2, dz/dtheta_2, dr/dtheta_3, dz/dtheta_3) in the arm plane of joint 1
    arm_plane = (
        (0.0, 0.0, 0.0, 0.0, 0.0),  # shoulder offset: r = z = 0
        (a2 * c2, -a2 * s2, -a2 * c2, 0.0, 0.0),  # elbow: r = a2 c2, z = -a2 s2
        (
            a2 * c2 + a3 * c23 - d4 * s23,
            -a2 * s2 - a3 * s23 - d4 * c23,
            -a2 * c2 - a3 * c23 + d4 * s23,
            -a3 * s23 - d4 * c23,
            -a3 * c23 + d4 * s23,
        ),  # wrist centre
    )
    for k, (r, dr2, dz2, dr3, dz3) in enumerate(arm_plane, start=1):
        # x = c1 r - s1 d2, y = s1 r + c1 d2: joint 1 turns the arm plane about z
        J[k, :, 0] = (-s1 * r - c1 * d2, c1 * r - s1 * d2, 0.0)
        J[k, :, 1] = (c1 * dr2, s1 * dr2, dz2)
        J[k, :, 2] = (c1 * dr3, s1 * dr3, dz3)
    return J


def control_jacobians(J: Array) -> Array:
    """The Jacobians (3, 3, 3) of the control points of ``force_at = "links"`` (elbow, upper
    arm's midpoint, forearm's midpoint) from the arm points' (:func:`arm_jacobians`)."""
    return np.stack([J[2], 0.5 * (J[1] + J[2]), 0.5 * (J[2] + J[3])])


def keys(rule: str, tau: Array, offsets: Array = OFFSETS) -> Array:
    """Each neighbour's key under the Jacobian ``rule``, smaller preferred.

    Parameters
    ----------
    rule : str
        One of :data:`RULES`.
    tau : ndarray, shape (n, 3)
        Joint torques J^T F, one row per target.
    offsets : ndarray, shape (27, 3)
        The neighbours' moves in lambda.

    Returns
    -------
    ndarray, shape (n, 27)
    """
    work = tau @ offsets.T  # (n, 27): tau . o
    if rule == "work":
        return -work
    if rule == "direction":
        size = np.linalg.norm(offsets, axis=1) * np.linalg.norm(tau, axis=1)[:, None]
        return -np.divide(work, size, out=np.zeros_like(work), where=size > 0)
    if rule == "gradient":
        top = np.abs(tau).max(axis=1, keepdims=True)
        g = np.divide(tau, top, out=np.zeros_like(tau), where=top > 0)
        d = offsets[None, :, :] - g[:, None, :]
        return (d * d).sum(axis=2)
    raise ValueError(f"unknown Jacobian rule {rule!r}; expected one of {', '.join(RULES)}")


def rounded(key: Array, valid: npt.NDArray[np.bool_]) -> Array:
    """Keys (n, 27) as the planner's ranking compares them
    (:func:`repro.kernels.step.rank_neighbours`): scaled by the power of ten below the
    largest magnitude among the valid neighbours, rounded to
    :data:`~repro.planners.neighbours.FORCE_DIGITS` decimals."""
    top = np.where(valid[None, :], np.abs(key), 0.0).max(axis=1)
    scale = np.ones_like(top)
    pos = (top > 0) & np.isfinite(top)
    scale[pos] = 10.0 ** np.maximum(-300.0, np.floor(np.log10(top[pos])))
    return np.rint((key / scale[:, None]) * 10.0**FORCE_DIGITS)


def torque(F_end: Array, J: Array, at: str, R_ctrl: Array | None = None) -> Array:
    """tau = J_wrist^T F_end (n, 3), plus each control point's repulsion ``R_ctrl`` (3, 3)
    through its Jacobian when ``at = "links"``."""
    tau = F_end @ J[3]
    if at == "links":
        if R_ctrl is None:
            raise ValueError("at = 'links' needs the control points' repulsion")
        Jc = control_jacobians(J)
        tau = tau + sum(R_ctrl[c] @ Jc[c] for c in range(3))
    return tau


class JacobianSearch:
    """Step (7) under a Jacobian rule on the planner's neighbour search (its field, limits,
    checker and lattice): the reference of the batched scoring (:mod:`.batch`)."""

    def __init__(self, search: NeighbourSearch, rule: str, at: str) -> None:
        if rule not in RULES or at not in AT:
            raise ValueError(f"unknown Jacobian reading {rule!r} at {at!r}")
        self.inner, self.rule, self.at = search, rule, at
        self.field, self.checker, self.params = search.field, search.checker, search.params
        self.lower, self.upper, self.robot = search.lower, search.upper, search.robot
        self.offsets = search.offsets

    def _tau(self, T: Array, x_now: Array, Xg: Array, pts_now: Array) -> Array:
        F = self.field.forces(np.asarray(x_now, dtype=float)[None, :], np.asarray(Xg))
        R = None
        if self.at == "links":
            e, up, fore = (
                pts_now[2],
                0.5 * (pts_now[1] + pts_now[2]),
                0.5 * (pts_now[2] + pts_now[3]),
            )
            c = np.stack([e, up, fore])
            R = np.stack([self.field.forces(c[k : k + 1], c[k])[0] for k in range(3)])
        return torque(F, arm_jacobians(T, self.robot), self.at, R)

    def best(self, T: Array, x_now: Array, Xg: Array) -> tuple[Array, Array] | None:
        """The chosen neighbour (joints (3,), end point (3,)), or None when none is valid:
        the valid neighbours in the rule's order, the first whose motion is free."""
        cand = T + self.offsets
        q = np.zeros((len(cand), 6))
        q[:, :3] = cand
        pts = np.asarray(arm_points(q, self.robot))
        valid = ~self.checker.in_collision(cand, pts)
        valid &= np.all((cand >= self.lower) & (cand <= self.upper), axis=1)
        if not valid.any():
            return None
        key = rounded(keys(self.rule, self._tau(T, x_now, Xg, pts[CURRENT])), valid)[0]
        idx = np.flatnonzero(valid)
        for i in idx[np.argsort(key[idx], kind="stable")].tolist():
            if i == CURRENT or self.checker.free(T, cand[i], pts[CURRENT], pts[i]):
                return cand[i], pts[i, 3].copy()
        return None

    def best_towards(
        self, T: Array, x_now: Array, targets: list[Array]
    ) -> list[tuple[Array, Array] | None]:
        """:meth:`best` towards each of ``targets``."""
        return [self.best(T, x_now, Xg) for Xg in targets]
