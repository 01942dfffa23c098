"""``repro sweep``'s grid and seeds are read strictly and checked whole before any file is
made; an error names the ``--param`` it is about."""

import pytest

from repro.cli import main
from repro.runs.bounds import parse_seeds
from repro.studies.sensitivity import parse_grid


def sweep(tmp_path, *args):
    out = tmp_path / "s.jsonl"
    code = main(["sweep", "paper-5.1", *args, "--out", str(out), "--no-progress"])
    return code, out


@pytest.mark.parametrize(
    "params,message",
    [
        (["b=-1"], "--param b: 'b' must"),
        (["b=0.5,-1", "eta=1,2"], "--param b: 'b' must"),
        (["b=1_0"], "--param b: cannot read '1_0' as float"),
        (["b=１"], "--param b: cannot read '１' as float"),
        (["max_steps=1.5"], "--param max_steps: cannot read '1.5' as int"),
        (["b=nan"], "--param b: 'b' must"),
        (["b=1", "b=2"], "--param b: given twice"),
        (["b=1,1.0"], "--param b: the value 1.0 is given twice"),
        (["b="], "--param b: no values"),
        (["rho0_from=centre", "b=0.5"], "--param rho0_from: 'rho0_from' = 'centre' needs"),
        (["b=0.5,2", "rho0_from=surface,centre"], "--param b=0.5, rho0_from=centre: "),
        (["link_radius=0.3"], "'start' puts the arm in collision"),
    ],
)
def test_a_bad_grid_is_refused_before_any_file(tmp_path, capsys, params, message):
    code, out = sweep(tmp_path, *[a for p in params for a in ("--param", p)])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert "--set" not in err[0]
    assert not out.exists()


@pytest.mark.parametrize("seeds", ["1_0", "１", "0-1_0", "x", "3-1", "0,-1", "0-99999999"])
def test_bad_seeds_are_refused_before_any_file(tmp_path, capsys, seeds):
    code, out = sweep(tmp_path, "--param", "b=1", "--seeds", seeds)
    assert code == 2 and "--seeds" in capsys.readouterr().err
    assert not out.exists()


def test_a_good_grid_reads_typed_values():
    grid = parse_grid(["b=0.5, 1", "max_steps=100", "goal_snap=true,False", "selection=eq17"])
    assert grid == {
        "b": [0.5, 1.0],
        "max_steps": [100],
        "goal_snap": [True, False],
        "selection": ["eq17"],
    }
    assert parse_seeds("0-3") == [0, 1, 2, 3] and parse_seeds("5, 7") == [5, 7]
    assert parse_grid([]) == {}  # one setting: the scenarios' own parameters


def test_a_sweep_larger_than_its_bound_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    many = ",".join(str(1 + i) for i in range(400))
    code = main(["sweep", "paper-5.1", "--param", f"eta={many}", "--param", f"k_att={many}",
                 "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "160000 plans, more than 100000" in err[0]
    code = main(["sweep", "paper-5.1", "paper-5.2", "--param", "b=1,2", "--seeds", "0-29999",
                 "--out", str(out)])
    assert code == 2 and "120000 plans" in capsys.readouterr().err
    assert not out.exists()
