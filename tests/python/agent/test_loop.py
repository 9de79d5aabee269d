"""bc.run (the BECCA loop) and goals_per_block: what gets recorded, and argument checks."""

import logging

import numpy as np
import pytest

import becca_cpp as bc
from corridor import RIGHT, Corridor, UniformRandomController


class AlwaysRight:
    """A controller without last_event / goal: walks right every step."""

    def __init__(self, world):
        self.command = world.command(RIGHT)

    def step(self, state):
        return self.command


def test_record_shapes_and_dtypes():
    world = Corridor(5)
    record = bc.run(world, bc.Agent.for_world(world, seed=0), 300, seed=0)
    assert len(record) == 300
    assert record.reached.shape == (300,) and record.reached.dtype == bool
    assert record.commands.shape == (300, world.n_bits) and record.commands.dtype == bool
    assert record.events.shape == (300,) and record.events.dtype.kind == "U"
    assert set(record.events) <= {"none", "stored", "following", "success", "failure"}
    assert record.decisions.shape == (300,)
    assert record.final_state.shape == (world.n_bits,) and record.final_state.dtype == bool
    assert record.seconds >= record.world_seconds + record.agent_seconds > 0


def test_commands_and_reached_match_what_happened():
    world = Corridor(5)
    record = bc.run(world, AlwaysRight(world), 12)
    np.testing.assert_array_equal(record.commands, np.tile(world.command(RIGHT), (12, 1)))
    # right x4 -> goal, back to 0, right x4 -> goal, ...: goals at iterations 3, 8 (0-based)
    np.testing.assert_array_equal(np.flatnonzero(record.reached), [3, 8])


def test_numeric_info_fields_are_stacked_and_others_skipped():
    world = Corridor(5)
    record = bc.run(world, AlwaysRight(world), 6)
    assert set(record.info) == {"reached", "position", "xy"}  # "label" is a string
    np.testing.assert_array_equal(record.info["position"], [1, 2, 3, 4, 0, 1])
    assert record.info["xy"].shape == (6, 2) and record.info["xy"].dtype == float
    np.testing.assert_array_equal(record.info["reached"], record.reached)


def test_runs_a_world_without_info_using_the_agents_goal():
    world = Corridor(5, with_info=False)
    assert not hasattr(world, "info")
    record = bc.run(world, bc.Agent.for_world(world, seed=0), 400)
    assert record.info == {}
    states_reached = record.reached.sum()
    assert states_reached > 0
    # Same run with info: reached agrees (the world's info and the goal say the same here).
    with_info = bc.run(Corridor(5), bc.Agent.for_world(Corridor(5), seed=0), 400)
    np.testing.assert_array_equal(record.reached, with_info.reached)


def test_a_controller_without_goal_needs_world_info_or_a_goal():
    world = Corridor(5, with_info=False)
    with pytest.raises(ValueError):
        bc.run(world, AlwaysRight(world), 10)
    record = bc.run(world, AlwaysRight(world), 10, goal=bc.Goal([world.goal_mask()]))
    assert record.reached.sum() == 2
    assert record.events is None and record.decisions is None


def test_on_step_sees_each_iteration_and_can_stop_the_run():
    world = Corridor(5)
    seen = []

    def on_step(t, state, command):
        seen.append((t, int(np.flatnonzero(state[:5])[0])))
        return t == 4

    record = bc.run(world, AlwaysRight(world), 100, on_step=on_step)
    assert seen == [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)]
    assert len(record) == 5 and record.commands.shape == (5, world.n_bits)


def test_reset_false_continues_from_the_given_state():
    world = Corridor(5)
    first = bc.run(world, AlwaysRight(world), 2)             # cells 1, 2
    second = bc.run(world, AlwaysRight(world), 3, reset=False, state=first.final_state)
    np.testing.assert_array_equal(second.info["position"], [3, 4, 0])
    with pytest.raises(ValueError):
        bc.run(world, AlwaysRight(world), 3, reset=False)   # no state to continue from


def test_reset_resets_the_agents_episode_memory():
    world = Corridor(5)
    agent = bc.Agent.for_world(world, seed=0)
    bc.run(world, agent, 50)
    assert agent.engine.history().shape[0] > 0
    bc.run(world, agent, 0)
    assert agent.engine.history().shape[0] == 0


