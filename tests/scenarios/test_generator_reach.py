"""A generated scenario's goal is reachable as written: rounded to the file's four places,
it once slipped inside the shoulder offset of joint 1's axis, so that ``repro bench --n``
of 259 or more stopped on a scenario the suite's own generator had made."""

import numpy as np

from repro.robot.ik import reach
from repro.scenarios.generator import generate, to_toml
from repro.scenarios.load import parse_scenario


def test_the_benchmark_scenario_that_slipped_out_of_reach_is_valid_now():
    ss = np.random.SeedSequence([2020, 1]).spawn(259)[258]  # bench-1b-258 of `--n 259`
    sc, _ = generate(1, np.random.default_rng(ss), "bench-1b-258", "head-on")
    assert reach(sc.goal).reachable
    parse_scenario(to_toml(sc), "bench-1b-258")  # the validator takes the file
