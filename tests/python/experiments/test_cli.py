"""The ``becca`` command line: help, and exit status 2 with a message for bad arguments."""

import argparse
import os
import signal
import subprocess
import sys
import time

import pytest

from becca_cpp.cli import build_parser, main


def _exit(argv, capsys):
    with pytest.raises(SystemExit) as raised:
        main(argv)
    captured = capsys.readouterr()
    return raised.value.code, captured.out, captured.err


def test_help_lists_the_commands(capsys):
    code, out, _ = _exit(["--help"], capsys)
    assert code == 0
    assert "reach" in out


def test_reach_help_lists_its_options(capsys):
    code, out, _ = _exit(["reach", "--help"], capsys)
    assert code == 0
    for option in ("--agent", "--seeds", "--out", "--scale", "--workers", "--block", "--no-figures", "--quiet"):
        assert option in out


def test_python_dash_m_runs_the_same_command():
    result = subprocess.run([sys.executable, "-m", "becca_cpp", "--help"], capture_output=True, text=True,
                            env=dict(os.environ), timeout=60)
    assert result.returncode == 0
    assert "reach" in result.stdout


@pytest.mark.parametrize("argv, message", [
    ([], "required"),                                   # no command
    (["fly"], "invalid choice"),                        # unknown command
    (["reach", "--seeds", "0"], "--seeds"),
    (["reach", "--seeds", "many"], "--seeds"),
    (["reach", "--scale", "-0.5"], "--scale"),
    (["reach", "--scale", "nan"], "--scale"),
    (["reach", "--agent", "deep-q"], "unknown agent 'deep-q'"),
    (["reach", "--workers", "0"], "--workers"),
    (["reach", "--block", "0"], "--block"),
    (["reach", "--block", "3"], "not a positive multiple of the block length 3"),
    (["reach", "--first-seed", "-1"], "--first-seed"),
    (["reach", "--unknown-option"], "unrecognized arguments"),
])
def test_bad_arguments_exit_2_with_a_message(argv, message, capsys):
    code, _, err = _exit(argv, capsys)
    assert code == 2
    assert message in err
    assert "usage: becca" in err


def test_an_out_path_that_is_a_file_is_refused(tmp_path, capsys):
    blocker = tmp_path / "results"
    blocker.write_text("not a folder")
    code, _, err = _exit(["reach", "--out", str(blocker), "--quiet"], capsys)
    assert code == 2
    assert "is not a folder" in err


@pytest.mark.parametrize("argv", [
    ["reach", "--seed", "5"],          # once read as --seeds 5
    ["reach", "--work", "1"],
    ["goals", "--seed", "5"],
    ["goals", "--learn", "babble"],
    ["--vers"],
])
def test_abbreviated_options_are_refused(argv, capsys):
    code, _, err = _exit(argv, capsys)
    assert code == 2
    assert "unrecognized arguments" in err or "required" in err


def test_every_parser_turns_abbreviations_off():
    parser = build_parser()
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert parser.allow_abbrev is False
    assert subparsers.choices  # reach, goals, ...
    for name, sub in subparsers.choices.items():
        assert sub.allow_abbrev is False, name


@pytest.mark.parametrize("command", ["reach", "goals"])
@pytest.mark.parametrize("option, value, message", [
    ("--seeds", "1000000000", "from 1 to 1000"),
    ("--first-seed", str(2**64), "2**64 - 1"),
    ("--scale", "1e9", "to 100"),
    ("--scale", "1e-9", "from 0.001 (blocks of one iteration)"),
    ("--workers", "100000", "from 1 to 256"),
    ("--out", "", "empty path"),
])
def test_out_of_range_values_are_argument_errors(command, option, value, message, capsys):
    code, _, err = _exit([command, option, value], capsys)
    assert code == 2
    assert option in err and message in err


def test_seeds_past_the_largest_seed_are_refused(capsys):
    code, _, err = _exit(["reach", "--first-seed", str(2**64 - 1), "--seeds", "2"], capsys)
    assert code == 2
    assert "goes past the largest seed" in err


def test_goals_shows_a_progress_bar_with_an_eta(tmp_path, capsys):
    assert main(["goals", "--scale", "0.01", "--seeds", "1", "--agent", "random", "--workers", "1",
                 "--no-figures", "--out", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    assert "becca goals: 100%" in err
    assert "<00:00" in err or "it/s" in err  # tqdm's elapsed<remaining and rate


def _descendants(pid):
    """Process ids below ``pid`` (Linux /proc)."""
    found, todo = [], [pid]
    while todo:
        p = todo.pop()
        try:
            tasks = os.listdir(f"/proc/{p}/task")
        except FileNotFoundError:
            continue
        for task in tasks:
            try:
                with open(f"/proc/{p}/task/{task}/children") as f:
                    children = [int(c) for c in f.read().split()]
            except FileNotFoundError:
                continue
            found += children
            todo += children
    return found


def _running(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has ended
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not os.path.exists("/proc/self/task"), reason="reads the process tree from /proc (Linux)")
def test_sigterm_ends_the_worker_processes_and_leaves_no_output(tmp_path):
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "becca_cpp", "reach", "--agent", "random", "--seeds", "4", "--workers", "2",
         "--quiet", "--no-figures", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        deadline = time.monotonic() + 120
        while len(_descendants(process.pid)) < 3 and time.monotonic() < deadline:  # 2 workers + tracker
            time.sleep(0.2)
        time.sleep(1.0)  # the workers are inside their first jobs (a full-length seed each)
        children = _descendants(process.pid)
        assert len(children) >= 3, "the worker processes never started"
        assert process.poll() is None, "the run ended before the signal"
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 128 + signal.SIGTERM
    assert "terminated" in err
    deadline = time.monotonic() + 10
    while any(_running(c) for c in children) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [c for c in children if _running(c)], "worker or resource-tracker processes outlived the run"
    assert list(tmp_path.iterdir()) == []  # no output folder, no partial folder
