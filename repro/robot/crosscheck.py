"""Table 1's PUMA560 checked against an independent model: ``puma560_robot.urdf`` of the
Robotics Toolbox for Python's data package (``rtb-data`` 2.0.0, MIT licence,
https://pypi.org/project/rtb-data/2.0.0/), shipped unchanged in ``urdf/rtb-puma560/`` with
its source (``SOURCE.md``, with the file's SHA-256) and licence.

The two models count their joint angles from different zeros and put their base frames in
different places, so :func:`fit_rtb_puma` fits, by least squares
(``scipy.optimize.least_squares``) over random configurations inside both models' joint
limits, a map q'_i = s_i q_i + o_i from our angles to theirs (s_i = +-1) and

* for the arm (joints 1-3), a rigid base transform (their world from our base frame at
  the shoulder) carrying our elbow (frame 3's origin, :func:`.kinematics.arm_points`) and
  wrist centre (frame 4's) onto theirs: the origins of ``link4`` (on axes 3 and 4) and of
  ``link6`` (where axes 4, 5 and 6 meet), which only joints 1-3 move;
* for the wrist (joints 4-6), constant rotations at both ends carrying our frame 6, seen
  from the frame joint 4 turns in, onto their ``link7`` seen from theirs;
* for the arm again with Table 1's a2, d2 and d4 free (a3 held: with o3 free the points
  fix only sqrt(a3^2 + d4^2)), to show which constants the residual comes from.

Every sign combination is tried, from the best of a grid of offsets in quarter turns.
Signs are taken with the joint axes pointing the same way: the base rotation starts at
the identity (both models' axis 1 points up) and the wrist's first rotation at the one
carrying our axis 4 onto theirs; of equally good fits (a spherical wrist reaches each
orientation twice) the one with the smaller offsets is kept.  Offsets are wrapped to
(-pi, pi].  :func:`measured_constants` reads the link constants off both models' axes.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares

from .arms import URDF_DIR
from .chain import Chain, read_chain
from .kinematics import arm_points, link_frames
from .model import A2, D2, D4, PUMA560, table1_arm

Array = npt.NDArray[np.float64]
RTB_PUMA = URDF_DIR / "rtb-puma560" / "puma560_robot.urdf"
"""The independent model: ``rtbdata/xacro/unimation_puma560_description/urdf/``
``puma560_robot.urdf`` of ``rtb-data`` 2.0.0 (https://pypi.org/project/rtb-data/)."""
ELBOW, WRIST = 3, 5
"""Indices in :meth:`.chain.Chain.frames` of their elbow (``link4``) and wrist (``link6``)."""
_QUARTERS = tuple(itertools.product(np.arange(4) * np.pi / 2, repeat=3))
_LM = {"method": "lm", "xtol": 1e-12, "ftol": 1e-12}  # the refinements: tight
_SIGNS = tuple(np.array(s) for s in itertools.product((1, -1), repeat=3))


@dataclass(frozen=True)
class Constant:
    """A link constant, m: Table 1's, the URDF's (both read off the joint axes by
    :func:`measured_constants`) and, where the second arm fit frees it, the fitted one."""

    name: str
    ours: float
    theirs: float
    fitted: float | None = None


@dataclass(frozen=True)
class JointRange:
    """Joint ``joint``'s range, rad: Table 1's, the URDF's, ours in their angles and the
    share of ours whose mapped angle lies inside theirs (up to whole turns)."""

    joint: int
    ours: tuple[float, float]
    theirs: tuple[float, float]
    mapped: tuple[float, float]
    share: float


@dataclass(frozen=True, eq=False)
class CrossCheck:
    """What :func:`fit_rtb_puma` found over ``n`` configurations inside both models' limits:
    the map (``signs``, ``offsets`` rad), ``base`` (4x4, their world from our base frame),
    ``wrist_in``/``wrist_out`` (3x3 rotations of the wrist fit), distances (median, max),
    m, angles (median, max), rad, the constants and the joint ranges."""

    n: int
    seed: int
    signs: tuple[int, ...]
    offsets: tuple[float, ...]
    base: Array
    wrist_in: Array
    wrist_out: Array
    elbow: tuple[float, float]
    wrist: tuple[float, float]
    axis4: tuple[float, float]
    orientation: tuple[float, float]
    fitted_elbow: tuple[float, float]
    fitted_wrist: tuple[float, float]
    constants: tuple[Constant, ...]
    ranges: tuple[JointRange, ...]


def _rx(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _wrap(a: npt.ArrayLike) -> Array:
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi)


def _angle(R: Array) -> Array:
    """Rotation angles of the rotations R (..., 3, 3), rad."""
    return np.arccos(np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0))


