"""A job's identity: the key of one (experiment, options, agent, parameters, seed).

The key is a hash of exactly those inputs (and the kind's version), so the same job has the
same key wherever and whenever it runs: a sweep's job file and a ``becca reach`` run's table
row name it alike.
"""

from __future__ import annotations

import hashlib
import json
from typing import Mapping

__all__ = ["job_key", "plain"]


def job_key(experiment: str, kind_version: str, options: Mapping, agent: str, parameters: Mapping,
            seed: int) -> str:
    """20 hex digits of the SHA-256 of the job's inputs (canonical JSON)."""
    text = json.dumps({"experiment": experiment, "kind_version": kind_version, "options": dict(options),
                       "agent": agent, "parameters": dict(parameters), "seed": int(seed)},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def plain(value):
    """NumPy scalars as Python ones (for JSON); lists and dicts element by element."""
    if hasattr(value, "item") and hasattr(value, "dtype") and getattr(value, "ndim", 1) == 0:
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    return value
