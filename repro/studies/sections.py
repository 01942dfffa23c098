"""A file section that one command writes and another keeps: BENCHMARK.md's
MotionBenchMaker sections sit between two marker lines (:data:`BEGIN`, :data:`END`), so
that ``repro bench`` keeps them when it rewrites the rest of the file and
``repro benchmark-mbm`` replaces only them."""

from __future__ import annotations

from pathlib import Path

from ..atomic import write_text_atomic

BEGIN = "<!-- benchmark-mbm: begin (written by `make benchmark-mbm`) -->"
END = "<!-- benchmark-mbm: end -->"


def kept_block(path: Path) -> str:
    """The MotionBenchMaker block of the file ``path`` (markers included), or ""."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError:
        return ""
    i, j = text.find(BEGIN), text.find(END)
    return text[i : j + len(END)] if 0 <= i < j else ""


def replace_block(path: Path, block: str) -> None:
    """Put ``block`` (markers included) in place of the file's block, or at its end."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError:
        text = ""
    i, j = text.find(BEGIN), text.find(END)
    if 0 <= i < j:
        text = text[:i] + block + text[j + len(END) :]
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + block + "\n"
    write_text_atomic(Path(path), text)
