"""Continual recording over a view of the state (Engine record_view / Agent record_view;
docs/agent.md, "Recording view"), and the presets of Agent.for_world.

The world that shows why: a grid whose states also carry detail bits that never repeat (like
the arm's fine joint angles and velocities), so whole observed states never recur.
"""

import numpy as np
import pytest
from test_chain_planner import first_reach

import becca_cpp as bc
from grid import RIGHT, Grid


class NoisyGrid:
    """The 5x5 grid (tests/python/helpers/grid.py) with ``n_detail`` extra bits after its own, a fresh
    random pattern at every step."""

    def __init__(self, n_detail=12, seed=0):
        self.grid = Grid(size=5)
        self.n_cells = self.grid.n_cells
        self.n_detail = n_detail
        self.n_bits = self.grid.n_bits + n_detail
        self.command_mask = self._pad(self.grid.command_mask)
        self.rng = np.random.default_rng(seed)
        self.info = {}

    @property
    def position(self):
        return self.grid.position

    def _pad(self, grid_bits, detail=None):
        return np.concatenate([grid_bits, np.zeros(self.n_detail, dtype=bool) if detail is None else detail])

    def cell_mask(self, row, col):
        return self._pad(self.grid.cell_mask(row, col))

    def goal_mask(self):
        return self._pad(self.grid.goal_mask())

    def cells_view(self):
        return self._pad(np.arange(self.grid.n_bits) < self.n_cells)

    def reset(self, seed=None):
        return self._pad(self.grid.reset(), self.rng.random(self.n_detail) < 0.5)

    def step(self, command):
        state = self.grid.step(np.asarray(command, dtype=bool)[: self.grid.n_bits])
        return self._pad(state, self.rng.random(self.n_detail) < 0.5)


def bits(n, *on):
    state = np.zeros(n, dtype=bool)
    state[list(on)] = True
    return state


# --- Engine ---------------------------------------------------------------------------------

def test_the_engine_records_windows_over_the_view_and_drops_the_first_command():
    view, first = bits(8, 0, 1, 2, 3), bits(8, 0, 1, 2)  # bit 3 is "the command"
    engine = bc.Engine(8, max_length=2, record=True, record_view=view, record_first_view=first)
    # View part 0 -> 1 (command 3) twice, with detail bits (4+) that never repeat.
    for state in (bits(8, 0, 4), bits(8, 1, 3, 5), bits(8, 0, 3, 6), bits(8, 1, 3, 7)):
        engine.observe(state, None)
    assert engine.recorded == 1
    np.testing.assert_array_equal(engine.library.sequence(engine.library.ids()[0]),
                                  [bits(8, 0), bits(8, 1, 3)])
    assert set(engine.recording_view) == {"first", "rest"}
    np.testing.assert_array_equal(engine.recording_view["first"], first)
    np.testing.assert_array_equal(engine.recording_view["rest"], view)
    assert bc.Engine(8, record=True).recording_view is None


def test_the_view_survives_save_and_load(tmp_path):
    view = bits(8, 0, 1, 2)
    engine = bc.Engine(8, record=True, record_view=view)
    engine.observe(bits(8, 0, 5), None)
    engine.save(tmp_path / "engine.bin")
    loaded = bc.Engine.load(tmp_path / "engine.bin")
    np.testing.assert_array_equal(loaded.recording_view["first"], view)
    np.testing.assert_array_equal(loaded.recording_view["rest"], view)
    assert loaded.candidate_count == engine.candidate_count


@pytest.mark.parametrize("kwargs, match", [
    ({"record_view": bits(8, 0)}, "record is False"),
    ({"record": True, "record_first_view": bits(8, 0)}, "needs record_view"),
    ({"record": True, "record_view": bits(8, 0), "record_first_view": bits(8)}, "no bit set"),
    ({"record": True, "record_view": bits(9, 0)}, "record_view"),
])
def test_bad_views_are_rejected(kwargs, match):
    with pytest.raises(ValueError, match=match):
        bc.Engine(8, **kwargs)


def test_a_view_set_later_records_over_it_and_clears_the_candidates(tmp_path):
    view, first = bits(8, 0, 1, 2, 3), bits(8, 0, 1, 2)
    engine = bc.Engine(8, max_length=2, record=True)
    engine.observe(bits(8, 0, 4), None)
    engine.observe(bits(8, 1, 3, 5), None)
    assert engine.candidate_count > 0 and engine.recording_view is None
    engine.set_recording_view(view, first)
    assert engine.candidate_count == 0  # counts of whole-state windows mean nothing under a view
    for state in (bits(8, 0, 4), bits(8, 1, 3, 5), bits(8, 0, 3, 6), bits(8, 1, 3, 7)):
        engine.observe(state, None)
    assert engine.recorded == 1
    np.testing.assert_array_equal(engine.library.sequence(engine.library.ids()[0]), [bits(8, 0), bits(8, 1, 3)])
    engine.save(tmp_path / "engine.bin")
    np.testing.assert_array_equal(bc.Engine.load(tmp_path / "engine.bin").recording_view["first"], first)
    engine.set_recording_view(view)  # the first element's mask defaults to the view
    np.testing.assert_array_equal(engine.recording_view["first"], view)
    engine.clear_recording_view()
    assert engine.recording_view is None and engine.candidate_count == 0


