"""The scheduler of ``reproduce``'s jobs: a worker is handed one job at a time, the others
wait where this process can take them back (the last first)."""

from __future__ import annotations

import os
import time

import pytest

from exopin.jobs import Done, Scheduler

RAN_HERE: list[int] = []
PREPARED: list[str] = []
PARENT = os.getpid()


def _blocked(gate: str) -> int:
    """Wait (at most a minute) until the file ``gate`` exists."""
    for _ in range(6000):
        if os.path.exists(gate):
            break
        time.sleep(0.01)
    return os.getpid()


def _prepared() -> tuple[list[str], bool]:
    return list(PREPARED), os.getpid() != PARENT


def _quick(k: int) -> tuple[int, int]:
    RAN_HERE.append(k)  # only a run in this process changes this process's list
    return k, os.getpid()


def _gone(pid: int, wait: float = 10.0) -> bool:
    """True once process ``pid`` has ended (reaped, or a zombie no one has reaped yet)."""
    for _ in range(int(wait / 0.01)):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                    return True
        except OSError:
            pass
        time.sleep(0.01)
    return False


class Gate(str):
    """A file name a blocked job waits for; :meth:`set` makes the file."""

    def set(self) -> None:
        open(self, "w").close()


@pytest.fixture()
def gate(tmp_path):
    g = Gate(tmp_path / "open")
    yield g
    g.set()  # a job still blocked ends


def test_a_busy_worker_holds_one_job_and_this_process_takes_the_rest_last_first(gate):
    RAN_HERE.clear()
    with Scheduler(1) as jobs:
        _busy_worker(jobs, gate)


def _busy_worker(jobs, gate):
    first = jobs.submit(_blocked, str(gate))
    rest = [jobs.submit(_quick, k) for k in range(4)]
    assert first.future is not None and all(j.future is None for j in rest)  # none handed out ahead
    jobs.help()
    assert RAN_HERE == [3, 2, 1, 0]
    assert [j.result() for j in rest] == [(k, os.getpid()) for k in range(4)]
    assert not first.done()
    gate.set()
    assert first.result() != os.getpid()


def test_a_free_worker_gets_the_next_job():
    with Scheduler(1) as jobs:
        submitted = [jobs.submit(_quick, k) for k in range(3)]
        results = [j.result() for j in submitted]
    assert [k for k, _ in results] == [0, 1, 2]
    assert results[0][1] != os.getpid()  # the first went to the worker at once


def test_result_of_a_queued_job_runs_it_here(gate):
    RAN_HERE.clear()
    with Scheduler(1) as jobs:
        jobs.submit(_blocked, str(gate))
        queued = jobs.submit(_quick, 7)
        assert queued.result() == (7, os.getpid())
        assert RAN_HERE == [7]
        jobs.help()  # nothing left
        assert RAN_HERE == [7]
        gate.set()


def test_prepare_runs_in_each_worker_as_it_starts_not_here():
    def prepare():
        PREPARED.append("loaded")

    with Scheduler(1, prepare=prepare) as jobs:
        assert jobs.pool is None  # no job yet: no pool
        seen = jobs.submit(_prepared).result()
    assert seen == (["loaded"], True)  # run by the worker, which had prepared once
    assert PREPARED == []  # not here


def test_a_failed_block_kills_the_workers(gate):
    with pytest.raises(KeyError):
        with Scheduler(1) as jobs:
            job = jobs.submit(_blocked, str(gate))
            pids = list(jobs.pool._processes)
            raise KeyError("stop")
    assert pids and all(_gone(pid) for pid in pids)
    assert jobs.pool is None and job.future is not None


def test_without_workers_every_job_runs_at_once():
    jobs = Scheduler(0)
    job = jobs.submit(_quick, 1)
    assert isinstance(job, Done) and job.done() and job.result() == (1, os.getpid())


def _pid() -> int:
    return os.getpid()


def test_away_jobs_are_never_taken_back_while_a_worker_lives(gate):
    """help() leaves the ``away`` jobs to the worker; result() of one waits for the worker."""
    RAN_HERE.clear()
    with Scheduler(1) as jobs:
        first = jobs.submit(_blocked, str(gate))
        away = [jobs.submit(_quick, k, away=True) for k in range(3)]
        mine = jobs.submit(_quick, 9)
        jobs.help()
        assert RAN_HERE == [9] and mine.result() == (9, os.getpid())
        assert not any(j.done() for j in away)
        gate.set()
        results = [j.result() for j in away]
    assert [k for k, _ in results] == [0, 1, 2]
    assert all(pid not in (os.getpid(),) for _, pid in results) and RAN_HERE == [9]
    assert first.result() != os.getpid()


def test_a_worker_is_handed_one_away_job_ahead_and_no_other(gate):
    with Scheduler(1) as jobs:
        jobs.submit(_blocked, str(gate))
        ahead = jobs.submit(_quick, 1, away=True)
        behind = jobs.submit(_quick, 2, away=True)
        plain = jobs.submit(_quick, 3)
        assert ahead.future is not None  # one more away job in the worker's queue
        assert behind.future is None and plain.future is None
        gate.set()
        assert [j.result()[0] for j in (ahead, behind, plain)] == [1, 2, 3]


def test_away_jobs_run_here_once_the_workers_are_gone(gate):
    """A pool that refuses jobs (shut down or broken) leaves them to this process: no wait forever."""
    with Scheduler(1) as jobs:
        jobs.submit(_blocked, str(gate))
        jobs.submit(_quick, 0, away=True)  # handed ahead
        queued = jobs.submit(_quick, 5, away=True)
        jobs.pool.shutdown(wait=False, cancel_futures=True)
        gate.set()
        for _ in range(1000):  # the pool refuses the next job once the worker's are done
            if jobs.broken:
                break
            time.sleep(0.01)
        assert jobs.broken
        assert queued.result() == (5, os.getpid())


def test_start_forks_the_workers_before_any_job_and_prepare_may_be_named():
    with Scheduler(1, prepare=f"{__name__}:_note_prepared") as jobs:
        jobs.start()
        pids = list(jobs.pool._processes)
        assert pids and os.getpid() not in pids  # forked now, not at the first job
        seen = jobs.submit(_prepared).result()
    assert seen == (["named"], True) and PREPARED == []


def _note_prepared() -> None:
    PREPARED.append("named")


def _fail_to_start() -> None:
    raise RuntimeError("no matplotlib here")


def test_a_worker_that_cannot_start_leaves_its_jobs_to_this_process():
    RAN_HERE.clear()
    with Scheduler(1, prepare=_fail_to_start) as jobs:
        away = [jobs.submit(_quick, k, away=True) for k in range(3)]
        assert [j.result() for j in away] == [(k, os.getpid()) for k in range(3)]
    assert RAN_HERE == [0, 1, 2] and jobs.pool is None
