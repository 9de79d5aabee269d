"""The goal-group replay (docs/algorithm.md, "Goal-group replay"): bc.CoActivation.one_hot_group,
bc.SequenceLibrary.replay_windows and the Agent's ``goal_replay`` keyword."""
import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.agent import GOAL_REPLAY


def mask(n, *on):
    m = np.zeros(n, dtype=bool)
    m[list(on)] = True
    return m


class TwoSensorGrid:
    """A 4 x 4 grid sensed as two one-hot sensors, row (bits 0-3) and column (bits 4-7), beside a
    distractor sensor (bits 8-10) that changes at random, and four command bits (11-14: up, down,
    left, right) holding the command that produced the state."""

    n_bits = 15

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)
        self.command_mask = mask(self.n_bits, 11, 12, 13, 14)
        self.position = (0, 0)

    def cell_mask(self, row, col):
        return mask(self.n_bits, row, 4 + col)

    def goal_mask(self):
        return self.cell_mask(3, 3)

    def _state(self, command_bit=None):
        s = self.cell_mask(*self.position)
        s[8 + self.rng.integers(3)] = True
        if command_bit is not None:
            s[command_bit] = True
        return s

    def reset(self, seed=None):
        self.position = (0, 0)
        return self._state()

    def step(self, command):
        on = np.flatnonzero(np.asarray(command, dtype=bool))
        row, col = self.position
        if len(on):
            dr, dc = {11: (-1, 0), 12: (1, 0), 13: (0, -1), 14: (0, 1)}[int(on[0])]
            row, col = min(max(row + dr, 0), 3), min(max(col + dc, 0), 3)
        self.position = (row, col)
        return self._state(int(on[0]) if len(on) else None)


def run(agent, world, steps, state=None):
    state = world.reset() if state is None else state
    for _ in range(steps):
        state = world.step(agent.step(state))
    return state


# ---- bc.CoActivation.one_hot_group ----

def test_one_hot_group_finds_each_sensor_of_the_grid():
    world = TwoSensorGrid()
    counts = bc.CoActivation(world.n_bits)
    rng = np.random.default_rng(1)
    state = world.reset()
    for _ in range(400):
        counts.observe(state)
        state = world.step(mask(world.n_bits, 11 + rng.integers(4)))
    rows, cols, noise = mask(15, 0, 1, 2, 3), mask(15, 4, 5, 6, 7), mask(15, 8, 9, 10)
    np.testing.assert_array_equal(counts.one_hot_group(2, world.command_mask), rows)
    np.testing.assert_array_equal(counts.one_hot_group(5, world.command_mask), cols)
    np.testing.assert_array_equal(counts.one_hot_group(9, world.command_mask), noise)
    assert not counts.one_hot_group(12, world.command_mask).any()  # an excluded bit: no group
    assert not bc.CoActivation(15).one_hot_group(0).any()           # nothing counted yet
    with pytest.raises(IndexError):
        counts.one_hot_group(15)
    with pytest.raises(ValueError, match="node_budget"):
        counts.one_hot_group(0, node_budget=0)
    with pytest.raises(ValueError, match="exclude"):
        counts.one_hot_group(0, exclude=np.zeros(3, dtype=bool))


# ---- bc.SequenceLibrary.replay_windows ----

def test_replay_windows_equals_recording_over_the_view_all_along():
    """The replay of a stream builds the library an engine recording over the same view from the
    start (with a candidate table that never forgets) builds, resets included."""
    rng = np.random.default_rng(3)
    n = 13  # bit 12 is never on: the engine's goal, never reached
    first, rest = mask(n, 0, 1, 2, 3), mask(n, 0, 1, 2, 3, 10, 11)
    stream = np.zeros((400, n), dtype=bool)
    stream[np.arange(400), rng.integers(4, size=400)] = True
    stream[np.arange(400), 4 + rng.integers(6, size=400)] = True   # outside the view
    stream[np.arange(400), 10 + rng.integers(2, size=400)] = True  # "commands"
    starts = rng.random(400) < 0.03
    starts[0] = True
    engine = bc.Engine(n, max_length=4, record=True, max_window=4, candidate_capacity=1 << 20,
                       record_view=rest, record_first_view=first)
    for t in range(400):
        if starts[t]:
            engine.reset_history()
        engine.observe(stream[t], mask(n, 12))
    library = bc.SequenceLibrary(n, max_length=4)
    adds = library.replay_windows(stream, first, rest, max_window=4, threshold=2, episode_starts=starts)
    assert adds > 0
    recorded = engine.library
    assert len(library) == len(recorded)
    for i in recorded.ids():
        np.testing.assert_array_equal(library.sequence(i), recorded.sequence(i))
        assert library.weight(i) == recorded.weight(i)