@pytest.mark.parametrize("engine_kwargs, args, match", [
    ({}, (bits(8, 0),), "recording is off"),
    ({"record": True}, (bits(8, 0), bits(8)), "no bit set"),
    ({"record": True}, (bits(9, 0),), "record_view"),
    ({"record": True}, (bits(8, 0), bits(7, 0)), "record_first_view"),
])
def test_bad_views_set_later_are_rejected_and_change_nothing(engine_kwargs, args, match):
    engine = bc.Engine(8, **engine_kwargs)
    with pytest.raises(ValueError, match=match):
        engine.set_recording_view(*args)
    assert engine.recording_view is None


# --- Agent ----------------------------------------------------------------------------------

def test_the_agent_view_keeps_the_commands_after_the_first_element():
    world = NoisyGrid()
    agent = bc.Agent.for_world(world, seed=0, record_view=world.cells_view())
    assert agent.engine.recording["record"] is True   # a view turns recording on
    view = agent.engine.recording_view
    np.testing.assert_array_equal(view["first"], world.cells_view())
    np.testing.assert_array_equal(view["rest"], world.cells_view() | world.command_mask)
    np.testing.assert_array_equal(agent.record_view, world.cells_view())
    with pytest.raises(ValueError, match="record is False"):
        bc.Agent.for_world(world, record_view=world.cells_view(), record=False)
    with pytest.raises(ValueError, match="outside the command bits"):
        bc.Agent.for_world(world, record_view=world.command_mask)


def test_agent_load_restores_the_view(tmp_path):
    world = NoisyGrid()
    agent = bc.Agent.for_world(world, seed=0, record_view=world.cells_view())
    agent.step(world.reset())
    agent.save(tmp_path / "agent.bin")
    loaded = bc.Agent.load(tmp_path / "agent.bin", world.command_mask, world.goal_mask())
    np.testing.assert_array_equal(loaded.record_view, world.cells_view())
    with pytest.raises(ValueError, match="record_view"):
        bc.Agent.load(tmp_path / "agent.bin", world.command_mask, world.goal_mask(), record_view=world.cells_view())


def novel_goal_run(seed, record_view):
    """Babble 1500 moves on the noisy grid, then aim for the cell opposite the walker."""
    world = NoisyGrid(seed=seed)
    view = world.cells_view() if record_view else None
    agent = bc.Agent.for_world(world, seed=seed, preset="paper", max_length=3, record=True, record_view=view, chains=True,
                               max_hops=5, exploration=1.0)
    state = world.reset()
    for _ in range(1500):
        state = world.step(agent.step(state))
    agent.planner.exploration = bc.ExplorationSchedule.constant(0.0)
    row, col = world.position
    goal = bc.Goal([world.cell_mask(4 - row, 4 - col)])
    distance = abs(4 - 2 * row) + abs(4 - 2 * col)
    return first_reach(world, agent, state, goal, 400), distance, agent.engine.recorded, agent.planner.chains_started


def test_with_never_repeating_detail_bits_only_a_view_lets_recording_and_chains_work():
    """Seeded, 8 runs (those ending within 2 moves of the target left out). Whole-state
    recording stores nothing (every state is new), so no chain exists; with the cells as the
    view the agent chains to the novel goal in at most twice the shortest number of moves."""
    with_view, without = [], []
    for seed in range(8):
        moves, distance, recorded, started = novel_goal_run(seed, record_view=True)
        if distance <= 2:
            continue
        assert recorded > 100 and started >= 1
        assert moves <= 2 * distance
        with_view.append(moves)
        moves_without, _, recorded_without, started_without = novel_goal_run(seed, record_view=False)
        assert recorded_without == 0 and started_without == 0
        without.append(moves_without)
    assert len(with_view) >= 4
    assert sum(without) > 2 * sum(with_view)


# --- Presets --------------------------------------------------------------------------------

def test_for_world_named_views_preset_on_the_arm_is_the_named_mask_configuration():
    arm = bc.ArmWorld(seed=0)
    agent = bc.Agent.for_world(arm, seed=0, preset="named_views")
    assert agent.preset == "named_views"
    assert agent.planner.chains is True
    assert agent.engine.library.max_length == 16
    assert agent.context_mask is not None and agent.context_mask.sum() > 0
    joints = bc.Agent.context_mask_for(arm, "joints")
    np.testing.assert_array_equal(agent.record_view, joints)
    paper = bc.Agent.for_world(arm, seed=0, preset="paper")
    assert paper.preset == "paper" and paper.planner.chains is False and paper.context_mask is None
    assert paper.record_view is None and paper.engine.recording["record"] is False
    override = bc.Agent.for_world(arm, seed=0, preset="named_views", chains=False, max_length=5)
    assert override.planner.chains is False and override.engine.library.max_length == 5
    assert override.record_view is not None


def test_presets_on_a_world_without_the_arm_groups():
    grid = Grid()
    assert bc.Agent.for_world(grid, seed=0).preset == "learned"
    with pytest.raises(ValueError, match="layout"):
        bc.Agent.for_world(grid, preset="named_views")
    with pytest.raises(ValueError, match="preset"):
        bc.Agent.for_world(grid, preset="fastest")
    assert bc.Agent(grid.n_bits, grid.command_mask, grid.goal_mask()).preset is None


def test_the_commands_in_a_view_recorded_window_are_issued_when_it_is_followed():
    world = NoisyGrid(seed=3)
    agent = bc.Agent.for_world(world, seed=0, max_length=2, record_view=world.cells_view(), exploration=0.0)
    agent.engine.library.add(np.array([world.cell_mask(0, 0),
                                       world.cell_mask(0, 1) | bits(world.n_bits, world.n_cells + RIGHT)]))
    agent.goal = world.cell_mask(0, 1)
    command = agent.step(world.reset())   # detail bits set: the window still matches by subset
    assert command[world.n_cells + RIGHT] and command.sum() == 1
