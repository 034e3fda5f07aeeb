"""The scheduler of ``reproduce``'s jobs: a worker is handed one job at a time, the others
wait where this process can take them back (the last first)."""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from concurrent.futures import ProcessPoolExecutor

import pytest

from exopin.paper.jobs import Done, Scheduler

RAN_HERE: list[int] = []


def _blocked(gate: str) -> int:
    """Wait (at most a minute) until the file ``gate`` exists."""
    for _ in range(6000):
        if os.path.exists(gate):
            break
        time.sleep(0.01)
    return os.getpid()


def _quick(k: int) -> tuple[int, int]:
    RAN_HERE.append(k)  # only a run in this process changes this process's list
    return k, os.getpid()


class Gate(str):
    """A file name a blocked job waits for; :meth:`set` makes the file."""

    def set(self) -> None:
        open(self, "w").close()


@pytest.fixture()
def one_worker(tmp_path):
    ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else None)
    gate = Gate(tmp_path / "open")
    pool = ProcessPoolExecutor(max_workers=1, mp_context=ctx)
    yield pool, gate
    gate.set()
    pool.shutdown(wait=True, cancel_futures=True)


def test_a_busy_worker_holds_one_job_and_this_process_takes_the_rest_last_first(one_worker):
    pool, gate = one_worker
    RAN_HERE.clear()
    jobs = Scheduler(pool, 1)
    first = jobs.submit(_blocked, str(gate))
    rest = [jobs.submit(_quick, k) for k in range(4)]
    assert first.future is not None and all(j.future is None for j in rest)  # none handed out ahead
    jobs.help()
    assert RAN_HERE == [3, 2, 1, 0]
    assert [j.result() for j in rest] == [(k, os.getpid()) for k in range(4)]
    assert not first.done()
    gate.set()
    assert first.result() != os.getpid()


def test_a_free_worker_gets_the_next_job(one_worker):
    pool, gate = one_worker
    gate.set()
    jobs = Scheduler(pool, 1)
    submitted = [jobs.submit(_quick, k) for k in range(3)]
    results = [j.result() for j in submitted]
    assert [k for k, _ in results] == [0, 1, 2]
    assert results[0][1] != os.getpid()  # the first went to the worker at once


def test_result_of_a_queued_job_runs_it_here(one_worker):
    pool, gate = one_worker
    RAN_HERE.clear()
    jobs = Scheduler(pool, 1)
    jobs.submit(_blocked, str(gate))
    queued = jobs.submit(_quick, 7)
    assert queued.result() == (7, os.getpid())
    assert RAN_HERE == [7]
    jobs.help()  # nothing left
    assert RAN_HERE == [7]


def test_without_a_pool_every_job_runs_at_once():
    jobs = Scheduler(None, 0)
    job = jobs.submit(_quick, 1)
    assert isinstance(job, Done) and job.done() and job.result() == (1, os.getpid())
