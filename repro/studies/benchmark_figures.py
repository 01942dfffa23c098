"""BENCHMARK.md's figures, from the benchmark's records (:mod:`.benchmark`): success against
the obstacle count per scenario family, success against time and check budgets, and the
distributions of the successful plans per family.

Fifteen planners do not fit one legend: every figure draws the planners in groups
(:func:`planner_groups`), the paper's planners with their references first, at most
:data:`MAX_LEGEND` to a legend, the others beside them in grey or as the range they span.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..planners.registry import PLANNERS
from ..runs.record import Record
from ..viz.style import planner_styles, pyplot, save
from .benchmark import OPTIMUM, metric, ran, solved_within
from .benchmark_report import main_planners
from .stats import wilson

TIME_BUDGETS = np.geomspace(1e-4, 1.0, 81)
"""Planning-time budgets of the success curves, s (0.1 ms to 1 s)."""
CHECK_BUDGETS = np.geomspace(10, 1e5, 61)
"""Check budgets of the success curves, configurations."""
MAX_LEGEND = 7
"""At most this many planners in one legend (a group)."""
FAMILY_TEXT = {
    "head-on": "balls on or near the straight start–goal line",
    "paper-like": "balls placed like those of the paper's Sec. 5.1 and 5.2",
}
"""What each generated scenario family (:mod:`repro.scenarios.families`) is, for titles."""
FAMILY_COLOURS = {"head-on": "#4c72b0", "paper-like": "#dd8452"}
OTHERS = "0.72"
"""The colour of the planners outside the group a panel is about."""


def family_of(r: Record) -> str:
    """The scenario family a benchmark record belongs to (its tag)."""
    return str(r.tags.get("family", "head-on"))


def families(records: list[Record]) -> list[str]:
    """The families that ran, in :data:`FAMILY_TEXT`'s order, then any other."""
    seen = dict.fromkeys(family_of(r) for r in records)
    return [f for f in FAMILY_TEXT if f in seen] + [f for f in seen if f not in FAMILY_TEXT]


def planner_groups(planners: list[str]) -> list[tuple[str, list[str]]]:
    """The planners as titled groups of at most :data:`MAX_LEGEND`: the paper's planners
    and the references they are compared with (RRT-Connect, the lattice optimum, any
    plug-in), then OMPL's RRT planners with FMT*, then OMPL's KPIECE planners, then any
    other built-in ones.  Empty groups are left out."""
    first = main_planners(planners) + [p for p in planners if p == OPTIMUM]
    rest = [p for p in planners if p not in first]
    kpiece = [p for p in rest if "kpiece" in p]
    ompl = [p for p in rest if p not in kpiece and PLANNERS[p].extra == "ompl"]
    other = [p for p in rest if p not in kpiece and p not in ompl]
    named = [
        ("the paper's planners and their references", first),
        ("OMPL's RRT planners and FMT*", ompl),
        ("OMPL's KPIECE planners", kpiece),
        ("other planners", other),
    ]
    out = []
    for title, members in named:
        for k in range(0, len(members), MAX_LEGEND):
            part = members[k : k + MAX_LEGEND]
            out.append((title if k == 0 else f"{title} (continued)", part))
    return [(t, m) for t, m in out if m]


def write_figures(records: list[Record], folder: Path) -> list[Path]:
    """Success against the obstacle count, success against time and check budgets, and the
    distributions of path length, time and checks."""
    planners = ran(records)
    out = _success_figure(records, planners, folder)
    out += _budget_figure(records, planners, folder)
    return out + _distribution_figure(records, planners, folder)


def _style(p: str, planners: Sequence[str] = ()) -> dict:
    """How planner ``p`` is drawn among ``planners``: its colour and marker
    (:func:`~repro.viz.style.planner_styles`), solid and thicker for the paper's planners."""
    main = bool(main_planners([p]))
    style = planner_styles([*planners, p])[p]
    return {
        "color": style.colour,
        "marker": style.marker,
        "lw": 2.0 if main else 1.4,
        "ls": "-" if main else "--",
    }


