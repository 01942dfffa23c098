"""The README is a front page and ``docs/`` holds the rest: the README stays short, its
tables stay narrow, its generated block stays where ``repro report`` writes it, no
document types a timing by hand, every relative link (and its ``#anchor``) resolves, and
``CITATION.cff`` agrees with ``pyproject.toml``."""

import re
import tomllib
import unicodedata
from dataclasses import fields
from pathlib import Path

import pytest

from repro.paper.verdicts.render import BEGIN, END
from repro.planners.params import PlannerParams, number_text
from repro.studies.timing import PAGE_BEGIN, PAGE_END

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
DOCS = sorted((REPO / "docs").glob("*.md"))
PAGES = [README, *DOCS]

MAX_README_LINES = 220
MAX_CELL = 300
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
TIMING = re.compile(r"\b\d[\d.,]*\s?(µs|us|ms|s|min|minutes?|seconds?|hours?)\b")


def _name(path: Path) -> str:
    return str(path.relative_to(REPO))


def prose(text: str) -> str:
    """``text`` without its fenced code blocks and without the blocks programs write
    (the README's verdicts, the speed page's tables)."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    for begin, end in ((BEGIN, END), (PAGE_BEGIN, PAGE_END)):
        text = re.sub(re.escape(begin) + ".*?" + re.escape(end), "", text, flags=re.S)
    return text


def slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading: lower case, punctuation dropped (letters,
    digits, spaces, hyphens and underscores kept), spaces to hyphens."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    kept = "".join(
        c for c in text if c in " -_" or unicodedata.category(c)[0] in ("L", "N")
    )
    return kept.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """The anchors of every heading of ``path`` (a repeated heading gets ``-1``, ``-2``)."""
    seen: dict[str, int] = {}
    out = set()
    text = re.sub(r"^```.*?^```", "", path.read_text(encoding="utf-8"), flags=re.S | re.M)
    for line in text.splitlines():
        m = re.match(r"#{1,6}\s+(.*)", line)
        if m:
            base = slug(m.group(1))
            n = seen.get(base, 0)
            seen[base] = n + 1
            out.add(base if n == 0 else f"{base}-{n}")
    return out


def links(path: Path) -> list[str]:
    text = re.sub(r"^```.*?^```", "", path.read_text(encoding="utf-8"), flags=re.S | re.M)
    text = re.sub(r"`[^`\n]*`", "", text)  # inline code is not a link
    return LINK.findall(text)


def test_the_readme_is_a_front_page() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) < MAX_README_LINES, f"README.md has {len(lines)} lines"


def test_the_verdicts_block_sits_under_what_we_find() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert lines.count(BEGIN) == 1 and lines.count(END) == 1
    i = lines.index(BEGIN)
    above = [ln for ln in lines[:i] if ln.strip()]
    assert above[-1] == "## What we find"
    assert lines.index(END) > i


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_no_table_cell_is_longer_than_a_few_lines(page: Path) -> None:
    for n, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("|"):
            for cell in re.split(r"(?<!\\)\|", line.strip().strip("|")):
                assert len(cell.strip()) <= MAX_CELL, f"{_name(page)}:{n}: a cell of {len(cell)}"


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_no_timing_is_typed_by_hand(page: Path) -> None:
    """A time belongs in a block a command writes (the speed page's), never in prose."""
    found = [m.group(0) for m in TIMING.finditer(prose(page.read_text(encoding="utf-8")))]
    assert not found, f"{_name(page)}: {found}"


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_every_relative_link_resolves(page: Path) -> None:
    for target in links(page):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # https:, mailto:
            continue
        file, _, anchor = target.partition("#")
        where = (page.parent / file).resolve() if file else page
        assert where.exists(), f"{_name(page)}: {target} -> no such file"
        if anchor and where.suffix == ".md":
            assert anchor in anchors(where), f"{_name(page)}: {target} -> no such heading"


def test_every_docs_page_is_linked_from_the_readme() -> None:
    linked = {(README.parent / t.partition("#")[0]).resolve() for t in links(README)}
    missing = [_name(p) for p in DOCS if p.resolve() not in linked and p.name != "README.md"]
    assert not missing, missing


def test_the_citation_matches_the_project() -> None:
    yaml = pytest.importorskip("yaml")
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert str(cff["version"]) == project["version"]
    assert cff["license"] == project["license"]
    assert cff["authors"] and all("name" in a for a in cff["authors"])
    (paper,) = cff["references"]
    assert paper["title"].startswith("Improved Manipulator Obstacle Avoidance Path Planning")
    assert paper["journal"] == "Mathematical Problems in Engineering" and paper["year"] == 2020
    assert [a["family-names"] for a in paper["authors"]] == ["Zhao", "Lv"]


def test_the_parameter_table_is_the_parameters() -> None:
    """docs/planners.md's table lists every planner parameter once, with its default as
    ``--set`` writes it, and nothing else."""
    text = (REPO / "docs" / "planners.md").read_text(encoding="utf-8")
    table = text.split("| parameter | default | valid range |", 1)[1].split("\n\n", 1)[0]
    rows = re.findall(r"^\| `(\w+)` \| ([^|]+) \|", table, re.M)
    want = []
    for f in fields(PlannerParams):
        v = f.default
        if isinstance(v, bool):
            v = "true" if v else "false"
        elif isinstance(v, int | float):
            v = number_text(v)
        want.append((f.name, str(v)))
    assert [(name, default.strip()) for name, default in rows] == want
