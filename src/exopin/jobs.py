"""The jobs of ``reproduce``: a worker pool fed one job per free worker, and the rest kept here.

A :class:`ProcessPoolExecutor` hands each worker a job ahead of the one it runs; a job so
handed out can no longer be cancelled, so the process that made the pool could not take it
back once its own work is done, and would sit idle while a worker runs two jobs in turn.
:class:`Scheduler` gives the pool a job only when a worker is free; every other job waits
in its queue, from which this process takes them back (:meth:`Scheduler.help`), the last
first, while the workers take them in order. A job submitted ``away`` (drawing a figure: this
process would first have to load what a worker loaded as it started) is never taken back while
a worker lives; a worker is handed one such job ahead, so that it does not wait for this
process between two of them.
"""

from __future__ import annotations

import collections
import os
import sys
import threading


class Done:
    """An already computed result with the interface of a :class:`Job`."""

    def __init__(self, value):
        self.value = value

    def result(self):
        """The value."""
        return self.value

    def done(self) -> bool:
        """Always True."""
        return True


class Job:
    """A call ``fn(*args)`` queued in a :class:`Scheduler`: run by a worker of its pool, or
    here if this process takes it back first."""

    def __init__(self, scheduler: Scheduler, fn, args: tuple, away: bool = False):
        self.scheduler, self.fn, self.args, self.away = scheduler, fn, args, away
        self.future = None  # set when handed to a worker
        self.handed = threading.Event()  # set with the future
        self.local: Done | None = None  # set when run here

    def run_here(self) -> None:
        self.local = Done(self.fn(*self.args))

    def result(self):
        """The job's value: run here if still queued, else the worker's (waiting for it); run
        here too if its worker died (the pool is broken: a worker that failed to start, or was
        killed), so a lost worker costs time, not the run."""
        from concurrent.futures.process import BrokenProcessPool

        while self.local is None:
            if self.scheduler.take(self):
                break
            if self.handed.wait(0.1):  # a worker has it (or will: an ``away`` job waits its turn)
                try:
                    return self.future.result()
                except BrokenProcessPool:
                    self.scheduler.broken = True
                    self.run_here()
        return self.local.value

    def done(self) -> bool:
        """True once the value is known (never blocks)."""
        return self.local is not None or (self.future is not None and self.future.done())


def pool_size(workers: int | None = None) -> int:
    """Processes for ``reproduce`` in all (this one included): ``workers``, or the CPUs this
    process may use."""
    if workers is not None:
        from exopin.checks import check_number

        return int(check_number(workers, param="jobs", unit="processes", low=1, high=256, low_open=False))
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not on Linux
        return max(1, os.cpu_count() or 1)


class Scheduler:
    """Feeds a pool of ``workers`` processes one job per free worker (``workers`` 0: every job
    runs here at once).

    The pool is made at the first job (or at :meth:`start`); each worker runs ``prepare()`` as it
    starts (what the jobs will need, loaded there while this process goes on with its own work;
    ``prepare`` may be a ``"module:function"`` name, imported by the worker). Use as a
    context manager: on leaving, the workers are waited for, or killed if the block raised
    (interrupted or failed: no worker outlives the run).
    """

    def __init__(self, workers: int, prepare=None):
        self.slots, self.prepare = workers, prepare
        self.pool = None
        self.queue: collections.deque[Job] = collections.deque()
        self.busy = 0
        self.broken = False  # the pool refused a job: every job may run here
        self.lock = threading.RLock()  # a callback may run inside submit (an already finished job)

    @property
    def parallel(self) -> bool:
        """True if jobs go to worker processes."""
        return self.slots > 0

    def __enter__(self) -> Scheduler:
        return self

    def __exit__(self, kind, value, tb) -> None:
        self.stop(kill=kind is not None)

    def start(self) -> Scheduler:
        """Start the workers now (they run ``prepare`` while this process goes on), not at the first job."""
        if self.parallel and self.pool is None:
            self.pool = worker_pool(self.slots, self.prepare)
            self.pool.submit(int)  # the pool forks its workers at its first call
        return self

    def submit(self, fn, *args, away: bool = False) -> Job | Done:
        """Queue ``fn(*args)`` (run it now, here, without workers). ``away``: for a worker only;
        this process runs it only if the workers are gone."""
        if not self.parallel:
            return Done(fn(*args))
        self.start()
        job = Job(self, fn, args, away)
        with self.lock:
            self.queue.append(job)
            self._dispatch()
        return job

    def _dispatch(self) -> None:
        with self.lock:
            # one job per worker, and one more ahead if it is for a worker only
            while self.queue and self.busy < self.slots * (2 if self.queue[0].away else 1):
                job = self.queue.popleft()
                try:
                    job.future = self.pool.submit(job.fn, *job.args)
                except RuntimeError:  # the pool was shut down or broken: the job stays here
                    self.queue.appendleft(job)
                    self.broken = True
                    return
                self.busy += 1
                job.handed.set()
                job.future.add_done_callback(self._finished)

    def _finished(self, _future) -> None:
        with self.lock:
            self.busy -= 1
            self._dispatch()

    def take(self, job: Job) -> bool:
        """Run ``job`` here if no worker has it yet (and it is not ``away`` while the workers
        live); True if it ran here."""
        with self.lock:
            if job.future is not None or job.local is not None:
                return False
            if job.away and self.pool is not None and not self.broken:
                return False
            try:
                self.queue.remove(job)
            except ValueError:
                pass  # dropped by stop(): nobody else will run it
        job.run_here()
        return True

    def help(self) -> None:
        """Run here, the last first, the jobs no worker has started (but the ``away`` ones),
        until none is left."""
        while True:
            with self.lock:
                mine = [j for j in self.queue if not j.away]
                if not mine:
                    return
                job = mine[-1]
                self.queue.remove(job)
            job.run_here()

    def stop(self, *, kill: bool) -> None:
        """Shut the pool down: wait for the workers to finish, or (``kill``) kill them and drop
        the queued jobs."""
        with self.lock:
            self.queue.clear()
            pool, self.pool = self.pool, None
        if pool is None:
            return
        if kill:
            for proc in list((getattr(pool, "_processes", None) or {}).values()):
                try:
                    proc.kill()
                except (OSError, AttributeError):
                    pass
        pool.shutdown(wait=not kill, cancel_futures=True)


def worker_pool(workers: int, prepare=None):
    """A process pool of ``workers`` processes, forked where the platform allows (the workers
    start with this process's imports), each running ``prepare()`` (if given) as it starts."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    method = "fork" if "fork" in mp.get_all_start_methods() else None
    return ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context(method),
                               initializer=_worker_start, initargs=(os.getpid(), prepare))


def _worker_start(parent: int, prepare=None) -> None:
    """A worker leaves signals to the main process (which stops the workers itself: Ctrl-C
    and SIGTERM reach the main process, which kills them) and dies with it (SIGKILL of the
    main process leaves no orphan holding its pipes)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the main process died before the line above
        os._exit(1)
    if isinstance(prepare, str):  # "module:function", imported here (the parent may not have it)
        import importlib

        module, _, name = prepare.partition(":")
        prepare = getattr(importlib.import_module(module), name)
    if prepare is not None:
        prepare()
