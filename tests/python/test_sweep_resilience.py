"""Sweeps that are killed, interrupted or resumed from damaged job files (issue 38;
docs/sweeps.md): a driver killed outright leaves no worker and no resource tracker behind, and
a job file is trusted on resume only when its checksum, its rows and its blocks check out.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def spec(tmp_path, sleep, seeds):
    path = tmp_path / "sweep.toml"
    path.write_text(f"""
experiment = "sweep_kinds:COUNTING"
tune_seeds = [0]
test_seeds = {list(seeds)}
baselines = ["b"]
[options]
log_dir = "{tmp_path}"
sleep = {sleep}
[select]
metric = "goals"
[[tune]]
agent = "a"
[tune.parameters]
x = [0, 1]
""")
    return path


def children(pid):
    """The pids of the processes whose parent is ``pid`` (from /proc)."""
    out = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        if int(fields[1]) == pid:
            out.append(int(entry.name))
    return out


def running(pid):
    """Whether ``pid`` is a live process (a zombie waiting to be reaped is not)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] != "Z"


def command_line(pid):
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def env():
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")]))}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_killed_sweep_driver_leaves_no_worker_and_no_resource_tracker_behind(tmp_path):
    path = spec(tmp_path, sleep=30.0, seeds=range(10, 16))
    process = subprocess.Popen([sys.executable, "-m", "becca_cpp", "sweep", str(path), "--out", str(tmp_path / "out"),
                                "--workers", "2", "--quiet", "--no-figures"], env=env(), stderr=subprocess.DEVNULL)
    left = []
    try:
        deadline = time.monotonic() + 60
        log = tmp_path / "executions.log"
        # both workers are running a job (each sleeps 30 s)
        while time.monotonic() < deadline and process.poll() is None and (
                not log.exists() or len(log.read_text().splitlines()) < 2):
            time.sleep(0.05)
        assert process.poll() is None, "the sweep ended before it could be killed"
        left = children(process.pid)
        workers = [p for p in left if "spawn_main" in command_line(p)]
        trackers = [p for p in left if "resource_tracker" in command_line(p)]
        assert len(workers) == 2, [command_line(p) for p in left]
        process.send_signal(signal.SIGKILL)
        process.wait(10)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and any(running(p) for p in left):
            time.sleep(0.05)
        alive = [command_line(p) for p in left if running(p)]
        assert not alive, f"still running 5 s after the driver was killed: {alive} (trackers were {trackers})"
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        for pid in left:  # a failed run must not leave them either
            if running(pid):
                os.kill(pid, signal.SIGKILL)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_killed_experiment_driver_leaves_no_worker_behind(tmp_path):
    # becca reach / goals run their jobs in the pool of experiments/_jobs.py: the same rule.
    code = ("import time\nfrom becca_cpp.experiments._jobs import run_jobs\n"
            "run_jobs(time.sleep, [30, 30], workers=2, total=0, desc='x', progress=False)\n")
    process = subprocess.Popen([sys.executable, "-c", code], env=env())
    left = []
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len([p for p in children(process.pid)
                                                   if "spawn_main" in command_line(p)]) < 2:
            time.sleep(0.05)
        time.sleep(1.0)  # the workers' initializers have run
        left = children(process.pid)
        assert len([p for p in left if "spawn_main" in command_line(p)]) == 2
        process.send_signal(signal.SIGKILL)
        process.wait(10)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and any(running(p) for p in left):
            time.sleep(0.05)
        assert not [command_line(p) for p in left if running(p)]
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        for pid in left:
            if running(pid):
                os.kill(pid, signal.SIGKILL)
