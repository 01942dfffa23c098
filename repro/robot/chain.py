"""Any serial arm as data, the PUMA560 among them: the chain of revolute joints, its
forward kinematics and its collision model.

The PUMA560 is Table 1's modified DH rows read as a chain (:mod:`.model`, through
:mod:`.dh`), which keeps its rows (:attr:`Chain.dh`) for the closed forms of Table 1's
structure (:mod:`.kinematics`, :mod:`.ik`) and has Table 2's link capsules as its
collision model (:attr:`Chain.collision`), checked by its own world and checker.  An arm
of the field's benchmarks (MotionBenchMaker's UR5 and Panda, a KUKA iiwa) is read here
from its URDF: the joints from the root link to a tip link, each a fixed ``origin`` transform from
its parent link's frame, an axis and limits; fixed joints fold into the next origin.  Its
collision model is spheres: those of a spherized URDF (one ``<sphere>`` per
``<collision>``, in its link's frame), as VAMP and MotionBenchMaker use them, and spheres
covering its cylinders, capsules and boxes (:mod:`.covering`); no element is dropped (a
link with a mesh only is refused).  An arm whose URDF has no collision element at all gets
spheres along the segments between its joint origins (:func:`segment_spheres`).

Forward kinematics is numpy, batched; a test holds it to PyBullet's on the same URDF.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..kernels.chain import ChainArrays
from .covering import cover, mesh_only

Array = npt.NDArray[np.float64]


def transform(xyz: npt.ArrayLike = (0, 0, 0), rpy: npt.ArrayLike = (0, 0, 0)) -> Array:
    """The 4x4 homogeneous transform of a URDF ``origin``: translation ``xyz`` (m) and
    fixed-axis roll, pitch, yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    out = np.eye(4)
    out[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    out[:3, 3] = np.asarray(xyz, dtype=float)
    return out


def _rotation(axis: Array, q: Array) -> Array:
    """Rotations (n, 4, 4) by the angles ``q`` (n,) about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    c, s = np.cos(q), np.sin(q)
    t = 1.0 - c
    out = np.zeros((len(q), 4, 4))
    out[:, 0, 0], out[:, 0, 1], out[:, 0, 2] = t * x * x + c, t * x * y - s * z, t * x * z + s * y
    out[:, 1, 0], out[:, 1, 1], out[:, 1, 2] = t * x * y + s * z, t * y * y + c, t * y * z - s * x
    out[:, 2, 0], out[:, 2, 1], out[:, 2, 2] = t * x * z - s * y, t * y * z + s * x, t * z * z + c
    out[:, 3, 3] = 1.0
    return out


@dataclass(frozen=True)
class DHLink:
    """One modified (Craig) DH row, as Table 1's: alpha_{i-1} [rad], a_{i-1} [m], d_i [m],
    the joint's range [rad]."""

    alpha: float
    a: float
    d: float
    lower: float
    upper: float


@dataclass(frozen=True, eq=False)
class ChainJoint:
    """A revolute joint of the chain: its ``name``, the transform from the previous moving
    frame (its parent link's, fixed joints folded in) to its own frame at zero angle
    (``origin``, 4x4), its unit ``axis`` in its own frame and its limits (rad); ``link``
    the link it moves."""

    name: str
    link: str
    origin: Array
    axis: Array
    lower: float
    upper: float


@dataclass(frozen=True, eq=False)
class Sphere:
    """A collision sphere: its centre in the frame of link ``frame`` (0 the base, k the
    link after joint k), m, its radius, m, and the URDF link it models (``link``; "" for
    a DH table's or a segment's sphere)."""

    frame: int
    center: Array
    radius: float
    link: str = ""


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial arm read from a URDF: its ``base`` transform (the world to the root
    link), the revolute ``joints`` from the root to the ``tip`` link, the fixed transform
    from the last joint's frame to the tip (``tip_offset``), and its collision
    ``spheres``."""

    name: str
    base: Array
    joints: tuple[ChainJoint, ...]
    tip: str
    tip_offset: Array
    spheres: tuple[Sphere, ...]
    links: tuple[str, ...]
    """The frames' link names: the root, then each joint's link."""
    self_pairs: tuple[tuple[int, int], ...] = ()
    """The pairs of spheres (indices, i < j) checked against each other for
    self-collision (:mod:`.srdf`); none: self-collision is not checked."""
    self_rule: str = "not checked"
    """Which pairs of the arm's own links are checked, in words (:mod:`.srdf`)."""
    named_states: tuple[tuple[str, tuple[float, ...]], ...] = ()
    """The SRDF's named configurations (MoveIt's group states: "home", "ready", ...)."""
    dh: tuple[DHLink, ...] = ()
    """The modified DH rows the arm was read from, without theta offsets (Table 1's for
    the PUMA560), which the closed forms of Table 1's structure read; none for an arm of a
    URDF or of another table."""
    collision: str = "spheres"
    """The collision model: ``"spheres"`` (:attr:`spheres`, checked by
    :class:`~repro.world.arm_world.ArmWorld`) or ``"capsules"`` (the PUMA560's Table 2 link
    capsules about its arm points, of the planners' ``link_radius``, checked by its worlds,
    :mod:`repro.world`)."""

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def shoulder(self) -> Array:
        """Where joint 1 sits in the world, m (3,): the PUMA560's base origin, about which
        the paper's planners place their invisible obstacle and workspace samples."""
        return (self.base @ self.joints[0].origin)[:3, 3].copy()

    @functools.cached_property
    def reach(self) -> float:
        """The wrist centre's greatest distance from the base origin, m, in the closed form
        of Table 1's structure: the shoulder offset d2 is perpendicular to the plane of the
        upper arm and forearm, so it is sqrt(d2^2 + (a2 + |(a3, d4)|)^2).  (Another arm's
        control point: :func:`repro.planners.neighbours.control_reach`.)"""
        if len(self.dh) < 4:
            raise ValueError(f"{self.name}: the closed-form reach needs Table 1's DH rows")
        l2, l3, l4 = self.dh[1], self.dh[2], self.dh[3]
        return float(np.hypot(l2.d, l3.a + np.hypot(l4.a, l4.d)))

    @property
    def lower(self) -> Array:
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> Array:
        return np.array([j.upper for j in self.joints])

    def frames(self, q: npt.ArrayLike) -> Array:
        """The world frames (n, dof + 1, 4, 4) of the root link and of each joint's link
        at the configurations ``q`` (n, dof) rad (a single (dof,) gives (dof + 1, 4, 4))."""
        qa = np.asarray(q, dtype=float)
        single = qa.ndim == 1
        qb = np.atleast_2d(qa)
        if qb.shape[1] != self.dof:
            raise ValueError(
                f"{self.name}: a configuration has {self.dof} joints, not {qb.shape[1]}"
            )
        out = np.empty((len(qb), self.dof + 1, 4, 4))
        out[:, 0] = self.base
        current = np.broadcast_to(self.base, (len(qb), 4, 4))
        for k, joint in enumerate(self.joints):
            current = current @ joint.origin @ _rotation(joint.axis, qb[:, k])
            out[:, k + 1] = current
        return out[0] if single else out

    def tip_frame(self, q: npt.ArrayLike) -> Array:
        """The tip link's world frame (n, 4, 4) (or (4, 4) for one configuration)."""
        return self.frames(q)[..., -1, :, :] @ self.tip_offset

    def control_point(self, q: npt.ArrayLike, k: int) -> Array:
        """The point the paper's lattice of joints 1..``k`` steers, at ``q`` (n, 3) m (or
        (3,)): the tip of the chain those joints move, the origin of link k + 1's frame
        (the first point only they move), and for k = dof the tip itself."""
        if k >= self.dof:
            return self.tip_frame(q)[..., :3, 3]
        return self.frames(q)[..., k + 1, :3, 3]

    def sphere_centres(self, q: npt.ArrayLike) -> Array:
        """The collision spheres' world centres (n, m, 3), m (or (m, 3))."""
        f = self.frames(q)
        idx = np.array([s.frame for s in self.spheres], dtype=int)
        local = np.array([[*s.center, 1.0] for s in self.spheres])  # (m, 4)
        return np.einsum("...mij,mj->...mi", f[..., idx, :, :], local)[..., :3]

    @property
    def radii(self) -> Array:
        return np.array([s.radius for s in self.spheres])

    def lever_arms(self) -> Array:
        """Bounds L (m, dof) on each sphere centre's distance from each joint's axis, m:
        joint k's axis passes through the origin of link k's frame, so a centre in the
        frame of link f >= k lies at most the lengths of the fixed origins from link k to
        link f, plus its offset in link f, from it (the triangle inequality); joints after
        f do not move it (0)."""
        steps = [float(np.linalg.norm(j.origin[:3, 3])) for j in self.joints]
        out = np.zeros((len(self.spheres), self.dof))
        for s, sphere in enumerate(self.spheres):
            for k in range(sphere.frame):  # joint k (0-based) moves links k + 1 ...
                out[s, k] = sum(steps[k + 1 : sphere.frame]) + float(
                    np.linalg.norm(sphere.center)
                )
        return out

    @property
    def self_collision_text(self) -> str:
        """The arm's self-collision rule in one phrase, with its count of sphere pairs."""
        return f"self-collision {self.self_rule} ({len(self.self_pairs)} sphere pairs)"

    def sphere_link(self, s: int) -> str:
        """The link sphere ``s`` models: its URDF link, else its frame's link."""
        return self.spheres[s].link or self.links[self.spheres[s].frame]

    def pair_arms(self) -> Array:
        """Bounds (p, dof) on how fast each self-collision pair's distance changes, m/rad:
        the distance between two spheres depends only on the joints between their links,
        which move the distal sphere about them (its :meth:`lever_arms` for those joints,
        0 for the joints below both, which move the pair rigidly)."""
        levers = self.lever_arms()
        out = np.zeros((len(self.self_pairs), self.dof))
        for t, (i, j) in enumerate(self.self_pairs):
            near, far = sorted((i, j), key=lambda s: self.spheres[s].frame)
            lo = self.spheres[near].frame
            out[t, lo:] = levers[far, lo:]
        return out

    def bounds(self) -> Array:
        """Every clearance's rate bound (m + p, dof), m/rad: the spheres' against the world
        (:meth:`lever_arms`), then the self-collision pairs' (:meth:`pair_arms`); the rows
        of the clearances the motion test adds up."""
        return np.vstack([self.lever_arms(), self.pair_arms()])

    def self_clearances(self, centres: Array) -> Array:
        """Each self-collision pair's clearance (n, p) from the spheres' world centres
        (n, m, 3): their distance less both radii, m."""
        if not self.self_pairs:
            return np.zeros((len(centres), 0))
        i, j = np.array(self.self_pairs).T
        gap = np.linalg.norm(centres[:, i] - centres[:, j], axis=-1)
        return gap - self.radii[i] - self.radii[j]

    def arrays(self) -> ChainArrays:
        """The arm as the compiled kernels take it (:class:`~repro.kernels.chain.
        ChainArrays`)."""
        c = np.ascontiguousarray
        return ChainArrays(
            c(self.base, dtype=float),
            c(np.array([j.origin for j in self.joints]), dtype=float),
            c(np.array([j.axis for j in self.joints]), dtype=float),
            np.array([s.frame for s in self.spheres], dtype=np.int64),
            c(np.array([s.center for s in self.spheres]).reshape(-1, 3), dtype=float),
            c(self.radii, dtype=float),
            c(self.bounds(), dtype=float),
            c(self.lower, dtype=float),
            c(self.upper, dtype=float),
            np.array(self.self_pairs, dtype=np.int64).reshape(-1, 2),
        )

    def clearance(self, q: npt.ArrayLike, centers: npt.ArrayLike, radii: npt.ArrayLike) -> Array:
        """The smallest gap (n,) between the arm's spheres and the balls (``centers``
        (b, 3), ``radii`` (b,)), m; negative where they overlap (inf with no balls)."""
        c = np.asarray(centers, dtype=float).reshape(-1, 3)
        r = np.asarray(radii, dtype=float).reshape(-1)
        pts = self.sphere_centres(np.atleast_2d(q))  # (n, m, 3)
        if not len(r):
            return np.full(len(pts), np.inf)
        d = np.linalg.norm(pts[:, :, None, :] - c[None, None], axis=-1)
        gap = d - self.radii[None, :, None] - r[None, None, :]
        return gap.min(axis=(1, 2))


def _floats(text: str | None, n: int, default: float = 0.0) -> Array:
    if text is None:
        return np.full(n, default)
    values = [float(v) for v in text.split()]
    if len(values) != n:
        raise ValueError(f"expected {n} numbers, got {text!r}")
    return np.array(values)


def _origin(element: ET.Element | None) -> Array:
    if element is None:
        return np.eye(4)
    return transform(_floats(element.get("xyz"), 3), _floats(element.get("rpy"), 3))


def read_chain(
    path: str | Path, tip: str | None = None, name: str | None = None, meshes_ok: bool = False
) -> Chain:
    """:func:`_read_chain`, a number that is not one (an origin's, a limit's) named in one
    line with the file."""
    try:
        return _read_chain(Path(path), tip, name, meshes_ok)
    except ValueError as exc:
        raise ReproError(f"{path}: {exc}") from None


def read_xml(path: Path, limit: int, kind: str, whose: str) -> ET.Element:
    """The root of the XML file ``path`` (a URDF, an SRDF), refused in one line naming
    the file when it is larger than ``limit`` bytes (not ``whose``) or cannot be read as
    ``kind``."""
    try:
        if path.stat().st_size > limit:
            raise ReproError(f"{path}: larger than {limit >> 20} MB; not {whose}")
        return ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ReproError(f"{path}: cannot read it as {kind}: {exc}") from None


def _read_chain(path: Path, tip: str | None, name: str | None, meshes_ok: bool) -> Chain:
    """The chain of revolute joints of the URDF ``path`` from its root link to ``tip`` (a
    link name; default the end of the longest chain of revolute joints, a tool link fixed
    to its last link included), with the
    collision elements of the chain's links as its spheres (:mod:`.covering`: spheres
    exactly, cylinders, capsules and boxes covered; a link whose only geometry is a mesh
    refused unless ``meshes_ok``, for an arm whose model is given otherwise, the iiwa's).
    Continuous joints have
    limits of -pi..pi; a prismatic or floating joint on the chain is refused, as is a URDF
    that is not a tree.  :class:`ReproError` names the file and the problem."""
    path = Path(path)
    root = read_xml(path, MAX_URDF_BYTES, "a URDF", "an arm's URDF")
    links = {link.get("name"): link for link in root.iter("link")}
    parent_of: dict[str, ET.Element] = {}
    for joint in root.iter("joint"):
        called = joint.get("name")
        ends = [joint.find(tag) for tag in ("parent", "child")]
        if any(e is None or e.get("link") is None for e in ends) or joint.get("type") is None:
            raise ReproError(
                f"{path}: joint {called!r} needs a type, a <parent link=...> and a "
                "<child link=...>"
            )
        for e in ends:
            if e.get("link") not in links:
                raise ReproError(
                    f"{path}: joint {called!r} names link {e.get('link')!r}, which the URDF "
                    "does not declare"
                )
        child = ends[1].get("link")
        if child in parent_of:
            raise ReproError(f"{path}: link {child!r} has two parents; a URDF is a tree")
        parent_of[child] = joint
    _refuse_cycles(path, links, parent_of)
    roots = [n for n in links if n not in parent_of]
    if len(roots) != 1:
        raise ReproError(f"{path}: {len(roots)} root links ({', '.join(roots)}); give one tree")
    end = tip or _deepest(links, parent_of)
    if end not in links:
        raise ReproError(f"{path}: no link {end!r}; give one of {', '.join(links)}")
    chain: list[ET.Element] = []
    link = end
    while link in parent_of:
        chain.append(parent_of[link])
        link = parent_of[link].find("parent").get("link")
    chain.reverse()
    joints, names = [], [roots[0]]
    pending = np.eye(4)  # fixed transforms since the last revolute joint
    for joint in chain:
        kind = joint.get("type")
        origin = _origin(joint.find("origin"))
        child = joint.find("child").get("link")
        if kind == "fixed":
            pending = pending @ origin
            continue
        if kind not in ("revolute", "continuous"):
            raise ReproError(f"{path}: joint {joint.get('name')!r} is {kind}; only revolute arms")
        axis_el = joint.find("axis")
        axis = _floats(None if axis_el is None else axis_el.get("xyz"), 3, 0.0)
        if not np.any(axis):
            axis = np.array([1.0, 0.0, 0.0])
        limit = joint.find("limit")
        if kind == "continuous" or limit is None:
            lo, hi = -math.pi, math.pi
        else:
            try:
                lo, hi = float(limit.get("lower", -math.pi)), float(limit.get("upper", math.pi))
            except ValueError as exc:
                raise ReproError(f"{path}: joint {joint.get('name')!r}'s limit: {exc}") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ReproError(
                f"{path}: joint {joint.get('name')!r}: its limits [{lo}, {hi}] rad must be "
                "finite, lower below upper"
            )
        if not np.all(np.isfinite(origin)) or not np.all(np.isfinite(axis)):
            raise ReproError(f"{path}: joint {joint.get('name')!r}: a non-finite origin or axis")
        unit = axis / np.linalg.norm(axis)
        joints.append(ChainJoint(joint.get("name"), child, pending @ origin, unit, lo, hi))
        pending = np.eye(4)
        names.append(child)
    if not joints:
        raise ReproError(f"{path}: no revolute joint from {roots[0]!r} to {end!r}; not an arm")
    moving = {j.link: k + 1 for k, j in enumerate(joints)}
    spheres = []
    for link_name in links:
        k, offset = _attached(link_name, parent_of, moving)
        covered, meshes = [], 0
        for col in links[link_name].iter("collision"):
            geometry = col.find("geometry")
            if geometry is None or len(geometry) != 1:
                raise ReproError(
                    f"{path}: link {link_name!r}: a <collision> needs one element in its "
                    "<geometry>"
                )
            local = offset @ _origin(col.find("origin"))
            c = cover(path, link_name, geometry[0], local)
            if c is None:
                meshes += 1
            else:
                covered.append(c)
        if meshes and not covered and not meshes_ok:
            raise mesh_only(path, link_name)
        for c in covered:
            pairs = zip(c.centres, c.radii, strict=True)
            spheres += [Sphere(k, centre.copy(), float(r), link_name) for centre, r in pairs]
            if len(spheres) > MAX_SPHERES:
                raise ReproError(f"{path}: more than {MAX_SPHERES} collision spheres")
    return Chain(
        name or root.get("name") or path.stem,
        np.eye(4),
        tuple(joints),
        end,
        pending,
        tuple(spheres),
        tuple(names),
    )


MAX_URDF_BYTES = 16 << 20
"""The largest URDF read (an arm's is tens of kilobytes)."""
MAX_SPHERES = 10_000
"""The most collision spheres an arm may have (the motion test's buffers grow with them)."""


def _refuse_cycles(path: Path, links: dict, parent_of: dict[str, ET.Element]) -> None:
    """Refuse a URDF whose joints close a cycle (no walk up from a link may meet itself)."""
    done: set[str] = set()
    for start in links:
        seen: set[str] = set()
        link = start
        while link in parent_of and link not in done:
            if link in seen:
                raise ReproError(f"{path}: the joints close a cycle through link {link!r}; "
                                 "a URDF is a tree")
            seen.add(link)
            link = parent_of[link].find("parent").get("link")
        done |= seen


def _attached(
    link: str, parent_of: dict[str, ET.Element], moving: dict[str, int]
) -> tuple[int, Array]:
    """The moving frame ``link`` is rigidly attached to (0 the root, k the link of chain
    joint k) and its transform from it: up the tree through fixed joints, and through
    joints off the chain (a gripper's fingers) taken at zero."""
    offset = np.eye(4)
    while link not in moving and link in parent_of:
        joint = parent_of[link]
        offset = _origin(joint.find("origin")) @ offset
        link = joint.find("parent").get("link")
    return moving.get(link, 0), offset


def _deepest(links: dict[str, ET.Element], parent_of: dict[str, ET.Element]) -> str:
    """The link with the most moving joints above it and, among those, the most joints
    (a tool link fixed to the last one: its tip; the first such in the file)."""

    def depth(link: str) -> tuple[int, int]:
        moving = every = 0
        while link in parent_of:
            moving += parent_of[link].get("type") != "fixed"
            every += 1
            link = parent_of[link].find("parent").get("link")
        return moving, every

    return max(links, key=depth)


def segment_spheres(chain: Chain, radius: float, spacing: float) -> tuple[Sphere, ...]:
    """Spheres of ``radius`` (m) at most ``spacing`` (m) apart along the segment from each
    joint's origin to the next's, in the first one's link frame: a collision model for an
    arm without a spherized URDF (conservative where its links are thinner than
    ``radius``, not where they are thicker)."""
    out = []
    for k in range(chain.dof):
        start = np.zeros(3)
        end = chain.joints[k + 1].origin[:3, 3] if k + 1 < chain.dof else chain.tip_offset[:3, 3]
        n = max(1, math.ceil(np.linalg.norm(end - start) / spacing))
        for t in np.linspace(0.0, 1.0, n + 1):
            out.append(Sphere(k + 1, start + t * (end - start), radius))
    return tuple(out)
