"""Names a newcomer types: OMPL's own planner names as aliases of ours, and a "did you
mean" for a mistyped scenario or planner."""

import subprocess
import sys

import pytest

from repro.errors import ReproError
from repro.planners.catalogue import ALIASES, canonical
from repro.planners.extras import ompl_installed
from repro.planners.registry import planner
from repro.scenarios.load import load_scenario


@pytest.mark.parametrize(
    "typed,ours",
    [
        ("RRTConnect", "rrtconnect"),
        ("rrt-connect", "rrtconnect"),
        ("ompl-rrtconnect", "rrtconnect"),
        ("KPIECE1", "ompl-kpiece"),
        ("BITstar", "ompl-bitstar"),
        ("FMT", "ompl-fmt"),
        ("RRT", "ompl-rrt"),
        ("improved", "improved"),
        ("no-such", "no-such"),
    ],
)
def test_ompl_names_are_aliases_of_ours(typed, ours):
    assert canonical(typed) == ours


def test_an_alias_never_takes_a_planners_own_name():
    assert not set(ALIASES) & {"improved", "baseline", "rrtconnect", "ompl-rrt", "ompl-fmt"}


def test_an_ompl_name_outside_the_command_line_says_ours():
    with pytest.raises(ReproError, match=r"did you mean rrtconnect \(OMPL's RRTConnect\)"):
        planner("RRTConnect")
    with pytest.raises(ReproError, match="did you mean improved"):
        planner("improvd")


def test_a_mistyped_scenario_gets_a_did_you_mean(tmp_path):
    with pytest.raises(ReproError, match=r"did you mean paper-5\.2, paper-5\.1\?"):
        load_scenario("paper-5.3")
    (tmp_path / "shelf.toml").write_text("", encoding="utf-8")
    with pytest.raises(ReproError, match=r"did you mean shelf\.toml\?"):
        load_scenario(str(tmp_path / "shelves.toml"))


@pytest.mark.slow
@pytest.mark.skipif(not ompl_installed(), reason="needs the [ompl] extra")
def test_repro_plan_takes_an_ompl_name():
    out = subprocess.run(
        [sys.executable, "-m", "repro.cli", "plan", "paper-5.1", "--planner", "RRTConnect"]
        + ["--backend", "analytic"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert "paper-5.1 rrtconnect seed 0 (analytic): reached the goal" in out.stderr