def _stats(x: Array) -> tuple[float, float]:
    return float(np.median(x)), float(np.max(x))


def rtb_chain() -> Chain:
    """The URDF's chain of six revolute joints, base ``link1`` to tip ``link7``."""
    return read_chain(RTB_PUMA, name="rtb-puma560")


def _their_frames(chain: Chain, qp: Array, first: int) -> Array:
    """Their frames with joints ``first``.. set to ``qp`` and the others at 0."""
    full = np.zeros((len(qp), chain.dof))
    full[:, first : first + qp.shape[1]] = qp
    return chain.frames(full)


def _line_distance(p1: Array, u1: Array, p2: Array, u2: Array) -> float:
    n = np.cross(u1, u2)
    if np.linalg.norm(n) < 1e-12:
        return float(np.linalg.norm(np.cross(p2 - p1, u1)))
    return float(abs(np.dot(p2 - p1, n)) / np.linalg.norm(n))


def _foot(p1: Array, u1: Array, p2: Array, u2: Array) -> Array:
    """The point of line 2 nearest line 1 (unit directions, not parallel)."""
    w, b = p2 - p1, float(np.dot(u1, u2))
    return p2 + (b * np.dot(u1, w) - np.dot(u2, w)) / (1 - b * b) * u2


def _constants(p: Array, u: Array, base: Array, wrist: Array, tip: Array) -> list[float]:
    """d1, a2, a3, d2, d4, sqrt(a3^2 + d4^2) and the flange offset of an arm whose joint axes pass
    through p[k] along u[k] at zero angles."""
    return [
        float(np.linalg.norm(p[0] - base)),
        _line_distance(p[1], u[1], p[2], u[2]),
        _line_distance(p[2], u[2], p[3], u[3]),
        float(abs(np.dot(wrist - p[0], u[1]))),
        float(np.linalg.norm(wrist - _foot(p[2], u[2], p[3], u[3]))),
        float(np.linalg.norm(np.cross(wrist - p[2], u[2]))),
        float(np.linalg.norm(tip - wrist)),
    ]


NAMES = (
    "d1, base to shoulder",
    "a2, axis 2 to axis 3",
    "a3, axis 3 to axis 4",
    "d2, shoulder to the forearm's plane along axis 2",
    "d4, along axis 4 to the wrist centre",
    "sqrt(a3^2 + d4^2), axis 3 to the wrist centre",
    "flange, wrist centre to the last frame",
)
"""The rows of :func:`measured_constants`."""


def measured_constants(chain: Chain) -> tuple[list[float], list[float]]:
    """The :data:`NAMES` constants, m, of Table 1's model and of the URDF's, read off each
    model's joint axes at zero angles (distances between axes, feet of common normals)."""
    F = link_frames(np.zeros(6))
    ours = _constants(F[:, :3, 3], F[:, :3, 2], np.zeros(3), F[3, :3, 3], F[5, :3, 3])
    G = chain.frames(np.zeros(chain.dof))
    u = np.array([G[k + 1, :3, :3] @ j.axis for k, j in enumerate(chain.joints)])
    theirs = _constants(G[1:, :3, 3], u, G[0, :3, 3], G[WRIST, :3, 3], G[-1, :3, 3])
    return ours, theirs


def _robot_with(a2: float, d2: float, d4: float) -> Chain:
    L = PUMA560.dh
    links = (L[0], replace(L[1], d=d2), replace(L[2], a=a2), replace(L[3], d=d4), *L[4:])
    return table1_arm(links, "puma560-fit")


