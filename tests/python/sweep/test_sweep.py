"""becca sweep: sweep files, tuning and test phases, resuming, backends (docs/sweeps.md).

The fast experiment kinds of tests/python/helpers/sweep_kinds.py count their executions; the Ray
tests share one local Ray session (num_cpus=2) and skip when Ray is not installed.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import sweep_kinds
from becca_cpp import sweep
from becca_cpp.cli import main
from becca_cpp.sweep.jobs import _checksum, job_key

HERE = Path(__file__).resolve().parents[1] / "helpers"  # sweep_kinds, for worker processes
try:
    import pyarrow.parquet as pq
except ImportError:  # the sweep writes results.csv instead
    pq = None


def write(tmp_path, text, name="sweep.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def counting_spec(tmp_path, log_dir, sleep=0.0, tune_seeds="[0, 1]", test_seeds="[10, 11, 12]"):
    return write(tmp_path, f"""
experiment = "sweep_kinds:COUNTING"
tune_seeds = {tune_seeds}
test_seeds = {test_seeds}
baselines = ["b"]
[options]
log_dir = "{log_dir}"
sleep = {sleep}
[select]
metric = "goals"
[[tune]]
agent = "a"
[tune.parameters]
x = [0, 1, 2, 3]
""")


def _value(text):
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    return None if text == "" else text


def table(out):
    """The sweep's table as a list of dicts (from results.parquet, else results.csv)."""
    if pq is not None:
        rows = pq.read_table(Path(out) / "results.parquet").to_pylist()
    else:
        with open(Path(out) / "results.csv", newline="") as f:
            rows = [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return sorted(rows, key=lambda r: (r["phase"], r["label"], r["config"], r["seed"], r["block"]))


def numbers(rows):
    """Every column but the job's wall time."""
    return [{k: v for k, v in r.items() if k != "job_seconds"} for r in rows]


# --------------------------------------------------------------------------------------------
# Sweep files


MALFORMED = {
    "tune_sedes": ('experiment = "corridor"\ntune_sedes = [0]\ntest_seeds = [1]\nbaselines = ["random"]\n', "tune_sedes"),
    "options.scael": ('experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["paper"]\n'
                      '[options]\nscael = 0.1\n', "options.scael"),
    "options.scale": ('experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["paper"]\n'
                      '[options]\nscale = -1\n', "options.scale"),
    "tune[0].search": ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\n'
                       '[[tune]]\nagent = "sl"\nsearch = "grdi"\nparameters = { max_length = [3] }\n', "tune[0].search"),
    "tune[0].parameters.alpha.high": ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\n'
                                      '[[tune]]\nagent = "qlearning"\nsearch = "random"\nsamples = 2\n'
                                      'parameters = { alpha = { low = 0.1 } }\n', "tune[0].parameters.alpha.high"),
    "tune[0].parameters refused": ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\n'
                                   '[[tune]]\nagent = "qlearning"\nparameters = { alpha = [0.5, 7.0] }\n',
                                   "tune[0].parameters"),
    "baselines[1]": ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["random", "rnd"]\n',
                     "baselines[1]"),
    "test_seeds overlap": ('experiment = "corridor"\ntune_seeds = [0, 1]\ntest_seeds = [1, 2]\nbaselines = ["random"]\n',
                           "test_seeds"),
    "select.metric": ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["random"]\n'
                      '[select]\nmetric = "gaols"\n', "select.metric"),
    "experiment": ('experiment = "rech"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["paper"]\n', "experiment"),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_a_malformed_sweep_file_raises_a_spec_error_naming_the_bad_key(tmp_path, case):
    text, key = MALFORMED[case]
    with pytest.raises(sweep.SpecError) as error:
        sweep.load_spec(write(tmp_path, text))
    assert str(error.value).startswith(f"{tmp_path / 'sweep.toml'}: {key}")


