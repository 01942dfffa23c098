"""Depth cues for pictures of balls and paths: which points of a curve a ball hides from a
viewer far away (an orthographic view), and the curve cut into its seen and hidden runs, so
a path that passes behind a ball is drawn as passing behind it, not through it."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
import numpy.typing as npt

from ..world.obstacles import Ball

Array = npt.NDArray[np.float64]


def towards_viewer(elev: float, azim: float) -> Array:
    """The unit vector towards the viewer of a Matplotlib 3-D view ``view_init(elev,
    azim)`` (deg), in data coordinates (axes at equal scale)."""
    e, a = np.radians(elev), np.radians(azim)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def hidden(points: npt.ArrayLike, balls: Sequence[Ball], towards: npt.ArrayLike) -> np.ndarray:
    """Whether a ball lies between each of ``points`` (n, 3), m, and a viewer far away in
    the direction ``towards`` (a point inside a ball counts as hidden); shape (n,)."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    d = np.asarray(towards, dtype=float)
    d = d / np.linalg.norm(d)
    out = np.zeros(len(pts), dtype=bool)
    for b in balls:
        w = pts - np.asarray(b.center, dtype=float)
        half = w @ d
        disc = half**2 - (np.einsum("ij,ij->i", w, w) - b.radius**2)
        out |= (disc > 0) & (-half + np.sqrt(np.maximum(disc, 0.0)) > 0)
    return out


def runs(points: npt.ArrayLike, mask: np.ndarray) -> Iterator[tuple[bool, Array]]:
    """The polyline ``points`` (n, 3) cut where ``mask`` changes: (masked, run) pairs whose
    runs share their end points, so drawn one after another they join up."""
    pts = np.asarray(points, dtype=float)
    if len(pts) == 0:
        return
    start = 0
    for i in range(1, len(pts) + 1):
        if i == len(pts) or mask[i] != mask[start]:
            yield bool(mask[start]), pts[start : min(i + 1, len(pts))]
            start = i


def densify(points: npt.ArrayLike, spacing: float = 0.01) -> Array:
    """The polyline ``points`` (n, 3) with points added so that none are more than
    ``spacing`` (m) apart (its corners kept)."""
    pts = np.asarray(points, dtype=float)
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        out.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.concatenate(out)
