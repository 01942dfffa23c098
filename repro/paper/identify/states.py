"""Table 4's rows as lattice states, and the transitions between them that the paper shows.

Inverted with the path's elbow branch, every known row of Table 4 is a node of the
lambda-lattice of Sec. 4.3 step (4) (lambda = 0.01 pi, Table 3) from the start joints
(0, 0, 0): :data:`STATES` gives them as whole multiples of lambda.  Rows 20 = 21 and 24 = 25
repeat (Sec. 4.3 step 9 fires there), and the jump-outs of Sec. 4.2.4 at steps 21 and 24
move the arm by the lattice moves 21 -> 22 and 25 -> 26.  Rows 3 -> 19 are 16 steps in which
theta_2 moves -lambda every step and theta_3 gains +10 lambda net, theta_1 turning once (the
"tube").
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...robot.chain import Chain
from ...robot.kinematics import wrist_centre
from ...robot.model import PUMA560
from .. import data as paper

Array = npt.NDArray[np.float64]
LAMBDA = 0.01 * np.pi
"""Table 3's lambda, rad."""

STATES: dict[int, tuple[int, int, int]] = {
    0: (0, 0, 0),
    1: (0, -1, 1),
    2: (0, -2, 2),
    3: (0, -3, 3),
    19: (-1, -19, 13),
    20: (-1, -20, 12),
    21: (-1, -20, 12),
    22: (-1, -20, 14),
    23: (-1, -21, 13),
    24: (-1, -22, 13),
    25: (-1, -22, 13),
    26: (-1, -21, 15),
    64: (-26, -51, -20),
    65: (-27, -51, -21),
}
"""Table 4's known rows (and the start, row 0) as lattice joints (theta_1..3) / lambda."""

MOVE, AFTER, REPEAT, JUMP, TUBE = "move", "after-jump", "repeat", "jump", "tube"
"""What counts as the paper's move: the lattice move to the next row (for ``AFTER``, the
one step after a jump-out, heading for the RRT's X_ggg: sg = 1 in Fig. 1), the repeat test
of Sec. 4.3 step (9) firing, the jump-out's move (Sec. 4.2.4), a 16-step walk in the tube."""


@dataclass(frozen=True)
class Transition:
    """One step of the paper's run to score: from row ``a`` to row ``b``, of ``kind``; the
    rows before it that the arm has passed are ``visited`` (for the repeat test)."""

    a: int
    b: int
    kind: str

    @property
    def name(self) -> str:
        """As written in ``figures/identify.csv``: ``19->20``."""
        return f"{self.a}->{self.b}"

    @property
    def move(self) -> tuple[int, int, int]:
        """The paper's lattice move, in lambda."""
        return tuple(int(v) for v in np.subtract(STATES[self.b], STATES[self.a]))  # type: ignore[return-value]

    @property
    def visited(self) -> tuple[int, ...]:
        """The known rows up to and including ``a`` (the paper's positions passed)."""
        return tuple(k for k in STATES if k <= self.a)


SINGLE = (
    Transition(0, 1, MOVE),
    Transition(1, 2, MOVE),
    Transition(2, 3, MOVE),
    Transition(19, 20, MOVE),
    Transition(20, 20, REPEAT),
    Transition(22, 23, AFTER),  # the step after the jump-out of step 21
    Transition(23, 24, MOVE),
    Transition(24, 24, REPEAT),
    Transition(64, 65, MOVE),
)
"""The nine single-step transitions of Sec. 4.3 (4)-(9)."""
JUMPS = (Transition(21, 22, JUMP), Transition(25, 26, JUMP))
"""The two jump-outs of Sec. 4.2.4 (steps 21 and 24)."""
TUBE_WALK = Transition(3, 19, TUBE)
"""The 16 steps from row 3 to row 19."""
TRANSITIONS = (*SINGLE, TUBE_WALK, *JUMPS)
"""Every transition scored, in the order of the outputs."""


def joints(row: int) -> Array:
    """Row ``row``'s arm joints (theta_1..3), rad."""
    return LAMBDA * np.asarray(STATES[row], dtype=float)


@functools.lru_cache(maxsize=256)
def position(row: int, robot: Chain = PUMA560) -> Array:
    """Row ``row``'s wrist centre from the kinematics, m, shape (3,) (computed once;
    read-only)."""
    q = np.zeros(6)
    q[:3] = joints(row)
    x = np.asarray(wrist_centre(q, robot), dtype=float)
    x.setflags(write=False)
    return x


def table_positions() -> dict[int, Array]:
    """Table 4's printed positions of the rows in :data:`STATES` (row 0: none), m."""
    return {k: np.asarray(xyz, dtype=float) for k, xyz in paper.TABLE4 if k in STATES}


def in_tube(walk: list[tuple[int, int, int]]) -> bool:
    """Whether a walk of lattice states from row 3 follows the paper's rows 3 -> 19: 16
    steps, each moving theta_2 by -lambda (forced: row 19 is 16 lambda lower in theta_2),
    ending on row 19 (theta_1 and theta_3 free in between: Table 4 omits rows 4-18)."""
    return len(walk) == 16 and can_reach_row19(walk) and tuple(walk[-1]) == STATES[19]


def can_reach_row19(walk: list) -> bool:
    """Whether the walk so far can still be the tube's: theta_2 -lambda every step, and
    theta_1 and theta_3 within the remaining steps of row 19's."""
    prev = STATES[3]
    for s in walk:
        if s is None or s[1] - prev[1] != -1:
            return False
        prev = s
    left = 16 - len(walk)
    end = STATES[19]
    return abs(prev[0] - end[0]) <= left and abs(prev[2] - end[2]) <= left