def _counted(records: list[Record], n_runs: int) -> str:
    n = len({(family_of(r), r.scenario) for r in records})
    return f"{n} scenarios, {n_runs} plans"


def _success_panel(ax, records: list[Record], shown, rest, counts) -> float:
    """One family's success rates against the obstacle count on ``ax``: the planners
    ``shown`` with Wilson intervals, the ``rest`` as the band between the lowest and the
    highest rate; returns the lowest interval bound drawn, %."""
    by: dict[tuple[str, int], list[Record]] = {}
    for r in records:
        by.setdefault((r.planner, int(r.tags["obstacles"])), []).append(r)

    def rates(p: str) -> np.ndarray:  # (counts, 3): rate, low, high
        rs = [by.get((p, c), []) for c in counts]
        return np.array([wilson(sum(r.success for r in x), len(x)) for x in rs])

    if rest:
        band = np.array([100 * rates(p)[:, 0] for p in rest])
        ax.fill_between(
            counts, band.min(axis=0), band.max(axis=0), color=OTHERS, alpha=0.45, lw=0, zorder=1
        )
    lowest = 100.0
    for j, p in enumerate(shown):
        r = rates(p)
        x = np.array(counts) + (j - (len(shown) - 1) / 2) * 0.06
        err = np.clip([r[:, 0] - r[:, 1], r[:, 2] - r[:, 0]], 0, 1)
        lowest = min(lowest, 100 * float(r[:, 1].min()))
        ax.errorbar(
            x,
            100 * r[:, 0],
            yerr=100 * err,
            ms=3.5,
            capsize=2,
            label=p,
            zorder=3,
            **_style(p, shown),
        )
    ax.set_xlabel("number of balls")
    ax.set_xticks(counts)
    return lowest


def _success_figure(records: list[Record], planners: list[str], folder: Path) -> list[Path]:
    """One panel per family: the first group's planners with Wilson intervals, every other
    planner as the grey band between the lowest and the highest rate."""
    from matplotlib.patches import Patch

    plt = pyplot()
    fams = families(records)
    counts = sorted({int(r.tags["obstacles"]) for r in records})
    shown = planner_groups(planners)[0][1]
    rest = [p for p in planners if p not in shown]
    fig, axs = plt.subplots(
        1, len(fams), figsize=(5.2 * len(fams) + 0.4, 4.4), sharey=True, squeeze=False
    )
    lowest = 100.0
    for ax, fam in zip(axs[0], fams, strict=True):
        mine = [r for r in records if family_of(r) == fam]
        lowest = min(lowest, _success_panel(ax, mine, shown, rest, counts))
        title = f"family {fam}: {FAMILY_TEXT.get(fam, fam)}\n({_counted(mine, len(mine))})"
        ax.set_title(title, fontsize=9)
    axs[0][0].set_ylim(max(0.0, 10 * np.floor(lowest / 10) - 10), 103)
    axs[0][0].set_ylabel("success rate [%] (Wilson 95 % CI)")
    handles, labels = axs[0][0].get_legend_handles_labels()
    if rest:
        handles.append(Patch(color=OTHERS, alpha=0.45))
        labels.append(f"the other {len(rest)} planners: from lowest to highest")
    fig.legend(
        handles, labels, loc="lower center", ncols=4, fontsize=8, bbox_to_anchor=(0.5, -0.01)
    )
    fig.suptitle("Success against the number of obstacles, per scenario family", fontsize=10)
    fig.subplots_adjust(bottom=0.26, top=0.8, wspace=0.08)
    return save(fig, folder / "benchmark_success")