def test_replay_windows_rejects_bad_arguments_and_changes_nothing():
    library = bc.SequenceLibrary(6, max_length=5)
    stream = np.eye(6, dtype=bool)[[0, 1, 0, 1]]
    view = mask(6, 0, 1)
    for kwargs, match in (({"max_window": 6}, "max_length"), ({"max_window": 1}, "max_window"),
                          ({"threshold": 0}, "threshold"), ({"episode_starts": np.ones(3, bool)}, "episode_starts"),
                          ({"episode_starts": np.full(4, 2)}, "episode_starts")):
        with pytest.raises(ValueError, match=match):
            library.replay_windows(stream, view, view, **kwargs)
    for bad in (stream[0], np.zeros((4, 5), bool), stream * 0.5, np.array([["a"] * 6] * 4)):
        with pytest.raises(ValueError, match="states"):
            library.replay_windows(bad, view, view)
    with pytest.raises(ValueError, match="first_view"):
        library.replay_windows(stream, view[:3], view)
    assert len(library) == 0
    assert library.replay_windows(np.zeros((0, 6), bool), view, view) == 0
    assert library.replay_windows(stream, view, view, max_window=2, threshold=1) == 3
    assert len(library) == 2


# ---- the Agent's goal_replay ----

def grid_agent(world, **kwargs):
    kwargs.setdefault("goal_replay", "default")
    return bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=0, record=True, chains=True,
                    max_length=8, max_window=4, **kwargs)


def test_a_goal_change_replays_the_kept_states_over_the_goal_groups():
    world = TwoSensorGrid()
    agent = grid_agent(world)
    assert agent.goal_replay.rule == GOAL_REPLAY
    run(agent, world, 600)
    before = len(agent.engine.library)
    agent.goal = world.cell_mask(1, 2)
    rows_cols = mask(15, 0, 1, 2, 3, 4, 5, 6, 7)
    np.testing.assert_array_equal(agent.goal_replay.view, rows_cols)  # the distractor's bits are left out
    assert len(agent.engine.library) > before
    view = agent.engine.recording_view
    np.testing.assert_array_equal(view["first"], rows_cols)
    np.testing.assert_array_equal(view["rest"], rows_cols | world.command_mask)
    # Scoped (the default): another goal over the same groups drops the windows and replays them
    # again from the same kept states. Unscoped, it replays nothing.
    size = len(agent.engine.library)
    agent.goal = world.cell_mask(2, 0)
    assert len(agent.engine.library) == size
    unscoped = grid_agent(world, goal_replay={"scoped": False})
    run(unscoped, world, 600)
    unscoped.goal = world.cell_mask(1, 2)
    assert unscoped.goal_replay.on_goal(bc.Goal(world.cell_mask(2, 0)), unscoped.engine) == 0


def test_the_replay_is_the_recording_rule_over_the_kept_states():
    world = TwoSensorGrid()
    agent = grid_agent(world, goal_replay={"set_view": False, "history": 300})
    run(agent, world, 200)
    agent.reset()
    run(agent, world, 200, state=world.reset())
    states, starts = agent.goal_replay.recent()
    assert states.shape == (300, 15) and starts.sum() == 1 and starts[100]  # the last 300, one reset among them
    library = bc.SequenceLibrary(15, max_length=8)
    goal = world.cell_mask(3, 0)
    groups = agent.goal_replay.groups(goal)
    expected = library.replay_windows(states, groups, groups | world.command_mask, 4, 2, starts)
    assert agent.goal_replay.on_goal(bc.Goal(goal), agent.engine) == expected > 0
    assert agent.engine.recording_view is None  # set_view False