def test_becca_sweep_on_a_malformed_file_exits_2_with_the_key_in_the_message(tmp_path, capsys):
    text, _ = MALFORMED["tune_sedes"]
    assert main(["sweep", str(write(tmp_path, text)), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "tune_sedes: unknown key" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_file_that_is_not_toml_names_the_file_and_the_line(tmp_path):
    with pytest.raises(sweep.SpecError, match=r"sweep.toml: not valid TOML.*line 2"):
        sweep.load_spec(write(tmp_path, 'experiment = "corridor"\ntune_seeds = = [0]\ntest_seeds = [1]\n'))


def test_the_shipped_small_sweep_file_is_valid():
    spec = sweep.load_spec(HERE.parents[2] / "examples" / "sweeps" / "small.toml")
    assert spec.experiment == "reach" and spec.tuned and not set(spec.tune_seeds) & set(spec.test_seeds)


def test_a_grid_tries_every_combination_in_order():
    configurations = sweep.spec.expand_search("grid", {"a": [1, 2], "b": ["x", "y"]}, "p")
    assert configurations == ({"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"}, {"a": 2, "b": "y"})


def test_a_random_search_is_reproducible_from_its_seed_and_stays_in_its_ranges():
    parameters = {"alpha": {"low": 0.01, "high": 1.0, "log": True}, "n": {"low": 2, "high": 9, "integer": True},
                  "c": ["u", "v"]}
    first = sweep.spec.expand_search("random", parameters, "p", samples=20, seed=5)
    assert first == sweep.spec.expand_search("random", parameters, "p", samples=20, seed=5)
    assert first != sweep.spec.expand_search("random", parameters, "p", samples=20, seed=6)
    assert all(0.01 <= c["alpha"] <= 1.0 and 2 <= c["n"] <= 9 and isinstance(c["n"], int) and c["c"] in "uv"
               for c in first)


def test_a_job_key_changes_with_every_input_of_the_job():
    base = ("reach", "1", {"scale": 0.1}, "sl", {"max_length": 5}, 3)
    keys = {job_key(*base)}
    for i, other in enumerate(("goals", "2", {"scale": 0.2}, "slc", {"max_length": 6}, 4)):
        keys.add(job_key(*(base[:i] + (other,) + base[i + 1:])))
    assert len(keys) == 7
    assert job_key(*base) == job_key("reach", "1", {"scale": 0.1}, "sl", {"max_length": 5}, 3)


# --------------------------------------------------------------------------------------------
# Tuning and test phases, the table, the summary


def test_tuning_chooses_the_best_configuration_on_the_tuning_seeds_and_tests_it_on_the_held_out_seeds(tmp_path):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    mean = {x: sum(sweep_kinds.goals(s, x, b) for s in (0, 1) for b in (1, 2, 3)) / 6 for x in range(4)}
    best = max(range(4), key=lambda x: (mean[x], -x))
    assert summary["tuning"]["a"]["chosen"]["parameters"] == {"x": best}
    assert [c["score"] for c in summary["tuning"]["a"]["configurations"]] == [pytest.approx(mean[x], abs=1e-4) for x in range(4)]
    test = summary["test"]["a"]
    per_seed = [sum(sweep_kinds.goals(s, best, b) for b in (1, 2, 3)) / 3 for s in (10, 11, 12)]
    assert test["n"] == 3 and test["mean"] == pytest.approx(sum(per_seed) / 3, abs=1e-4)
    assert sorted(set(sweep_kinds.executions(tmp_path))) == sorted(
        [("a", x, s) for x in range(4) for s in (0, 1)] + [("a", best, s) for s in (10, 11, 12)]
        + [("b", 0, s) for s in (10, 11, 12)])


def test_the_table_has_one_row_per_label_configuration_seed_and_block_with_parameters_as_columns(tmp_path):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    rows = table(tmp_path / "out")
    keys = [(r["phase"], r["label"], r["config"], r["seed"], r["block"]) for r in rows]
    assert len(keys) == len(set(keys)) == (4 * 2 + 2 * 3) * 3
    assert {r["phase"] for r in rows if r["seed"] < 10} == {"tune"}
    assert {r["phase"] for r in rows if r["seed"] >= 10} == {"test"}
    for r in rows:
        assert r["goals"] == sweep_kinds.goals(r["seed"], r["param_x"] or 0, r["block"])
        assert r["option_log_dir"] == str(tmp_path)
    assert {r["param_x"] for r in rows if r["label"] == "b"} == {None}
    assert summary["jobs"] == {"total": 14, "run_now": 14, "rows": len(rows), "bad_files_run_again": 0}


def test_the_figures_are_written(tmp_path):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, progress=False, log=lambda m: None)
    for name in ("fig_tune.png", "fig_test.png"):
        assert (tmp_path / "out" / name).stat().st_size > 1000
        assert name in summary["files"].values()


def test_a_renamed_agent_in_a_sweep_file_names_its_new_name(tmp_path):
    text = 'experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["sl"]\n'
    with pytest.raises(sweep.SpecError, match=r": baselines\[0\]: agent 'sl' is now named 'paper'$"):
        sweep.load_spec(write(tmp_path, text))
    text = 'experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [1]\n[[tune]]\nagent = "sl"\nparameters = { max_length = [3] }\n'
    with pytest.raises(sweep.SpecError, match=r": tune\[0\]\.agent: agent 'sl' is now named 'paper'$"):
        sweep.load_spec(write(tmp_path, text))
    text = 'experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [1]\nbaselines = ["nope"]\n'
    with pytest.raises(sweep.SpecError, match=r": baselines\[0\]: unknown agent 'nope'; this experiment has "):
        sweep.load_spec(write(tmp_path, text))


def test_the_table_falls_back_to_csv_with_the_same_columns(tmp_path):
    rows = [{"agent": "a", "seed": 1, "block": 1, "goals": 3, "x": None}, {"agent": "b", "seed": 2, "block": 1, "goals": 4, "x": 0.5}]
    assert sweep.write_table(rows, tmp_path, format="csv") == "results.csv"
    assert (tmp_path / "results.csv").read_text() == "agent,seed,block,goals,x\na,1,1,3,\nb,2,1,4,0.5\n"


def test_reach_rows_are_the_goals_per_block_of_becca_reach_for_the_same_seed():
    from becca_cpp.experiments import reach

    protocol = reach.Protocol.paper(scale=0.01)
    expected = reach.run_job(reach.Job("paper", 4, protocol, record_paths=False))["goals_per_block"]
    rows = reach.sweep_job({"agent": "paper", "parameters": {}, "options": {"scale": 0.01}}, 4)
    assert [r["goals"] for r in rows] == expected
    assert [r["block"] for r in rows] == list(range(1, 21))


def test_becca_reach_writes_the_rows_a_sweep_of_the_same_agent_and_seed_has(tmp_path):
    from becca_cpp.experiments import reach

    spec = sweep.load_spec(write(tmp_path, 'experiment = "reach"\ntune_seeds = [0]\ntest_seeds = [4]\n'
                                           'baselines = ["paper"]\n[options]\nscale = 0.01\n'))
    sweep.run_sweep(spec, tmp_path / "sweep", workers=1, figures=False, progress=False, log=lambda m: None)
    reach.run_experiment(["paper"], [4], tmp_path / "reach", reach.Protocol.paper(scale=0.01), workers=1,
                         progress=False, figures=False)
    with open(tmp_path / "reach" / "results.csv", newline="") as f:
        ran = [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(f)]
    swept = table(tmp_path / "sweep")
    assert [r["goals"] for r in ran] == [r["goals"] for r in swept] and len(ran) == 20
    assert sum(r["goals"] for r in ran) > 0  # a comparison of counts, not of empty blocks
    # Every column but the phase, the label and the wall time is the same, the job key included.
    assert list(ran[0]) == list(swept[0].keys())
    drop = ("phase", "label", "job_seconds")
    assert [{k: v for k, v in r.items() if k not in drop} for r in ran] == \
        [{k: v for k, v in r.items() if k not in drop} for r in swept]


def test_a_tuned_parameter_reaches_the_agent(monkeypatch):
    from becca_cpp.experiments import corridor

    seen = []
    original = corridor._agent

    def spy(name, world, seed, parameters):
        agent = original(name, world, seed, parameters)
        seen.append(agent.alpha)
        return agent

    monkeypatch.setattr(corridor, "_agent", spy)
    corridor.sweep_job({"agent": "qlearning", "parameters": {"alpha": 0.25},
                        "options": {"cells": 5, "iterations": 20, "block": 10}}, 0)
    assert seen == [0.25]


def test_a_tuned_parameter_reaches_the_reach_agents_engine(monkeypatch):
    from becca_cpp.experiments import reach

    seen = []
    original = reach.make_agent

    def spy(name, world, seed, **overrides):
        agent, parameters = original(name, world, seed, **overrides)
        seen.append(dict(agent.engine.library.params)["max_length"])
        return agent, parameters

    monkeypatch.setattr(reach, "make_agent", spy)
    reach.sweep_job({"agent": "paper", "parameters": {"max_length": 3}, "options": {"scale": 0.005}}, 0)
    assert seen == [3]


# --------------------------------------------------------------------------------------------
# Resuming


def test_running_a_finished_sweep_again_runs_no_job(tmp_path):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    before = table(tmp_path / "out")
    n = len(sweep_kinds.executions(tmp_path))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    assert len(sweep_kinds.executions(tmp_path)) == n and summary["jobs"]["run_now"] == 0
    assert numbers(table(tmp_path / "out")) == numbers(before)


def test_an_interrupted_sweep_resumes_without_repeating_its_finished_jobs(tmp_path, monkeypatch):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    monkeypatch.setenv("SWEEP_TEST_INTERRUPT_AT", "1")  # Ctrl-C in the first job on seed 1
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    finished = sweep_kinds.executions(tmp_path)[:-1]  # the last one was interrupted
    assert finished == [("a", 0, 0)]
    assert len(list((tmp_path / "out" / "jobs").glob("*.json"))) == 1
    assert not (tmp_path / "out" / "results.parquet").exists()
    monkeypatch.delenv("SWEEP_TEST_INTERRUPT_AT")
    sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    runs = sweep_kinds.executions(tmp_path)
    assert runs.count(("a", 0, 0)) == 1          # finished before: not repeated
    assert runs.count(("a", 0, 1)) == 2          # interrupted: run again
    assert len(runs) == 14 + 1
    assert len(table(tmp_path / "out")) == 14 * 3


def test_an_unreadable_job_file_is_run_again(tmp_path):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    victim = sorted((tmp_path / "out" / "jobs").glob("*.json"))[0]
    inputs = json.loads(victim.read_text())["job"]
    victim.write_text('{"key": "trunc')
    n = len(sweep_kinds.executions(tmp_path))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    assert summary["jobs"]["run_now"] == 1
    assert sweep_kinds.executions(tmp_path)[n:] == [(inputs["agent"], inputs["parameters"].get("x", 0), inputs["seed"])]


DAMAGED_ROWS = {
    "a block that is a str": lambda rows: [dict(r, block="1") for r in rows],
    "no rows": lambda rows: [],
    "rows of ints": lambda rows: [1, 2],
    "an infinite score": lambda rows: [dict(r, goals=float("inf")) for r in rows],
    "a score beyond int64": lambda rows: [dict(r, goals=10 ** 400) for r in rows],
    "a score that is a str": lambda rows: [dict(r, goals="7") for r in rows],
    "a nested value": lambda rows: [dict(r, goals=[[1]]) for r in rows],
}


@pytest.mark.parametrize("damage", sorted(DAMAGED_ROWS))
def test_a_job_file_with_rows_no_job_writes_is_run_again(tmp_path, damage):
    # A job file is hostile input: such rows used to crash the resume with a traceback, or
    # (an infinite score) win the selection with "score": Infinity in summary.json.
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    first = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    victim = sorted((tmp_path / "out" / "jobs").glob("*.json"))[0]
    data = json.loads(victim.read_text())
    data["rows"] = DAMAGED_ROWS[damage](data["rows"])
    data["checksum"] = _checksum(data)  # signed again: the rows themselves must be refused
    victim.write_text(json.dumps(data, allow_nan=True))
    summary = sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    assert summary["jobs"]["run_now"] == 1
    assert summary["tuning"] == first["tuning"] and summary["test"] == first["test"]


def test_a_sweep_writes_only_into_a_new_an_empty_or_its_own_folder(tmp_path, monkeypatch):
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    foreign = tmp_path / "thesis"
    foreign.mkdir()
    (foreign / "summary.json").write_text('{"experiment": "mine"}')
    with pytest.raises(FileExistsError, match="no earlier sweep"):
        sweep.run_sweep(spec, foreign, workers=1, figures=False, progress=False, log=lambda m: None)
    assert (foreign / "summary.json").read_text() == '{"experiment": "mine"}'
    monkeypatch.chdir(tmp_path)
    for out in ("", ".", "/"):
        with pytest.raises(ValueError, match="output folder"):
            sweep.run_sweep(spec, out, workers=1, figures=False, progress=False, log=lambda m: None)


def test_a_rerun_into_a_sweep_folder_removes_the_old_summary_before_it_starts(tmp_path, monkeypatch):
    # An interrupted rerun with another spec used to leave the first run's summary.json beside
    # the second run's spec.toml, a folder that looked complete.
    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path))
    sweep.run_sweep(spec, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    assert (tmp_path / "out" / "summary.json").exists()
    other = sweep.load_spec(counting_spec(tmp_path, tmp_path, tune_seeds="[3, 4]"))
    monkeypatch.setenv("SWEEP_TEST_INTERRUPT_AT", "3")
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(other, tmp_path / "out", workers=1, figures=False, progress=False, log=lambda m: None)
    assert not (tmp_path / "out" / "summary.json").exists()
    assert "[3, 4]" in (tmp_path / "out" / "spec.toml").read_text()


@pytest.mark.parametrize("text,match", [
    ("tune_seeds = { first = 0, count = 100000000000 }", "tune_seeds.count"),
    ("tune_seeds = { first = 9223372036854775807, count = 2 }", "below 2\\*\\*63"),
])
def test_seed_ranges_beyond_their_bounds_are_spec_errors(tmp_path, text, match):
    source = f'experiment = "corridor"\n{text}\ntest_seeds = [1]\nbaselines = ["random"]\n'
    with pytest.raises(sweep.SpecError, match=match):
        sweep.load_spec(write(tmp_path, source))


def test_a_grid_or_a_random_search_too_large_is_a_spec_error(tmp_path):
    grid = ", ".join(str(i) for i in range(10))
    params = "\n".join(f"p{k} = [{grid}]" for k in range(5))  # 10**5 combinations
    source = ('experiment = "sweep_kinds:COUNTING"\ntune_seeds = [0]\ntest_seeds = [1]\n'
              f'[[tune]]\nagent = "a"\n[tune.parameters]\n{params}\n')
    with pytest.raises(sweep.SpecError, match="combinations"):
        sweep.load_spec(write(tmp_path, source))
    source = ('experiment = "corridor"\ntune_seeds = [0]\ntest_seeds = [1]\n[[tune]]\nagent = "qlearning"\n'
              'search = "random"\nsamples = 1000000000000\nparameters = { alpha = { low = 0.1, high = 0.9 } }\n')
    with pytest.raises(sweep.SpecError, match="samples"):
        sweep.load_spec(write(tmp_path, source))


def test_a_sweep_file_nested_too_deeply_or_not_text_is_a_spec_error(tmp_path):
    with pytest.raises(sweep.SpecError, match="nested too deeply"):
        sweep.load_spec(write(tmp_path, "x = " + "[" * 100_000 + "]" * 100_000 + "\n"))
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(sweep.SpecError, match="not a text file"):
        sweep.load_spec(path)


def test_ctrl_c_while_the_local_pool_is_being_fed_stops_its_workers(tmp_path, monkeypatch):
    # Ctrl-C between two submissions (the backend's loop that queues the jobs): the pool must
    # be stopped there and then, not left for close() to wait until every queued job has run
    import concurrent.futures as cf

    from becca_cpp.sweep.backends import LocalBackend
    from becca_cpp.sweep.runner import _entries

    spec = sweep.load_spec(counting_spec(tmp_path, tmp_path, sleep=0.3))
    jobs = [e.job for e in _entries(spec, "a", "a", {"x": 0}, [0, 1, 2, 3, 4, 5], "test")]
    submit, pools = cf.ProcessPoolExecutor.submit, []

    def interrupted_submit(pool, *args, **kwargs):
        pools.append(pool)
        if len(pools) == 3:
            raise KeyboardInterrupt
        return submit(pool, *args, **kwargs)

    monkeypatch.setattr(cf.ProcessPoolExecutor, "submit", interrupted_submit)
    backend = LocalBackend(workers=2)
    with pytest.raises(KeyboardInterrupt):
        backend.run(jobs, lambda job, result: None)
    assert backend._pool is None  # stopped, nothing left for close() to wait on
    assert not [p for p in (pools[0]._processes or {}).values() if p.is_alive()]
    backend.close()


def test_ctrl_c_on_becca_sweep_exits_130_and_leaves_a_sweep_that_resumes(tmp_path):
    path = counting_spec(tmp_path, tmp_path, sleep=0.4, tune_seeds="[0, 1, 2]")
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")]))}
    # SIGINT back to its default in the child: a test run started in the background of a
    # non-interactive shell (nohup ... &) inherits SIGINT ignored, and Python then never
    # raises KeyboardInterrupt
    process = subprocess.Popen([sys.executable, "-m", "becca_cpp", "sweep", str(path), "--out", str(out),
                                "--workers", "2", "--quiet", "--no-figures"], env=env, stderr=subprocess.PIPE,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while len(list((out / "jobs").glob("*.json"))) < 3 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err.decode()
    assert b"interrupted" in err
    done = {json.loads(p.read_text())["key"] for p in (out / "jobs").glob("*.json")}
    assert 3 <= len(done) < 18
    assert not list((out / "jobs").glob(".*"))  # no half-written job file
    before = sweep_kinds.executions(tmp_path)
    spec = sweep.load_spec(path)
    summary = sweep.run_sweep(spec, out, workers=1, figures=False, progress=False, log=lambda m: None)
    assert summary["jobs"]["run_now"] == summary["jobs"]["total"] - len(done) == 18 - len(done)
    assert len(sweep_kinds.executions(tmp_path)) - len(before) == 18 - len(done)
    assert len(table(out)) == 18 * 3


def test_a_failing_job_fails_the_sweep_but_the_others_are_kept(tmp_path):
    path = write(tmp_path, f"""
experiment = "sweep_kinds:FAILING"
tune_seeds = [0]
test_seeds = [1, 2, 3]
baselines = ["a"]
[options]
log_dir = "{tmp_path}"
fail_seed = 2
""")
    with pytest.raises(sweep.SweepError, match="1 job\\(s\\) failed.*seed 2: RuntimeError"):
        sweep.run_sweep(sweep.load_spec(path), tmp_path / "out", workers=1, progress=False, log=lambda m: None)
    assert len(list((tmp_path / "out" / "jobs").glob("*.json"))) == 2


# --------------------------------------------------------------------------------------------
# Backends: the same numbers everywhere

REACH_SWEEP = """
experiment = "reach"
tune_seeds = [0]
test_seeds = [5, 6]
baselines = ["random"]
[options]
scale = 0.01
[[tune]]
agent = "paper"
[tune.parameters]
max_length = [3, 5]
"""


def test_a_process_pool_gives_the_numbers_of_a_run_in_this_process(tmp_path):
    spec = sweep.load_spec(write(tmp_path, REACH_SWEEP))
    sweep.run_sweep(spec, tmp_path / "one", workers=1, figures=False, progress=False, log=lambda m: None)
    sweep.run_sweep(spec, tmp_path / "two", workers=2, figures=False, progress=False, log=lambda m: None)
    assert numbers(table(tmp_path / "one")) == numbers(table(tmp_path / "two"))


@pytest.fixture(scope="module")
def ray_session():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONPATH": os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")]))}})
    yield ray
    ray.shutdown()


