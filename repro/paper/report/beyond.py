"""REPORT.md's section on other arms: where the suite takes the paper's planners beyond
the PUMA560, and where their results are.  It reads no file: REPORT.md comes out of
``make reproduce`` alone, byte for byte, also from a wheel in an empty folder, and the arm
benchmarks are separate targets (``make benchmark-mbm``, ``make benchmark-arms``) whose
tables are in BENCHMARK.md and whose summaries are ``figures/mbm_summary.json`` and
``figures/bench-arm-ROBOT.json``."""

from __future__ import annotations


def beyond_section() -> list[str]:
    """The section's lines."""
    return [
        "## Beyond the PUMA560: other arms",
        "",
        "The paper's planners also run on other serial arms: MotionBenchMaker's UR5 and "
        "Panda, a KUKA iiwa, any URDF or DH table. The lattice moves joints 1..K and steers "
        "a control point, the origin of link K + 1 (the wrist centre for the PUMA560), and "
        "every parameter keeps its meaning ([docs/arms.md](docs/arms.md)). Table 1 "
        "rebuilt as such an arm and posed the paper's scenes gets the PUMA560's own plans "
        "move for move, away from contact (`tests/planners/test_arm.py`). Two separate "
        "targets test the paper's claim of fewer failures there, paired by problem or "
        "scenario with Holm's correction: `make benchmark-mbm` on MotionBenchMaker's "
        "problems and `make benchmark-arms` on the generated families of Sec. 5.3 posed to "
        "the UR5 and the Panda. Their tables are in "
        "[BENCHMARK.md](BENCHMARK.md#motionbenchmaker-problems-ur5-panda), their summaries "
        "in `figures/mbm_summary.json` and `figures/bench-arm-ROBOT.json`.",
        "",
        "Table 1's PUMA560 itself is checked against an independent model, the Robotics "
        "Toolbox's URDF: the same arm up to joint zeros and three link constants "
        "([docs/puma-crosscheck.md](docs/puma-crosscheck.md)); Table 1 is used as printed.",
        "",
    ]
