"""A finished plan rendered by PyBullet (Figs. 2 and 4 beside their 3-D plots): two camera
views, chosen so that every ball shows, of the coloured balls, the arm solid at the start
and at the end and pale between, the wrist centre's path as a red tube, the goal, and the
closest approach of the arm to a ball with its clearance (:mod:`.approach`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import numpy.typing as npt

from ..world.bullet import BulletWorld
from ..world.obstacles import Ball
from .approach import PlanPicture
from .depth import hidden
from .scene import Camera, add_arm, add_balls, add_sphere, add_tube, rgba
from .style import (
    APPROACH_COLOUR,
    APPROACH_POSE_RGBA,
    GHOST_RGBA,
    GOAL_COLOUR,
    PATH_COLOUR,
    START_POSE_RGBA,
    ball_colour,
)

Array = npt.NDArray[np.float64]

PITCH = -18.0
"""The cameras' tilt, deg (from a little above)."""
YAWS = tuple(range(0, 181, 15))
"""The cameras' candidate yaws, deg: yaw 0 looks along +y, yaw 90 along -x (from the front
of the arm, which reaches to +x), yaw 180 along -y; never from behind the pedestal."""
APART = (60, 120)
"""How far apart the two cameras' yaws are, deg."""
PATH_RADIUS = 0.01
"""The wrist path's tube, m."""


def _plane(cam: Camera) -> tuple[Array, Array, Array]:
    v = cam.view()
    return v[0, :3], v[1, :3], v[2, :3]


def _hidden_share(points: Array, balls: Sequence[Ball], towards: Array) -> float:
    """The share of ``points`` that a ball hides from a viewer far away along ``towards``."""
    return float(hidden(points, balls, towards).mean()) if balls and len(points) else 0.0


def _view_cost(pic: PlanPicture, cam: Camera) -> float:
    """How much of what matters a camera cannot see: the overlap of the balls' outlines (a
    share of the smaller ball), the share of the path hidden behind balls, and half the
    share of the drawn arms hidden behind them."""
    right, up, towards = _plane(cam)
    cost = 0.0
    balls = pic.balls
    for i in range(len(balls)):
        for j in range(i + 1, len(balls)):
            d = np.asarray(balls[i].center) - np.asarray(balls[j].center)
            gap = np.hypot(d @ right, d @ up)
            r_i, r_j = balls[i].radius, balls[j].radius
            cost += max(0.0, r_i + r_j - gap) / min(r_i, r_j)
    cost += _hidden_share(pic.path, balls, towards)
    return cost + 0.5 * _hidden_share(pic.arm_samples(), balls, towards)


def cameras(pic: PlanPicture, width: int, height: int) -> tuple[Camera, Camera]:
    """Two cameras :data:`APART` that show the balls apart and the path and the arms
    unhidden (the least :func:`_view_cost` over :data:`YAWS`, with the closest approach's
    gap seen across, not along, in at least one), each framing the whole scene."""
    gap = None if pic.approach is None else pic.approach.on_ball - pic.approach.on_link
    cams = {y: Camera((0.0, 0.0, 0.0), 3.0, y, PITCH, width, height) for y in YAWS}
    cost = {y: _view_cost(pic, c) for y, c in cams.items()}
    best, pair = np.inf, (YAWS[0], YAWS[0] + 90)
    for a in YAWS:
        for b in YAWS:
            if not APART[0] <= b - a <= APART[1]:
                continue
            total = cost[a] + cost[b] + 1e-3 * abs(a + b - 180) / 180  # ties: face the front
            if gap is not None and np.linalg.norm(gap) > 0:
                unit = gap / np.linalg.norm(gap)
                total += 0.5 * min(abs(cams[y].towards() @ unit) for y in (a, b))
            if total < best - 1e-12:
                best, pair = total, (a, b)
    pts = pic.extent_points()
    return cams[pair[0]].framing(pts), cams[pair[1]].framing(pts)


def build_scene(world: BulletWorld, pic: PlanPicture, arms: bool = True) -> None:
    """Add the picture's balls, goal, closest approach and (``arms``) its path and poses to
    ``world`` (opened without balls): the start pose solid slate, the end pose in the arm's
    own colours (the world's arm), the others pale grey, and the link that passes closest
    at its closest approach pale pink (unless a drawn pose is there)."""
    rec = pic.record
    add_balls(world, pic.balls)
    add_sphere(world, pic.goal, 0.022, rgba(GOAL_COLOUR))
    ap = pic.approach
    if ap is not None:
        add_tube(world, [ap.on_link, ap.on_ball], 0.004, rgba(APPROACH_COLOUR))
        for x in (ap.on_link, ap.on_ball):
            add_sphere(world, x, 0.009, rgba(APPROACH_COLOUR))
    if not arms:
        return
    add_tube(world, pic.path, PATH_RADIUS, rgba(PATH_COLOUR))
    if pic.states_marked:
        for x in rec.end_points:
            add_sphere(world, x, 1.6 * PATH_RADIUS, rgba(PATH_COLOUR))
    world.set_joints(pic.pose(pic.poses[-1]))
    if len(pic.poses) > 1:
        add_arm(world, pic.pose(pic.poses[0]), START_POSE_RGBA)
    for s in pic.poses[1:-1]:
        add_arm(world, pic.pose(s), GHOST_RGBA)
    if pic.approach_pose:
        add_arm(world, ap.q, APPROACH_POSE_RGBA, links=[ap.link])


