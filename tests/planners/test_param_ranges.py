"""Every planner parameter has a valid range: nothing typed through ``--set`` raises a
traceback, hangs or takes memory, and the range table is what is checked."""

from __future__ import annotations

import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from repro.cli import main
from repro.errors import ReproError
from repro.planners.applies import PUMA, declared
from repro.planners.overrides import params_from_mapping, parse_set_option
from repro.planners.params import RANGES, ZERO_ALLOWED, PlannerParams, number_text
from repro.runs.execute import run_plan
from repro.scenarios.load import load_scenario

NAMES = [f.name for f in PlannerParams.__dataclass_fields__.values()]
INNER = "REPRO_PARAM_FUZZ_INNER"
LIMIT = 1 << 30
"""The property test's memory bound above what the process holds after its imports."""


FUZZED = ("improved", "baseline", "improved-complete", "lattice-astar")
"""The planners the property test plans with (OMPL's own are bounded by their guard)."""


def _cli(items: list[str], planner: str = "improved") -> int:
    argv = ["plan", "paper-5.1", "--backend", "analytic", "--planner", planner]
    for item in items:
        argv += ["--set", item]
    try:
        return main(argv)
    except SystemExit as exc:  # argparse refusing the command line
        return int(exc.code or 0)


def _text(v: object) -> str:
    return repr(v) if isinstance(v, float) else str(v)


EDGES = ["nan", "inf", "-inf", "1_0", "１０", " 1", "1 ", "1e309", "5e-324", "-0", "true", ""]
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True).map(_text),
    st.integers(min_value=-(10**40), max_value=10**40).map(_text),
    st.sampled_from(EDGES),
    st.text(max_size=8),
)
ITEMS = st.lists(
    st.tuples(st.one_of(st.sampled_from(NAMES), st.text(max_size=6)), VALUES).map(
        lambda kv: f"{kv[0]}={kv[1]}"
    ),
    min_size=1,
    max_size=3,
)


@pytest.mark.skipif(INNER not in os.environ, reason="run by test_set_never_tracebacks")
@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(ITEMS, st.sampled_from(FUZZED))
def test_set_fuzz_inner(items: list[str], planner: str) -> None:
    t0 = time.perf_counter()
    assert _cli(items, planner) in (0, 1, 2), (planner, items)
    assert time.perf_counter() - t0 < 60, items


@pytest.mark.slow
def test_set_never_tracebacks() -> None:
    """Random ``--set`` items through the real CLI in a child process whose data segment may
    grow by at most 1 GiB beyond its imports (RLIMIT_DATA counts heap and private mappings,
    not the address space numba's LLVM reserves) and which must end within 10 minutes."""
    warm = subprocess.run(
        [sys.executable, "-c", "import repro.cli, repro.runs.execute, hypothesis, pytest;"
         "print(open('/proc/self/status').read())"],
        capture_output=True, text=True, check=True,
    )
    data_kb = next(int(ln.split()[1]) for ln in warm.stdout.splitlines() if ln.startswith("VmData"))
    limit = data_kb * 1024 + LIMIT

    def bound() -> None:
        resource.setrlimit(resource.RLIMIT_DATA, (limit, limit))

    test = f"{Path(__file__)}::test_set_fuzz_inner"
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", test, "-q", "-x", "-p", "no:cacheprovider", "-W",
         "error::RuntimeWarning"],
        env={**os.environ, INNER: "1"}, preexec_fn=bound, capture_output=True, text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert "1 passed" in proc.stdout


def _above(name: str) -> float | int:
    hi = RANGES[name][1]
    return hi + 1 if isinstance(hi, int) else math.nextafter(hi, math.inf)


def _below(name: str) -> float | int:
    lo = RANGES[name][0]
    return lo - 1 if isinstance(lo, int) else math.nextafter(lo, -math.inf)


def test_every_numeric_field_has_a_range_and_the_defaults_lie_in_it() -> None:
    numeric = [n for n in NAMES if isinstance(getattr(PlannerParams(), n), int | float)]
    assert sorted(RANGES) == sorted(n for n in numeric if not isinstance(
        getattr(PlannerParams(), n), bool))
    PlannerParams().validated()
    for name, (lo, hi, _) in RANGES.items():
        v = getattr(PlannerParams(), name)
        assert lo <= v <= hi or (name in ZERO_ALLOWED and v == 0)
        assert f"``{name}``: [" in PlannerParams.__doc__


