"""Numeric inverse kinematics for any serial arm (:class:`~.chain.Chain`): damped least
squares (Wampler 1986; Buss, "Introduction to inverse kinematics with Jacobian transpose,
pseudoinverse and damped least squares methods", 2004).

The PUMA560 keeps its closed form (:mod:`.ik`); another arm's goal configurations come
from here.  Two problems:

* a point: the origin of link frame ``frame`` (the tip for dof + 1) at a target position,
  moving joints ``0..k-1`` only (the paper's planners steer such a point,
  :func:`repro.planners.lattice_walk.plan_on_chain`);
* a pose: the tip link's frame at a target position and orientation, every joint moving.

Each iteration takes dq = J^T (J J^T + damping^2 I)^-1 e, clipped to the joint limits,
where J's column j is a_j x (p - o_j) (and a_j for the orientation rows) with a_j the
world axis of joint j through o_j; the orientation error is the rotation vector (axis
times angle) from the current to the target orientation.  :func:`solve` restarts
from seeded random configurations until one converges to a valid configuration.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kernels.chain import chain_frames
from .chain import Chain

Array = npt.NDArray[np.float64]

POSITION_TOLERANCE = 1e-6
"""m: a solution's position error."""
ORIENTATION_TOLERANCE = 1e-5
"""rad: a pose solution's orientation error (the angle of the rotation between them)."""
ITERATIONS = 200
"""Iterations per start."""
DAMPING = 0.05
"""The damping of the least squares (m and rad)."""
MAX_STEP = 0.3
"""rad: the largest joint change of one iteration."""
RESTARTS = 30
"""Starts tried by :func:`solve`: the seed configuration, then random ones."""


@dataclass(frozen=True)
class IKResult:
    """A solution ``q`` (None when none was found), the starts tried, the iterations
    spent over all of them and the time, s."""

    q: Array | None
    starts: int
    iterations: int
    seconds: float


def _jacobian(chain: Chain, frames: Array, point: Array, joints: int, rotation: bool) -> Array:
    rows = 6 if rotation else 3
    J = np.zeros((rows, joints))
    for j in range(joints):
        f = frames[j + 1]
        axis = f[:3, :3] @ chain.joints[j].axis
        J[:3, j] = np.cross(axis, point - f[:3, 3])
        if rotation:
            J[3:, j] = axis
    return J


def _error(current: Array, target: Array, rotation: bool) -> Array:
    e = target[:3, 3] - current[:3, 3]
    if not rotation:
        return e
    from scipy.spatial.transform import Rotation  # here: importing it costs 0.2 s a command

    w = Rotation.from_matrix(target[:3, :3] @ current[:3, :3].T).as_rotvec()
    return np.concatenate([e, w])


def descend(
    chain: Chain,
    target: Array,
    q0: Array,
    joints: int,
    frame: int | None,
    iterations: int = ITERATIONS,
) -> tuple[Array, bool, int]:
    """Damped least squares from ``q0``: the point problem (``frame``: the link frame
    whose origin goes to ``target`` (3,), the tip's for ``frame`` = dof + 1, moving joints
    ``0..joints-1``) or, with
    ``frame`` None, the pose problem (the tip frame to ``target`` (4, 4)).  Returns (q,
    converged, iterations used)."""
    rotation = frame is None
    goal = np.eye(4)
    if rotation:
        goal = np.asarray(target, dtype=float)
    else:
        goal[:3, 3] = target
    lo, hi = chain.lower, chain.upper
    q = np.clip(np.asarray(q0, dtype=float).copy(), lo, hi)
    arrays = chain.arrays()
    frames = np.empty((chain.dof + 1, 4, 4))
    for it in range(1, iterations + 1):
        chain_frames(q, arrays, frames)  # compiled; the same frames as chain.frames(q)
        tip = rotation or frame > chain.dof
        current = frames[-1] @ chain.tip_offset if tip else frames[frame]
        e = _error(current, goal, rotation)
        pos_ok = np.linalg.norm(e[:3]) <= POSITION_TOLERANCE
        if pos_ok and (not rotation or np.linalg.norm(e[3:]) <= ORIENTATION_TOLERANCE):
            return q, True, it - 1
        J = _jacobian(chain, frames, current[:3, 3], joints, rotation)
        A = J @ J.T + DAMPING**2 * np.eye(len(e))
        dq = J.T @ np.linalg.solve(A, e)
        step = float(np.max(np.abs(dq)))
        if step > MAX_STEP:
            dq *= MAX_STEP / step
        q[:joints] = np.clip(q[:joints] + dq, lo[:joints], hi[:joints])
    return q, False, iterations


def solve(
    chain: Chain,
    target: Array,
    seed_q: Array,
    rng: np.random.Generator,
    valid: Callable[[Array], bool],
    joints: int | None = None,
    frame: int | None = None,
    restarts: int = RESTARTS,
) -> IKResult:
    """A valid solution of the point problem (``frame`` given, moving ``joints``) or of
    the pose problem (``frame`` None, every joint): :func:`descend` from ``seed_q``, then
    from up to ``restarts - 1`` configurations drawn by ``rng`` within the limits (the
    joints not moved keep ``seed_q``'s values); the first that converges and that
    ``valid`` accepts (e.g. out of collision) is the solution."""
    t0 = time.perf_counter()
    k = chain.dof if joints is None else joints
    used = 0
    for start in range(restarts):
        q0 = np.asarray(seed_q, dtype=float).copy()
        if start:
            q0[:k] = rng.uniform(chain.lower[:k], chain.upper[:k])
        q, ok, n = descend(chain, target, q0, k, frame)
        used += n
        if ok and valid(q):
            return IKResult(q, start + 1, used, time.perf_counter() - t0)
    return IKResult(None, restarts, used, time.perf_counter() - t0)
