"""Sweeps of seeds x agents x parameters (``becca sweep``; docs/sweeps.md).

A sweep file names an experiment kind, the agents, a grid or random search over agent
parameters, tuning seeds and held-out test seeds, and a selection criterion. The tuning phase
picks each tuned agent's best configuration on the tuning seeds; the test phase runs it with
the baselines on the test seeds. Jobs run on a local process pool or on Ray; every finished
job is a file, so a sweep resumes where it stopped; the results are one long table.
"""

from .backends import LocalBackend, RayBackend, open_backend
from .jobs import JobStore, SweepJob, execute, job_key
from .kinds import KINDS, ExperimentKind, get_kind, register_kind
from .runner import SweepError, report, run_sweep, write_table
from .spec import Criterion, SpecError, SweepSpec, TunedAgent, load_spec, parse_spec

__all__ = ["Criterion", "ExperimentKind", "JobStore", "KINDS", "LocalBackend", "RayBackend", "SpecError",
           "SweepError", "SweepJob", "SweepSpec", "TunedAgent", "execute", "get_kind", "job_key", "load_spec",
           "open_backend", "parse_spec", "register_kind", "report", "run_sweep", "write_table"]
