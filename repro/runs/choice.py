"""The arm a study plans on (``--robot``, ``--wrist``, ``--moved-joints``), and the
readings of each planner it makes of every scenario.  Light, as the command line's
argument checks are."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import ReproError
from ..planners.catalogue import PAPER_PLANNERS
from ..scenarios.spec import PUMA, is_other_arm


@dataclass(frozen=True)
class ArmChoice:
    """The arm a study plans on (``--robot``, ``--wrist``, ``--moved-joints``): ``robot``
    ("" for the PUMA560 or each arm scenario's own arm), the reading of the joints off the
    lattice for the paper's planners on another arm (``goal``, ``start`` or ``both``, each
    reading a planner of its own) and the lattice's joints (0: the arm's default)."""

    robot: str = ""
    wrist: str = "goal"
    moved_joints: int = 0

    def readings(self, text: str, planner_name: str) -> list[dict[str, Any]]:
        """:meth:`Task.make`'s arm arguments for the scenario ``text`` and the planner:
        one per reading of the wrist (none for the PUMA560, whose lattice moves joints
        1-3)."""
        robot = "" if self.robot in ("", PUMA) else self.robot
        if not is_other_arm(text, self.robot):
            if self.moved_joints or self.wrist not in ("goal", "both"):
                raise ReproError(
                    "--wrist and --moved-joints are for another arm than the PUMA560 (whose "
                    "lattice moves joints 1-3, Sec. 4.3); leave them out"
                )
            return [{"robot": robot}]
        wrists = ["goal", "start"] if self.wrist == "both" else [self.wrist]
        if planner_name not in PAPER_PLANNERS:
            wrists = ["goal"]  # the joints off the lattice are the walks' reading alone
        return [{"robot": robot, "wrist": w, "moved_joints": self.moved_joints} for w in wrists]


PUMA_CHOICE = ArmChoice()
"""The PUMA560 (or each arm scenario's own arm) under the default readings."""
