"""The extreme-point jump-out of Sec. 4.2.4, all of it.

When the chosen end position repeats one passed before (Sec. 4.3 step 9), the arm is at an
extreme point (a local minimum of the field).  The jump-out then

1. moves the arm by BQGA's small displacement (:mod:`.bqga`): the best
   (lambda_1, lambda_2, lambda_3) in a box of +-``bqga_box`` about the current joints whose
   configuration is within the limits and out of collision, minimising |F| at its end point,
   executed as one step whose motion is validated (when no such move is found, the arm
   stays); with ``bqga_quantum`` > 0 the displacements are rounded to whole multiples of
   it (the lattice moves of Sec. 5.2's two jump-outs) before they are evaluated or tried;
2. grows a workspace RRT (:mod:`repro.planners.rrt`) from the (new) end point, whose
   chosen node X_ggg directs the next action only (sg = 1 in the flow chart of Fig. 1).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...kernels.jump import BQGA, bqga_fitness, bqga_jump, bqga_points, force_norms
from ...robot.kinematics import wrist_centre
from ..lattice_walk import Setup
from ..neighbours import ChainSearch, NeighbourSearch
from ..params import PlannerParams
from ..rrt import Tree, workspace_tree
from .bqga import bqga_minimise

Array = npt.NDArray[np.float64]

FUSED_BQGA = True
"""Whether BQGA runs fused where the world offers its compiled balls: its fitness as one
kernel and, for the continuous displacement, the whole move (draws, generations, ranking
and motion tries) as one more, :func:`~repro.kernels.jump.bqga_jump` (False: the kernels
one by one through the checker, the reference; the tests compare the two)."""

BQGA_MOTION_TRIES = 25
"""How many of BQGA's best solutions are tried, best first, for a collision-free motion."""


@dataclass(frozen=True)
class JumpOut:
    """What one jump-out does: the BQGA move (joints (3,), or None when the arm stays), the
    end point x (3,) it starts the RRT from, and the RRT whose chosen node is the next
    step's target X_ggg."""

    q: Array | None
    x: Array
    tree: Tree

    @property
    def target(self) -> Array:
        """X_ggg, m, shape (3,)."""
        return self.tree.target


def jump_out(st: Setup, T: Array, Xg: Array, x_now: Array) -> JumpOut:
    """Sec. 4.2.4 from joints T (end point ``x_now``) trapped while heading for ``Xg``."""
    q, x = bqga_step(st.search, T, Xg, st.params, st.rng)
    x = x_now if x is None else x
    return JumpOut(q, x, workspace_tree(st, x))


def bqga_settings(params: PlannerParams) -> BQGA:
    """BQGA's settings from the planner's parameters, as :func:`bqga_jump` takes them."""
    return BQGA(
        float(params.bqga_box),
        int(params.bqga_population),
        int(params.bqga_generations),
        float(params.bqga_rotation),
        float(params.bqga_mutation),
        BQGA_MOTION_TRIES,
    )


def bqga_move(
    search: NeighbourSearch, T: Array, Xg: Array, params: PlannerParams, rng: np.random.Generator
) -> Array | None:
    """BQGA's small displacement from T: the best (lambda_1, lambda_2, lambda_3) in the box
    whose end is out of collision, minimising |F| there.  Returns new joints or None."""
    return bqga_step(search, T, Xg, params, rng)[0]


def bqga_step(
    search: NeighbourSearch | ChainSearch,
    T: Array,
    Xg: Array,
    params: PlannerParams,
    rng: np.random.Generator,
) -> tuple[Array | None, Array | None]:
    """:func:`bqga_move` and the end point (3,) of its move (None, None when the arm stays):
    the whole move in one kernel (:func:`~repro.kernels.jump.bqga_jump`) where the world
    offers its compiled balls and the displacement is continuous."""
    if isinstance(search, ChainSearch):
        return _chain_move(search, T, Xg, params, rng)
    c = search.checker
    if c.compiled is not None and FUSED_BQGA and params.bqga_quantum == 0:
        f, settings = search.field.arrays, bqga_settings(params)
        found, q, x = bqga_jump(T, Xg, settings, rng, c.geometry, c.compiled, f, c.memo, c.counts)
        return (q, x) if found else (None, None)
    q = _reference_move(search, T, Xg, params, rng)
    return q, None if q is None else wrist_centre(q, search.robot)


