"""Where a replay of a plan is and how it moves on (:mod:`.replay`), without a window: play,
pause, step from one planned state to the next, speed and loop, as plain state that a test
can drive."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

RATE = 50.0
"""Dense configurations shown a second at speed 1: the fastest-moving joint turns at
0.5 rad/s at replay_path's 0.01 rad spacing."""
SPEEDS = (0.1, 10.0)
"""The least and the greatest speed, a multiple of :data:`RATE`."""
FACTORS = (1 / 64, 64.0)
"""The least and the greatest factor the keys put on the slider's speed."""
HOLD_S = 1.0
"""How long a looping replay rests at the goal before it starts again, s."""
ACTIONS = ("play", "step", "back", "faster", "slower", "loop", "restart")
"""What :meth:`Playback.act` does."""


@dataclass
class Playback:
    """A replay's state: ``pos`` is the index into the dense path of ``n`` configurations
    (fractional between frames), ``states`` the dense index of each planned state (the
    second array of :func:`repro.planners.result.replay_path`), ``speed`` the slider's
    multiple of :data:`RATE` and ``factor`` the keys' on top of it."""

    states: npt.NDArray[np.int64]
    n: int
    playing: bool = True
    loop: bool = True
    speed: float = 1.0
    factor: float = 1.0
    pos: float = 0.0
    held: float = 0.0

    @property
    def multiple(self) -> float:
        """The speed, a multiple of :data:`RATE` within :data:`SPEEDS`."""
        return float(np.clip(self.speed * self.factor, *SPEEDS))

    @property
    def index(self) -> int:
        """The dense configuration shown."""
        return min(int(self.pos), self.n - 1)

    @property
    def state(self) -> int:
        """The last planned state reached (0 first)."""
        return int(np.searchsorted(self.states, self.index, side="right")) - 1

    def advance(self, dt: float) -> None:
        """Move on by ``dt`` seconds: towards the goal at :attr:`multiple` times
        :data:`RATE`, then, looping, rest there :data:`HOLD_S` and start again, else stop."""
        if not self.playing:
            return
        last = self.n - 1
        if self.pos < last:
            self.pos = min(float(last), self.pos + dt * RATE * self.multiple)
        elif not self.loop:
            self.playing = False
        else:
            self.held += dt
            if self.held >= HOLD_S:
                self.pos, self.held = 0.0, 0.0

    def act(self, action: str) -> None:
        """Do one of :data:`ACTIONS`: ``play`` plays or pauses (from the start again when
        paused at the goal), ``step`` and ``back`` pause and go to the next or the
        previous planned state, ``faster`` and ``slower`` double or halve the speed,
        ``loop`` turns looping on or off, ``restart`` goes back to the start."""
        if action == "play":
            if not self.playing and self.index == self.n - 1:
                self.pos = 0.0
            self.playing = not self.playing
        elif action == "step":
            self.playing, self.held = False, 0.0
            ahead = self.states[self.states > self.index]
            self.pos = float(ahead[0] if len(ahead) else self.n - 1)
        elif action == "back":
            self.playing, self.held = False, 0.0
            behind = self.states[self.states < self.index]
            self.pos = float(behind[-1] if len(behind) else 0)
        elif action in ("faster", "slower"):
            by = 2.0 if action == "faster" else 0.5
            self.factor = float(np.clip(self.factor * by, *FACTORS))
        elif action == "loop":
            self.loop = not self.loop
        elif action == "restart":
            self.pos, self.held = 0.0, 0.0
        else:
            raise ValueError(f"no replay action {action!r}; one of {', '.join(ACTIONS)}")
