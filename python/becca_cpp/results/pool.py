"""The one local job runner: jobs in this process or in a pool of worker processes.

Jobs are top-level functions of picklable data (one agent, one seed; one sweep job). With
several workers they run in a ``spawn`` process pool (:class:`WorkerPool`), which both the
experiments (:func:`run_jobs`) and the sweep's local backend
(:class:`becca_cpp.sweep.backends.LocalBackend`) use. The workers report progress through a
queue to the parent's tqdm bar. Whatever stops the parent (an error, Ctrl-C, SIGTERM turned
into an exception by the CLI) ends the workers at once (:meth:`WorkerPool.terminate`): no worker
outlives the run, and the queue is closed, so multiprocessing's resource tracker exits with the
parent too. A parent killed outright (SIGKILL) runs nothing: then the workers end themselves (a
parent-death signal and a watchdog, :mod:`becca_cpp._worker`), and the tracker with them. The
workers ignore SIGINT, so Ctrl-C in a terminal (which signals the whole process group) is
handled once, by the parent.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import queue
import signal
import sys
from typing import Callable, Dict, List, Optional, Sequence

from .._optional import lab_import
from .._worker import die_with_parent

__all__ = ["report_progress", "run_jobs", "progress_bar", "WorkerPool"]

# Progress of the jobs in this process: a callable(job_key, iterations_done), or None.
_progress_sink: Optional[Callable] = None


def report_progress(key, n: int) -> None:
    """Called by a job: ``n`` more iterations of job ``key`` are done."""
    if _progress_sink is not None:
        _progress_sink(key, n)


def _init_worker(progress_queue, nice: int = 0, parent: Optional[int] = None) -> None:
    """Worker-process initializer: progress goes to the parent; Ctrl-C is the parent's; the
    worker runs at niceness ``nice`` at least (a shared machine), never lower than it was, and
    dies with the process ``parent`` if that is killed outright (becca_cpp._worker)."""
    global _progress_sink
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent is not None:
        die_with_parent(parent)
    if nice > 0:
        current = os.nice(0)
        if current < nice:
            os.nice(nice - current)
    _progress_sink = None if progress_queue is None else (lambda key, n: progress_queue.put((key, n)))


class WorkerPool:
    """A pool of ``workers`` spawned processes that ignore SIGINT (niceness ``nice`` at least)
    and die with this process if it is killed outright.

    With ``progress=True`` the jobs' :func:`report_progress` calls reach :meth:`drain` in this
    process. :meth:`submit` queues a job; :meth:`terminate` ends the workers at once (queued
    jobs are dropped), :meth:`close` waits for the running ones."""

    def __init__(self, workers: int, nice: int = 0, progress: bool = False):
        context = multiprocessing.get_context("spawn")
        self._queue = context.Queue() if progress else None
        self.executor: Optional[cf.ProcessPoolExecutor] = cf.ProcessPoolExecutor(
            max_workers=workers, mp_context=context, initializer=_init_worker,
            initargs=(self._queue, nice, os.getpid()))

    def submit(self, function: Callable, job) -> cf.Future:
        """Queue ``function(job)``; the future holds its result or its exception."""
        if self.executor is None:
            raise RuntimeError("the pool is closed")
        return self.executor.submit(function, job)

    def drain(self, on_progress: Callable[[int], None]) -> None:
        """Pass the progress reported since the last call to ``on_progress(n)``."""
        while self._queue is not None:
            try:
                _, n = self._queue.get_nowait()
            except queue.Empty:
                return
            on_progress(n)

    def terminate(self) -> None:
        """End the worker processes now (a job running in one is lost)."""
        executor, self.executor = self.executor, None
        if executor is not None:
            terminate = getattr(executor, "terminate_workers", None)  # Python 3.14+
            if terminate is not None:
                terminate()
            else:
                processes = list((getattr(executor, "_processes", None) or {}).values())
                executor.shutdown(wait=False, cancel_futures=True)
                for process in processes:
                    process.terminate()
                for process in processes:
                    process.join(5)
        self._close_queue()

    def close(self, on_progress: Optional[Callable[[int], None]] = None) -> None:
        """Wait for the submitted jobs, shut the worker processes down, and pass the progress
        they reported last to ``on_progress(n)``."""
        executor, self.executor = self.executor, None
        if executor is not None:
            executor.shutdown(wait=True)
        if on_progress is not None:
            self.drain(on_progress)
        self._close_queue()

    def _close_queue(self) -> None:
        if self._queue is not None:
            self._queue.close()
            self._queue.cancel_join_thread()
            self._queue = None


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def progress_bar(total: int, desc: str, enabled: bool = True):
    """A tqdm bar on stderr (iterations, with rate and ETA), or a silent stand-in."""
    if not enabled:
        return _NoBar()
    tqdm = lab_import("tqdm", "the progress bar (without it: progress=False, --quiet)").tqdm
    return tqdm(total=total, unit="it", unit_scale=True, desc=desc, file=sys.stderr,
                smoothing=0.1, mininterval=0.5)


def run_jobs(function: Callable, jobs: Sequence, workers: int, total: int, desc: str,
             progress: bool = True, nice: int = 0, on_result: Optional[Callable] = None) -> List:
    """``[function(job) for job in jobs]``, in ``min(workers, len(jobs))`` processes.

    ``total`` is the number of iterations the jobs report through :func:`report_progress`.
    Results come back in the order of ``jobs``. The first job to fail stops the run: its
    exception is raised here after the other workers are terminated. ``nice``: the worker
    processes' niceness (at least). ``on_result(result)`` is called in this process for every
    finished job, as it finishes.
    """
    global _progress_sink
    bar = progress_bar(total, desc, progress)
    try:
        if workers <= 1 or len(jobs) <= 1:
            def sink(key, n):
                bar.update(n)

            _progress_sink = sink
            try:
                values = []
                for job in jobs:
                    values.append(function(job))
                    if on_result is not None:
                        on_result(values[-1])
                return values
            finally:
                _progress_sink = None
        return _run_in_pool(function, jobs, workers, bar, nice, on_result)
    finally:
        bar.close()


def _run_in_pool(function, jobs, workers, bar, nice=0, on_result=None) -> List:
    pool = WorkerPool(min(workers, len(jobs)), nice, progress=True)
    finished = False
    try:
        futures: Dict[cf.Future, int] = {pool.submit(function, job): i for i, job in enumerate(jobs)}
        values: List = [None] * len(jobs)
        pending = set(futures)
        while pending:
            done, pending = cf.wait(pending, timeout=0.2, return_when=cf.FIRST_COMPLETED)
            pool.drain(bar.update)
            for future in sorted(done, key=lambda f: futures[f]):
                values[futures[future]] = future.result()  # a failed job stops the run at once
                if on_result is not None:
                    on_result(values[futures[future]])
        pool.close(on_progress=bar.update)
        finished = True
        return values
    finally:
        if not finished:
            pool.terminate()