@pytest.mark.parametrize("name", sorted(RANGES))
def test_the_bounds_are_accepted_and_beyond_them_refused(name: str, capsys) -> None:
    lo, hi, _ = RANGES[name]
    for v in (lo, hi):
        extra = {"vt_range_min": 0.0} if name == "vt_range_max" and v == lo else {}
        extra = {"vt_range_max": 10.0} if name == "vt_range_min" and v == hi else extra
        params_from_mapping(parse_set_option([f"{name}={_text(v)}"]) | extra, where="--set")
    capsys.readouterr()
    for v in (_above(name), _below(name)):
        assert _cli([f"{name}={_text(v)}"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"'{name}' must" in err, err
        assert "lie in [" in err
    if name in ZERO_ALLOWED:
        params_from_mapping({name: 0.0})


MAXIMA_FAIL = {
    "b": 1, "vt_threshold": 1, "vt_range_max": 1, "invisible_rho0": 1, "baseline_vt_tolerance": 1
}
"""The maxima with which paper-5.1's plan fails (exit 1): the others reach the goal."""
MAXIMA_REFUSED = {"link_radius": "'start' puts the arm in collision"}
"""The maxima paper-5.1 cannot be planned with (exit 2): 0.5 m links hit its ball."""
READERS = ("improved", "baseline", "improved-complete", "lattice-astar", "rrtconnect-simplify")
"""The planners a parameter's maximum is planned with: the first that reads it."""


def test_the_maxima_plan(capsys) -> None:
    """A plan at every single maximum, by the first planner that reads it, finishes with
    its pinned outcome; vt_range_min's maximum needs vt_range_max as large."""
    for name, (_, hi, _) in RANGES.items():
        if name == "vt_range_min":
            continue
        planner = next(p for p in READERS if name in (declared(p, PUMA) or ()))
        code = _cli([f"{name}={_text(hi)}"], planner)
        err = capsys.readouterr().err
        if name in MAXIMA_REFUSED:
            assert code == 2 and MAXIMA_REFUSED[name] in err, (name, err)
        else:
            assert code == MAXIMA_FAIL.get(name, 0), (name, planner, err)
    assert _cli(["vt_range_min=10", "vt_range_max=10"]) == 1


@pytest.mark.parametrize("raw", ["1_0", "１０", " 1", "1 ", "0x10", "1e3"])
def test_set_reads_numbers_strictly(raw: str) -> None:
    with pytest.raises(ReproError, match="cannot read"):
        parse_set_option([f"max_steps={raw}"])
    if raw != "1e3":
        with pytest.raises(ReproError, match="cannot read"):
            parse_set_option([f"b={raw}"])
    assert _cli([f"max_steps={raw}"]) == 2


def test_the_overflowing_gains_of_the_reports_are_refused(capsys) -> None:
    for item in ("k_att=1e155", "k_att=1e200", "eta=1e160", "invisible_factor=1e308"):
        assert _cli([item]) == 2
        assert "must lie in [" in capsys.readouterr().err
    with pytest.raises(ReproError, match=r"\[planner\]: 'k_att' must lie in \[1e-6, 1e6\]"):
        params_from_mapping({"k_att": 1e200})


MAXIMAL = {n: hi for n, (_, hi, _) in RANGES.items() if isinstance(hi, int)}


@pytest.mark.slow
def test_a_plan_at_the_maximal_budgets_is_bounded() -> None:
    """paper-5.2 with a goal tolerance it never reaches: the improved planner spends every
    jump-out (each a BQGA of 3 x 100 x 101 displacements and an RRT of 5000 samples).  The
    work is counted; the clock only guards against a hang (documented: about 10 s)."""
    over = MAXIMAL | {"goal_tolerance": 1e-6}
    t0 = time.perf_counter()
    r = run_plan(load_scenario("paper-5.2"), "improved", 0, "analytic", over)
    elapsed = time.perf_counter() - t0
    assert not r.success and len(r.extreme_points) <= MAXIMAL["max_jumpouts"]
    assert r.s_sum <= MAXIMAL["max_steps"] + MAXIMAL["max_jumpouts"]
    bqga = 3 * MAXIMAL["bqga_population"] * (MAXIMAL["bqga_generations"] + 1)
    steps = (r.s_sum + 1) * 27 + r.motion_checks * 20_000  # candidates and motion tests
    assert r.checks <= MAXIMAL["max_jumpouts"] * bqga + steps
    assert elapsed < 300


def test_the_parameter_table_lists_every_parameter_with_its_range() -> None:
    readme = (Path(__file__).resolve().parents[2] / "docs" / "planners.md").read_text()
    for name in NAMES:
        assert f"| `{name}` |" in readme, name
    for name, (lo, hi, _) in RANGES.items():
        row = next(ln for ln in readme.splitlines() if ln.startswith(f"| `{name}` |"))
        assert f"[{number_text(lo)}, {number_text(hi)}]" in row, name
