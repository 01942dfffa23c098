"""Collision detection between the arm's links and the obstacle balls, Sec. 3.2.

Each link is a segment (the axis of its enveloping cylinder); each ball is inflated by the
link radius, so link against ball becomes segment against ball.  The segment P + t (Q - P),
0 <= t <= 1 (Eqs. 3-4) meets the ball (Eq. 5) where a t^2 + b t + c = 0, and Table 2
decides from the roots.  Table 2's last row says the segment misses when both roots are
below 0 *and* both above 1, which no pair satisfies; it is read as *or*.

Everything is batched: ``seg_start``/``seg_end`` have shape (..., 3) and the balls (m,),
giving verdicts of shape (..., m).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def segment_hits_ball(
    seg_start: Array, seg_end: Array, centers: Array, radii: Array
) -> npt.NDArray[np.bool_]:
    """Table 2: does each segment meet each (already inflated) ball?

    Parameters
    ----------
    seg_start, seg_end : ndarray, shape (..., 3)
        Segment end points, m.
    centers : ndarray, shape (m, 3)
        Ball centres, m.
    radii : ndarray, shape (m,)
        Ball radii including the link radius, m.

    Returns
    -------
    ndarray of bool, shape (..., m)
    """
    d = seg_end - seg_start
    w = seg_start[..., None, :] - centers  # (..., m, 3)
    a = np.einsum("...k,...k->...", d, d)[..., None]
    half_b = np.einsum("...mk,...k->...m", w, d)  # b / 2
    c = np.einsum("...mk,...mk->...m", w, w) - radii**2
    disc = half_b * half_b - a * c  # (b^2 - 4ac) / 4
    # Table 2 row 1: no real solution, no collision.
    real = disc >= 0.0
    sq = np.sqrt(np.maximum(disc, 0.0))
    t1 = (-half_b - sq) / a
    t2 = (-half_b + sq) / a
    # Rows 2-5 (last row read with "or"): a root in [0, 1], or t1 < 0 < 1 < t2 (the segment
    # lies inside the ball).  With t1 <= t2 that is exactly: t1 <= 1 and t2 >= 0.
    return real & (t1 <= 1.0) & (t2 >= 0.0)


def segment_closest(seg_start: Array, seg_end: Array, centers: Array) -> tuple[Array, Array]:
    """Distance from each segment to each ball centre, m, and where along the segment
    (0 at its start, 1 at its end) that closest approach lies; both shape (..., m)."""
    d = (seg_end - seg_start)[..., None, :]
    w = centers - seg_start[..., None, :]
    t = np.clip((w * d).sum(axis=-1) / (d * d).sum(axis=-1), 0.0, 1.0)
    gap = w - t[..., None] * d
    return np.sqrt((gap * gap).sum(axis=-1)), t


def segment_ball_distance(seg_start: Array, seg_end: Array, centers: Array) -> Array:
    """Distance from each segment to each ball centre, m, shape (..., m)."""
    return segment_closest(seg_start, seg_end, centers)[0]


def arm_segments(points: Array) -> tuple[Array, Array]:
    """The three link segments from the arm points of :func:`repro.kinematics.arm_points`.

    Shoulder offset (frame 1 -> frame 2), upper arm (frame 2 -> 3), forearm (frame 3 ->
    wrist centre).  Input shape (..., 4, 3); output two arrays of shape (..., 3, 3).
    """
    return points[..., :-1, :], points[..., 1:, :]


LINK_NAMES = (
    "shoulder offset (frame 1 to 2)",
    "upper arm (frame 2 to the elbow)",
    "forearm (elbow to the wrist centre)",
)
"""The three link segments of :func:`arm_segments`, in order, as messages name them."""


def closest_pair(
    points: Array, centers: Array, radii: Array, link_radius: float
) -> tuple[int, int, float]:
    """The link (index into :data:`LINK_NAMES`) and ball nearest to each other for one
    configuration's arm ``points`` (4, 3), with their signed clearance, m (negative: the
    link's capsule enters the ball).  Needs at least one ball."""
    c = pair_clearance(points, centers, radii, link_radius)  # (3, m)
    link, ball = np.unravel_index(int(np.argmin(c)), c.shape)
    return int(link), int(ball), float(c[link, ball])


def arm_hits_balls(points: Array, centers: Array, radii: Array, link_radius: float) -> Array:
    """Table 2 for the whole arm: True where any link meets any ball, shape (...)."""
    if len(radii) == 0:
        return np.zeros(points.shape[:-2], dtype=bool)
    start, end = arm_segments(points)
    hits = segment_hits_ball(start, end, centers, radii + link_radius)
    return np.any(hits, axis=(-2, -1))


def pair_clearance(points: Array, centers: Array, radii: Array, link_radius: float) -> Array:
    """Signed clearance of each link capsule from each ball surface, m, shape (..., 3, m).

    Negative where the capsule penetrates the ball (the Table 2 verdict "collision").
    """
    start, end = arm_segments(points)
    return segment_ball_distance(start, end, centers) - radii - link_radius


def arm_clearance(points: Array, centers: Array, radii: Array, link_radius: float) -> Array:
    """Signed clearance: smallest distance from the link capsules to the ball surfaces, m.

    Negative when a capsule penetrates a ball.  ``inf`` when there are no balls.
    """
    if len(radii) == 0:
        return np.full(points.shape[:-2], np.inf)
    return np.min(pair_clearance(points, centers, radii, link_radius), axis=(-2, -1))
