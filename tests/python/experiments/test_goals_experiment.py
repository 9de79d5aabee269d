"""`becca goals`: a short seeded run writes its files; the goal masks; CLI errors."""

import csv
import json

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.cli import main
from becca_cpp.experiments import goals


def test_joint_goal_is_one_shoulder_and_one_elbow_bin():
    world = bc.ArmWorld(seed=0)
    masks = goals.goal_masks(world, "joints", (15.0, 125.0))
    assert masks.shape == (1, world.n_bits)
    assert masks[0, world.group("shoulder_coarse")].sum() == 1
    assert masks[0, world.group("elbow_coarse")].sum() == 1
    assert masks.sum() == 2


def test_hand_region_goal_holds_the_bin_pairs_whose_hand_lies_in_the_disc():
    from becca_cpp.arm import arm_kinematics
    world = bc.ArmWorld(seed=0)
    masks = goals.goal_masks(world, "hand", (-0.15, 0.30, 0.05))
    assert masks.shape[0] >= 1
    edges = {g["name"]: np.asarray(g["edges"]) for g in world.layout()}
    kin = arm_kinematics(world)
    for mask in masks:
        i = np.flatnonzero(mask[world.group("shoulder_coarse")])[0]
        j = np.flatnonzero(mask[world.group("elbow_coarse")])[0]
        s = (edges["shoulder_coarse"][i] + edges["shoulder_coarse"][i + 1]) / 2
        e = (edges["elbow_coarse"][j] + edges["elbow_coarse"][j + 1]) / 2
        assert np.hypot(*(kin.hand(s, e) - np.array([-0.15, 0.30]))) <= 0.05


