"""``repro identify``: one-step likelihoods of the paper's moves at Table 4's states under
each reading of its open choices, the most likely readings planned forward
(:mod:`repro.paper.identify`)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from ..paper.identify.forward import plan_forward
from ..paper.identify.run import identify, with_forward
from ..paper.identify.scoring import DRAWS, SEED
from ..paper.identify.space import readings
from ..paper.report.identify import write_identification
from .args import add_pool, int_in, output_folder, seed
from .commands import HELP
from .outdir import add_out_dir, enter_out_dir
from .warmup import say_compiling, warm_kernels

MAX_DRAWS = 10_000
"""The most draws per transition ``--draws`` takes (a probability resolved to 1e-4; the
work grows with the draws)."""


def register(sub) -> None:
    p = sub.add_parser(
        "identify",
        help=HELP["identify"],
        description="Put the arm at each known state of Table 4 and ask every reading for its "
        "next move (teacher-forced, DRAWS draws of the virtual target); plan the 10 most "
        "likely readings forward on Sec. 5.1 and 5.2 (cached in the results folder).",
    )
    add_out_dir(p)
    p.add_argument("--out", default="figures", help="output folder (default figures)")
    p.add_argument("--results", default="results", help="result cache folder (default results)")
    p.add_argument(
        "--draws",
        type=int_in(1, MAX_DRAWS),
        default=DRAWS,
        help=f"draws per transition, 1 to {MAX_DRAWS:,} (default {DRAWS}; the time grows with it)",
    )
    p.add_argument("--seed", type=seed, default=SEED, help=f"root seed (default {SEED})")
    p.add_argument("--no-forward", action="store_true", help="skip the forward check")
    add_pool(p, dask=False)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    enter_out_dir(args.out_dir)
    if not args.no_forward:
        output_folder(args.results)  # before the first plan
    output_folder(args.out)  # a file or a path through one is named before any work
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    warm_kernels()
    t0 = time.perf_counter()
    space = readings()
    done = [0]

    def tick(n: int) -> None:
        done[0] += n
        if not args.no_progress and (done[0] % 1000 < n or done[0] == len(space)):
            print(f"identify: {done[0]}/{len(space)} readings", file=sys.stderr, flush=True)

    workers = args.workers or os.cpu_count() or 1
    ident = identify(args.draws, args.seed, space, tick, workers)
    if not args.no_forward:
        forward = plan_forward(args.results, args.workers, not args.no_progress, say_compiling)
        ident = with_forward(ident, forward)
    paths = write_identification(ident, out)
    for path in paths:
        print(f"wrote {path}", file=sys.stderr)
    print(f"identify: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0
