"""Sweep jobs, their keys, and the job files that make a sweep resumable.

A job is one (experiment, options, agent, parameters, seed); its key
(:func:`becca_cpp.results.jobs.job_key`) is a hash of exactly those inputs, so the same job
always has the same key, wherever and whenever it runs. A finished job is one file
``DIR/jobs/<key>.json`` holding its inputs and rows, written atomically by the driver as the
job's result arrives; a sweep run again reads the files it finds and runs only the jobs
without one. The table is assembled from these files, one per key, so a job retried by Ray
(or run twice by two interrupted sweeps) is counted once. A job file carries a checksum of
its content; on resume a file is trusted only if the checksum, its key and inputs, and its
rows (blocks in the kind's range, each once) check out (:func:`job_file_problem`); otherwise
its job is run again and the sweep says so.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional

from .._files import atomic_write_text
from ..results.jobs import job_key
from ..results.jobs import plain as _plain
from ..results.kinds import KINDS

__all__ = ["SweepJob", "job_key", "execute", "JobStore", "job_file_problem"]

JOB_FILE_VERSION = 2  # 2: with a checksum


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


def _checksum(data: Mapping) -> str:
    """SHA-256 of a job file's content without its ``checksum`` (canonical JSON, NaN as NaN)."""
    body = {k: v for k, v in data.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True).encode()).hexdigest()


def _blocks_of(job: SweepJob) -> Optional[int]:
    """How many blocks the job's kind writes under its options (None: the kind does not say)."""
    from ..results.kinds import get_kind

    try:
        blocks = get_kind(job.experiment).blocks
        return None if blocks is None else int(blocks(job.config["options"]))
    except Exception:  # a kind that cannot say: its rows get the general checks only
        return None


def job_file_problem(data, key: str, job: Optional[SweepJob] = None) -> Optional[str]:
    """Why the content ``data`` of the job file of ``key`` cannot be trusted, or None if it can.

    Checked: the file's own checksum (a file without one, written before checksums, is
    unverified), its key, with ``job`` its inputs (agent, parameters, options and seed) and,
    that no block appears twice (the table has one row per job and block) and, if the kind
    says how many blocks a job writes (``ExperimentKind.blocks``), that its rows are blocks
    1..n. And that its rows are what a job writes (:func:`_valid_rows`)."""
    if not isinstance(data, dict):
        return "not a JSON object"
    if "checksum" not in data:
        return ("no checksum (written by an older becca, before job files had one): unverified, so the job is "
                "run again")
    if data["checksum"] != _checksum(data):
        return "its checksum does not match its content (edited or damaged)"
    if data.get("key") != key:
        return "it holds another job's key"
    if job is not None and data.get("job") != json.loads(json.dumps(job.inputs())):
        return "its inputs (agent, parameters, options, seed) are not the job's"
    rows = data.get("rows")
    if not isinstance(rows, list) or not _valid_rows(rows):
        return "its rows are not what a job writes"
    blocks = sorted(r["block"] for r in rows)
    if len(set(blocks)) != len(blocks):  # the table has one row per (job, block)
        return "it holds a block twice"
    n = None if job is None else _blocks_of(job)
    if n is not None and blocks != list(range(1, n + 1)):
        return f"its rows are not blocks 1-{n} (the kind's blocks for these options)"
    return None


class JobStore:
    """The folder of job files, ``DIR/jobs``. ``rejected`` collects, by key, why a job file
    found was not trusted (its job is run again)."""

    def __init__(self, out: Path):
        self.folder = Path(out) / "jobs"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.rejected: Dict[str, str] = {}

    def path(self, key: str) -> Path:
        """The job file of the job ``key``."""
        return self.folder / f"{key}.json"

    def load(self, key: str, job: Optional[SweepJob] = None) -> Optional[dict]:
        """The finished job's file, or None if there is none or it cannot be trusted
        (:func:`job_file_problem`, with ``job`` its inputs and blocks too; the reason is
        kept in :attr:`rejected`): the job is then run again."""
        path = self.path(key)
        try:
            text = path.read_text()
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as error:
            self.rejected[key] = f"unreadable ({type(error).__name__})"
            return None
        try:
            data = json.loads(text)
        except (ValueError, RecursionError):
            self.rejected[key] = "not valid JSON"
            return None
        problem = job_file_problem(data, key, job)
        if problem is not None:
            self.rejected[key] = problem
            return None
        return data

    def save(self, job: SweepJob, result: dict) -> None:
        """Write the job's file atomically (a crash leaves either no file or the whole file),
        with its checksum."""
        data = {"version": JOB_FILE_VERSION, "key": job.key, "job": job.inputs(), "rows": result["rows"],
                "seconds": result["seconds"], "host": result.get("host"), "pid": result.get("pid"),
                "finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        data = json.loads(json.dumps(data, allow_nan=True))  # the checksum is of what is read back
        data["checksum"] = _checksum(data)
        atomic_write_text(self.path(job.key), json.dumps(data, allow_nan=True) + "\n")
        self.rejected.pop(job.key, None)

    def pending(self, jobs: List[SweepJob]) -> List[SweepJob]:
        """The jobs without a file that can be trusted (each key once)."""
        seen, out = set(), []
        for job in jobs:
            if job.key not in seen and self.load(job.key, job) is None:
                out.append(job)
            seen.add(job.key)
        return out
