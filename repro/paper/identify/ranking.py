"""What every rule of Sec. 4.3 step (7) ranks at one lattice state, for many readings and
targets at once: the neighbours as every reading sees them (:class:`Nodes`), one field's
repulsion there (:class:`Local`), the targets' attraction (:class:`Towards`, the virtual
target's draws: :func:`vt_targets`), every rule's keys (:func:`keys_for`) and the choice
(:func:`choose`).

The keys, their rounding and the order of operations are those of the planner's compiled
ranking (:func:`repro.kernels.step.rank_neighbours`, :func:`repro.kernels.field.force`,
:func:`~repro.kernels.field.potential`), so the choices are the planner's; the virtual
target is :func:`repro.planners.improved.virtual_target.virtual_target`'s, its point path
traced once and each draw's arc length picked on it.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...kernels.field import point_path
from ...kernels.geometry import neighbour_points
from ...kernels.step import within
from ...planners.lattice_walk import Setup
from ...planners.neighbours import CURRENT, OFFSETS, neighbours_of
from ...planners.params import PlannerParams
from ...robot.kinematics import wrist_centre
from . import jacobian
from .space import Overrides, jacobian_of, params_of

Array = npt.NDArray[np.float64]
Bools = npt.NDArray[np.bool_]
Node = tuple[int, int, int]


@dataclass(frozen=True)
class Neighbourhood:
    """One lattice state's 27 neighbours as every reading sees them: the joints ``T`` (3,)
    and end ``x`` (3,) there, the neighbours' arm points ``pts`` (27, 4, 3), which are
    ``valid`` (within the limits, out of collision) and which are ``ok`` (valid and their
    motion from T free, or staying), their control points ``ctrl`` (27, 3, 3: elbow, upper
    arm's and forearm's midpoints) and the arm points' Jacobians ``J`` (4, 3, 3) at T."""

    T: Array
    x: Array
    pts: Array
    valid: Bools
    ok: Bools
    ctrl: Array
    J: Array


class Nodes:
    """The :class:`Neighbourhood` of every lattice state asked for, computed once (they
    depend on the world, the link radius and lambda only)."""

    def __init__(self, st: Setup) -> None:
        self.search, self.robot = st.search, st.robot
        self.step = float(st.params.step)
        self._nb = neighbours_of(self.step)
        self._cache: dict[Node, Neighbourhood] = {}

    def __call__(self, node: Node) -> Neighbourhood:
        if node not in self._cache:
            self._cache[node] = self._make(node)
        return self._cache[node]

    def _make(self, node: Node) -> Neighbourhood:
        search, checker = self.search, self.search.checker
        T = self.step * np.asarray(node, dtype=float)
        pts = np.empty((len(OFFSETS), 4, 3))
        neighbour_points(T, self._nb.trig, checker.geometry.arm.consts, pts)
        cand = T + self._nb.offsets
        valid = ~checker.in_collision(cand, pts)
        within(T, self._nb.offsets, search.lower, search.upper, valid)
        ok = valid.copy()
        for i in np.flatnonzero(valid):
            if i != CURRENT:
                ok[i] = checker.free(T, cand[i], pts[CURRENT], pts[i])
        elbow = pts[:, 2]
        ctrl = np.stack([elbow, 0.5 * (pts[:, 1] + elbow), 0.5 * (elbow + pts[:, 3])], axis=1)
        q = np.zeros(6)
        q[:3] = T
        x = np.asarray(wrist_centre(q, self.robot), dtype=float)
        J = jacobian.arm_jacobians(T, self.robot)
        return Neighbourhood(T, x, pts, valid, ok, ctrl, J)


@functools.lru_cache(maxsize=4096)
def cached_params(over: Overrides) -> PlannerParams:
    """:func:`.space.params_of`, remembered (the parts of a reading recur across fields)."""
    return params_of(over)


def _contributions(X: Array, f) -> tuple[Array, Array]:
    """Each repelling ball's term of Eq. (16)'s force (m, n, 3) and of the potential's
    U_rep (m, n) at the points X (n, 3), in the kernels' operations and order
    (:func:`repro.kernels.field.force`, :func:`~repro.kernels.field.potential`)."""
    m = len(f.radii)
    F = np.zeros((m, len(X), 3))
    U = np.zeros((m, len(X)))
    for j in range(m):
        d = X - f.centers[j]
        dist = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
        rho = np.maximum(np.abs(dist - f.radii[j]), 1e-12)
        inside = rho <= f.rho0[j]
        mag = f.eta * (1.0 / rho - 1.0 / f.rho0[j]) / (rho * rho) / np.maximum(dist, 1e-12)
        F[j] = np.where(inside, mag, 0.0)[:, None] * d
        dd = 1.0 / rho - 1.0 / f.rho0[j]
        U[j] = np.where(inside, 0.5 * f.eta * dd * dd, 0.0)
    return F, U