def test_goal_replay_state_round_trips_through_an_agent_file():
    world = TwoSensorGrid()
    agent = grid_agent(world, goal_replay={"history": 256})
    state = run(agent, world, 300)
    agent.goal = world.cell_mask(0, 3)
    agent.reset()
    state = run(agent, world, 40, state=world.reset())
    copy = bc.Agent.from_bytes(agent.to_bytes())
    a, b = agent.goal_replay.get_state(), copy.goal_replay.get_state()
    assert a.keys() == b.keys() and a["seen"] == b["seen"] == 340
    for key in ("states", "starts", "view"):
        np.testing.assert_array_equal(a[key], b[key])
    # Both go on alike, including the next replay.
    for goal in (world.cell_mask(2, 2), world.cell_mask(3, 1)):
        agent.goal, copy.goal = goal, goal
        assert len(agent.engine.library) == len(copy.engine.library)
        for _ in range(30):
            command = agent.step(state)
            np.testing.assert_array_equal(copy.step(state), command)
            state = world.step(command)


def test_goal_replay_with_its_own_counts_saves_them():
    world = TwoSensorGrid()
    agent = grid_agent(world)  # no coarse recording view: goal_replay counts the pairs itself
    assert agent.co_activation is None and agent.goal_replay.own_counts
    run(agent, world, 200)
    state = agent.goal_replay.get_state()
    assert state["counts"]["states"] == 200
    copy = bc.Agent.from_bytes(agent.to_bytes())
    np.testing.assert_array_equal(copy.goal_replay.counts.pairs(), agent.goal_replay.counts.pairs())


def test_goal_replay_rejects_bad_rules_and_hostile_states():
    world = TwoSensorGrid()
    for bad, match in (({"history": 0}, "history"), ({"node_budget": 1.5}, "node_budget"),
                       ({"set_view": "yes"}, "set_view"), ({"window": 3}, "unknown"), ("all", "expected")):
        with pytest.raises(ValueError, match=match):
            grid_agent(world, goal_replay=bad)
    with pytest.raises(ValueError, match="record"):
        bc.Agent(15, world.command_mask, world.goal_mask(), goal_replay="default", record=False)
    agent = grid_agent(world, goal_replay={"history": 16})
    run(agent, world, 20)
    good = agent.goal_replay.get_state()
    high = good["states"].copy()
    high[0, -1] |= 1  # bit 15 of 15: beyond n_bits
    for key, value in (("states", good["states"][:3]), ("states", good["states"].astype(int)), ("states", high),
                       ("starts", good["starts"][1:]), ("seen", -1), ("seen", True), ("view", np.ones(3, bool)),
                       ("next_starts", 1), ("coarse_held", True), ("coarse_held", "no")):
        with pytest.raises(ValueError, match="goal_replay"):
            agent.goal_replay.set_state({**good, key: value})
    np.testing.assert_array_equal(agent.goal_replay.get_state()["states"], good["states"])


def test_goal_replay_set_state_missing_fields_and_bad_counts_are_value_errors_naming_them():
    world = TwoSensorGrid()
    agent = grid_agent(world)  # own counts
    run(agent, world, 20)
    good = agent.goal_replay.get_state()
    with pytest.raises(ValueError, match="goal_replay: the state has no 'states'"):
        agent.goal_replay.set_state({})
    for key in ("starts", "seen", "view", "next_starts"):
        with pytest.raises(ValueError, match=f"goal_replay: the state has no '{key}'"):
            agent.goal_replay.set_state({k: v for k, v in good.items() if k != key})
    for counts in (5, None, [1, 2]):
        with pytest.raises(ValueError, match="goal_replay: 'counts'"):
            agent.goal_replay.set_state({**good, "counts": counts})
    with pytest.raises(ValueError, match="goal_replay: 'counts'"):
        agent.goal_replay.set_state({k: v for k, v in good.items() if k != "counts"})
    agent.goal_replay.set_state(good)  # the state itself still loads


def strided(a):
    """`a` as a non-contiguous view (every other column of a wider array)."""
    wide = np.zeros(a.shape[:-1] + (2 * a.shape[-1],), dtype=a.dtype)
    wide[..., ::2] = a
    return wide[..., ::2]


def reversed_view(a):
    """`a` as a view with negative strides."""
    return np.ascontiguousarray(a[..., ::-1])[..., ::-1]


