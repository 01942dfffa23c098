from repro.robot.ik import reach_residual


def test_reach_residual():
    assert reach_residual((0.35, -0.25, 0.40))[0] < 1e-6
    assert reach_residual((1.5, 0.0, 0.0))[0] > 0.5
