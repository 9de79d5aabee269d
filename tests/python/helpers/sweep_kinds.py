"""Test-only experiment kinds for tests/python/sweep/test_sweep.py (named "sweep_kinds:NAME" in a
sweep file, so worker processes and Ray workers import this module through PYTHONPATH).

Both are instant and deterministic: goals = (7 * seed + 3 * x + block) % 10 per block, for
the agent parameter ``x`` (default 0), so the best ``x`` on the tuning seeds is computable.
Every execution appends one line "agent x seed pid" to ``log_dir/executions.log``.
"""

import os
import time
from pathlib import Path

from becca_cpp.sweep import ExperimentKind

BLOCKS = 3


def goals(seed, x, block):
    return (7 * seed + 3 * x + block) % 10


def _log(config, seed):
    line = f"{config['agent']} {config['parameters'].get('x', 0)} {seed} {os.getpid()}\n"
    fd = os.open(Path(config["options"]["log_dir"]) / "executions.log", os.O_WRONLY | os.O_CREAT | os.O_APPEND)
    try:
        os.write(fd, line.encode())
    finally:
        os.close(fd)


def _rows(config, seed):
    x = config["parameters"].get("x", 0)
    return [{"block": b, "goals": goals(seed, x, b)} for b in range(1, BLOCKS + 1)]


def run_counting(config, seed):
    """Logs the execution; sleeps ``options.sleep`` s; Ctrl-C (KeyboardInterrupt) on the seed
    in the environment variable SWEEP_TEST_INTERRUPT_AT, as if the user pressed it then."""
    _log(config, seed)
    if os.environ.get("SWEEP_TEST_INTERRUPT_AT") == str(seed):
        raise KeyboardInterrupt
    time.sleep(config["options"]["sleep"])
    return _rows(config, seed)


def run_crash_once(config, seed):
    """On the seed ``options.crash_seed``, the first attempt kills its own process (a marker
    file in log_dir tells a later attempt it is not the first)."""
    _log(config, seed)
    if seed == config["options"]["crash_seed"]:
        marker = Path(config["options"]["log_dir"]) / f"crashed-{seed}"
        try:
            os.close(os.open(marker, os.O_WRONLY | os.O_CREAT | os.O_EXCL))  # one attempt wins
        except FileExistsError:
            return _rows(config, seed)
        os._exit(1)
    return _rows(config, seed)


def run_failing(config, seed):
    """Raises on the seed ``options.fail_seed``."""
    _log(config, seed)
    if seed == config["options"]["fail_seed"]:
        raise RuntimeError(f"job failure on seed {seed}")
    return _rows(config, seed)


def _x(config):
    if not isinstance(config["parameters"].get("x", 0), int):
        raise ValueError("x must be an integer")


_OPTIONS = {"log_dir": (None, str), "sleep": (0.0, float)}
COUNTING = ExperimentKind("counting", run_counting, ("a", "b"), options=_OPTIONS, check=_x)
CRASH_ONCE = ExperimentKind("crash_once", run_crash_once, ("a", "b"),
                            options={"log_dir": (None, str), "crash_seed": (0, int)})
FAILING = ExperimentKind("failing", run_failing, ("a", "b"), options={"log_dir": (None, str), "fail_seed": (0, int)})


def executions(log_dir):
    """The executions logged so far: a list of (agent, x, seed) tuples."""
    path = Path(log_dir) / "executions.log"
    if not path.exists():
        return []
    return [tuple(int(v) if v.lstrip("-").isdigit() else v for v in line.split()[:3])
            for line in path.read_text().splitlines()]