def test_a_local_ray_gives_the_numbers_of_the_local_backend(tmp_path, ray_session):
    spec = sweep.load_spec(write(tmp_path, REACH_SWEEP))
    local = sweep.run_sweep(spec, tmp_path / "local", workers=1, figures=False, progress=False, log=lambda m: None)
    on_ray = sweep.run_sweep(spec, tmp_path / "ray", backend="ray", figures=False, progress=False, log=lambda m: None)
    assert numbers(table(tmp_path / "local")) == numbers(table(tmp_path / "ray"))
    assert local["test"] == on_ray["test"] and local["tuning"] == on_ray["tuning"]
    assert on_ray["backend"].startswith("ray, 2 CPU")


def test_a_ray_task_whose_worker_dies_is_retried_and_its_job_counted_once(tmp_path, ray_session):
    path = write(tmp_path, f"""
experiment = "sweep_kinds:CRASH_ONCE"
tune_seeds = [0, 1]
test_seeds = [2, 3]
baselines = ["b"]
[options]
log_dir = "{tmp_path}"
crash_seed = 1
[[tune]]
agent = "a"
[tune.parameters]
x = [0, 1]
""")
    summary = sweep.run_sweep(sweep.load_spec(path), tmp_path / "out", backend="ray", figures=False,
                              progress=False, log=lambda m: None)
    runs = sweep_kinds.executions(tmp_path)
    crashed = [r for r in runs if r[2] == 1]
    assert (tmp_path / "crashed-1").exists()
    assert len(crashed) == 3  # x = 0 and x = 1 on seed 1: the first of them died and was retried
    rows = table(tmp_path / "out")
    assert len(rows) == len({(r["phase"], r["label"], r["config"], r["seed"], r["block"]) for r in rows})
    assert len([r for r in rows if r["seed"] == 1]) == 2 * sweep_kinds.BLOCKS
    assert summary["jobs"]["total"] == len({r["job"] for r in rows}) == 4 + 2 + 2


def test_ray_is_used_through_the_becca_sweep_command(tmp_path, ray_session, capsys):
    path = counting_spec(tmp_path, tmp_path)
    assert main(["sweep", str(path), "--backend", "ray", "--out", str(tmp_path / "out"), "--no-figures"]) == 0
    out = capsys.readouterr().out
    assert "test phase, 3 held-out seed(s)" in out
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["backend"].startswith("ray") and summary["jobs"]["run_now"] == 14