def supersampled(world: BulletWorld, cam: Camera, factor: int = 2) -> npt.NDArray[np.uint8]:
    """The camera's image rendered ``factor`` times larger and averaged down: smooth edges
    (the TinyRenderer does not antialias)."""
    big = replace(cam, width=cam.width * factor, height=cam.height * factor)
    img = big.image(world).astype(np.float64)
    img = img.reshape(cam.height, factor, cam.width, factor, 3).mean(axis=(1, 3))
    return np.round(img).astype(np.uint8)


class Labels:
    """Places labels on a rendered image where it is empty: each label goes to the
    candidate spot around its anchor with the least of the scene and of the labels placed
    before under it (then the nearest).  Sizes are in image pixels; ``scale`` is the pixels
    of one typographic point (the image as the figure shows it)."""

    def __init__(self, image: npt.NDArray[np.uint8], scale: float = 2.0) -> None:
        busy = (image.min(axis=2) < 240).astype(np.float64)
        self.sum = np.pad(busy.cumsum(axis=0).cumsum(axis=1), ((1, 0), (1, 0)))
        self.height, self.width = busy.shape
        self.scale = scale
        self.taken: list[tuple[float, float, float, float]] = []

    def _busy(self, x0: float, y0: float, x1: float, y1: float) -> float:
        a, b = int(max(0, y0)), int(min(self.height, y1))
        c, d = int(max(0, x0)), int(min(self.width, x1))
        if a >= b or c >= d:
            return 0.0
        s = self.sum
        return float(s[b, d] - s[a, d] - s[b, c] + s[a, c]) / ((y1 - y0) * (x1 - x0))

    def place(self, anchor, text: str, fontsize: float, near: float = 0.0) -> np.ndarray:
        """The centre of ``text``'s box, px, at least ``near`` px from ``anchor``."""
        lines = text.split("\n")
        w = (0.62 * fontsize * max(map(len, lines)) + 6) * self.scale
        h = (1.35 * fontsize * len(lines) + 4) * self.scale
        best, spot = np.inf, np.asarray(anchor, dtype=float)
        for r in (near, near + 25, near + 55, near + 90, near + 130, near + 180, near + 240):
            for ang in np.radians(np.arange(0, 360, 22.5) + 90):
                c = np.asarray(anchor, dtype=float) + r * np.array([np.cos(ang), -np.sin(ang)])
                box = (c[0] - w / 2, c[1] - h / 2, c[0] + w / 2, c[1] + h / 2)
                if box[0] < 0 or box[1] < 0 or box[2] > self.width or box[3] > self.height:
                    continue
                cost = 3 * self._busy(*box) + 5 * sum(_overlap(box, t) for t in self.taken)
                cost += r / 400
                if cost < best - 1e-9:
                    best, spot = cost, c
                if r == 0:
                    break
        self.taken.append((spot[0] - w / 2, spot[1] - h / 2, spot[0] + w / 2, spot[1] + h / 2))
        return spot


def _overlap(a, b) -> float:
    """The share of box ``a`` that box ``b`` covers (boxes as x0, y0, x1, y1)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(0.0, w) * max(0.0, h) / ((a[2] - a[0]) * (a[3] - a[1]))


def view_name(cam: Camera) -> str:
    """Where a camera looks from, as Matplotlib's 3-D views say it: the azimuth of the
    camera about z from +x (deg) and its elevation above the x-y plane."""
    return f"azimuth {cam.yaw - 90:.0f}°, elevation {-cam.pitch:.0f}°"


def label_scene(ax, pic: PlanPicture, cam: Camera, image, fontsize: float = 8) -> None:
    """Name the balls, the start, the goal and the closest approach where ``image`` (the
    camera's render, shown on ``ax``) is empty, and draw the base frame's axis directions
    in its lower left corner."""
    halo = {"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.85, "lw": 0}
    view = cam.view()
    spots = Labels(image, scale=cam.width / (5.2 * 72))
    o = np.array([0.07 * cam.width, 0.9 * cam.height])
    spots.taken.append((0, o[1] - 0.1 * cam.width, o[0] + 0.1 * cam.width, cam.height))
    for name, e in zip("xyz", np.eye(3), strict=True):
        d = np.array([view[0, :3] @ e, -(view[1, :3] @ e)]) * 0.06 * cam.width
        ax.annotate("", o + d, xytext=o, arrowprops={"arrowstyle": "-|>", "color": "0.3", "lw": 1})
        ax.text(*(o + 1.3 * d), name, ha="center", va="center", fontsize=fontsize, color="0.3")
    labels = []
    ap = pic.approach
    if ap is not None:
        mid = 0.5 * (ap.on_link + ap.on_ball)
        labels.append((f"closest: {1e3 * ap.clearance:.0f} mm", mid, APPROACH_COLOUR, 45, True))
    for i, b in enumerate(pic.balls):
        top = np.asarray(b.center) + b.radius * view[1, :3]
        labels.append((f"ball {i + 1}, r = {b.radius:.2f} m", top, ball_colour(i), 14, True))
    labels.append(("start", pic.record.end_points[0], "k", 20, True))
    labels.append(("goal", pic.goal, GOAL_COLOUR, 20, True))
    for text, point, colour, near, line in labels:
        (anchor,) = cam.project([point])
        at = spots.place(anchor, text, fontsize, near)
        arrow = {"arrowstyle": "-", "color": colour, "lw": 0.9, "shrinkA": 0, "shrinkB": 2}
        ax.annotate(
            text,
            anchor,
            xytext=at,
            textcoords="data",
            ha="center",
            va="center",
            fontsize=fontsize,
            color=colour,
            fontweight="bold",
            bbox=halo,
            arrowprops=arrow if line else None,
        )
