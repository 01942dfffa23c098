"""The PUMA560 as data: Table 1's modified (Craig) DH rows with their joint limits, read as
an arm of the one arm type (:class:`~repro.robot.chain.Chain`, through
:func:`~repro.robot.dh.chain_from_dh`), its collision model Table 2's link capsules.

The robot lives here once.  Every other module (kinematics, the URDF generator, the worlds,
the planners) reads :data:`PUMA560`.  Units: metres and radians throughout; Table 1 gives
angles in degrees and lengths in mm.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import numpy.typing as npt

from .chain import Chain, DHLink
from .dh import chain_from_dh

Joints = npt.NDArray[np.float64]
"""Joint angles in rad, shape (6,), (3,), (n, 6) or (n, 3)."""
Point = npt.NDArray[np.float64]
"""A point or points in the base frame, m, shape (3,) or (n, 3)."""


A2, A3, D2, D4 = 0.4318, 0.02032, 0.14909, 0.43307
"""Table 1's lengths, m: a2 = 431.8 mm, a3 = 20.32 mm, d2 = 149.09 mm, d4 = 433.07 mm."""

_deg = np.deg2rad
TABLE1 = (
    DHLink(alpha=0.0, a=0.0, d=0.0, lower=_deg(-160), upper=_deg(160)),
    DHLink(alpha=_deg(-90), a=0.0, d=D2, lower=_deg(-225), upper=_deg(45)),
    DHLink(alpha=0.0, a=A2, d=0.0, lower=_deg(-45), upper=_deg(225)),
    DHLink(alpha=_deg(-90), a=A3, d=D4, lower=_deg(-110), upper=_deg(170)),
    DHLink(alpha=_deg(90), a=0.0, d=0.0, lower=_deg(-100), upper=_deg(100)),
    DHLink(alpha=_deg(-90), a=0.0, d=0.0, lower=_deg(-266), upper=_deg(266)),
)
"""Table 1's rows."""


def table1_arm(rows: tuple[DHLink, ...] = TABLE1, name: str = "puma560") -> Chain:
    """The arm of modified DH ``rows`` with the PUMA560's collision model, Table 2's link
    capsules (Table 1's by default; other rows: a variant of it, for a fit or a test)."""
    chain = chain_from_dh([dataclasses.asdict(row) for row in rows], "modified", name)
    return dataclasses.replace(chain, collision="capsules")


PUMA560 = table1_arm()
"""The PUMA560 of Table 1.  The base frame is at the shoulder (d1 = 0)."""


DEFAULT_LINK_RADIUS = 0.05
"""Radius of the links' enveloping cylinders, m (Sec. 3.2; the paper gives no value)."""


def as_batch(q: npt.ArrayLike, n_joints: int) -> tuple[Joints, bool]:
    """Return q as an (n, n_joints) array padded with zeros, and whether q was a single vector."""
    q = np.asarray(q, dtype=float)
    single = q.ndim == 1
    q = np.atleast_2d(q)
    if q.shape[1] > n_joints:
        raise ValueError(f"expected at most {n_joints} joint angles, got {q.shape[1]}")
    if q.shape[1] < n_joints:
        q = np.concatenate([q, np.zeros((q.shape[0], n_joints - q.shape[1]))], axis=1)
    return q, single


def within_limits(q: npt.ArrayLike, robot: Chain = PUMA560, tol: float = 1e-12) -> np.ndarray:
    """True where every joint lies inside Table 1's range (shape () or (n,))."""
    qb, single = as_batch(q, robot.dof)
    ok = np.all((qb >= robot.lower - tol) & (qb <= robot.upper + tol), axis=1)
    return ok[0] if single else ok