def test_same_seeds_same_record():
    a = bc.run(Corridor(5), bc.Agent.for_world(Corridor(5), seed=5), 500, seed=1)
    b = bc.run(Corridor(5), bc.Agent.for_world(Corridor(5), seed=5), 500, seed=1)
    np.testing.assert_array_equal(a.commands, b.commands)
    np.testing.assert_array_equal(a.events, b.events)


def test_goals_per_block_counts_complete_blocks_only():
    reached = np.zeros(2500, dtype=bool)
    reached[[0, 999, 1000, 1001, 1002, 2400]] = True
    np.testing.assert_array_equal(bc.goals_per_block(reached, 1000), [2, 3])
    assert bc.goals_per_block(reached, 1000).dtype == np.int64
    np.testing.assert_array_equal(bc.goals_per_block(reached, 500), [1, 1, 3, 0, 1])


@pytest.mark.parametrize("reached", [[0.0, np.nan, 1.0], [0, 2, 1], [0.5, 0.5, 0.0]])
def test_goals_per_block_refuses_values_other_than_0_and_1(reached):
    with pytest.raises(ValueError, match="0/1"):
        bc.goals_per_block(np.array(reached), 1)


def test_goals_per_block_accepts_0_1_integers_as_bools():
    np.testing.assert_array_equal(bc.goals_per_block(np.array([1, 0, 1, 1]), 2), [1, 2])


def test_record_goals_per_block_matches_the_function():
    world = Corridor(5)
    record = bc.run(world, UniformRandomController(world, seed=0), 2000)
    np.testing.assert_array_equal(record.goals_per_block(500), bc.goals_per_block(record.reached, 500))
    assert record.goals_per_block(500).sum() == record.reached.sum()


@pytest.mark.parametrize("kwargs", [
    {"iterations": -1}, {"iterations": 2.5}, {"progress": "yes"}, {"on_step": 3},
    {"reset": False, "seed": 1, "state": np.zeros(7, dtype=bool)},
    {"reset": False, "state": np.zeros(3, dtype=bool)},
    {"goal": "the end"},
])
def test_bad_arguments_raise_value_error(kwargs):
    world = Corridor(5)
    arguments = {"iterations": 10}
    arguments.update(kwargs)
    with pytest.raises(ValueError):
        bc.run(world, AlwaysRight(world), arguments.pop("iterations"), **arguments)


def test_bad_world_or_agent_raise_value_error():
    with pytest.raises(ValueError):
        bc.run(object(), AlwaysRight(Corridor(5)), 10)
    with pytest.raises(ValueError):
        bc.run(Corridor(5), object(), 10)


@pytest.mark.parametrize("block", [0, -5, 1.5])
def test_goals_per_block_rejects_bad_blocks(block):
    with pytest.raises(ValueError):
        bc.goals_per_block(np.zeros(10, dtype=bool), block)


def test_progress_shows_a_tqdm_bar_with_recent_goals_on_stderr(capsys):
    world = Corridor(5)
    bc.run(world, AlwaysRight(world), 350, progress=100)
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "becca run" in captured.err and "350/350" in captured.err
    assert "goals in the last 100" in captured.err


def test_without_progress_nothing_is_printed(capsys):
    world = Corridor(5)
    bc.run(world, bc.Agent.for_world(world, seed=0), 300)
    assert capsys.readouterr() == ("", "")


def test_diagnostics_go_to_the_becca_cpp_logger(caplog):
    world = Corridor(5)
    with caplog.at_level(logging.DEBUG, logger="becca_cpp"):
        bc.run(world, AlwaysRight(world), 12)
    messages = [r.getMessage() for r in caplog.records if r.name.startswith("becca_cpp")]
    assert any("not numeric" in m and "label" in m for m in messages)
    assert any("12 iterations" in m and "2 goals" in m for m in messages)


class LosingField(Corridor):
    """The corridor whose info loses its "xy" field from iteration 3 on."""

    def step(self, command):
        state = super().step(command)
        if self.iteration > 3:
            self._info = {k: v for k, v in self._info.items() if k != "xy"}
        return state


def test_a_field_missing_later_is_nan_and_logged_once(caplog):
    world = LosingField(5)
    with caplog.at_level(logging.DEBUG, logger="becca_cpp"):
        record = bc.run(world, AlwaysRight(world), 8)
    assert np.isnan(record.info["xy"][3:]).all() and not np.isnan(record.info["xy"][:3]).any()
    missing = [r for r in caplog.records if "'xy'" in r.getMessage()]
    assert len(missing) == 1 and "iteration 3" in missing[0].getMessage()