class Local:
    """One field at one :class:`Neighbourhood`: what no target changes (the balls' terms
    at the neighbours' ends and at the current end, the control points' own keys, and the
    repulsion at the current configuration's control points)."""

    def __init__(self, nb: Neighbourhood, f) -> None:
        self.nb, self.f = nb, f
        n = len(OFFSETS)
        self.X = np.ascontiguousarray(nb.pts[:, 3])
        P = np.concatenate([self.X, nb.x[None, :], nb.ctrl.transpose(1, 0, 2).reshape(-1, 3)])
        F, U = _contributions(P, f)  # one pass over every point of the node
        self.F_end, self.U_end, self.F_now = F[:, :n], U[:, :n], F[:, n]
        Fc = np.zeros((3 * n, 3))
        Uc = np.zeros(3 * n)
        for j in range(len(F)):  # each control point is its own target: only the balls' terms
            Fc += F[j, n + 1 :]
            Uc += U[j, n + 1 :]
        self._Fc, self._Uc = Fc.reshape(3, n, 3), Uc.reshape(3, n)
        self.R_ctrl = self._Fc[:, CURRENT]
        """The repulsion at the current configuration's control points (3, 3)."""
        self._ctrl: dict[str, Array] = {}

    def control(self, code: str) -> Array:
        """The control points' keys (3, 27) under rule ``code`` (each point its own target,
        so only its repulsion counts: :func:`repro.kernels.step.control_key`)."""
        if code not in self._ctrl:
            self._ctrl[code] = _point_keys(code, self._Fc, self._Uc)
        return self._ctrl[code]


def _point_keys(code: str, F: Array, U: Array) -> Array:
    """|F|^2, the potential, F_x + F_y + F_z or its absolute value (the kernels'
    ``point_key``) from the forces F (..., 3) and potentials U (...)."""
    return U if code == "potential" else _force_keys(code, F)


def _force_keys(code: str, F: Array) -> Array:
    """:func:`_point_keys` for the rules that rank by the force."""
    s = F[..., 0] + F[..., 1] + F[..., 2]
    if code == "scalar_sum":
        return s
    if code == "scalar_abs":
        return np.abs(s)
    return F[..., 0] * F[..., 0] + F[..., 1] * F[..., 1] + F[..., 2] * F[..., 2]


class Towards:
    """A :class:`Local` towards targets G (n, 3): the forces and potentials the rules rank
    by, each computed once, when first asked for."""

    def __init__(self, loc: Local, G: Array) -> None:
        self.loc, self.G = loc, np.asarray(G, dtype=float).reshape(-1, 3)
        self._F: Array | None = None
        self._U: Array | None = None
        self._now: Array | None = None

    def F(self) -> Array:
        """Eq. (16) at each neighbour's end towards each target (n, 27, 3)."""
        if self._F is None:
            loc = self.loc
            F = loc.f.k_att * (self.G[:, None, :] - loc.X[None, :, :])
            for j in range(len(loc.F_end)):
                F += loc.F_end[j][None]
            self._F = F
        return self._F

    def U(self) -> Array:
        """U_att + sum U_rep at each neighbour's end (n, 27)."""
        if self._U is None:
            loc = self.loc
            e = loc.X[None, :, :] - self.G[:, None, :]
            U = (
                0.5
                * loc.f.k_att
                * (e[..., 0] * e[..., 0] + e[..., 1] * e[..., 1] + e[..., 2] * e[..., 2])
            )
            for j in range(len(loc.U_end)):
                U += loc.U_end[j][None]
            self._U = U
        return self._U

    def now(self) -> Array:
        """Eq. (16) at the current end towards each target (n, 3)."""
        if self._now is None:
            loc = self.loc
            F = loc.f.k_att * (self.G - loc.nb.x[None, :])
            for j in range(len(loc.F_now)):
                F += loc.F_now[j][None]
            self._now = F
        return self._now


@dataclass(frozen=True)
class Rule:
    """Step (7)'s rule of a reading: ``code`` (a planner selection, or ``jacobian``), the Eq.
    (17) step ``l``, where the force acts (``at``), and the Jacobian rule (``jac``)."""

    code: str
    l: float = 0.0
    at: str = "wrist"
    jac: str = ""

    @staticmethod
    def of(over: Overrides) -> Rule:
        jac = jacobian_of(over)
        if jac is not None:
            return Rule("jacobian", 0.0, jac[1], jac[0])
        p = cached_params(over)
        if p.selection == "eq17":
            return Rule("eq17", float(p.eq17_step))
        return Rule(p.selection, 0.0, p.force_at)