def _budget_figure(records: list[Record], planners: list[str], folder: Path) -> list[Path]:
    """One row per planner group, time budget on the left and check budget on the right;
    the planners of the other groups in grey behind."""
    plt = pyplot()
    groups = planner_groups(planners)
    budgets = (
        ("plan_s", TIME_BUDGETS, "planning-time budget [s]"),
        ("checks", CHECK_BUDGETS, "budget of configuration checks"),
    )
    curves = {
        (p, name): 100 * np.array(solved_within([r for r in records if r.planner == p], name, b))
        for p in planners
        for name, b, _ in budgets
    }
    fig, axs = plt.subplots(
        len(groups),
        2,
        figsize=(11.5, 2.9 * len(groups) + 0.9),
        sharex="col",
        sharey=True,
        squeeze=False,
    )
    for row, (title, members) in zip(axs, groups, strict=True):
        for ax, (name, b, _) in zip(row, budgets, strict=True):
            for p in planners:
                if p not in members:
                    ax.step(b, curves[p, name], where="post", color=OTHERS, lw=0.8, zorder=1)
            for p in members:
                ax.step(
                    b,
                    curves[p, name],
                    where="post",
                    label=p,
                    zorder=2,
                    markevery=0.1,
                    ms=3.5,
                    **_style(p, planners),
                )
            ax.set_xscale("log")
            ax.grid(True, which="both", alpha=0.3)
            ax.set_ylim(0, 102)
        row[0].set_ylabel("solved within\nthe budget [%]")
        row[0].set_title(title, fontsize=9, loc="left")
        row[1].legend(fontsize=7.5, loc="center left", bbox_to_anchor=(1.02, 0.5))
    for ax, (_, _, label) in zip(axs[-1], budgets, strict=True):
        ax.set_xlabel(label)
    fams = " and ".join(families(records))
    fig.suptitle(
        f"Success against a budget: families {fams} and every obstacle count pooled "
        f"({_counted(records, len(records))})\ngrey: the planners of the other rows",
        fontsize=10,
    )
    fig.subplots_adjust(right=0.8, hspace=0.32, wspace=0.06, top=1 - 0.75 / fig.get_figheight())
    return save(fig, folder / "benchmark_budget")


def _distribution_figure(records: list[Record], planners: list[str], folder: Path) -> list[Path]:
    """Box plots of the successful plans per planner, one box per family."""
    from matplotlib.patches import Patch

    plt = pyplot()
    fams = families(records)
    k = len(fams)
    fig, axs = plt.subplots(1, 3, figsize=(12, 0.3 * k * len(planners) + 2.0), sharey=True)
    width = 0.8 / k
    for ax, (name, label, scale) in zip(
        axs,
        (
            ("dx_sum", r"end-point path length $\Delta X_{sum}$ [m]", 1.0),
            ("plan_s", "planning time [ms]", 1e3),
            ("checks", "configurations checked", 1.0),
        ),
        strict=True,
    ):
        for f, fam in enumerate(fams):
            data = [
                [
                    scale * metric(r, name)
                    for r in records
                    if r.planner == p and family_of(r) == fam and r.success
                ]
                or [np.nan]
                for p in planners
            ]
            pos = np.arange(len(planners)) + (f - (k - 1) / 2) * width
            colour = FAMILY_COLOURS.get(fam, "0.5")
            ax.boxplot(
                data,
                positions=pos,
                orientation="horizontal",
                widths=0.9 * width,
                patch_artist=True,
                manage_ticks=False,
                flierprops={"ms": 2.5, "markeredgecolor": colour},
                medianprops={"color": "k"},
                boxprops={"facecolor": colour, "alpha": 0.75},
            )
        ax.set_yticks(np.arange(len(planners)), planners)
        ax.set_ylim(len(planners) - 0.5, -0.5)
        ax.set_xlabel(label)
        ax.set_xscale("log")
    handles = [
        Patch(color=FAMILY_COLOURS.get(f, "0.5"), alpha=0.75, label=f"family {f}") for f in fams
    ]
    top = 1 - 0.8 / fig.get_figheight()
    fig.legend(
        handles=handles, loc="lower center", ncols=len(fams), fontsize=8, bbox_to_anchor=(0.5, top)
    )
    fig.suptitle("Successful plans per scenario family, every obstacle count pooled", fontsize=10)
    fig.subplots_adjust(top=top, wspace=0.08)
    return save(fig, folder / "benchmark_distributions")
