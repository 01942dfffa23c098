"""``repro plan`` for an arm scenario (a shipped arm or ``--robot FILE.urdf``): one plan
of an arm planner among exact primitives, its path re-checked densely."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown, write_json_atomic
from ..errors import ReproError
from ..planners.arm.lattice import ArmProblem, ArmSettings
from ..planners.arm.registry import arm_planners, plan_arm
from ..planners.arm.result import measure
from ..planners.overrides import params_from_mapping, parse_set_option
from ..planners.params import PlannerParams
from ..robot.arms import arm, robot_of
from ..scenarios.arm import parse_arm_scenario
from ..world.arm_world import ArmWorld

ARM_TIME_LIMIT = 60.0
"""s: an arm plan's wall-clock guard without ``--time-limit``."""


def run_arm_plan(args: argparse.Namespace, text: str) -> int:
    """Plan the arm scenario ``text`` (the file ``args.scenario``) as the options say."""
    if "--backend" in sys.argv[2:]:
        raise ReproError(
            "--backend chooses the PUMA560's collision world; an arm plans among its "
            "scenario's exact primitives (leave --backend out)"
        )
    if args.robot == "puma560":
        raise ReproError(
            f"--robot puma560: {shown(args.scenario)} is an arm scenario (a joint start and "
            "goal among primitives); the PUMA560 plans the paper's scenarios (e.g. paper-5.1)"
        )
    chain = None if args.robot is None else robot_of(args.robot)
    sc = parse_arm_scenario(text, args.scenario, chain)
    chain = chain or arm(sc.robot)
    arm_planners([args.planner])
    params = params_from_mapping(parse_set_option(args.set or []), PlannerParams())
    limit = args.time_limit or ARM_TIME_LIMIT
    settings = ArmSettings(args.moved_joints, args.wrist, limit)
    settings.moved(chain.name, chain.dof)  # validated before any planning
    world = ArmWorld(chain, sc.obstacles)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    # the first plan compiles or loads the kernels it meets: planned again, the same plan
    # (one seed, one rng), so that the time recorded includes neither
    plan_arm(args.planner, world, problem, params, settings, args.seed)
    plan = plan_arm(args.planner, world, problem, params, settings, args.seed)
    result = measure(plan, world, args.planner, sc.name, args.seed, sc.goal)
    if args.out:
        write_json_atomic(args.out, {"arm_result": result.to_json(), "scenario": text})
    status = "reached the goal configuration" if result.success else f"FAILED: {result.reason}"
    check = "free" if result.dense_valid else "COLLIDES"
    print(
        f"{sc.name} {args.planner} seed {args.seed} ({chain.name}, {chain.dof} joints): "
        f"{status}; {len(result.path) - 1} moves, path length {result.joint_length:.3f} rad "
        f"(L2), tip travel {result.dx_sum:.3f} m, least clearance {result.min_clearance:.4f} m "
        f"(dense re-check: {check}), {result.checks} checks, {result.motion_checks} motion "
        f"checks, {result.plan_s * 1e3:.1f} ms",
        file=sys.stderr,
    )
    if args.out:
        print(f"wrote {shown(args.out)}", file=sys.stderr)
    return 0 if result.success else 1