def keys_for(rules: list[Rule], tw: Towards) -> Array:
    """The raw keys (R, n, 27) of each of ``rules`` towards ``tw``'s n targets (smaller
    preferred), each intermediate computed once for all of them."""
    loc = tw.loc
    out = np.empty((len(rules), len(tw.G), len(OFFSETS)))
    eq = [i for i, r in enumerate(rules) if r.code == "eq17"]
    if eq:  # Eq. (17)'s point for every l at once
        F = tw.now()
        norm = np.sqrt(F[:, 0] * F[:, 0] + F[:, 1] * F[:, 1] + F[:, 2] * F[:, 2])
        big = norm > 1e-12
        l = np.array([rules[i].l for i in eq])[:, None, None]
        x = loc.nb.x
        t = x[None, None, :] + l * F[None] / np.where(big, norm, 1.0)[None, :, None]
        t = np.where(big[None, :, None], t, x[None, None, :])
        d = loc.X[None, None, :, :] - t[:, :, None, :]
        out[eq] = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
    base: dict[str, Array] = {}
    for i, r in enumerate(rules):
        if r.code == "eq17":
            continue
        if r.code == "jacobian":
            tau = jacobian.torque(tw.now(), loc.nb.J, r.at, loc.R_ctrl)
            out[i] = jacobian.keys(r.jac, tau)
            continue
        if r.code not in base:
            base[r.code] = tw.U() if r.code == "potential" else _force_keys(r.code, tw.F())
        key = base[r.code]
        if r.at != "wrist":
            ctrl = loc.control(r.code)
            key = key + ctrl[0][None]
            if r.at == "links":
                key = key + ctrl[1][None]
                key = key + ctrl[2][None]
        out[i] = key
    return out


def choose(nb: Neighbourhood, key: Array) -> npt.NDArray[np.intp]:
    """The chosen neighbour per rule and target (R, n), -1 where none is valid: the keys
    (R, n, 27) rounded as the planner's ranking rounds them (scaled over the valid
    neighbours), the first ``ok`` one in that order (ties to the lower index)."""
    shape = key.shape[:-1]
    if not nb.ok.any():
        return np.full(shape, -1, dtype=np.intp)
    rk = jacobian.rounded(key.reshape(-1, key.shape[-1]), nb.valid)
    if not np.isfinite(rk[:, nb.ok]).all():
        raise FloatingPointError("identify: a key that is not finite (the planner sorts it last)")
    masked = np.where(nb.ok[None, :], rk, np.inf)
    return np.argmin(masked, axis=1).reshape(shape)


def vt_targets(loc: Local, goal: Array, p: PlannerParams, u: Array) -> Array:
    """The virtual target of Sec. 4.2.1 for each uniform draw ``u`` (k,) at the local end:
    :func:`repro.planners.improved.virtual_target.virtual_target` with its point path
    traced once and its arc-length point (:func:`repro.kernels.field.arc_point`) in numpy,
    the same operations in the same order (k, 3)."""
    limit = max(p.vt_threshold, p.vt_range_max)
    step = p.vt_point_step
    pts, n, reached = point_path(loc.nb.x, goal, loc.f.arrays, step, limit + step, p.vt_max_points)
    s = p.vt_range_min + (p.vt_range_max - p.vt_range_min) * np.asarray(u, dtype=float)
    length, point = arc_points(pts[:n], s)
    if reached:
        to_goal = (length <= p.vt_threshold) | (s >= length)
        point = np.where(to_goal[:, None], goal[None, :], point)
    return point


def arc_points(path: Array, s: Array) -> tuple[float, Array]:
    """The polyline's length and its points at arc lengths min(s, length) (k, 3): the
    compiled :func:`~repro.kernels.field.arc_point` for many s at once."""
    d = np.diff(path, axis=0)
    seg = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
    ends = np.cumsum(seg)  # the loop's acc + seg, in order
    length = float(ends[-1]) if len(ends) else 0.0
    target = np.minimum(s, length)
    out = np.repeat(path[-1][None, :], len(s), axis=0)
    if not len(seg):
        return length, out
    reach = (ends[None, :] >= target[:, None]) & (seg[None, :] > 0)
    has = reach.any(axis=1)
    i = np.argmax(reach, axis=1)
    before = np.concatenate([[0.0], ends[:-1]])
    t = (target - before[i]) / np.where(has, seg[i], 1.0)
    pt = path[i] + t[:, None] * d[i]
    return length, np.where(has[:, None], pt, out)