def test_short_seeded_run_writes_csv_json_and_figure(tmp_path):
    protocol = goals.GoalsProtocol(learning_iterations=100, goal_iterations=50)
    summary = goals.run_goals_experiment(["slchain", "random"], [0], tmp_path, protocol, workers=1)
    with open(tmp_path / "novel_goals.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * len(goals.NOVEL_GOALS)
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["results"]["random"]["goal_runs"] == len(goals.NOVEL_GOALS)
    assert (tmp_path / "fig_novel_goals.png").stat().st_size > 1000
    for row in rows:  # a first reach is within the goal phase, and counted among the reaches
        assert int(row["goal_iterations"]) == 50
        if row["censored"] == "0":
            assert 1 <= int(row["first_reach"]) <= 50 and int(row["reaches"]) >= 1
        else:
            assert row["censored"] == "1"
            assert int(row["first_reach"]) == 50 and int(row["reaches"]) == 0
    # Seeded: the same run gives the same numbers.
    again = goals.run_goals_experiment(["random"], [0], tmp_path / "again", protocol, workers=1, figures=False)
    assert again["results"]["random"]["per_goal"] == summary["results"]["random"]["per_goal"]


def test_novel_goals_csv_holds_the_rows_of_the_long_table(tmp_path):
    protocol = goals.GoalsProtocol.scaled(0.02)  # 100 learning iterations, 40 per goal
    summary = goals.run_goals_experiment(["sl", "random"], [0, 1], tmp_path, protocol, workers=1, figures=False)
    with open(tmp_path / "results.csv", newline="") as f:
        table = list(csv.DictReader(f))
    with open(tmp_path / "novel_goals.csv", newline="") as f:
        view = list(csv.DictReader(f))
    assert len(table) == len(view) == 2 * 2 * len(goals.NOVEL_GOALS)
    assert {(r["experiment"], r["phase"], r["option_scale"], r["option_learning"]) for r in table} == {
        ("goals", "run", "0.02", "reach")}
    from_table = [(r["agent"], r["seed"], r["goal"], r["goal_kind"], r["first_reach"], str(int(r["reached_once"] == "False")),
                   r["goals"], r["goals_per_1000"]) for r in table]
    from_view = [(r["agent"], r["seed"], r["goal"], r["kind"], r["first_reach"], r["censored"], r["reaches"],
                  r["goals_per_1000"]) for r in view]
    assert from_table == from_view
    assert summary["files"]["table"] == "results.csv"


def test_cli_runs_and_reports(tmp_path, capsys):
    assert main(["goals", "--scale", "0.01", "--seeds", "1", "--agent", "sl,random", "--workers", "1",
                 "--no-figures", "--out", str(tmp_path)]) == 0
    assert "median iterations to first reach" in capsys.readouterr().out
    assert (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("argv, message", [
    (["goals", "--agent", "nope"], "unknown agent"),
    (["goals", "--seeds", "0"], "from 1 to 1000"),
    (["goals", "--scale", "-1"], "from 0.001"),
    (["goals", "--learning", "sleep"], "invalid choice"),
])
def test_cli_rejects_bad_arguments(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


def test_cli_rejects_an_out_path_that_is_a_file(tmp_path, capsys):
    path = tmp_path / "file"
    path.write_text("x")
    with pytest.raises(SystemExit):
        main(["goals", "--out", str(path), "--scale", "0.01", "--seeds", "1"])
    assert "not a folder" in capsys.readouterr().err


def test_the_default_agent_reaches_novel_goals_sooner_and_more_often_than_random():
    """A short seeded version of `becca goals` (scale 0.2: 1,000 learning iterations, 400 per
    goal, world seed 0): the Agent's default on the arm (preset "named_views", agent slchain_view)
    against random exploration on the same worlds and start postures. The full run's
    difference (docs/results.md) must show already: a lower median first reach and several
    times more reaches."""
    protocol = goals.GoalsProtocol.scaled(0.2)
    runs = {name: goals.run_goals_job(goals.GoalsJob(name, 0, protocol)) for name in ("slchain_view", "random")}

    def median_first(run):
        return np.median([g["first_reach"] or protocol.goal_iterations for g in run["goals"]])

    def reaches(run):
        return sum(g["reaches"] for g in run["goals"])

    assert median_first(runs["slchain_view"]) < median_first(runs["random"])
    assert reaches(runs["slchain_view"]) > 5 * reaches(runs["random"])
    assert sum(g["chains_started"] for g in runs["slchain_view"]["goals"]) > 0


def test_jobs_start_with_the_costliest_agent_and_keep_the_seed_order():
    protocol = goals.GoalsProtocol(learning_iterations=10, goal_iterations=5)
    jobs = [goals.GoalsJob(a, s, protocol) for a in ("random", "sl", "slchain_view") for s in (0, 1)]
    order = [(j.agent, j.seed) for j in goals._longest_first(jobs)]
    assert order == [("slchain_view", 0), ("slchain_view", 1), ("sl", 0), ("sl", 1), ("random", 0), ("random", 1)]
    assert set(goals._AGENT_MS) == set(goals.AGENTS)  # every agent has a cost estimate


def _record(agent, seed, firsts):
    return {"agent": agent, "seed": seed, "goals": [{"goal": f"g{i}", "first_reach": f} for i, f in enumerate(firsts)]}


def test_csv_marks_never_reached_goals_as_censored_at_the_cap():
    rows = list(csv.DictReader(goals._csv([{"agent": "sl", "seed": 0, "goals": [
        {"goal": "a", "kind": "joints", "masks": 1, "first_reach": None, "reaches": 0, "goals_per_1000": 0.0,
         "chains_started": 0},
        {"goal": "b", "kind": "joints", "masks": 1, "first_reach": 7, "reaches": 3, "goals_per_1000": 1.5,
         "chains_started": 0}]}], cap=2000).splitlines()))
    assert [(r["first_reach"], r["censored"]) for r in rows] == [("2000", "1"), ("7", "0")]
    # pandas or any reader now gets the same median as the report, with censoring explicit.


def test_medians_are_kaplan_meier_and_undefined_when_most_runs_never_reach():
    rows = [{"first_reach": f} for f in (5, 9, None, None, None)]
    assert goals._median_first(rows, cap=100) is None
    rows = [{"first_reach": f} for f in (5, 9, 12, None)]
    assert goals._median_first(rows, cap=100) == 9.0  # numpy would average 9 and 12


def test_faster_than_random_is_a_sign_test_over_paired_runs_with_censoring_ordered():
    agent = [_record("a", s, [3, 4, None, 10]) for s in range(3)]
    random = [_record("random", s, [30, None, None, 5]) for s in range(3)]
    test = goals.faster_than(agent, random, cap=100)
    # Per seed: win (3 < 30), win (4 reached, random never), tie (neither), loss (10 > 5).
    assert (test["wins"], test["losses"], test["ties"], test["pairs"]) == (6, 3, 3, 12)
    assert test["n"] == 9 and 0 < test["p"] < 1 and test["holds"] is False


def test_summary_json_stores_the_test_p_value_and_n_against_random(tmp_path):
    protocol = goals.GoalsProtocol(learning_iterations=50, goal_iterations=20)
    goals.run_goals_experiment(["sl", "random"], [0], tmp_path / "out", protocol, workers=1, figures=False)
    saved = json.loads((tmp_path / "out" / "summary.json").read_text())
    test = saved["results"]["sl"]["faster_than_random"]
    assert test["pairs"] == len(goals.NOVEL_GOALS)
    assert set(test) >= {"p", "n", "wins", "losses", "ties", "holds", "test"}
    assert "Kaplan-Meier" in saved["censoring"]
