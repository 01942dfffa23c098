"""Planners: the paper's improved APF planner (Sec. 4.2-4.3) and the commonly used
APF+RRT method (Sec. 5.3).  Planners never import pybullet: they receive a world
(:class:`repro.world.World`) that answers collision queries, and an ``rng``."""

from .baseline import plan_baseline
from .common import PlanResult
from .improved import plan_improved

PLANNERS = {"improved": plan_improved, "baseline": plan_baseline}
"""The paper's two methods.  OMPL's RRT-Connect (``rrtconnect.py``) is an optional extra."""

__all__ = ["PLANNERS", "PlanResult", "plan_baseline", "plan_improved"]