def _reference_move(
    search: NeighbourSearch, T: Array, Xg: Array, params: PlannerParams, rng: np.random.Generator
) -> Array | None:
    """:func:`bqga_move` through :func:`~.bqga.bqga_minimise` (its fitness one kernel per
    generation, or the kernels one by one through the checker: the reference)."""
    field_ = search.field.arrays
    consts = search.checker.geometry.arm.consts
    lo = np.maximum(T - params.bqga_box, search.lower) - T
    hi = np.minimum(T + params.bqga_box, search.upper) - T
    quantum = params.bqga_quantum

    compiled = search.checker.compiled

    def fitness(lam: Array) -> Array:
        """|F| at the end of each displaced configuration (inf where it leaves the limits
        or collides); compiled limits, kinematics and forces, the world's verdicts (in one
        kernel, :func:`~repro.kernels.jump.bqga_fitness`, where the world offers its
        compiled balls)."""
        if quantum > 0:
            lam = quantised(lam, quantum)
        if compiled is not None and FUSED_BQGA:
            lower, upper, counts = search.lower, search.upper, search.checker.counts
            moved_only = quantum > 0
            return bqga_fitness(
                T, lam, lower, upper, consts, 1e-12, moved_only, compiled, field_, Xg, counts
            )
        fit = np.full(len(lam), np.inf)
        ok, pts = bqga_points(T, lam, search.lower, search.upper, consts, 1e-12)
        if quantum > 0:
            ok &= np.any(lam != 0.0, axis=1)  # a zero displacement does not jump out
        if not ok.any():
            return fit
        idx = np.flatnonzero(ok)
        free = ~search.checker.in_collision(T + lam[idx], pts[idx])
        if free.any():
            ends = np.ascontiguousarray(pts[idx[free], 3])
            fit[idx[free]] = force_norms(ends, Xg, field_)
        return fit

    res = bqga_minimise(
        fitness,
        lo,
        hi,
        params.bqga_population,
        params.bqga_generations,
        params.bqga_rotation,
        params.bqga_mutation,
        rng,
    )
    if quantum > 0:
        return _lattice_move(search, T, res.solutions, res.fitness, quantum)
    for lam, fit in zip(res.solutions[:BQGA_MOTION_TRIES], res.fitness, strict=False):
        if not np.isfinite(fit):
            break
        q = T + lam
        if search.checker.free(T, q):
            return q
    return None


def quantised(lam: Array, quantum: float) -> Array:
    """BQGA's displacements (n, 3) rounded to whole multiples of ``quantum``, rad."""
    return np.round(lam / quantum) * quantum + 0.0  # + 0.0: no negative zeros


def _lattice_move(
    search: NeighbourSearch, T: Array, solutions: Array, fitness: Array, quantum: float
) -> Array | None:
    """The first of BQGA's best solutions, rounded to multiples of ``quantum``, whose motion
    from T is free (:func:`_first_free`; a zero displacement has no finite fitness here)."""
    rounded = quantised(solutions, quantum)
    lam = _first_free(rounded, fitness, lambda d: search.checker.free(T, T + d))
    return None if lam is None else T + lam


def _first_free(solutions: Array, fitness: Array, free: Callable[[Array], bool]) -> Array | None:
    """The first of BQGA's best ``solutions`` (displacements, best first) whose move is
    ``free``: the distinct non-zero ones of finite fitness, at most
    :data:`BQGA_MOTION_TRIES` tried (rounded solutions repeat; each is tried once)."""
    tried: set[bytes] = set()
    for lam, fit in zip(solutions, fitness, strict=True):
        if not np.isfinite(fit) or len(tried) >= BQGA_MOTION_TRIES:
            break
        key = lam.tobytes()
        if key in tried or not np.any(lam):
            continue
        tried.add(key)
        if free(lam):
            return lam
    return None


def _chain_move(
    search: ChainSearch, T: Array, Xg: Array, params: PlannerParams, rng: np.random.Generator
) -> tuple[Array | None, Array | None]:
    """:func:`bqga_step` on another arm: the displacement of the lattice joints in the box
    minimising |F| at the control point (:meth:`~repro.planners.neighbours.ChainSearch.
    bqga_fitness`), then BQGA's best distinct non-zero solutions tried, best first, for a
    free motion (at most :data:`BQGA_MOTION_TRIES`); the move and its control point, or
    (None, None) when the arm stays."""
    p = params
    lo = np.maximum(T - p.bqga_box, search.lower) - T
    hi = np.minimum(T + p.bqga_box, search.upper) - T

    def fitness(lam: Array) -> Array:
        if p.bqga_quantum > 0:
            lam = quantised(lam, p.bqga_quantum)
        return search.bqga_fitness(T, Xg, lam)

    res = bqga_minimise(
        fitness,
        lo,
        hi,
        p.bqga_population,
        p.bqga_generations,
        p.bqga_rotation,
        p.bqga_mutation,
        rng,
    )
    sols = res.solutions if p.bqga_quantum == 0 else quantised(res.solutions, p.bqga_quantum)
    q = search.full(T)
    lam = _first_free(sols, res.fitness, lambda d: search.checker.free(q, search.full(T + d)))
    return (None, None) if lam is None else (T + lam, search.point_of(T + lam))
