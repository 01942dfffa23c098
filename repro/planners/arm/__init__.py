"""Planners for any serial arm among exact primitives (:mod:`repro.world.arm_world`):
the paper's two planners on n joints (:mod:`.lattice`), OMPL's in the arm's full joint
space (:mod:`.ompl`), all on one counted checker (:mod:`.checker`), with results that
re-check their paths densely (:mod:`.result`).

The PUMA560 planners of :mod:`repro.planners` stay as they are (Table 1's structure,
compiled for it); these take a :class:`~repro.robot.chain.Chain` and a joint-space goal,
as MotionBenchMaker poses its problems.
"""