def test_goal_replay_reads_strided_and_reversed_masks_as_their_copies():
    world = TwoSensorGrid()
    agent = grid_agent(world, goal_replay={"history": 64, "scoped": True})
    run(agent, world, 200)
    replay = agent.goal_replay
    masks = np.stack([world.cell_mask(1, 2), world.cell_mask(3, 0)])
    expected = replay.groups(masks)
    assert expected.any()
    for view in (strided(masks), reversed_view(masks)):
        assert not view.flags.c_contiguous
        np.testing.assert_array_equal(replay.groups(view), expected)
    np.testing.assert_array_equal(replay.groups(masks[::-1]), replay.groups(masks[::-1].copy()))
    # the saved reached goals, restored from views
    good = replay.get_state()
    replay.set_state({**good, "reached": [strided(masks), reversed_view(masks)]})
    for got in replay.reached:
        np.testing.assert_array_equal(got, masks)


def test_for_world_defaults():
    world = TwoSensorGrid()
    assert bc.Agent.for_world(world).goal_replay.rule == GOAL_REPLAY
    assert bc.Agent.for_world(world, preset="paper").goal_replay is None
    assert bc.Agent.for_world(world, record=False).goal_replay is None  # nothing to replay into


def test_the_default_reaches_the_arms_joint_goals_sooner_with_the_replay():
    """Seeded (the worlds suite's novel-goals setup, world seed 0): the arm seen as bits only,
    5,000 learning steps of subtask A, then the three joint-configuration goals in turn, each until
    its first reach. Measured: first reaches 4, 13, 17 with the replay, 1508, 29, 341 without."""
    from becca_cpp.experiments import worlds as W
    from becca_cpp.experiments.agents import episode_seed

    def first_reaches(**kwargs):
        world, goals = W._novel_setup("arm", 0)
        world.set_task(bc.SUBTASK_A)
        agent = bc.Agent.for_world(world, seed=W.agent_seed(0, "default"), **kwargs)
        run(agent, world, W.NOVEL_LEARNING, state=world.reset(seed=0))
        firsts = []
        for index, (name, masks) in enumerate(goals.items()):
            if not name.startswith("joints"):
                continue
            goal = bc.Goal(masks)
            agent.goal = goal
            state = world.reset(seed=episode_seed(0, index, 0))
            agent.reset()
            for t in range(1, 1601):
                state = world.step(agent.step(state))
                if goal.satisfied(state):
                    break
            firsts.append(t)
        return firsts

    with_replay, without = first_reaches(), first_reaches(goal_replay=None)
    assert np.median(with_replay) * 5 <= np.median(without)
    assert max(with_replay) <= 100


def test_hold_view_keeps_the_goal_view_through_the_coarse_views_updates():
    """With a coarse recording view (updated at steps 1000, 2000, 4000, ...), the goal's view
    set at a goal change stays with hold_view (the default) and is replaced at the next update
    without it; an agent file keeps the hold."""
    world = TwoSensorGrid()
    rows_cols = mask(15, 0, 1, 2, 3, 4, 5, 6, 7)
    views = {}
    for hold in (True, False):
        agent = grid_agent(world, coarse_record_view={"first_update": 100, "only_if_refined": False},
                           goal_replay={"hold_view": hold})
        state = run(agent, world, 150)
        agent.goal = world.cell_mask(1, 2)
        np.testing.assert_array_equal(agent.engine.recording_view["first"], rows_cols)
        if hold:
            copy = bc.Agent.from_bytes(agent.to_bytes())
            assert copy.goal_replay.get_state()["coarse_held"] is True
            run(copy, world, 300, state=state)
            np.testing.assert_array_equal(copy.engine.recording_view["first"], rows_cols)
        run(agent, world, 300, state=state)  # past the update at step 400
        views[hold] = np.asarray(agent.engine.recording_view["first"])
    np.testing.assert_array_equal(views[True], rows_cols)
    assert views[False][8:11].any()  # the coarse view again: the distractor's bits are back


