"""Tables 4-7 of Sec. 5 as Markdown and CSV, from finished plans' records."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

from ..atomic import write_text_atomic
from ..runs.record import Record

Result = Record
INF = "∞"


def fmt_metric(result: Result, metric: str) -> str:
    """One method's value as the paper prints it: an integer step count, four decimals
    otherwise, and infinity for a failed plan."""
    if not result.success:
        return INF
    v = getattr(result, metric)
    return f"{int(v)}" if metric == "s_sum" else f"{v:.4f}"


def fmt_extreme(result: Result) -> str:
    if not result.success:
        return INF
    return "Yes" if result.extreme_points else "No"


def pair_cell(improved: Result, baseline: Result, metric: str) -> str:
    """The paper's layout: improved outside the parentheses, baseline inside."""
    if metric == "extreme":
        a, b = fmt_extreme(improved), fmt_extreme(baseline)
    else:
        a, b = fmt_metric(improved, metric), fmt_metric(baseline, metric)
    return f"{a} ({b})"


COLUMNS = (
    ("S/N", None),
    ("$s_{sum}$", "s_sum"),
    (r"$\Delta\theta_{sum}$ [rad]", "dtheta_sum"),
    (r"$\Delta X_{sum}$ [m]", "dx_sum"),
    ("Extreme point?", "extreme"),
)


def comparison_markdown(pairs: Sequence[tuple[Result, Result]], caption: str) -> str:
    """Tables 5-7: one row per S/N."""
    lines = [
        f"**{caption}**",
        "",
        "| " + " | ".join(c for c, _ in COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    for n, (imp, base) in enumerate(pairs, start=1):
        cells = [str(n)] + [pair_cell(imp, base, key) for _, key in COLUMNS[1:]]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def comparison_csv(pairs: Sequence[tuple[Result, Result]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["sn", "scenario"]
    for who in ("improved", "baseline"):
        head += [
            f"{who}_{k}" for k in ("success", "s_sum", "dtheta_sum", "dx_sum", "extreme_points")
        ]
    w.writerow(head)
    for n, (imp, base) in enumerate(pairs, start=1):
        row = [n, imp.scenario]
        for r in (imp, base):
            row += [
                r.success,
                r.s_sum,
                f"{r.dtheta_sum:.6f}",
                f"{r.dx_sum:.6f}",
                " ".join(map(str, r.extreme_points)),
            ]
        w.writerow(row)
    return buf.getvalue()


def table4_rows(result: Result, head: int = 3, around: int = 2, tail: int = 3) -> list[int | None]:
    """Steps to show: the first ``head``, ``around`` either side of each jump-out, the last
    ``tail``; ``None`` marks an elision ("...").  Steps are rows of the executed path
    (which keeps the jump-out moves that ``count_jumpouts = false`` leaves out of s_sum)."""
    n = len(result.end_points) - 1
    keep = set(range(1, min(head, n) + 1)) | set(range(max(1, n - tail + 1), n + 1))
    for e in result.extreme_points:
        keep |= {s for s in range(e - around, e + around + 1) if 1 <= s <= n}
    rows: list[int | None] = []
    for s in sorted(keep):
        if rows and rows[-1] is not None and s != rows[-1] + 1:
            rows.append(None)
        rows.append(s)
    return rows


def table4_markdown(result: Result, caption: str) -> str:
    """Table 4: step and TT (x y z) of the path, in the paper's two-column layout."""
    pts = result.end_points
    cells = []
    for s in table4_rows(result):
        if s is None:
            cells.append(("...", "..."))
        else:
            x, y, z = pts[s]
            mark = " ←jump-out" if s in result.extreme_points else ""
            cells.append((str(s), f"({x:.4f} {y:.4f} {z:.4f}){mark}"))
    half = (len(cells) + 1) // 2
    left, right = cells[:half], cells[half:] + [("", "")] * (2 * half - len(cells))
    lines = [
        f"**{caption}**",
        "",
        "| Steps | TT (x y z) [m] | Steps | TT (x y z) [m] |",
        "|---|---|---|---|",
    ]
    for (a, b), (c, d) in zip(left, right, strict=True):
        lines.append(f"| {a} | {b} | {c} | {d} |")
    return "\n".join(lines) + "\n"


def table4_csv(result: Result) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["step", "x", "y", "z", "theta1", "theta2", "theta3", "jump_out"])
    for s, (x, q) in enumerate(zip(result.end_points, result.joints, strict=True)):
        w.writerow(
            [
                s,
                f"{x[0]:.6f}",
                f"{x[1]:.6f}",
                f"{x[2]:.6f}",
                f"{q[0]:.6f}",
                f"{q[1]:.6f}",
                f"{q[2]:.6f}",
                int(s in result.extreme_points),
            ]
        )
    return buf.getvalue()


def write_table(stem: Path, markdown: str, csv_text: str) -> list[Path]:
    """Write ``stem``.md and ``stem``.csv atomically."""
    md, cs = Path(f"{stem}.md"), Path(f"{stem}.csv")
    write_text_atomic(md, markdown)
    write_text_atomic(cs, csv_text)
    return [md, cs]
