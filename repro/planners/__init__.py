"""Planners: the paper's improved APF planner (Sec. 4.2-4.3), the commonly used APF+RRT
method (Sec. 5.3) and OMPL's RRT-Connect, behind one registry (:mod:`.registry`).

Planners never import pybullet: they receive a world (:class:`repro.world.base.World`)
that answers collision queries, a :class:`~repro.planners.problem.Problem`, the parameters
and a seed.
"""
