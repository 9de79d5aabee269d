"""`becca reach --agent dqn|ppo`: the deep-RL agents on the paper's protocol (the rl extra)."""

import builtins
import csv
import json

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.cli import build_parser, main
from becca_cpp.experiments.deep_rl import missing_requirements

needs_rl = pytest.mark.skipif(missing_requirements() is not None, reason=str(missing_requirements()))


def _hide_modules(monkeypatch, names):
    """Make ``import name`` fail for the given top-level modules, as if not installed."""
    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name.split(".")[0] in names:
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)


def test_dqn_without_stable_baselines3_exits_2_naming_the_extra(monkeypatch, tmp_path, capsys):
    _hide_modules(monkeypatch, {"stable_baselines3"})
    with pytest.raises(SystemExit) as raised:
        main(["reach", "--agent", "dqn", "--scale", "0.02", "--seeds", "1", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert raised.value.code == 2
    assert 'pip install ".[rl]"' in err
    assert "stable_baselines3" in err
    assert not (tmp_path / "out").exists()  # refused before anything ran


def test_the_default_and_all_agent_sets_leave_out_the_deep_rl_agents():
    parser = build_parser()
    for argv in (["reach"], ["reach", "--agent", "all"]):
        agents = parser.parse_args(argv).agent
        assert "default" in agents and "paper" in agents
        assert "dqn" not in agents and "ppo" not in agents


@needs_rl
def test_dqn_at_tiny_scale_writes_the_files_and_counts_goals_per_block(tmp_path):
    out = tmp_path / "out"
    code = main(["reach", "--agent", "dqn", "--scale", "0.02", "--seeds", "1", "--workers", "1",
                 "--out", str(out), "--quiet"])
    assert code == 0
    for name in ("goals_per_block.csv", "summary.json", "hand_paths.json", "fig4_goals_per_block.png"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    result = summary["results"]["dqn"]
    assert summary["agents"] == ["dqn"]
    assert "stable_baselines3" in summary["versions"]
    assert result["parameters"]["learning_starts"] == 1000
    rows = list(csv.DictReader((out / "goals_per_block.csv").open()))
    assert [r["epoch"] for r in rows] == ["A1"] * 10 + ["B"] * 5 + ["A2"] * 5
    goals = [int(r["goals"]) for r in rows]
    assert goals == [int(g) for g in result["goals_per_block_mean"]]
    # 20 blocks of 20 iterations: a goal needs at least one movement, so at most 20 per block.
    assert all(0 <= g <= 20 for g in goals)
    assert result["seconds_per_seed"][0] > 0


@needs_rl
def test_dqn_meets_the_same_world_and_switches_the_task_at_the_epoch_boundaries():
    from becca_cpp.experiments import reach
    from becca_cpp.experiments.deep_rl import _make_env

    env = _make_env(3, "A")  # an SB3 VecEnv of one arm
    env.seed(999)  # SB3 passes its own seed; the world seed wins
    observation = env.reset()
    world = bc.ArmWorld(seed=3)
    world.set_task(bc.SUBTASK_A)
    assert np.array_equal(observation[0].astype(bool), world.reset(seed=3))

    record = reach.run_job(reach.Job("dqn", 0, reach.Protocol.paper(scale=0.02)))
    shown = record["epoch_targets"]
    assert set(shown) == {"A1", "B", "A2"}
    assert set(shown["A1"]) <= set(map(tuple, bc.SUBTASK_A))
    assert set(shown["B"]) <= set(map(tuple, bc.SUBTASK_B))
    assert set(shown["A2"]) <= set(map(tuple, bc.SUBTASK_A))
    assert len(record["goals_per_block"]) == 20


@needs_rl
def test_a_dqn_run_is_reproducible_from_its_seed():
    from becca_cpp.experiments import reach

    protocol = reach.Protocol.paper(scale=0.02)
    first = reach.run_job(reach.Job("dqn", 1, protocol, record_paths=False))
    second = reach.run_job(reach.Job("dqn", 1, protocol, record_paths=False))
    assert first["goals_per_block"] == second["goals_per_block"]
