"""An arm's URDF collision elements as the spheres its checker tests: a ``<sphere>`` exactly,
a ``<cylinder>``, ``<capsule>`` or ``<box>`` by spheres that cover it (every point of the
element lies in one of them), with the bound on how far the covering reaches beyond the
element stated (:class:`Covered`).

* A cylinder of radius r and length l along its frame's z axis: n = ceil(l / (r / 2))
  slices, each covered by the sphere at its centre of radius R = sqrt(r^2 + (l / 2n)^2) (at
  most 1.031 r): the covering lies within R - r of the side and R - l / 2n of each end
  face (its ``excess``, the larger).
* A capsule (a cylinder with hemispherical ends, as some URDFs write ``<capsule>``): its
  cylinder so covered, and a sphere of radius r at each end, exact.
* A box of sides (a, b, c): a grid of cells no side longer than half the shortest side,
  each covered by the sphere about its centre through its corners (radius rho): the
  covering lies within rho minus half the cell's shortest side of the box.

A ``<mesh>`` is no model: a link with a mesh and no primitive is refused in one line (give
the link spheres, e.g. from a spherizing tool such as ``foam`` or ``sphere-tree``; VAMP
ships spherized URDFs of its robots); a mesh beside primitives of the same link is left to
them, as spherized URDFs are written.  Any other geometry is refused.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import ReproError

Array = npt.NDArray[np.float64]

PRIMITIVES = ("sphere", "cylinder", "capsule", "box")
"""The collision geometries modelled."""
MAX_COVERING = 2000
"""The most spheres one element's covering may take (a needle-thin box would take more)."""


@dataclass(frozen=True)
class Covered:
    """One collision element of link ``link`` as spheres: its ``kind``, the spheres
    (centres (n, 3) in the link's frame, m; radii (n,), m) and ``excess``, m: how far the
    covering reaches beyond the element at most (0 for a sphere)."""

    link: str
    kind: str
    centres: Array
    radii: Array
    excess: float


def _number(path: Path, link: str, kind: str, text: str | None, what: str) -> float:
    try:
        x = float(text) if text is not None else math.nan
    except ValueError:
        x = math.nan
    if not (math.isfinite(x) and x > 0):
        raise ReproError(
            f"{path}: link {link!r}: a collision {kind} needs a positive finite {what} "
            f"(got {text!r})"
        )
    return x


def _at(local: Array, points: Array) -> Array:
    """``points`` (n, 3) of an element's frame in its link's frame (``local`` 4x4)."""
    return points @ local[:3, :3].T + local[:3, 3]


def _cylinder(r: float, length: float) -> tuple[Array, Array, float]:
    n = max(1, math.ceil(length / (0.5 * r)))
    half = 0.5 * length / n
    z = -0.5 * length + (2 * np.arange(n) + 1) * half
    radius = math.hypot(r, half)
    centres = np.column_stack([np.zeros(n), np.zeros(n), z])
    return centres, np.full(n, radius), radius - half


def _box(sides: Array) -> tuple[Array, Array, float]:
    counts = np.maximum(1, np.ceil(sides / (0.5 * sides.min()) - 1e-9)).astype(int)
    cell = sides / counts
    axes = [
        -0.5 * s + (np.arange(k) + 0.5) * c for s, k, c in zip(sides, counts, cell, strict=True)
    ]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    radius = 0.5 * float(np.linalg.norm(cell))
    return grid, np.full(len(grid), radius), radius - 0.5 * float(cell.min())


def cover(path: Path, link: str, geometry: ET.Element, local: Array) -> Covered | None:
    """The element ``geometry`` (the child of a ``<geometry>``) of ``link`` at ``local``
    (its origin in the link's frame, 4x4) as spheres; None for a mesh (the caller decides);
    :class:`ReproError` for anything else or a bad size, naming the file and the link."""
    kind = geometry.tag
    if kind == "mesh":
        return None
    if kind not in PRIMITIVES:
        raise ReproError(
            f"{path}: link {link!r}: a collision <{kind}> is not modelled; give "
            f"{', '.join(PRIMITIVES)} or spheres"
        )
    if not np.all(np.isfinite(local)):
        raise ReproError(f"{path}: link {link!r}: a collision {kind} with a non-finite origin")
    if kind == "sphere":
        r = _number(path, link, kind, geometry.get("radius"), "radius")
        return Covered(link, kind, local[:3, 3][None].copy(), np.array([r]), 0.0)
    if kind == "box":
        try:
            sides = np.array([float(v) for v in (geometry.get("size") or "").split()])
        except ValueError:
            sides = np.array([])
        if len(sides) != 3 or not np.all(np.isfinite(sides)) or not np.all(sides > 0):
            raise ReproError(
                f"{path}: link {link!r}: a collision box needs three positive finite sides "
                f"(size {geometry.get('size')!r})"
            )
        centres, radii, excess = _box(sides)
    else:
        r = _number(path, link, kind, geometry.get("radius"), "radius")
        length = _number(path, link, kind, geometry.get("length"), "length")
        centres, radii, excess = _cylinder(r, length)
        if kind == "capsule":
            ends = np.array([[0.0, 0.0, -0.5 * length], [0.0, 0.0, 0.5 * length]])
            centres, radii = np.vstack([centres, ends]), np.concatenate([radii, [r, r]])
    if len(centres) > MAX_COVERING:
        raise ReproError(
            f"{path}: link {link!r}: covering its collision {kind} takes {len(centres)} "
            f"spheres (at most {MAX_COVERING}); give that link spheres"
        )
    return Covered(link, kind, _at(local, centres), radii, excess)


def mesh_only(path: Path, link: str) -> ReproError:
    """The refusal of a link whose only collision geometry is a mesh."""
    return ReproError(
        f"{path}: link {link!r}: its collision geometry is a mesh only, which repro does not "
        "model; give the link spheres, cylinders or boxes (a spherizing tool such as foam "
        "or sphere-tree writes them)"
    )