def _arm_residual(p: Array, s: Array, q: Array, chain: Chain) -> Array:
    """Our elbow and wrist centre in their world minus theirs, m, flat; p = (o1..o3, tilt
    about x, about y, translation) and, for the second fit, (a2, d2, d4)."""
    R, robot = _rx(p[3]) @ _ry(p[4]), PUMA560 if len(p) == 8 else _robot_with(*p[8:])
    ours = arm_points(q, robot)[:, 2:4] @ R.T + p[5:8]
    return (ours - _their_frames(chain, s * q + p[:3], 0)[:, (ELBOW, WRIST)][..., :3, 3]).ravel()


def _wrist_pair(p: Array, s: Array, ours: Array, q: Array, chain: Chain, C: Array) -> tuple:
    """A ours B and theirs (wrist orientations, (n, 3, 3)); p = (o4..o6, A's tilts about x
    and y, B's about y and x)."""
    A, B = _rx(p[3]) @ _ry(p[4]), _ry(p[5]) @ _rx(p[6])
    return A @ ours @ B, C.T @ _their_frames(chain, s * q + p[:3], 3)[:, -1, :3, :3]


def _wrist_residual(p: Array, s: Array, ours: Array, q: Array, chain: Chain, C: Array) -> Array:
    mine, theirs = _wrist_pair(p, s, ours, q, chain, C)
    return (mine - theirs).ravel()


def _search(residual, rest: Array, args: tuple) -> tuple[Array, Array]:
    """Least squares from the best quarter-turn offsets for each sign combination; the
    lowest cost, ties to the smaller offsets: (signs, parameters)."""
    found = []
    for s in _SIGNS:
        starts = [np.r_[o, rest] for o in _QUARTERS]
        p0 = min(starts, key=lambda p: float(np.sum(residual(p, s, *args) ** 2)))
        fit = least_squares(residual, p0, args=(s, *args), method="lm", max_nfev=100)
        found.append((fit.cost, float(np.abs(_wrap(fit.x[:3])).sum()), s, fit.x))
    least = min(f[0] for f in found)
    tied = [f for f in found if f[0] <= least * (1 + 1e-6) + 1e-12]
    _, _, s, x = min(tied, key=lambda f: f[1])
    return s, x


def _axis4(x: Array, s: Array, q: Array, chain: Chain) -> Array:
    """Angles between our axis 4 (in their world) and theirs, rad, shape (n,)."""
    ours = link_frames(q[:, :3])[:, 3, :3, 2] @ (_rx(x[3]) @ _ry(x[4])).T
    G = _their_frames(chain, s * q[:, :3] + x[:3], 0)
    theirs = G[:, 4, :3, :3] @ chain.joints[3].axis
    return np.arccos(np.clip(np.sum(ours * theirs, axis=1), -1.0, 1.0))


def _ranges(chain: Chain, signs: Array, offsets: Array) -> list[tuple[JointRange, list]]:
    """Each joint's :class:`JointRange` and the pieces of our range inside theirs."""
    out = []
    for j in range(6):
        lo, hi, lo_t, hi_t = PUMA560.lower[j], PUMA560.upper[j], chain.lower[j], chain.upper[j]
        s, o = signs[j], offsets[j]
        pieces = []
        for k in range(-2, 3):
            a, b = sorted(s * (np.array([lo_t, hi_t]) - o - 2 * np.pi * k))
            if min(hi, b) > max(lo, a):
                pieces.append((max(lo, a), min(hi, b)))
        m = sorted(s * np.array([lo, hi]) + o)
        shift = float(_wrap((m[0] + m[1]) / 2)) - (m[0] + m[1]) / 2
        share = sum(b - a for a, b in pieces) / (hi - lo)
        rng = JointRange(j + 1, (lo, hi), (lo_t, hi_t), (m[0] + shift, m[1] + shift), share)
        out.append((rng, pieces))
    return out


