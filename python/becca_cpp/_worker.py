"""Worker processes that die with their driver (the sweep's and the experiments' pools).

A pool's workers are children of the driver. If the driver is killed outright (SIGKILL, the
out-of-memory killer), nothing in it runs to stop them, and they would go on with their jobs
for nobody, each holding its memory and multiprocessing's resource tracker (which exits only
when every process holding its pipe has ended). :func:`die_with_parent`, called in a worker's
initializer, ends the worker within about a second of its driver's death, two ways:

- on Linux, the parent-death signal: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` through ctypes, so
  the kernel kills the worker when the driver's thread that started it ends (the pools start
  their workers from the driver's main thread, or a thread that lives as long as the pool);
- everywhere, a watchdog thread that checks every :data:`WATCH_SECONDS` whether the worker's
  parent is still the driver (a child whose parent died is given another parent) and ends the
  worker at once (``os._exit``) if not.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

__all__ = ["die_with_parent", "WATCH_SECONDS"]

WATCH_SECONDS = 0.5
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def _parent_death_signal() -> bool:
    """Arm the Linux parent-death signal (SIGKILL); False where there is none or it failed."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent: int) -> None:
    while True:
        time.sleep(WATCH_SECONDS)
        if os.getppid() != parent:
            os._exit(1)  # the driver is gone: nobody waits for this worker's result


def die_with_parent(parent: int) -> None:
    """End this process when the process ``parent`` (its driver's pid, passed to the worker's
    initializer by the driver) dies; see the module docstring."""
    _parent_death_signal()
    if os.getppid() != parent:  # the driver died before the signal was armed
        os._exit(1)
    threading.Thread(target=_watch, args=(parent,), name="becca-driver-watchdog", daemon=True).start()
