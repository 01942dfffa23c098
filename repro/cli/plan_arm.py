"""``repro plan`` for an arm scenario (a shipped arm or ``--robot FILE.urdf``): one plan
of an arm planner among exact primitives, its path re-checked densely."""

from __future__ import annotations

import argparse
import sys

from ..atomic import shown, write_json_atomic
from ..errors import ReproError
from ..planners.arm.lattice import TIME_LIMIT, ArmProblem, ArmSettings
from ..planners.arm.registry import arm_planners, plan_arm
from ..planners.arm.result import measure
from ..planners.overrides import params_from_mapping, parse_set_option
from ..planners.params import PlannerParams
from ..robot.arms import arm, robot_of
from ..robot.chain import Chain
from ..runs.task import resolve_params
from ..scenarios.arm import paper_scene_for, parse_arm_scenario
from ..scenarios.model import Scenario
from ..world.arm_world import ArmWorld
from ..world.primitives import Primitive


def run_arm_plan(args: argparse.Namespace, text: str) -> int:
    """Plan the arm scenario ``text`` (the file ``args.scenario``) as the options say."""
    refuse_backend()
    if args.robot == "puma560":
        raise ReproError(
            f"--robot puma560: {shown(args.scenario)} is an arm scenario (a joint start and "
            "goal among primitives); the PUMA560 plans the paper's scenarios (e.g. paper-5.1)"
        )
    chain = None if args.robot is None else robot_of(args.robot)
    sc = parse_arm_scenario(text, args.scenario, chain)
    chain = chain or arm(sc.robot)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    params = params_from_mapping(parse_set_option(args.set or []), PlannerParams())
    return plan_and_report(args, chain, sc.obstacles, problem, params, {"scenario": text})


def run_paper_scene(args: argparse.Namespace, scenario: Scenario) -> int:
    """Plan the PUMA560 scenario ``scenario`` with the arm ``args.robot``
    (:func:`~repro.scenarios.arm.paper_scene_for`: the scene at the arm's joint 1, the goal
    point for its control point, the start its zero configuration)."""
    refuse_backend()
    chain = robot_of(args.robot)
    obstacles, problem = paper_scene_for(scenario, chain)
    params = resolve_params(scenario, parse_set_option(args.set or []))
    meta = {"paper_scenario": scenario.name, "robot": args.robot}
    return plan_and_report(args, chain, obstacles, problem, params, meta)


def refuse_backend() -> None:
    if "--backend" in sys.argv[2:]:
        raise ReproError(
            "--backend chooses the PUMA560's collision world; another arm plans among its "
            "scenario's exact primitives (leave --backend out)"
        )


def plan_and_report(
    args: argparse.Namespace,
    chain: Chain,
    obstacles: tuple[Primitive, ...],
    problem: ArmProblem,
    params: PlannerParams,
    meta: dict,
) -> int:
    """One plan of ``args.planner``, timed without compilation, re-checked, summarised on
    stderr and written to ``args.out`` with ``meta``; exit 0 when it reached the goal."""
    arm_planners([args.planner])
    settings = ArmSettings(args.moved_joints, args.wrist, args.time_limit or TIME_LIMIT)
    settings.moved(chain.name, chain.dof)  # validated before any planning
    world = ArmWorld(chain, obstacles)
    # the first plan compiles or loads the kernels it meets: planned again, the same plan
    # (one seed, one rng), so that the time recorded includes neither
    plan_arm(args.planner, world, problem, params, settings, args.seed)
    plan = plan_arm(args.planner, world, problem, params, settings, args.seed)
    result = measure(plan, world, args.planner, problem, args.seed, params, settings)
    if args.out:
        write_json_atomic(args.out, {"arm_result": result.to_json(), **meta})
    goal = "goal configuration" if problem.goal is not None else "goal"
    status = f"reached the {goal}" if result.success else f"FAILED: {result.reason}"
    check = "free" if result.dense_valid else "COLLIDES"
    print(
        f"{problem.name} {args.planner} seed {args.seed} ({chain.name}, {chain.dof} joints): "
        f"{status}; {len(result.path) - 1} moves, path length {result.joint_length:.3f} rad "
        f"(L2), tip travel {result.dx_sum:.3f} m, least clearance {result.min_clearance:.4f} m "
        f"(dense re-check: {check}), {result.checks} checks, {result.motion_checks} motion "
        f"checks, {result.plan_s * 1e3:.1f} ms",
        file=sys.stderr,
    )
    if args.out:
        print(f"wrote {shown(args.out)}", file=sys.stderr)
    return 0 if result.success else 1