def _sample(rng: np.random.Generator, n: int, pieces: list) -> Array:
    """n configurations drawn uniformly from the pieces of each joint's range."""
    q = np.empty((n, len(pieces)))
    for j, joint in enumerate(pieces):
        a, b = np.array(joint).T
        pick = rng.choice(len(a), size=n, p=(b - a) / (b - a).sum())
        q[:, j] = a[pick] + rng.uniform(size=n) * (b - a)[pick]
    return q


def _wrist_args(chain: Chain, q: Array) -> tuple:
    """The fixed arguments of :func:`_wrist_residual`: our frame 6 in the frame joint 4
    turns in (n, 3, 3), their wrist angles' stand-in q (n, 3), the chain, their frame."""
    C_ours = link_frames(np.zeros(6))[3, :3, :3]
    ours = C_ours.T @ link_frames(np.c_[np.zeros((len(q), 3)), q])[:, 5, :3, :3]
    return ours, q, chain, chain.frames(np.zeros(chain.dof))[4, :3, :3]


def _wrist_start(chain: Chain, x_arm: Array) -> Array:
    """A's tilts carrying z onto our axis 4 seen in their frame joint 4 turns in, at a
    pair of corresponding configurations (0 and the arm's offsets); B's at 0."""
    ours = _rx(x_arm[3]) @ _ry(x_arm[4]) @ link_frames(np.zeros(6))[3, :3, 2]
    v = _their_frames(chain, x_arm[None, :3], 0)[0, 4, :3, :3].T @ ours
    return np.array([np.arctan2(-v[1], v[2]), np.arcsin(np.clip(v[0], -1.0, 1.0)), 0.0, 0.0])


def fit_rtb_puma(n: int = 300, seed: int = 0) -> CrossCheck:
    """Fit the map from Table 1's PUMA560 to the URDF's (see the module): searched over n
    configurations inside Table 1's limits, refined and measured over n inside both
    models' (randomness from ``numpy.random.default_rng(seed)`` only)."""
    chain, rng = rtb_chain(), np.random.default_rng(seed)
    q = rng.uniform(PUMA560.lower, PUMA560.upper, (n, 6))
    start = np.r_[0.0, 0.0, chain.frames(np.zeros(chain.dof))[1, :3, 3]]
    s_arm, x_arm = _search(_arm_residual, start, (q[:, :3], chain))
    s_wr, x_wr = _search(_wrist_residual, _wrist_start(chain, x_arm), _wrist_args(chain, q[:, 3:]))
    ranges = _ranges(chain, np.r_[s_arm, s_wr], np.r_[x_arm[:3], x_wr[:3]])
    q = _sample(rng, n, [pieces for _, pieces in ranges])
    arm_args = (s_arm, q[:, :3], chain)
    x_arm = least_squares(_arm_residual, x_arm, args=arm_args, **_LM).x
    wrist_args = (s_wr, *_wrist_args(chain, q[:, 3:]))
    x_wr = least_squares(_wrist_residual, x_wr, args=wrist_args, **_LM).x
    x_c = least_squares(_arm_residual, np.r_[x_arm, A2, D2, D4], args=arm_args, **_LM).x
    d = np.linalg.norm(_arm_residual(x_arm, *arm_args).reshape(n, 2, 3), axis=2)
    d_c = np.linalg.norm(_arm_residual(x_c, *arm_args).reshape(n, 2, 3), axis=2)
    mine, theirs = _wrist_pair(x_wr, *wrist_args)
    signs, offsets = np.r_[s_arm, s_wr], np.r_[x_arm[:3], x_wr[:3]]
    base = np.eye(4)
    base[:3, :3], base[:3, 3] = _rx(x_arm[3]) @ _ry(x_arm[4]), x_arm[5:8]
    a3 = PUMA560.dh[3].a
    fitted = [None, x_c[8], a3, x_c[9], x_c[10], float(np.hypot(a3, x_c[10])), None]
    return CrossCheck(
        n=n,
        seed=seed,
        signs=tuple(int(v) for v in signs),
        offsets=tuple(float(v) for v in _wrap(offsets)),
        base=base,
        wrist_in=_rx(x_wr[3]) @ _ry(x_wr[4]),
        wrist_out=_ry(x_wr[5]) @ _rx(x_wr[6]),
        elbow=_stats(d[:, 0]),
        wrist=_stats(d[:, 1]),
        axis4=_stats(_axis4(x_arm, s_arm, q, chain)),
        orientation=_stats(_angle(np.swapaxes(mine, 1, 2) @ theirs)),
        fitted_elbow=_stats(d_c[:, 0]),
        fitted_wrist=_stats(d_c[:, 1]),
        constants=tuple(
            Constant(name, a, b, None if f is None else float(f))
            for name, a, b, f in zip(NAMES, *measured_constants(chain), fitted, strict=True)
        ),
        ranges=tuple(r for r, _ in _ranges(chain, signs, offsets)),
    )


