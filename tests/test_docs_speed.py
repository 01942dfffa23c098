"""``make bench`` writes its tables into ``docs/speed.md`` (:mod:`repro.studies.timing`):
between the page's bench markers, headed by the machine and the date, the prose around
them kept, atomically."""

import re
from pathlib import Path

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
