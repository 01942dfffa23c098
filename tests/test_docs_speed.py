"""``make bench`` writes its tables into ``docs/speed.md`` (:mod:`repro.studies.timing`):
between the page's bench markers, headed by the machine and the date, the prose around
them kept, atomically."""

import re
from pathlib import Path

import pytest

from repro.planners.extras import ompl_installed
from repro.studies.speed_targets import VAMP_MEDIAN_US, Target, mbm_rrtconnect, targets
from repro.studies.timing import (
    PAGE_BEGIN,
    PAGE_END,
    cpu_model,
    machine,
    speed_page,
    write_speed_page,
)

SPEED = Path(__file__).resolve().parents[1] / "docs" / "speed.md"
HEADER = re.compile(r"on (\d{4}-\d{2}-\d{2}), (.+) \((\w+)\), (\d+) cores \((\d+) usable\)")


def test_the_machine_line_names_the_date_cpu_and_cores() -> None:
    assert cpu_model().strip()
    m = HEADER.search("on " + machine())
    assert m and int(m.group(4)) >= int(m.group(5)) >= 1


def test_the_block_replaces_only_itself() -> None:
    page = f"# Speed\n\nprose\n\n{PAGE_BEGIN}\nold\n\n{PAGE_END}\n\nafter\n"
    new = speed_page(page, "| a | b |")
    assert new == f"# Speed\n\nprose\n\n{PAGE_BEGIN}\n| a | b |\n\n{PAGE_END}\n\nafter\n"
    assert speed_page(new, "| a | b |") == new


def test_a_page_without_a_block_gets_one() -> None:
    assert speed_page(None, "x") == f"# Speed\n\n{PAGE_BEGIN}\nx\n\n{PAGE_END}\n"
    mine = speed_page("# Mine\n\ntext\n", "x")
    assert mine == f"# Mine\n\ntext\n\n{PAGE_BEGIN}\nx\n\n{PAGE_END}\n"
    lone_end = f"# Mine\n{PAGE_END}\n{PAGE_BEGIN}\n"  # markers out of order: left alone
    assert speed_page(lone_end, "x").startswith(lone_end.rstrip("\n"))


def test_the_page_is_written_atomically(tmp_path) -> None:
    page = tmp_path / "docs" / "speed.md"
    write_speed_page(page, "first")
    write_speed_page(page, "second")
    assert page.read_text(encoding="utf-8").count(PAGE_BEGIN) == 1
    assert "second" in page.read_text(encoding="utf-8")
    assert [p.name for p in page.parent.iterdir()] == ["speed.md"]  # no temporary left


def test_the_committed_page_was_written_by_make_bench() -> None:
    text = SPEED.read_text(encoding="utf-8")
    assert text.count(PAGE_BEGIN) == 1 and text.count(PAGE_END) == 1
    block = text.split(PAGE_BEGIN, 1)[1].split(PAGE_END, 1)[0]
    assert block.lstrip().startswith("Measured by `make bench`")
    assert HEADER.search(block), "the block does not name its date, CPU and cores"
    assert "### Targets" in block


@pytest.mark.slow
def test_the_motionbenchmaker_target_is_measured_against_its_floor() -> None:
    """``make bench``'s MotionBenchMaker row: RRT-Connect on one problem per scene, its
    median plan with and without simplification beside its checks at the compiled batch
    rate, judged against 10 times VAMP's median (no time is asserted)."""
    if not ompl_installed():
        pytest.skip("needs the [ompl] extra")
    m = mbm_rrtconnect("ur5", per_scene=1)
    assert m["problems"] == 7 and 0 <= m["solved"] <= 7
    assert 0 < m["floor"] and 0 < m["plan"] <= m["simplified"]
    rows = [t for t in targets_with_mbm(targets, m) if "MotionBenchMaker ur5" in t.what]
    assert len(rows) == 1 and isinstance(rows[0], Target)
    assert rows[0].goal == pytest.approx(10 * VAMP_MEDIAN_US["ur5"] * 1e-3)


def targets_with_mbm(targets, m):
    """The targets of a run that measured only the MotionBenchMaker row (the others'
    measurements stand-ins, their floors measured as ``targets`` measures them)."""
    keys = ("walk_step", "step_kernel", "plan51_analytic", "step_bullet", "plan51_bullet")
    measured = dict.fromkeys(keys, 1e-6)
    measured |= {"plans_per_min_2": 1.0, "plans_per_min_2_ceiling": 1.0}
    measured |= {"mbm_ur5": m["plan"], "mbm_ur5_floor": m["floor"]}
    return targets(measured)
