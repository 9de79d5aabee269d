"""The worlds suite (becca_cpp.worlds): the grid options, the bits-only arm, the suite's list."""

import numpy as np
import pytest

from becca_cpp import worlds


def move(world, index):
    command = np.zeros(world.n_bits, dtype=bool)
    command[np.flatnonzero(world.command_mask)[index]] = True
    return command


RIGHT, DOWN = 3, 1  # indices into a 2-D grid's four command bits (up, down, left, right)


def test_corridor_reaches_the_goal_at_the_far_end_then_restarts():
    world = worlds.Corridor(3)
    world.reset(seed=0)
    right = move(world, 1)
    world.step(right)
    state = world.step(right)
    assert world.info["reached"] and state[world.goal_mask()].all()
    state = world.step(right)
    assert world.position == (0, 0) and not state[world.goal_mask()].any()


def test_delayed_reward_shows_the_given_number_of_steps_after_the_goal_cell():
    world = worlds.GridWorld(1, 2, target=(0, 1), delay=2)
    world.reset(seed=0)
    rewards = [world.step(move(world, 1))[world.goal_mask()].any() for _ in range(3)]
    assert rewards == [False, False, True]


def test_distractor_bits_change_at_random_and_noise_misreports_the_cell():
    world = worlds.GridWorld(3, 3, distractors=4, noise=0.5, seed=1)
    world.reset(seed=1)
    states = np.array([world.step(np.zeros(world.n_bits, dtype=bool)) for _ in range(200)])
    distractors = states[:, 9:13]
    assert 0.3 < distractors.mean() < 0.7
    sensed_start = states[:, 0].mean()  # the walker never moves from (0, 0)
    assert 0.4 < sensed_start < 0.7


def test_moving_target_is_sensed_and_jumps_when_reached():
    world = worlds.GridWorld(2, 2, moving_target=True, seed=0)
    state = world.reset(seed=0)
    target = world.target
    assert state[world.n_cells + target[0] * 2 + target[1]]
    moves = ([RIGHT] if target[1] == 1 else []) + ([DOWN] if target[0] == 1 else [])
    for index in moves:
        state = world.step(move(world, index))
    assert world.info["reached"] and state[world.goal_mask()].all()
    assert world.position == target and world.target != target


def test_walls_cannot_be_entered():
    world = worlds.GridWorld(1, 3, walls=[(0, 1)], target=(0, 2))
    world.reset()
    world.step(move(world, 1))
    assert world.position == (0, 0)


def test_bad_grid_parameters_raise():
    with pytest.raises(ValueError):
        worlds.GridWorld(3, 3, noise=1.0)
    with pytest.raises(ValueError):
        worlds.GridWorld(3, 3, target=(5, 5))
    with pytest.raises(ValueError):
        worlds.make("no_such_world")
    with pytest.raises(ValueError, match="rows must be an int"):
        worlds.GridWorld(2.5, 3)


@pytest.mark.parametrize("value", [float("nan"), 2.0, -1])
def test_a_grid_command_with_values_other_than_0_and_1_is_refused(value):
    # A NaN or a 2 used to count as a set bit; GymWorld and the engine refuse them.
    world = worlds.GridWorld(3, 3)
    world.reset()
    command = np.zeros(world.n_bits)
    command[np.flatnonzero(world.command_mask)[0]] = value
    with pytest.raises(ValueError, match="0 and 1"):
        world.step(command)
    command[np.flatnonzero(world.command_mask)[0]] = 1.0
    world.step(command)  # 0/1 floats are a command


def test_bits_only_arm_exposes_no_layout_groups_or_commands():
    arm = worlds.BitsOnlyArm(seed=0)
    for name in ("layout", "group", "commands"):
        assert not hasattr(arm, name)
    state = arm.reset(seed=0)
    assert state.shape == (arm.n_bits,) and arm.goal_mask().sum() == 1
    arm.step(np.zeros(arm.n_bits, dtype=bool))
    assert arm.info.keys() == {"reached"}


def test_the_suite_has_at_least_ten_worlds_and_one_held_out():
    assert len(worlds.SUITE) >= 10
    assert worlds.HELD_OUT and not set(worlds.HELD_OUT) & set(worlds.SUITE)
    for name in ("corridor", "grid", "grid_noisy", "grid_distractors", "grid_delayed", "grid_moving"):
        world = worlds.make(name, seed=0)
        assert world.goal_mask().sum() == 1 and world.command_mask.any()


def test_novel_goal_repeats_keep_the_world_and_change_only_the_agent_seed():
    from becca_cpp.experiments import worlds as experiments

    assert experiments.novel_agent_seed(3, "default", 0) == experiments.agent_seed(3, "default")
    seeds = {experiments.novel_agent_seed(3, "default", k) for k in range(4)}
    assert len(seeds) == 4
    records = experiments.run_novel_goals(["corridor20"], ["random"], [3], workers=1, repeats=2)
    assert [r["repeat"] for r in records] == [0, 1]
    assert [g["goal"] for g in records[0]["goals"]] == [g["goal"] for g in records[1]["goals"]]
    # Repeat 0 is the run without repeats, step for step.
    assert experiments.run_novel(("corridor20", "random", 3)) == records[0]
    assert records[0]["goals"] != records[1]["goals"]  # random's own draws differ
    table = experiments.novel_table(records, ["random"], ["corridor20"])
    assert "| corridor20 | random | 6 |" in table  # 3 goals x 2 runs, pooled
    with pytest.raises(ValueError, match="repeats"):
        experiments.run_novel_goals(["corridor20"], ["random"], [3], workers=1, repeats=0)


def test_paired_runs_give_every_agent_the_named_agents_seed():
    from becca_cpp.experiments import worlds as experiments

    # learned_wb20k is the default's parameters under another name (the default's work budget
    # is 20,000 since the tenth round): paired with the default it is the default, step for step.
    assert experiments.make_agent("learned_wb20k", worlds.make("grid_noisy", seed=0), 1).planner.work_budget == \
        experiments.make_agent("default", worlds.make("grid_noisy", seed=0), 1).planner.work_budget
    paired = experiments.run_suite(["grid_noisy"], ["default", "learned_wb20k"], [0], workers=1, budget=1500,
                                   progress=False, paired="default")
    assert [r["seeded_as"] for r in paired] == ["default", "default"]
    assert paired[0]["reached"] == paired[1]["reached"] and paired[0]["library"] == paired[1]["library"]
    own = experiments.run_suite(["grid_noisy"], ["learned_wb20k"], [0], workers=1, budget=1500, progress=False)
    assert own[0]["seeded_as"] == "learned_wb20k"
    # Its own seed draws other random numbers: unpaired, the same parameters give another run.
    assert (own[0]["reached"], own[0]["library"]) != (paired[0]["reached"], paired[0]["library"])
    assert experiments.agent_seed(0, "learned_wb20k") != experiments.agent_seed(0, "default")
    arm = experiments.run_arm(("random", 3, 0.01, "default"))
    assert arm["seeded_as"] == "default"
    novel = experiments.run_novel(("corridor20", "random", 3, 0, "default"))
    assert novel["seeded_as"] == "default"
    with pytest.raises(ValueError, match="unknown agent"):
        experiments.run_suite(["grid"], ["default"], [0], workers=1, budget=10, paired="nobody")
    with pytest.raises(SystemExit):
        experiments.main(["--paired", "nobody", "--worlds", "grid"])
