"""becca bench-gym: the runner, its metrics and its table, on short budgets."""
import json

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from becca_cpp import cli  # noqa: E402
from becca_cpp.experiments import bench_gym  # noqa: E402

# A task that needs no hazard option: the deterministic 4x4 lake, goal the goal tile.
LAKE = bench_gym.GymTask("lake_plain", "FrozenLake-v1", {"is_slippery": False}, {})


@pytest.fixture
def lake(monkeypatch):
    monkeypatch.setitem(bench_gym.TASKS, LAKE.name, LAKE)
    return LAKE.name


def test_metrics_on_a_known_record():
    record = {"budget": 1000, "episode_returns": [0.0] * 12 + [1.0] * 10, "episode_ends": list(range(50, 1001, 45))[:22]}
    ends = record["episode_ends"]
    tail = [r for r, e in zip(record["episode_returns"], ends) if e > 900]
    assert bench_gym.return_last10(record) == pytest.approx(np.mean(tail))
    # The mean of the last 10 returns reaches 1.0 only at the 22nd episode, 0.5 at the 17th.
    assert bench_gym.steps_to(record, 1.0) == ends[21]
    assert bench_gym.steps_to(record, 0.5) == ends[16]
    assert bench_gym.steps_to(record, 2.0) is None
    assert bench_gym.return_last10({"budget": 1000, "episode_returns": [1.0], "episode_ends": [10]}) is None


def test_the_cheap_agents_run_and_are_seeded(lake):
    records = [bench_gym.run_job((lake, agent, 10, 3000)) for agent in ("default", "qlearning", "random")]
    for r in records:
        assert r["steps"] == 3000
        assert len(r["episode_returns"]) == len(r["episode_ends"]) > 0
        assert all(0 < e <= 3000 for e in r["episode_ends"])
        assert set(r["episode_returns"]) <= {0.0, 1.0}
    again = bench_gym.run_job((lake, "default", 10, 3000))
    assert again["episode_returns"] == records[0]["episode_returns"]
    # Learning shows: the default reaches the goal tile more often than random does.
    default, _, random = (sum(r["episode_returns"]) for r in records)
    assert default > random


def test_summary_and_table(lake):
    records = [bench_gym.run_job((lake, agent, s, 2000)) for agent in ("default", "random") for s in (10, 11)]
    summary = bench_gym.summarize(records)
    entry = summary[lake]["default"]
    assert entry["seeds"] == [10, 11]
    assert entry["threshold_from"] == "spec" and entry["threshold"] == pytest.approx(0.70)
    assert len(entry["steps_to_threshold"]) == 2
    text = bench_gym.table(summary, ["default", "random"])
    assert text.splitlines()[0] == "| task | threshold | default | random |"
    assert lake in text


def test_deep_agent_runs_a_short_budget(lake):
    pytest.importorskip("stable_baselines3")
    record = bench_gym.run_job((lake, "dqn", 10, 500))
    assert record["steps"] >= 500 and len(record["episode_returns"]) == len(record["episode_ends"])


def test_the_zoo_schedules():
    schedule = bench_gym._schedule("lin_0.001")
    assert schedule(1.0) == pytest.approx(0.001) and schedule(0.0) == 0.0
    assert bench_gym._schedule(0.2) == 0.2


def test_cli_writes_its_folder(lake, tmp_path, capsys):
    out = tmp_path / "bench"
    status = cli.main(["bench-gym", "--tasks", lake, "--agents", "random", "--seeds", "1", "--budget", "500",
                       "--workers", "1", "--out", str(out)])
    assert status == 0
    assert json.loads((out / "summary.json").read_text())["experiment"] == "bench-gym"
    assert f"| {lake} |" in (out / "table.md").read_text()
    assert "command: becca bench-gym" in capsys.readouterr().out


def test_cli_refuses_unknown_names():
    with pytest.raises(SystemExit):
        cli.main(["bench-gym", "--tasks", "nope"])
    with pytest.raises(SystemExit):
        cli.main(["bench-gym", "--agents", "a2c"])


def test_discrete_actions_cover_every_combination():
    gymnasium = pytest.importorskip("gymnasium")
    env = bench_gym._discrete_actions(gymnasium.make("Pendulum-v1"), (-2.0, 0.0, 2.0))
    assert env.action_space.n == 3
    assert [float(env.action(i)[0]) for i in range(3)] == [-2.0, 0.0, 2.0]


def test_reacher_runs_when_mujoco_is_there():
    pytest.importorskip("mujoco")
    pytest.importorskip("imageio")
    task = bench_gym.TASKS["reacher"]
    env = bench_gym.make_env(task)
    assert env.action_space.n == 9 and env.observation_space.shape == (11,)
    world, goal = bench_gym.make_world(task, env, 0)
    assert goal.sum() == 1 and goal[world.group("observation[10]").stop - 1]
    record = bench_gym.run_job(("reacher", "random", 10, 300))
    assert record["steps"] == 300 and record["episode_ends"] == [50, 100, 150, 200, 250, 300]
