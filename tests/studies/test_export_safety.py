"""``repro export`` writes nothing a spreadsheet runs, and never over the file it reads."""

import csv
import dataclasses
import io
import json

from repro.cli import main
from repro.runs.record import Record
from repro.studies.export import csv_text, text_cell


def test_a_text_cell_that_starts_as_a_formula_is_neutralised():
    for bad in ("=1+1", "+SUM(A1)", "-2+3", "@cmd", "\tx", "\rx"):
        assert text_cell(bad) == "'" + bad
    assert text_cell("paper-5.1") == "paper-5.1"


def test_a_scenario_named_as_a_formula_exports_as_text(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", "paper-5.1", "--backend", "analytic", "--out", str(out)]) == 0
    rec = dataclasses.replace(Record.from_json(json.loads(out.read_text())), scenario="=2*3")
    (row,) = csv.DictReader(io.StringIO(csv_text([rec])))
    assert row["scenario"] == "'=2*3"
    assert not row["dtheta_sum_rad"].startswith("'")  # numbers stay numbers


def test_the_results_file_is_not_overwritten_by_its_export(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", "paper-5.1", "--backend", "analytic", "--out", str(out)]) == 0
    before = out.read_bytes()
    capsys.readouterr()
    assert main(["export", str(out), "--csv", str(out)]) == 2
    err = capsys.readouterr().err
    assert "is the results file being exported" in err and err.count("\n") == 1
    assert out.read_bytes() == before


def test_ompl_logs_keep_experiments_and_settings_apart(tmp_path, capsys):
    """Two experiments whose names sanitise alike once overwrote one log; a name with
    spaces lost all but its last word in OMPL's reader; a sweep's settings were one
    planner configuration."""
    from repro.studies.export import configuration, ompl_log_text, write_ompl_logs

    out = tmp_path / "p.json"
    assert main(["plan", "paper-5.1", "--backend", "analytic", "--out", str(out)]) == 0
    base = Record.from_json(json.loads(out.read_text()))
    a = dataclasses.replace(base, scenario="paper 5.1")
    b = dataclasses.replace(base, scenario="paper_5.1")
    c = dataclasses.replace(base, scenario="paper 5.1", overrides={"b": 0.5}, seed=1)
    paths = write_ompl_logs([a, b, c], tmp_path / "logs", "test")
    assert len(paths) == 2 and len(set(paths)) == 2 and all(p.is_file() for p in paths)
    text = ompl_log_text([a, c], "paper 5.1", "test")
    assert "Experiment paper_5.1\n" in text
    assert configuration(c) == "improved[b=0.5]" and configuration(a) == "improved"
    assert "2 planners" in text
