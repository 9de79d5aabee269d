"""Where the jobs run: a local process pool, or Ray (the ``[ray]`` extra).

A backend takes a list of jobs and calls ``on_result(job, result)`` in the driver as each one
finishes (the runner writes the job file there). Both run the same :func:`.jobs.execute`, so
the numbers depend only on the jobs, not on the backend. A job that raises is reported in the
returned failures and the others go on. Ctrl-C (KeyboardInterrupt) stops the workers and
propagates; the job files written until then stay, so the sweep resumes. The local pool's
workers also die with the driver when it is killed outright (SIGKILL): a parent-death signal
and a watchdog (:mod:`becca_cpp._worker`, set up by the pool's worker initializer).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import sys
from typing import Callable, List, Optional, Tuple

from ..results.pool import WorkerPool
from .jobs import SweepJob, execute

__all__ = ["LocalBackend", "RayBackend", "open_backend", "RAY_MAX_RETRIES"]

# Ray retries a task whose worker process died (killed, out of memory, os._exit) up to this
# many times; an exception raised by the job itself is not retried (it would fail again).
RAY_MAX_RETRIES = 3

Failures = List[Tuple[SweepJob, str]]


class LocalBackend:
    """A pool of ``workers`` spawned processes (``workers == 1``: this process, no pool); the
    pool is the experiments' own (:class:`becca_cpp.results.pool.WorkerPool`)."""

    name = "local"

    def __init__(self, workers: Optional[int] = None):
        self.workers = workers or os.cpu_count() or 1
        self._pool: Optional[WorkerPool] = None

    def describe(self) -> str:
        """The backend in a few words (for the log and summary.json)."""
        return f"local, {self.workers} worker process(es)" if self.workers > 1 else "local, in this process"

    def run(self, jobs: List[SweepJob], on_result: Callable) -> Failures:
        """Runs the jobs, calling ``on_result(job, result)`` as each finishes; returns the failures."""
        failures: Failures = []
        if self.workers == 1:
            for job in jobs:
                try:
                    result = execute(job)
                except Exception as error:  # a failing job must not stop the others
                    failures.append((job, f"{type(error).__name__}: {error}"))
                    continue
                on_result(job, result)
            return failures
        try:
            # the submissions inside the try: a Ctrl-C while they are queued must stop the
            # workers too, not leave close() waiting for every queued job to run
            if self._pool is None:
                self._pool = WorkerPool(self.workers)
            futures = {}
            for job in jobs:
                futures[self._pool.submit(execute, job)] = job
            for future in cf.as_completed(futures):
                job = futures[future]
                try:
                    result = future.result()
                except cf.process.BrokenProcessPool:
                    raise
                except Exception as error:
                    failures.append((job, f"{type(error).__name__}: {error}"))
                    continue
                on_result(job, result)
        except BaseException:
            self._terminate()
            raise
        return failures

    def _terminate(self) -> None:
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.terminate()

    def close(self) -> None:
        """Shut the worker processes down."""
        if self._pool is not None:
            self._pool.close()
            self._pool = None


def _import_ray():
    try:
        import ray
    except ImportError:
        raise ImportError("--backend ray needs Ray: pip install \".[ray]\" (from the becca-cpp checkout)") from None
    return ray


def _driver_paths() -> List[str]:
    """The driver's import paths that a fresh worker would not have (e.g. a folder of kinds)."""
    prefixes = tuple({sys.prefix, sys.base_prefix, sys.exec_prefix})
    paths = [os.path.abspath(p or os.curdir) for p in sys.path]  # "" is the working folder
    out = []
    for p in paths:
        if os.path.isdir(p) and not p.startswith(prefixes) and p not in out:
            out.append(p)
    return out


class RayBackend:
    """Plain Ray tasks, one per job, each retried up to ``max_retries`` times if its worker dies.

    If Ray is already initialised in this process that session is used; else ``address``
    connects to an existing cluster; else a local Ray with ``workers`` CPUs is started for the
    run (and shut down by :meth:`close`), its workers given the driver's extra import paths.
    """

    name = "ray"

    def __init__(self, workers: Optional[int] = None, address: Optional[str] = None,
                 max_retries: int = RAY_MAX_RETRIES):
        ray = _import_ray()
        self._ray = ray
        self.started = False     # a local Ray was started for the run
        self._connected = False  # this backend called ray.init (so close() disconnects)
        if not ray.is_initialized():
            self._connected = True
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                extra = _driver_paths()
                env = {"PYTHONPATH": os.pathsep.join(extra + [os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
                ray.init(num_cpus=workers or os.cpu_count() or 1, include_dashboard=False,
                         runtime_env={"env_vars": env} if extra else None, log_to_driver=False)
                self.started = True
        self._remote = ray.remote(num_cpus=1, max_retries=max_retries)(execute)

    def describe(self) -> str:
        """The backend in a few words: the cluster's CPUs, and whether the run started it."""
        cpus = self._ray.cluster_resources().get("CPU", 0)
        where = " (started for this run)" if self.started else (" (cluster at --address)" if self._connected else "")
        return f"ray, {cpus:g} CPU(s){where}"

    def run(self, jobs: List[SweepJob], on_result: Callable) -> Failures:
        """Submits one task per job and calls ``on_result(job, result)`` as each arrives."""
        ray = self._ray
        failures: Failures = []
        refs: dict = {}
        pending: list = []
        try:
            for job in jobs:  # inside the try: a Ctrl-C while submitting cancels what was submitted
                ref = self._remote.remote(job)
                refs[ref] = job
                pending.append(ref)
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                if pending:
                    more, pending = ray.wait(pending, num_returns=len(pending), timeout=0)
                    done += more
                for ref in done:
                    job = refs.pop(ref)
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayError as error:
                        # RayTaskError: the job raised; WorkerCrashedError etc.: retries exhausted
                        cause = getattr(error, "cause", None)
                        failures.append((job, f"{type(cause or error).__name__}: {cause or error}"))
                        continue
                    on_result(job, result)
        except BaseException:
            for ref in pending:
                try:
                    ray.cancel(ref, force=True)
                except Exception:  # already finished or gone
                    pass
            raise
        return failures

    def close(self) -> None:
        """Stop the local Ray if this backend started it, or disconnect from the cluster it
        joined; a session that was already running in this process is left as it was."""
        if self._connected:
            self._ray.shutdown()
            self._connected = False


def open_backend(name: str, workers: Optional[int] = None, address: Optional[str] = None):
    """A backend by name: "local" or "ray" (``address`` only for ray)."""
    if name == "local":
        if address:
            raise ValueError("--address is for --backend ray")
        return LocalBackend(workers)
    if name == "ray":
        return RayBackend(workers, address)
    raise ValueError(f"unknown backend {name!r}; choose local or ray")
