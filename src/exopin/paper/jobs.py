"""The jobs of ``reproduce``: a worker pool fed one job per free worker, and the rest kept here.

A :class:`ProcessPoolExecutor` hands each worker a job ahead of the one it runs; a job so
handed out can no longer be cancelled, so the process that made the pool could not take it
back once its own work is done, and would sit idle while a worker runs two jobs in turn.
:class:`Scheduler` gives the pool a job only when a worker is free; every other job waits
in its queue, from which this process takes them back (:meth:`Scheduler.help`), the last
first, while the workers take them in order.
"""

from __future__ import annotations

import collections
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

    def __init__(self, scheduler: Scheduler, fn, args: tuple):
        self.scheduler, self.fn, self.args = scheduler, fn, args
        self.future = None  # set when handed to a worker
        self.local: Done | None = None  # set when run here

    def run_here(self) -> None:
        self.local = Done(self.fn(*self.args))

    def result(self):
        """The job's value: run here if still queued, else the worker's (waiting for it)."""
        if self.local is None and not self.scheduler.take(self):
            return self.future.result()
        return self.local.value

    def done(self) -> bool:
        """True once the value is known (never blocks)."""
        return self.local is not None or (self.future is not None and self.future.done())


class Scheduler:
    """Feeds ``pool`` (``workers`` processes) one job per free worker; ``pool`` None runs every
    job here at once."""

    def __init__(self, pool, workers: int):
        self.pool, self.slots = pool, workers
        self.queue: collections.deque[Job] = collections.deque()
        self.busy = 0
        self.lock = threading.RLock()  # a callback may run inside submit (an already finished job)

    def submit(self, fn, *args) -> Job | Done:
        """Queue ``fn(*args)`` (run it now, here, without a pool)."""
        if self.pool is None:
            return Done(fn(*args))
        job = Job(self, fn, args)
        with self.lock:
            self.queue.append(job)
            self._dispatch()
        return job

    def _dispatch(self) -> None:
        with self.lock:
            while self.busy < self.slots and self.queue:
                job = self.queue.popleft()
                try:
                    job.future = self.pool.submit(job.fn, *job.args)
                except RuntimeError:  # the pool was shut down (an interrupted run): the job stays here
                    self.queue.appendleft(job)
                    return
                self.busy += 1
                job.future.add_done_callback(self._finished)

    def _finished(self, _future) -> None:
        with self.lock:
            self.busy -= 1
            self._dispatch()

    def take(self, job: Job) -> bool:
        """Run ``job`` here if no worker has it yet; True if it ran here."""
        with self.lock:
            try:
                self.queue.remove(job)
            except ValueError:
                return False
        job.run_here()
        return True

    def help(self) -> None:
        """Run here, the last first, the jobs no worker has started, until none is left."""
        while True:
            with self.lock:
                if not self.queue:
                    return
                job = self.queue.pop()
            job.run_here()
