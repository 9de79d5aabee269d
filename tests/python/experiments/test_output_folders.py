"""Experiment output folders: a run never mixes with another, and never looks complete early."""

import json

import pytest

from becca_cpp.cli import main
from becca_cpp.experiments import goals, reach
from becca_cpp.results.folders import check_output_folder, staged_output_folder

TINY = reach.Protocol.paper(scale=0.005)  # blocks of 5 iterations: 100 iterations in all


def _run(out, **kwargs):
    return reach.run_experiment(["random"], [0], out, TINY, workers=1, progress=False, figures=False, **kwargs)


def test_a_second_run_into_a_used_folder_is_refused(tmp_path):
    _run(tmp_path / "out")
    with pytest.raises(FileExistsError, match="not empty"):
        _run(tmp_path / "out")


def test_force_replaces_an_earlier_run_as_a_whole(tmp_path):
    out = tmp_path / "out"
    _run(out)
    (out / "left-over.txt").write_text("from the first run")
    summary = _run(out, force=True)
    assert not (out / "left-over.txt").exists()
    assert json.loads((out / "summary.json").read_text())["wall_seconds"] == summary["wall_seconds"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging or old folder left


def test_force_does_not_replace_a_folder_that_is_not_a_becca_output(tmp_path):
    out = tmp_path / "documents"
    out.mkdir()
    (out / "thesis.txt").write_text("precious")
    with pytest.raises(FileExistsError, match="not the output of an earlier becca run"):
        _run(out, force=True)
    assert (out / "thesis.txt").read_text() == "precious"


def test_the_output_folder_gets_the_permissions_of_a_plain_mkdir(tmp_path):
    import os
    (tmp_path / "plain").mkdir()
    _run(tmp_path / "out")
    assert os.stat(tmp_path / "out").st_mode & 0o777 == os.stat(tmp_path / "plain").st_mode & 0o777


def test_an_existing_empty_folder_is_used(tmp_path):
    (tmp_path / "out").mkdir()
    _run(tmp_path / "out")
    assert (tmp_path / "out" / "summary.json").is_file()


def test_while_a_run_writes_the_target_does_not_exist_and_the_staging_folder_is_hidden(tmp_path):
    with staged_output_folder(tmp_path / "out") as staging:
        assert not (tmp_path / "out").exists()
        assert staging.parent == tmp_path.resolve()
        assert staging.name.startswith(".out.partial-")
        (staging / "summary.json").write_text("{}")
    assert (tmp_path / "out" / "summary.json").is_file()


def test_an_interrupted_run_leaves_no_output(tmp_path, monkeypatch):
    def interrupted(job):
        raise KeyboardInterrupt

    monkeypatch.setattr(reach, "run_job", interrupted)
    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_a_failed_goals_run_leaves_no_output(tmp_path, monkeypatch):
    def failing(job):
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(goals, "run_goals_job", failing)
    with pytest.raises(RuntimeError):
        goals.run_goals_experiment(["random"], [0], tmp_path / "out", goals.GoalsProtocol(10, 5), figures=False)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("out, message", [("", "empty path"), (".", "current folder")])
def test_an_empty_path_and_the_current_folder_are_refused(out, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=message):
        check_output_folder(out)


@pytest.mark.parametrize("command", ["reach", "goals"])
def test_cli_refuses_a_used_folder_before_running(command, tmp_path, capsys):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "summary.json").write_text('{"experiment": "reach"}')
    with pytest.raises(SystemExit) as raised:
        main([command, "--out", str(tmp_path / "out"), "--quiet"])
    assert raised.value.code == 2
    err = capsys.readouterr().err
    assert "not empty" in err and "--force" in err


@pytest.mark.parametrize("command", ["reach", "goals"])
def test_cli_refuses_an_empty_out(command, capsys):
    with pytest.raises(SystemExit) as raised:
        main([command, "--out", "", "--quiet"])
    assert raised.value.code == 2
    assert "empty path" in capsys.readouterr().err


def test_a_folder_that_cannot_be_made_is_named_as_asked(tmp_path):
    # Not by the hidden staging folder beside it, which the user never asked for.
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError, match="cannot write the output folder") as caught:
        with staged_output_folder(blocker / "out"):
            pass
    assert str(blocker / "out") in str(caught.value) and "partial" not in str(caught.value)


@pytest.mark.parametrize("summary", ['"no experiment here"', '["experiment"]', "[" * 100_000, "fifo"])
def test_force_reads_a_summary_json_as_hostile_input(tmp_path, summary):
    # A JSON str or list holding "experiment" used to count as a becca output, so --force
    # deleted the folder; a pipe blocked the read; deep nesting raised RecursionError.
    import os

    out = tmp_path / "documents"
    out.mkdir()
    (out / "thesis.txt").write_text("precious")
    if summary == "fifo":
        os.mkfifo(out / "summary.json")
    else:
        (out / "summary.json").write_text(summary)
    with pytest.raises(FileExistsError, match="not the output of an earlier becca run"):
        check_output_folder(out, force=True)
    assert (out / "thesis.txt").read_text() == "precious"
