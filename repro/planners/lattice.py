"""The paper's own lambda-lattice (Sec. 4.3 step (4)) as a box of nodes, and the dense
per-node arrays a search over it keeps.

Joints 1-3 move by -lambda, 0 or +lambda each from the start, within Table 1's limits: the
nodes are q = q_start[:3] + lambda k, k in Z^3 within the limits, numbered in C order over
the box of their offsets.  :mod:`.lattice_astar` searches it.

Memory: 26 bytes per node of the box of lattice points within the limits (flags 1, g 8,
h 8, parent 1, heap 4, heap slot 4; :mod:`repro.kernels.astar`), 178 x 151 x 151 =
4.06e6 nodes and 106 MB at lambda = 0.01 pi.  The search refuses boxes above
:data:`MAX_NODES`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kernels import lattice as L
from ..robot.chain import Chain
from ..robot.model import PUMA560

Array = npt.NDArray[np.float64]

MAX_NODES = 20_000_000
"""The largest box searched (520 MB at 26 bytes per node)."""
BYTES_PER_NODE = 26


@dataclass(frozen=True)
class Lattice:
    """The lattice q = origin + step * (kmin + i), 0 <= i < shape, of joints 1-3."""

    origin: Array
    step: float
    kmin: npt.NDArray[np.int64]
    shape: npt.NDArray[np.int64]

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def config(self, nodes: npt.ArrayLike) -> Array:
        """Joints 1-3 (n, 3) of nodes (n,), computed as the kernel does."""
        idx = np.stack(np.unravel_index(np.asarray(nodes, dtype=np.int64), self.shape), -1)
        return self.origin + self.step * (self.kmin + idx)

    def node(self, k: npt.ArrayLike) -> int:
        """The node of the integer offsets k (3,) from the origin."""
        return int(np.ravel_multi_index(tuple(np.asarray(k) - self.kmin), self.shape))

    def kernel(self) -> L.Grid:
        """The lattice as the compiled search takes it."""
        return L.Grid(self.origin, float(self.step), self.kmin, self.shape)


def make_lattice(start: npt.ArrayLike, step: float, robot: Chain = PUMA560) -> Lattice:
    """The lattice through the start's joints 1-3 with spacing ``step`` over the points
    within ``robot``'s limits (lower <= q <= upper, as the neighbour search tests)."""
    s = np.asarray(start, dtype=float)[:3].copy()
    lo, hi = robot.lower[:3], robot.upper[:3]
    if np.any(s < lo) or np.any(s > hi):
        raise ValueError(f"start joints {s.tolist()} are outside the joint limits")
    kmin, kmax = np.empty(3, dtype=np.int64), np.empty(3, dtype=np.int64)
    for i in range(3):
        a, b = math.ceil((lo[i] - s[i]) / step), math.floor((hi[i] - s[i]) / step)
        while s[i] + step * a < lo[i]:
            a += 1
        while s[i] + step * (a - 1) >= lo[i]:
            a -= 1
        while s[i] + step * b > hi[i]:
            b -= 1
        while s[i] + step * (b + 1) <= hi[i]:
            b += 1
        kmin[i], kmax[i] = a, b
    return Lattice(s, float(step), kmin, kmax - kmin + 1)


class Workspace:
    """The dense arrays of one box size, kept between searches: on this kind of machine
    mapping 100 MB of fresh pages costs seconds, filling mapped ones milliseconds.  One
    workspace (the last size searched) is kept per process; :func:`release` drops it."""

    _kept: Workspace | None = None

    def __init__(self, n: int) -> None:
        self.n = n
        self.flags, self.h, self.g = np.empty(n, np.uint8), np.empty(n), np.empty(n)
        self.parent, self.pos = np.empty(n, np.int8), np.empty(n, np.int32)
        self.heap = np.empty(n, np.int32)  # also the breadth-first queue of the heuristic

    @classmethod
    def get(cls, n: int) -> Workspace:
        """The kept workspace for n nodes, reset (flags 0, g inf), or a new one kept."""
        ws = cls._kept if cls._kept is not None and cls._kept.n == n else None
        if ws is None:
            cls._kept = None
            ws = cls._kept = cls(n)
        ws.flags[:] = 0
        ws.g[:] = np.inf
        return ws


def release() -> None:
    """Drop the kept workspace (its 26 bytes per node)."""
    Workspace._kept = None
