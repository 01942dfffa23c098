"""Where an improved plan's time goes (``make bench``): each part of the loop of Fig. 1 timed
by wrapping the function that does it with a clock, on the analytic backend.

The parts, each its own time less the wrapped parts it calls: the compiled walk
(``walk_steps``: steps (3)-(9) from event to event, with the virtual target of Sec. 4.2.1,
the step kernel, the motion certificates and the repeat test inside it); the jump-out of
Sec. 4.2.4 (BQGA's whole move, one kernel, and the workspace RRT, each apart); the trace's
bookkeeping outside the compiled walk (``Trace.add``: the start and the jump-out's moves);
the set-up (field, checker, trace); the result's packaging (``finish``, ``PlanResult.counted``
with the minimum clearance, the goal snap); and what is left of the walk's own Python loop.
The clocks add about a quarter of a microsecond per wrapped call, so the shares are of the
instrumented time (printed beside the uninstrumented median).
"""

from __future__ import annotations

import importlib
import statistics
import time
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..planners import improved as improved_mod
from ..planners import lattice_walk
from ..planners.result import PlanResult
from ..planners.trace import Trace
from ..runs.execute import run_plan
from ..runs.warm import warm
from ..scenarios.generator import generate
from ..scenarios.load import load_scenario
from ..scenarios.model import Scenario

jump_out_mod = importlib.import_module("repro.planners.improved.jump_out")
"""The module (``repro.planners.improved.jump_out`` names the function)."""

PARTS = (
    ("compiled walk (walk_steps), from event to event", improved_mod, "walk_steps"),
    ("jump-out (Sec. 4.2.4): BQGA", jump_out_mod, "bqga_step"),
    ("jump-out (Sec. 4.2.4): workspace RRT", jump_out_mod, "workspace_tree"),
    ("jump-out (Sec. 4.2.4): the rest", improved_mod, "jump_out"),
    ("Trace.add", Trace, "add"),
    ("set-up", lattice_walk, "setup"),
    ("finish", lattice_walk, "finish"),
    ("PlanResult.counted (min clearance)", PlanResult, "counted"),
    ("goal snap", lattice_walk, "snap_to_goal"),
    ("the walk's own loop", improved_mod, "walk"),
)
"""(label, owner, attribute) of every wrapped function."""


@dataclass
class Clocks:
    """Exclusive seconds (a wrapped part's own, less the wrapped parts it calls) and calls
    per wrapped part."""

    seconds: dict[str, float] = field(default_factory=dict)
    calls: dict[str, int] = field(default_factory=dict)
    _inner: list[float] = field(default_factory=lambda: [0.0])

    def wrap(self, label: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        self.seconds.setdefault(label, 0.0)
        self.calls.setdefault(label, 0)
        clock, inner = time.perf_counter, self._inner

        def timed(*args: Any, **kwargs: Any) -> Any:
            inner.append(0.0)
            t = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                spent = clock() - t
                self.seconds[label] += spent - inner.pop()
                inner[-1] += spent
                self.calls[label] += 1

        return timed


@contextmanager
def _patched(owner: Any, name: str, value: Any) -> Iterator[None]:
    old = getattr(owner, name)
    setattr(owner, name, value)
    try:
        yield
    finally:
        setattr(owner, name, old)


def breakdown_scenarios(n_generated: int = 6) -> list[Scenario]:
    """paper-5.1, paper-5.2 and ``n_generated`` generated head-on scenarios (1-3 balls)."""
    out = [load_scenario("paper-5.1"), load_scenario("paper-5.2")]
    for i in range(n_generated):
        rng = np.random.default_rng([2026, 24, i])
        out.append(generate(1 + i % 3, rng, f"profile-{i}", "head-on")[0])
    return out


@dataclass(frozen=True)
class Breakdown:
    """The instrumented exclusive seconds and calls per part over all plans, the steps
    (``s_sum``) and plans, the instrumented total and the uninstrumented total (the sum of
    each scenario's median plan time), s."""

    seconds: dict[str, float]
    calls: dict[str, int]
    steps: int
    plans: int
    plain_total: float
    total: float

    def rows(self) -> list[tuple[str, float, float]]:
        """(part, share of the instrumented plan time, µs per step), largest first."""
        s = dict(self.seconds)
        s["run_plan's rest (world, parameters, timer)"] = self.total - sum(self.seconds.values())
        rows = [(k, v / self.total, 1e6 * v / self.steps) for k, v in s.items()]
        return sorted(rows, key=lambda r: -r[1])

    def table(self) -> str:
        lines = [
            f"{self.plans} plans, {self.steps} steps; instrumented "
            f"{1e6 * self.total / self.steps:.1f} µs per step, uninstrumented "
            f"{1e6 * self.plain_total / self.steps:.1f} µs per step",
            "",
            "| part | share | µs per step |",
            "|---|---|---|",
        ]
        for name, share, us in self.rows():
            lines.append(f"| {name} | {100 * share:.1f} % | {us:.2f} |")
        return "\n".join(lines)


def plan_breakdown(repeat: int = 5, scenarios: list[Scenario] | None = None) -> Breakdown:
    """Time the parts of ``repeat`` improved plans (seed 0, analytic) of each scenario
    (:func:`breakdown_scenarios`), once instrumented and once not."""
    warm()
    scenarios = breakdown_scenarios() if scenarios is None else scenarios
    plain = 0.0
    steps = 0
    for sc in scenarios:
        run_plan(sc, "improved", 0, "analytic")
        times = []
        for _ in range(repeat):
            t = time.perf_counter()
            r = run_plan(sc, "improved", 0, "analytic")
            times.append(time.perf_counter() - t)
        plain += repeat * statistics.median(times)
        steps += repeat * r.s_sum
    clocks = Clocks()
    total = 0.0
    with ExitStack() as stack:
        for label, owner, name in PARTS:
            stack.enter_context(_patched(owner, name, clocks.wrap(label, getattr(owner, name))))
        for sc in scenarios:
            for _ in range(repeat):
                t = time.perf_counter()
                run_plan(sc, "improved", 0, "analytic")
                total += time.perf_counter() - t
    return Breakdown(clocks.seconds, clocks.calls, steps, repeat * len(scenarios), plain, total)


if __name__ == "__main__":
    print(plan_breakdown().table())
