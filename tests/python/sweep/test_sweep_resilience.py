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

HERE = Path(__file__).resolve().parents[1] / "helpers"  # sweep_kinds, for worker processes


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
    # becca reach / goals run their jobs in the pool of results/pool.py: the same rule.
    code = ("import time\nfrom becca_cpp.results.pool import run_jobs\n"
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


# --------------------------------------------------------------------------------------------
# Job files checked on resume

def _sweep(tmp_path, messages=None):
    from becca_cpp import sweep

    spec = sweep.load_spec(spec_path(tmp_path))
    log = (lambda m: None) if messages is None else messages.append
    return sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=log)


def spec_path(tmp_path):
    path = tmp_path / "sweep.toml"
    if not path.exists():
        spec(tmp_path, sleep=0.0, seeds=[10, 11])
    return path


def _resume_with(tmp_path, change, sign=True):
    """Runs the sweep, changes one job file (signed again with a valid checksum unless
    ``sign`` is False), runs it again; returns (first summary, second summary, messages, key)."""
    import json

    from becca_cpp.sweep.jobs import _checksum

    first = _sweep(tmp_path)
    victim = sorted((tmp_path / "out" / "jobs").glob("*.json"))[0]
    data = json.loads(victim.read_text())
    change(data)
    if sign:
        data["checksum"] = _checksum(data)
    victim.write_text(json.dumps(data, allow_nan=True))
    messages = []
    second = _sweep(tmp_path, messages)
    return first, second, messages, data["key"]


def _assert_run_again(first, second, messages, key, reason):
    assert second["jobs"]["run_now"] == 1 and second["jobs"]["bad_files_run_again"] == 1
    assert reason in second["bad_job_files"][key]
    assert any(key in m and reason in m and "run again" in m for m in messages), messages
    assert second["jobs"]["rows"] == first["jobs"]["rows"]  # nothing counted twice
    assert second["tuning"] == first["tuning"] and second["test"] == first["test"]


def test_a_job_file_with_a_duplicated_row_is_run_again_and_counted_once(tmp_path):
    first, second, messages, key = _resume_with(tmp_path, lambda d: d["rows"].append(dict(d["rows"][0])))
    _assert_run_again(first, second, messages, key, "holds a block twice")


def test_a_job_file_with_a_block_beyond_the_kinds_range_is_run_again(tmp_path):
    import sweep_kinds

    def block_999(data):
        data["rows"][-1]["block"] = 999

    # COUNTING says nothing of its blocks: a kind that does (ExperimentKind.blocks) is held to them
    original = sweep_kinds.COUNTING
    from dataclasses import replace
    sweep_kinds.COUNTING = replace(original, blocks=lambda options: sweep_kinds.BLOCKS)
    try:
        first, second, messages, key = _resume_with(tmp_path, block_999)
    finally:
        sweep_kinds.COUNTING = original
    _assert_run_again(first, second, messages, key, "not blocks 1-3")


def test_a_job_file_whose_numbers_were_edited_fails_its_checksum_and_is_run_again(tmp_path):
    def edit(data):
        data["rows"][0]["goals"] += 1

    first, second, messages, key = _resume_with(tmp_path, edit, sign=False)
    _assert_run_again(first, second, messages, key, "checksum does not match")


def test_a_job_file_whose_seed_was_edited_is_run_again(tmp_path):
    def edit(data):
        data["job"]["seed"] += 100

    first, second, messages, key = _resume_with(tmp_path, edit)
    _assert_run_again(first, second, messages, key, "not the job's")


def test_an_old_job_file_without_a_checksum_is_unverified_and_run_again(tmp_path):
    def old(data):
        del data["checksum"]
        data["version"] = 1

    first, second, messages, key = _resume_with(tmp_path, old, sign=False)
    _assert_run_again(first, second, messages, key, "no checksum")
    assert "unverified" in second["bad_job_files"][key]


def test_a_resumed_sweep_with_sound_job_files_runs_nothing_again(tmp_path):
    first = _sweep(tmp_path)
    second = _sweep(tmp_path)
    assert second["jobs"]["run_now"] == 0 and second["jobs"]["bad_files_run_again"] == 0
    assert second["bad_job_files"] == {} and second["test"] == first["test"]


def test_the_built_in_kinds_say_how_many_blocks_a_job_writes():
    from becca_cpp.experiments.goals import NOVEL_GOALS
    from becca_cpp.sweep.kinds import get_kind

    corridor = get_kind("corridor")
    options = corridor.resolve_options({"iterations": 200, "block": 50})
    rows = corridor.run({"agent": corridor.agents[0], "parameters": {}, "options": options}, 0)
    assert [r["block"] for r in rows] == list(range(1, corridor.blocks(options) + 1)) == [1, 2, 3, 4]
    # the paper's protocol: A1, B and A2 (20,000 iterations) in 20 blocks at every scale
    assert get_kind("reach").blocks({"scale": 0.1}) == get_kind("reach").blocks({"scale": 1.0}) == 20
    assert get_kind("goals").blocks({"scale": 1.0, "learning": "reach"}) == len(NOVEL_GOALS)
