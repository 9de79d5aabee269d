"""Running an experiment's jobs, in this process or in worker processes, with one progress bar.

Jobs are top-level functions of picklable data (one agent, one seed). With several workers they
run in a ``spawn`` pool; the workers report progress through a queue to the parent's tqdm bar.
Whatever stops the parent (an error, Ctrl-C, SIGTERM turned into an exception by the CLI) ends
the workers at once (``Pool.terminate``): no worker outlives the run, and the queue is closed,
so multiprocessing's resource tracker exits with the parent too. A parent killed outright
(SIGKILL) runs nothing: then the workers end themselves (a parent-death signal and a watchdog,
becca_cpp._worker), and the tracker with them. The workers ignore SIGINT, so
Ctrl-C in a terminal (which signals the whole process group) is handled once, by the parent.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import signal
import sys
from typing import Callable, List, Optional, Sequence

__all__ = ["report_progress", "run_jobs", "progress_bar"]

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
        from .._worker import die_with_parent
        die_with_parent(parent)
    if nice > 0:
        current = os.nice(0)
        if current < nice:
            os.nice(nice - current)
    _progress_sink = None if progress_queue is None else (lambda key, n: progress_queue.put((key, n)))


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def progress_bar(total: int, desc: str, enabled: bool = True):
    """A tqdm bar on stderr (iterations, with rate and ETA), or a silent stand-in."""
    if not enabled:
        return _NoBar()
    from tqdm import tqdm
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
            _progress_sink = lambda key, n: bar.update(n)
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
    context = multiprocessing.get_context("spawn")
    progress_queue = context.Queue()
    pool = context.Pool(min(workers, len(jobs)), initializer=_init_worker,
                        initargs=(progress_queue, nice, os.getpid()))
    finished = False
    try:
        results = [pool.apply_async(function, (job,)) for job in jobs]
        told = set()

        def tell():
            for i, other in enumerate(results):
                if other.ready() and not other.successful():
                    other.get()  # a failed job anywhere stops the run at once
                if on_result is not None and i not in told and other.ready():
                    told.add(i)
                    on_result(other.get())

        for result in results:
            while not result.ready():
                result.wait(0.2)
                _drain(progress_queue, bar)
                tell()
        tell()
        values = [result.get() for result in results]
        _drain(progress_queue, bar)
        pool.close()
        pool.join()
        finished = True
        return values
    finally:
        if not finished:
            pool.terminate()
            pool.join()
        progress_queue.close()
        progress_queue.cancel_join_thread()


def _drain(progress_queue, bar) -> None:
    while True:
        try:
            _, n = progress_queue.get_nowait()
        except queue.Empty:
            return
        bar.update(n)