def _deg(x: float) -> str:
    return f"{round(float(np.rad2deg(x)), 3) + 0.0:.3f}"


def _mm(x: float) -> str:
    return f"{x * 1e3:.3g}"


def crosscheck_markdown(result: CrossCheck) -> str:
    """A Markdown section of ``result``: the map with both models' joint ranges, the base
    transform, the residuals and Table 1's constants against the URDF's."""
    r, b = result, result.base
    rows = [
        f"| {j.joint} | {s:+d} | {_deg(o)} | {_deg(j.ours[0])} to {_deg(j.ours[1])} "
        f"| {_deg(j.theirs[0])} to {_deg(j.theirs[1])} "
        f"| {_deg(j.mapped[0])} to {_deg(j.mapped[1])} | {j.share:.1%} |"
        for j, s, o in zip(r.ranges, r.signs, r.offsets, strict=True)
    ]
    residuals = [
        ("Elbow, mm", r.elbow, _mm),
        ("Wrist centre, mm", r.wrist, _mm),
        ("Angle between the axes 4, deg", r.axis4, _deg),
        ("Wrist orientation (joints 4-6), deg", r.orientation, _deg),
        ("Elbow, a2, d2, d4 fitted, mm", r.fitted_elbow, _mm),
        ("Wrist centre, a2, d2, d4 fitted, mm", r.fitted_wrist, _mm),
    ]
    constants = [
        f"| {c.name} | {c.ours * 1e3:.3f} | {c.theirs * 1e3:.3f} "
        f"| {(c.theirs - c.ours) * 1e3:+.3f} "
        f"| {'' if c.fitted is None else f'{c.fitted * 1e3:.3f}'}{held} |"
        for c, held in zip(r.constants, ["", "", " (held)", "", "", "", ""], strict=True)
    ]
    return "\n".join(
        [
            "## Table 1's PUMA560 against the Robotics Toolbox's URDF",
            "",
            f"Fitted over {r.n} random configurations inside both models' joint limits "
            f"(seed {r.seed}): the URDF's angle of joint i is sign x ours + offset.",
            "",
            "| Joint | Sign | Offset, deg | Table 1's range, deg | The URDF's range, deg "
            "| Table 1's range in the URDF's angles, deg | Share of Table 1's inside |",
            "|---|---|---|---|---|---|---|",
            *rows,
            "",
            f"Base (the URDF's world from our base frame): a rotation by {_deg(_angle(b[:3, :3]))}"
            f" deg and a translation of ({', '.join(f'{v * 1e3:.3f}' for v in b[:3, 3])}) mm. "
            f"The wrist's end rotations: {_deg(_angle(r.wrist_in))} deg before joint 4, "
            f"{_deg(_angle(r.wrist_out))} deg after joint 6.",
            "",
            "| Residual | Median | Max |",
            "|---|---|---|",
            *[f"| {name} | {f(v[0])} | {f(v[1])} |" for name, v, f in residuals],
            "",
            "| Constant | Table 1, mm | URDF, mm | URDF - Table 1, mm | Fitted, mm |",
            "|---|---|---|---|---|",
            *constants,
            "",
            "Fitted: the second arm fit, with a3 held at Table 1's value (the points fix only "
            "sqrt(a3^2 + d4^2); the split goes into joint 3's offset).",
        ]
    )
