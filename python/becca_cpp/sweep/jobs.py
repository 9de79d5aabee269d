"""Sweep jobs, their keys, and the job files that make a sweep resumable.

A job is one (experiment, options, agent, parameters, seed); its key
(:func:`becca_cpp.results.jobs.job_key`) is a hash of exactly those inputs, so the same job
always has the same key, wherever and whenever it runs. A finished job is one file
``DIR/jobs/<key>.json`` holding its inputs and rows, written atomically by the driver as the
job's result arrives; a sweep run again reads the files it finds and runs only the jobs
without one. The table is assembled from these files, one per key, so a job retried by Ray
(or run twice by two interrupted sweeps) is counted once.
"""

from __future__ import annotations

import json
import math
import os
import socket
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional

from .._files import atomic_write_text
from ..results.jobs import job_key
from ..results.jobs import plain as _plain
from ..results.kinds import KINDS

__all__ = ["SweepJob", "job_key", "execute", "JobStore"]

JOB_FILE_VERSION = 1


@dataclass(frozen=True)
class SweepJob:
    """Everything a worker needs to run one job (picklable: ``run`` is a top-level function)."""

    key: str
    experiment: str
    run: Callable
    config: dict      # {"agent", "parameters", "options"}
    seed: int

    def inputs(self) -> dict:
        """What the job's key is made of, as a JSON-ready dict (stored in its job file)."""
        return {"experiment": self.experiment, "agent": self.config["agent"],
                "parameters": self.config["parameters"], "options": self.config["options"], "seed": self.seed}


def execute(job: SweepJob) -> dict:
    """Runs one job (in a worker) and returns its result: key, rows, seconds, where it ran."""
    started = time.perf_counter()
    rows = job.run(job.config, job.seed)
    if not isinstance(rows, list) or not all(isinstance(r, dict) and isinstance(r.get("block"), int) for r in rows):
        raise TypeError(f"experiment {job.experiment!r}: a job must return a list of dicts with an int 'block'")
    rows = [{str(k): _plain(v) for k, v in r.items()} for r in rows]
    return {"key": job.key, "rows": rows, "seconds": round(time.perf_counter() - started, 4),
            "host": socket.gethostname(), "pid": os.getpid()}


# Largest block number and largest integer a job row may hold (a file is hostile input: a
# huge or infinite number would overflow the table or win the selection).
_MAX_BLOCK = 10 ** 9
_MAX_INT = 2 ** 63 - 1


def _valid_rows(rows) -> bool:
    """Whether ``rows`` is what a job writes: a non-empty list of dicts of str keys, each with an
    int ``block`` from 1 to 10**9, the registered kinds' metrics numbers (or null: a str there
    would silently drop the seed from a selection), and every number finite (or NaN, a missing
    value) and within the int64 range."""
    if not isinstance(rows, list) or not rows:
        return False
    metrics = {m for kind in KINDS.values() for m in kind.metrics}
    for row in rows:
        if not isinstance(row, dict) or not all(isinstance(k, str) for k in row):
            return False
        if any(isinstance(row.get(k), (bool, str)) for k in metrics):
            return False
        block = row.get("block")
        if isinstance(block, bool) or not isinstance(block, int) or not 1 <= block <= _MAX_BLOCK:
            return False
        for value in row.values():
            if isinstance(value, bool) or value is None or isinstance(value, str):
                continue
            if isinstance(value, int):
                if abs(value) > _MAX_INT:
                    return False
            elif isinstance(value, float):
                if math.isinf(value):
                    return False
            else:  # a list or an object: no job writes one
                return False
    return True


class JobStore:
    """The folder of job files, ``DIR/jobs``."""

    def __init__(self, out: Path):
        self.folder = Path(out) / "jobs"
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        """The job file of the job ``key``."""
        return self.folder / f"{key}.json"

    def load(self, key: str) -> Optional[dict]:
        """The finished job's file, or None if there is none, or it is unreadable or its rows are
        not what a job writes (see :func:`_valid_rows`): the job is then run again."""
        try:
            data = json.loads(self.path(key).read_text())
        except (OSError, ValueError, RecursionError):
            return None
        if not isinstance(data, dict) or data.get("key") != key or not _valid_rows(data.get("rows")):
            return None
        return data

    def save(self, job: SweepJob, result: dict) -> None:
        """Write the job's file atomically (a crash leaves either no file or the whole file)."""
        data = {"version": JOB_FILE_VERSION, "key": job.key, "job": job.inputs(), "rows": result["rows"],
                "seconds": result["seconds"], "host": result.get("host"), "pid": result.get("pid"),
                "finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        atomic_write_text(self.path(job.key), json.dumps(data, allow_nan=True) + "\n")

    def pending(self, jobs: List[SweepJob]) -> List[SweepJob]:
        """The jobs without a file (each key once)."""
        seen, out = set(), []
        for job in jobs:
            if job.key not in seen and self.load(job.key) is None:
                out.append(job)
            seen.add(job.key)
        return out
