"""A real ``repro sweep`` with two workers, stopped by a signal to its main process alone:
no worker outlives it, SIGINT and SIGTERM exit 130 within seconds keeping finished lines
(SIGINT also when the sweep was started with it ignored, as a shell script's ``&`` starts
it), a second sweep on the same file is refused while the first runs, and a re-run
resumes."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import repro.runs.execute as ex
from repro.runs.store import ResultLines
from repro.runs.task import Task

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc"),
]

REPRO = [sys.executable, "-m", "repro.cli"]
IN_BACKGROUND = [
    sys.executable,
    "-c",
    "import signal, runpy\n"
    "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"  # what `repro sweep ... &` inherits
    "runpy.run_module('repro.cli', run_name='__main__', alter_sys=True)\n",
]
"""``repro`` started with SIGINT ignored."""
SWEEP = ["sweep", "paper-5.1", "paper-5.2", "--param", "b=0.5,1,1.5,2", "--seeds", "0-199"]
"""1600 small tasks: far more than the seconds each test lets the sweep run."""
START_TIMEOUT = 40.0
"""How long the sweep may take to start its workers and write a line, s (a loaded
machine)."""
WORKER_GRACE = 5.0
"""Every worker must be gone this long after its parent was killed, s."""


def state(pid: int) -> tuple[str, int] | None:
    """(state, parent pid) of a live process, None once it is gone or a zombie."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text.rsplit(")", 1)[1].split()
    return None if fields[0] in "ZXx" else (fields[0], int(fields[1]))


def children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (s := state(int(entry.name))) and s[1] == pid:
            out.append(int(entry.name))
    return out


def lines(out: Path) -> list[bytes]:
    return out.read_bytes().splitlines() if out.exists() else []


def wait_until(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.05)


class Sweep:
    """A ``repro sweep`` subprocess in its own session, its stderr in a file."""

    def __init__(
        self,
        tmp: Path,
        out: Path,
        progress: bool = False,
        repro=REPRO,
        workers: int = 2,
        command: list[str] = SWEEP,
    ) -> None:
        self.err = tmp / f"stderr-{time.monotonic_ns()}.txt"
        backend = [] if "--robot" in command else ["--backend", "analytic"]
        args = [*command, *backend, "--workers", str(workers), "--out", str(out)]
        with open(self.err, "wb") as err:
            self.proc = subprocess.Popen(
                [*repro, *args, *([] if progress else ["--no-progress"])],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=err,
                start_new_session=True,
            )
        self.workers: list[int] = []

    def wait_for_work(self, out: Path, more_than: int = 0) -> int:
        """Wait until both workers run and the file has grown; the number of lines."""

        def running() -> bool:
            assert self.proc.poll() is None, self.stderr()
            self.workers = sorted(set(self.workers) | set(children(self.proc.pid)))
            return len(self.workers) >= 2 and len(lines(out)) > more_than

        wait_until(running, START_TIMEOUT, "two workers and a finished line")
        return len(lines(out))

    def stderr(self) -> str:
        return self.err.read_text(errors="replace")

    def assert_workers_gone(self) -> None:
        wait_until(lambda: not any(state(w) for w in self.workers), WORKER_GRACE, "workers to die")

    def cleanup(self) -> None:
        for pid in [*self.workers, self.proc.pid]:
            if state(pid):
                os.kill(pid, signal.SIGKILL)
        self.proc.wait(timeout=10)


@pytest.fixture
def sweeps():
    started: list[Sweep] = []
    yield started
    for s in started:
        s.cleanup()


def complete_records(out: Path) -> list[dict]:
    data = out.read_bytes()
    assert data.endswith(b"\n")
    return [json.loads(line) for line in data.splitlines()]


def test_sigkill_of_the_parent_takes_the_workers(tmp_path, sweeps):
    out = tmp_path / "k.jsonl"
    sweeps.append(s := Sweep(tmp_path, out))
    s.wait_for_work(out)
    os.kill(s.proc.pid, signal.SIGKILL)
    assert s.proc.wait(timeout=10) == -signal.SIGKILL
    s.assert_workers_gone()


