"""The paper's own numbers, typed in from Sec. 5 (Tables 4-7 and the text).

A run is (s_sum, dtheta_sum, dx_sum, extreme) with ``None`` for the paper's infinity
(a failed plan); ``extreme`` is True, False or None (failed).
"""

from __future__ import annotations

INF = None

SEC51 = {"s_sum": 52, "dtheta_sum": 4.1783, "dx_sum": 1.2232, "extreme_points": []}
"""Sec. 5.1: one obstacle, no extreme point."""

SEC52 = {"s_sum": 59, "dtheta_sum": 4.2158, "dx_sum": 1.4400, "extreme_points": [21, 24]}
"""Sec. 5.2: three obstacles, jump-outs at steps 21 and 24."""

TABLE4 = [
    (1, (0.4519, 0.1491, -0.4195)),
    (2, (0.4513, 0.1491, -0.4060)),
    (3, (0.4502, 0.1491, -0.3924)),
    (19, (0.4627, 0.1346, -0.1789)),
    (20, (0.4812, 0.1340, -0.1606)),
    (21, (0.4812, 0.1340, -0.1606)),
    (22, (0.4549, 0.1349, -0.1678)),
    (23, (0.4730, 0.1343, -0.1498)),
    (24, (0.4775, 0.1342, -0.1350)),
    (25, (0.4775, 0.1342, -0.1350)),
    (26, (0.4468, 0.1351, -0.1569)),
    (64, (0.3251, -0.1284, 0.7131)),
    (65, (0.3150, -0.1318, 0.7233)),
    (66, (0.2000, -0.1500, 0.7200)),
]
"""Table 4: step and wrist-centre position TT (x y z), m, of the 5.2 path."""


def _run(s, th, dx, ext):
    return {"s_sum": s, "dtheta_sum": th, "dx_sum": dx, "extreme": ext}


_F = _run(INF, INF, INF, None)

# Each row: (improved, baseline), "outside" and "inside" the parentheses.
TABLES = {
    5: [
        (_run(44, 3.5500, 1.4616, False), _run(45, 3.5500, 1.5082, False)),
        (_run(52, 4.2412, 1.3254, False), _run(53, 4.2097, 1.5204, False)),
        (_run(44, 3.6757, 1.4493, False), _run(46, 3.6128, 1.4825, False)),
        (_run(51, 3.8642, 1.4639, False), _run(56, 4.0527, 1.5969, False)),
        (_run(48, 3.2358, 1.5348, False), _run(48, 3.3615, 1.5828, False)),
        (_run(50, 3.8327, 1.5411, False), _run(54, 4.0527, 1.4013, False)),
    ],
    6: [
        (_run(64, 5.5292, 1.4867, False), _run(113, 8.4195, 2.2876, True)),
        (_run(58, 4.4726, 1.3254, True), _run(53, 4.3354, 1.5356, False)),
        (_run(70, 5.9062, 1.5150, False), _run(119, 8.8593, 2.1116, True)),
        (_run(70, 5.8434, 1.5056, False), _F),
        (_run(72, 5.9690, 1.5247, False), _run(113, 11.0898, 2.5900, True)),
        (_run(128, 6.4088, 1.5740, True), _F),
    ],
    7: [
        (_run(78, 6.5973, 1.5905, False), _run(105, 8.9850, 2.2011, True)),
        (_run(84, 6.6602, 1.6221, True), _run(150, 12.4093, 2.7519, True)),
        (_run(91, 6.6403, 1.7230, False), _F),
        (_run(114, 6.8801, 1.8434, True), _run(130, 10.4301, 2.1753, True)),
        (_F, _F),
        (_run(143, 7.2257, 1.7650, True), _F),
    ],
}
"""Tables 5-7: one, two, and three or more obstacles."""

HEADLINE = {
    "extreme": 27.78,
    "failure": 22.22,
    "steps": 27.37,
    "angle": 31.66,
    "distance": 28.77,
}
"""Sec. 5.3's five headline reductions, %."""
