"""The ``becca`` command line: help, and exit status 2 with a message for bad arguments."""

import os
import subprocess
import sys

import pytest

from becca_cpp.cli import main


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