def test_sigterm_exits_130_keeps_finished_lines_and_resumes(tmp_path, sweeps):
    out = tmp_path / "t.jsonl"
    sweeps.append(s := Sweep(tmp_path, out))
    seen = s.wait_for_work(out)
    os.kill(s.proc.pid, signal.SIGTERM)
    assert s.proc.wait(timeout=20) == 130, s.stderr()
    s.assert_workers_gone()
    assert s.stderr().rstrip().splitlines()[-1] == "repro: interrupted"
    kept = complete_records(out)
    assert len(kept) >= seen
    sweeps.append(again := Sweep(tmp_path, out))  # resumes: adds lines, repeats none
    again.wait_for_work(out, more_than=len(kept))
    os.kill(again.proc.pid, signal.SIGTERM)
    assert again.proc.wait(timeout=20) == 130, again.stderr()
    records = complete_records(out)
    assert records[: len(kept)] == kept
    assert len(records) > len(kept)
    assert len({r["task_id"] for r in records}) == len(records)


def test_sigint_to_the_parent_alone_stops_within_seconds(tmp_path, sweeps):
    out = tmp_path / "i.jsonl"
    sweeps.append(s := Sweep(tmp_path, out, progress=True, repro=IN_BACKGROUND))
    s.wait_for_work(out)
    second = subprocess.run(  # a second sweep on the same file, while the first runs
        [*REPRO, "sweep", "paper-5.1", "--param", "b=1", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert second.returncode == 2
    assert second.stderr.strip().splitlines() == [
        f"repro: error: {out}: in use by another run writing to it now; wait for it to end "
        "or give another output file"
    ]
    seen = len(lines(out))
    t0 = time.monotonic()
    os.kill(s.proc.pid, signal.SIGINT)
    assert s.proc.wait(timeout=20) == 130, s.stderr()
    assert time.monotonic() - t0 < 10
    s.assert_workers_gone()
    # the bar is closed before the message: nothing is drawn after it
    assert s.stderr().rstrip().splitlines()[-1] == "repro: interrupted"
    kept = complete_records(out)
    assert seen <= len(kept) < 1600
    assert len({r["task_id"] for r in kept}) == len(kept)


ARM_COMPARE = [
    "compare",
    str(Path(__file__).resolve().parents[2] / "scenarios" / "mbm" / "ur5" / "box"),
    "--robot",
    "ur5",
    "--planners",
    "improved,baseline",
    "--seeds",
    "0-9",
]
"""4,000 plans of the UR5 among MotionBenchMaker's boxes (100 problems x 2 planners x the
two wrist readings x 10 seeds): far more than the test lets run."""


def test_an_arm_compare_is_interrupted_locked_and_resumed_as_a_sweep_is(tmp_path, sweeps):
    """Another arm's compare runs on the one runner: SIGINT exits 130 keeping its finished
    lines, a second compare into the same folder is refused while it runs, and a rerun
    resumes (an arm compare once wrote nothing at SIGINT and let two runs write one
    file)."""
    folder = tmp_path / "arm"
    out = folder / "compare.jsonl"
    sweeps.append(s := Sweep(tmp_path, folder, repro=IN_BACKGROUND, command=ARM_COMPARE))
    s.wait_for_work(out)
    second = subprocess.run(
        [*REPRO, *ARM_COMPARE, "--out", str(folder), "--no-progress"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert second.returncode == 2, second.stderr
    assert second.stderr.strip().splitlines() == [
        f"repro: error: {out}: in use by another run writing to it now; wait for it to end "
        "or give another output file"
    ]
    os.kill(s.proc.pid, signal.SIGINT)
    assert s.proc.wait(timeout=20) == 130, s.stderr()
    s.assert_workers_gone()
    assert s.stderr().rstrip().splitlines()[-1] == "repro: interrupted"
    kept = complete_records(out)
    assert 0 < len(kept) < 4000 and all(r["robot"] == "ur5" for r in kept), kept[:1]
    sweeps.append(again := Sweep(tmp_path, folder, command=ARM_COMPARE))
    again.wait_for_work(out, more_than=len(kept))
    os.kill(again.proc.pid, signal.SIGTERM)
    assert again.proc.wait(timeout=20) == 130, again.stderr()
    records = complete_records(out)
    assert records[: len(kept)] == kept and len(records) > len(kept)
    assert len({r["task_id"] for r in records}) == len(records)


def test_a_killed_worker_ends_an_arm_compare_in_one_line_and_a_rerun_resumes(tmp_path, sweeps):
    """A worker of an arm compare killed mid-run once could leave it running for ever:
    the run ends within seconds, exit 2, in one line saying what happened and what to do,
    its other worker gone; a rerun adds to what was kept."""
    folder = tmp_path / "arm"
    out = folder / "compare.jsonl"
    sweeps.append(s := Sweep(tmp_path, folder, command=ARM_COMPARE))
    s.wait_for_work(out)
    os.kill(s.workers[0], signal.SIGKILL)
    assert s.proc.wait(timeout=20) == 2, s.stderr()
    s.assert_workers_gone()
    last = s.stderr().rstrip().splitlines()[-1]
    assert last.startswith("repro: error: a planning worker died (killed, or out of memory)")
    assert last.endswith("run the command again to resume"), last
    kept = complete_records(out)
    sweeps.append(again := Sweep(tmp_path, folder, command=ARM_COMPARE))
    again.wait_for_work(out, more_than=len(kept))
    os.kill(again.proc.pid, signal.SIGTERM)
    assert again.proc.wait(timeout=20) == 130, again.stderr()
    assert complete_records(out)[: len(kept)] == kept


def sleeper(task):
    time.sleep(60)


def test_an_interrupt_cancels_queued_tasks_and_stops_busy_workers(tmp_path, monkeypatch):
    monkeypatch.setattr(ex, "run_task", sleeper)  # the forked workers inherit it
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = None
    try:
        main = threading.main_thread().ident
        timer = threading.Timer(1.5, signal.pthread_kill, (main, signal.SIGINT))
        ts = [Task.make("paper-5.1", "improved", s, "analytic") for s in range(6)]
        others = set(children(os.getpid()))  # e.g. what earlier tests started
        t0 = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            ex.execute(ts, ResultLines(tmp_path / "s.jsonl"), workers=2, progress=False)
        assert time.monotonic() - t0 < 10  # not the 60 s the busy workers would sleep
        assert set(children(os.getpid())) <= others  # the workers are gone
    finally:
        if timer is not None:
            timer.cancel()
        signal.signal(signal.SIGINT, signal.SIG_DFL if before is None else before)


@pytest.mark.parametrize("attempt", range(8))
def test_sigterm_to_the_process_group_exits_130_keeping_finished_lines(tmp_path, sweeps, attempt):
    """What ``timeout``, CI and SLURM send: the workers get the SIGTERM with the run, and
    the pool they leave broken is an interrupt, not a failed task."""
    out = tmp_path / "g.jsonl"
    sweeps.append(s := Sweep(tmp_path, out))
    seen = s.wait_for_work(out)
    os.killpg(s.proc.pid, signal.SIGTERM)
    assert s.proc.wait(timeout=20) == 130, s.stderr()
    assert s.stderr().rstrip().splitlines()[-1] == "repro: interrupted", s.stderr()
    assert len(complete_records(out)) >= seen


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGKILL])
def test_a_huge_worker_count_is_capped_and_its_pool_ends_with_the_run(tmp_path, sweeps, stop):
    """``--workers 10000`` once forked about 2,200 workers, ignored SIGTERM for minutes and
    left about 80 orphans after a SIGKILL of the parent."""
    from repro.runs.bounds import WORKERS_PER_CORE

    out = tmp_path / "w.jsonl"
    sweeps.append(s := Sweep(tmp_path, out, workers=10000))
    s.wait_for_work(out)
    cap = WORKERS_PER_CORE * (os.cpu_count() or 1)
    assert f"--workers 10000 capped at {cap}" in s.stderr(), s.stderr()
    time.sleep(1.0)  # let the pool start the rest of its workers
    s.workers = sorted(set(s.workers) | set(children(s.proc.pid)))
    assert 2 <= len(s.workers) <= cap, s.workers
    t0 = time.monotonic()
    os.kill(s.proc.pid, stop)
    code = s.proc.wait(timeout=20)
    assert code == (130 if stop == signal.SIGTERM else -signal.SIGKILL), s.stderr()
    assert time.monotonic() - t0 < 10
    s.assert_workers_gone()