def test_scoped_a_new_goal_undoes_the_last_replay_and_a_goal_reached_before_replays_nothing():
    """Scoped (the default): leaving a goal drops the windows lying within its view and gives
    the recording back to the coarse view; a goal the agent has reached before (here the first
    goal) replays nothing."""
    world = TwoSensorGrid()
    agent = grid_agent(world, coarse_record_view={"first_update": 100, "only_if_refined": False})
    home = agent.goal
    state = run(agent, world, 2000)
    assert agent.goal_replay._was_reached(home)  # the first goal was reached in the 2000 steps
    coarse_view = np.asarray(agent.engine.recording_view["first"]).copy()
    agent.goal = world.cell_mask(1, 2)
    rows_cols = mask(15, 0, 1, 2, 3, 4, 5, 6, 7)
    np.testing.assert_array_equal(agent.engine.recording_view["first"], rows_cols)
    state = run(agent, world, 200, state=state)

    def within_view(library):
        return [i for i in library.ids()
                if not (library.sequence(i)[0] & ~rows_cols).any()
                and not (library.sequence(i)[1:] & ~(rows_cols | world.command_mask)).any()]

    assert within_view(agent.engine.library)
    agent.goal = home
    assert within_view(agent.engine.library) == []       # the novel goal's windows are gone
    assert agent.goal_replay.view is None                 # and the home goal replayed nothing
    np.testing.assert_array_equal(agent.engine.recording_view["first"], coarse_view)
    assert agent.co_activation is not None and not agent._coarse.held
    # The state round-trips, the reached goals with it.
    copy = bc.Agent.from_bytes(agent.to_bytes())
    assert copy.goal_replay._was_reached(home) and copy.goal_replay.get_state()["goal_reached"] is True


def test_library_remove_within():
    library = bc.SequenceLibrary(6, max_length=3)
    library.add(np.eye(6, dtype=bool)[[0, 1]])
    keep = library.add(np.eye(6, dtype=bool)[[0, 4]])
    assert library.remove_within(mask(6, 0, 1), mask(6, 0, 1)) == 1
    assert library.ids().tolist() == [keep]
    with pytest.raises(ValueError, match="first_view"):
        library.remove_within(mask(5, 0), mask(6, 0))


def test_after_a_novel_goal_the_default_reaches_its_first_goal_as_before():
    """Seeded (world seed 0): the arm seen as bits, 5,000 steps toward the "within 4 cm" goal,
    1,000 toward a joint posture, then 4,000 toward the first goal again. Measured goals in those
    4,000 steps: 940 with the (scoped) replay, 1,169 without a replay, 54 for round 8c (unscoped)."""
    from becca_cpp import worlds
    from becca_cpp.experiments import goals as arm_goals

    def returned(**kwargs):
        world = worlds.BitsOnlyArm(seed=0)
        world.set_task(bc.SUBTASK_A)
        agent = bc.Agent.for_world(world, seed=0, **kwargs)
        home = agent.goal
        state = run(agent, world, 5000, state=world.reset(seed=0))
        agent.goal = bc.Goal(arm_goals.goal_masks(bc.ArmWorld(seed=0), "joints", (75.0, 55.0)))
        state = run(agent, world, 1000, state=state)
        agent.goal = home
        reached = 0
        for _ in range(4000):
            state = world.step(agent.step(state))
            reached += bool(world.info.get("reached", False))
        return reached

    scoped, none, unscoped = returned(), returned(goal_replay=None), returned(goal_replay={"scoped": False})
    assert scoped >= 0.5 * none
    assert unscoped < 0.1 * none


def test_scoped_leaving_restores_a_recording_view_given_by_the_caller():
    world = TwoSensorGrid()
    given = mask(15, 0, 1, 2, 3, 8, 9, 10)  # rows and the distractor, as a caller might choose
    agent = grid_agent(world, record_view=given)
    assert agent.goal_replay.own_counts  # no coarse view: the replay counts the pairs itself
    run(agent, world, 300)
    agent.goal = world.cell_mask(1, 2)
    np.testing.assert_array_equal(agent.engine.recording_view["first"], mask(15, 0, 1, 2, 3, 4, 5, 6, 7))
    agent.goal = world.goal_mask()  # the first goal, reached before: leaving, no replay
    np.testing.assert_array_equal(agent.engine.recording_view["first"], given)
    np.testing.assert_array_equal(agent.engine.recording_view["rest"], given | world.command_mask)
