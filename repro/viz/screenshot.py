"""What PyBullet's GUI window shows, as a picture (``repro show --gui --screenshot``): the
scene rendered by OpenGL from the window's camera, with the window's debug lines drawn
over it where nothing in the scene is nearer, as the window draws them (PyBullet's camera
images leave debug lines out), and above it a caption band: what was planned (scenario,
planner, seed, reached or failed) and the replay's status line when it was taken.  The
window and the picture both carry a floor grid and the base frame's axes
(:func:`floor_and_axes`) for scale and direction."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..world.bullet import BulletWorld

Array = npt.NDArray[np.float64]

LINE_WIDTH = 3.0
"""A debug line's width, px."""
DEPTH_SLACK = 0.005
"""How far behind the scene's surface a line's point may lie and still be drawn, m."""


@dataclass(frozen=True)
class Line:
    """A debug line: the polyline ``points`` (n, 3), m, in ``colour`` (RGB, 0 to 1),
    ``width`` px."""

    points: Array
    colour: tuple[float, float, float]
    width: float = LINE_WIDTH


def _pixels(points: Array, view: Array, proj: Array, w: int, h: int) -> tuple[Array, Array]:
    """Where ``points`` (n, 3) fall in a w x h image (column, row from the top; (n, 2)) and
    their distance in front of the camera, m (n,)."""
    eye = np.c_[points, np.ones(len(points))] @ view.T
    clip = eye @ proj.T
    ndc = clip[:, :2] / clip[:, 3:4]
    return np.c_[(ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * h], -eye[:, 2]


def draw_line(
    image: npt.NDArray[np.uint8], depth: Array, view: Array, proj: Array, line: Line
) -> None:
    """Draw ``line`` into ``image`` (h, w, 3), in place, where the scene's depth buffer
    ``depth`` (h, w; OpenGL's, 0 near to 1 far) shows nothing nearer; ``view`` and ``proj``
    are the camera's view and projection matrices (4, 4) that rendered both."""
    h, w = depth.shape
    pts = np.asarray(line.points, dtype=float)
    px, _ = _pixels(pts, view, proj, w, h)
    dense = [pts[:1]]
    for i in range(len(pts) - 1):  # samples at most half a pixel apart on the screen
        k = int(np.clip(np.ceil(2 * np.linalg.norm(px[i + 1] - px[i])), 1, 4 * (w + h)))
        t = np.arange(1, k + 1)[:, None] / k
        dense.append(pts[i] + t * (pts[i + 1] - pts[i]))
    px, dist = _pixels(np.concatenate(dense), view, proj, w, h)
    col, row = np.floor(px[:, 0]).astype(int), np.floor(px[:, 1]).astype(int)
    inside = (dist > 0) & (col >= 0) & (col < w) & (row >= 0) & (row < h)
    col, row, dist = col[inside], row[inside], dist[inside]
    ndc = 2 * depth[row, col] - 1
    scene = proj[2, 3] / (ndc + proj[2, 2])  # the distance of what the pixel shows, m
    seen = dist <= scene + DEPTH_SLACK
    col, row = col[seen], row[seen]
    r = line.width / 2
    colour = np.round(255 * np.asarray(line.colour)).astype(np.uint8)
    for dy in range(-int(r), int(r) + 1):
        for dx in range(-int(r), int(r) + 1):
            if dx * dx + dy * dy <= r * r:
                y, x = row + dy, col + dx
                ok = (x >= 0) & (x < w) & (y >= 0) & (y < h)
                image[y[ok], x[ok]] = colour


GRID_STEP = 0.25
"""The floor grid's spacing, m (doubled until a wide scene needs at most
:data:`MAX_GRID_LINES` lines a direction)."""
MAX_GRID_LINES = 40
GRID_COLOUR = (0.5, 0.5, 0.55)
AXIS_LENGTH = 0.2
"""The base frame's axes drawn, m: x red, y green, z blue."""
AXES = (
    ((1.0, 0.0, 0.0), (0.85, 0.1, 0.1)),
    ((0.0, 1.0, 0.0), (0.1, 0.6, 0.1)),
    ((0.0, 0.0, 1.0), (0.1, 0.25, 0.85)),
)


def floor_and_axes(points: npt.ArrayLike, floor: float) -> list[Line]:
    """A floor grid at height ``floor`` (m) under the x-y extent of ``points`` (n, 3), its
    lines :data:`GRID_STEP` apart (or a multiple of it) on multiples of it, and the base
    frame's axes from the origin (:data:`AXIS_LENGTH`)."""
    xy = np.asarray(points, dtype=float).reshape(-1, 3)[:, :2]
    step = GRID_STEP
    while (xy.max(axis=0) - xy.min(axis=0)).max() / step > MAX_GRID_LINES - 3:
        step *= 2  # a scene metres wide: wider squares, never thousands of lines
    lo = np.floor(xy.min(axis=0) / step - 1) * step
    hi = np.ceil(xy.max(axis=0) / step + 1) * step
    out = []
    for x in np.arange(lo[0], hi[0] + step / 2, step):
        out.append(Line(np.array([[x, lo[1], floor], [x, hi[1], floor]]), GRID_COLOUR, 1.0))
    for y in np.arange(lo[1], hi[1] + step / 2, step):
        out.append(Line(np.array([[lo[0], y, floor], [hi[0], y, floor]]), GRID_COLOUR, 1.0))
    for axis, colour in AXES:
        out.append(Line(np.array([[0.0, 0.0, 0.0], AXIS_LENGTH * np.array(axis)]), colour, 2.0))
    return out


CAPTION_SIZE = 14
"""The caption's font size, px."""
CAPTION_ROW = 19
"""A caption line's height, px."""


def captioned(image: npt.NDArray[np.uint8], lines: Sequence[str]) -> npt.NDArray[np.uint8]:
    """``image`` (h, w, 3) under a white band holding ``lines`` of text, dark on white."""
    from PIL import Image, ImageDraw, ImageFont

    band = CAPTION_ROW * len(lines) + 8
    h, w = image.shape[:2]
    out = Image.new("RGB", (w, h + band), "white")
    out.paste(Image.fromarray(image), (0, band))
    draw = ImageDraw.Draw(out)
    font = ImageFont.load_default(size=CAPTION_SIZE)
    for i, text in enumerate(lines):
        draw.text((8, 4 + CAPTION_ROW * i), text, fill=(30, 30, 40), font=font)
    return np.asarray(out)


def screenshot(world: BulletWorld, lines: Sequence[Line]) -> npt.NDArray[np.uint8]:
    """What the GUI window of ``world`` shows, shape (h, w, 3): the scene rendered by
    OpenGL with the window camera's view and projection, and ``lines`` over it."""
    p, cid = world.pybullet, world.client
    width, height, view, proj = p.getDebugVisualizerCamera(physicsClientId=cid)[:4]
    img = p.getCameraImage(
        width,
        height,
        viewMatrix=view,
        projectionMatrix=proj,
        renderer=p.ER_BULLET_HARDWARE_OPENGL,
        physicsClientId=cid,
    )
    rgb = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3].copy()
    depth = np.reshape(np.asarray(img[3], dtype=float), (height, width))
    v, pr = np.reshape(view, (4, 4)).T, np.reshape(proj, (4, 4)).T  # column-major lists
    for line in lines:
        draw_line(rgb, depth, v, pr, line)
    return rgb
