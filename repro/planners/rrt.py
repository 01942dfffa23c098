"""Workspace RRT of Sec. 4.2.4 (refs. 5, 15, 16): grow a tree of end-point positions.

Both of the paper's planners grow it: the improved one in its jump-out (X_ggg, Sec. 4.2.4)
and the commonly used method of Sec. 5.3 for its virtual target (:func:`workspace_tree`).

(1) start at the current end point q_start with separation distance Delta l; (2) sample
q_rand in the arm's workspace (uniform in the ball of its reach); (3) extend the nearest
node by at most Delta l towards it; (4) keep q_new only if the segment q_near -> q_new
misses every ball inflated by the link radius (Table 2 test); (5) after the iteration
budget, the node at the end of the tree's best path is the virtual target X_ggg.  The paper
does not say which path; we take the path to the node nearest the final goal X_g0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kernels.jump import grow_tree as compiled_grow_tree
from ..world.collision import segment_hits_ball
from .lattice_walk import Setup

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Tree:
    """Nodes (k, 3) m, parent indices (k,) (-1 for the root), and the chosen node index."""

    nodes: Array
    parents: npt.NDArray[np.intp]
    chosen: int

    @property
    def target(self) -> Array:
        """X_ggg, the chosen node."""
        return self.nodes[self.chosen]

    def path(self) -> Array:
        """Root to the chosen node, shape (p, 3)."""
        idx, out = self.chosen, []
        while idx >= 0:
            out.append(self.nodes[idx])
            idx = int(self.parents[idx])
        return np.array(out[::-1])


def sample_workspace(rng: np.random.Generator, reach: float, n: int) -> Array:
    """n points uniform in the ball of radius ``reach`` about the base origin, (n, 3)."""
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return v * (reach * rng.random(n) ** (1.0 / 3.0))[:, None]


def grow_tree(
    start: Array,
    goal: Array,
    centers: Array,
    inflated_radii: Array,
    reach: float,
    step: float,
    iterations: int,
    rng: np.random.Generator,
) -> Tree:
    """Grow the tree for ``iterations`` samples and choose the node nearest ``goal``.

    The growth runs compiled (:func:`repro.kernels.jump.grow_tree`); :func:`grow_tree_reference`
    is the numpy reference it is tested against."""
    samples = sample_workspace(rng, reach, iterations)  # step (2), drawn up front
    nodes, parents, k = compiled_grow_tree(
        np.asarray(start, dtype=float), samples, centers, inflated_radii, step
    )
    nodes, parents = nodes[:k], parents[:k]
    dg = nodes - goal
    chosen = int(np.argmin(np.einsum("nk,nk->n", dg, dg)))
    return Tree(nodes, parents, chosen)


def grow_tree_reference(
    start: Array,
    samples: Array,
    centers: Array,
    inflated_radii: Array,
    step: float,
) -> tuple[Array, npt.NDArray[np.intp]]:
    """Steps (1), (3) and (4) in numpy for the drawn samples: (nodes, parents)."""
    nodes = np.empty((len(samples) + 1, 3))
    parents = np.full(len(samples) + 1, -1, dtype=np.intp)
    nodes[0] = start
    k = 1
    for q_rand in samples:
        d = nodes[:k] - q_rand
        near = int(np.argmin((d * d).sum(axis=1)))
        vec = q_rand - nodes[near]
        dist = float(np.linalg.norm(vec))
        q_new = q_rand if dist < step else nodes[near] + step * vec / dist
        if (
            len(inflated_radii)
            and segment_hits_ball(nodes[near], q_new, centers, inflated_radii).any()
        ):
            continue  # step (4): round off q_new
        nodes[k] = q_new
        parents[k] = near
        k += 1
    return nodes[:k], parents[:k]


def workspace_tree(st: Setup, x: Array) -> Tree:
    """The workspace RRT of Sec. 4.2.4 from end point x towards the goal X_g0, with the
    walk's parameters, balls and rng, its samples in the ball of the control point's reach
    about joint 1 (the PUMA560's base origin; another arm's ``st.origin``)."""
    p, o = st.params, st.origin
    grow = (st.reach, p.rrt_step, p.rrt_iterations, st.rng)
    if not o.any():
        return grow_tree(x, st.goal, st.centers, st.inflated, *grow)
    tree = grow_tree(x - o, st.goal - o, st.centers - o, st.inflated, *grow)
    return Tree(tree.nodes + o, tree.parents, tree.chosen)
