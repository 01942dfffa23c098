"""``make bench``'s command-line latencies: each row states its value, its goal and whether
it met it (nothing is asserted of the machine), and the compare's scenarios are the same
every run."""

from repro.studies.latency import TABLE_HEAD, Latency, compare_scenarios


def test_a_row_states_value_goal_and_verdict() -> None:
    columns = TABLE_HEAD.splitlines()[0].count("|")
    met = Latency("`repro plan`", 0.94, 1.05, 0.9, floor=0.7).row()
    assert met == "| `repro plan` | 0.94 s | ≤ 1.05 s | 1.34 | met | 0.90 s |"
    assert met.count("|") == columns
    late = Latency("`repro compare`", 2.5, 2.0, 2.4, compiled=True).row()
    assert "| ≤ 2.00 s | – | not met (a run compiled: not a cached start) |" in late
    assert "| – | – | floor |" in Latency("numba alone", 0.7, None, 0.7).row()


def test_the_compare_scenarios_are_the_same_every_run(tmp_path) -> None:
    first = compare_scenarios(tmp_path / "a")
    second = compare_scenarios(tmp_path / "b")
    assert first[:2] == ["paper-5.1", "paper-5.2"] and len(first) == 8
    texts = [[open(p).read() for p in specs[2:]] for specs in (first, second)]
    assert texts[0] == texts[1]
