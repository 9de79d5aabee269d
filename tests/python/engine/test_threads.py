"""Engines and agents driven from several Python threads (issue 15).

Separate objects in separate threads must give exactly what a serial run gives; one object
shared by several threads must stay consistent (every call sees it whole: each one takes the
object's mutex) and end as the same library a serial run builds.
"""

import threading

import numpy as np

import becca_cpp as bc
from grid import Grid

N_BITS = (8, 100, 300)  # widths 64, 256, 1024


def engine_run(n_bits, seed, steps=400):
    """Events and final bytes of an engine fed a seeded random stream (with plans followed)."""
    rng = np.random.default_rng(seed)
    engine = bc.Engine(n_bits, record=True, capacity=60)
    goal = bc.Goal(np.eye(n_bits, dtype=bool)[0])
    events = []
    for _ in range(steps):
        state = rng.random(n_bits) < 0.2
        events.append(engine.observe(state, goal))
        if engine.following is None:
            plans = engine.plans(goal)
            if plans:
                engine.follow(plans[0])
        engine.chains(goal, node_budget=50)
    return events, engine.to_bytes()


def run_in_threads(target, args_list):
    results = [None] * len(args_list)

    def work(i, args):
        results[i] = target(*args)

    threads = [threading.Thread(target=work, args=(i, args)) for i, args in enumerate(args_list)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def test_separate_engines_in_threads_match_a_serial_run():
    jobs = [(n_bits, seed) for n_bits in N_BITS for seed in range(2)]
    serial = [engine_run(*job) for job in jobs]
    assert run_in_threads(engine_run, jobs) == serial


def agent_run(seed, steps=600):
    world = Grid(size=4)
    agent = bc.Agent.for_world(world, seed=seed, record=True, chains=True)
    state = world.reset()
    commands = []
    for _ in range(steps):
        command = agent.step(state)
        commands.append(command.tobytes())
        state = world.step(command)
    return commands


def test_separate_agents_in_threads_match_a_serial_run():
    jobs = [(seed,) for seed in range(4)]
    serial = [agent_run(*job) for job in jobs]
    assert run_in_threads(agent_run, jobs) == serial


def sequences_of(library):
    """The stored sequences with their weights, independent of the ids they got."""
    return sorted((library.sequence(i).tobytes(), library.weight(i)) for i in library.ids())


def test_one_library_shared_by_threads_ends_as_the_serial_library():
    n_bits = 100
    rng = np.random.default_rng(0)
    batches = [[rng.random((3, n_bits)) < 0.1 for _ in range(300)] for _ in range(4)]
    serial = bc.SequenceLibrary(n_bits)
    for batch in batches:
        for states in batch:
            serial.add(states)
    shared = bc.SequenceLibrary(n_bits)
    errors = []

    def writer(batch):
        for states in batch:
            shared.add(states)

    def reader():
        # Queries and snapshots while the writers run: each sees a whole library.
        try:
            for _ in range(100):
                shared.matching(np.ones(n_bits, dtype=bool))
                bc.SequenceLibrary.from_bytes(shared.to_bytes())
        except Exception as error:  # noqa: BLE001 - any error is the failure
            errors.append(error)

    threads = [threading.Thread(target=writer, args=(b,)) for b in batches] + [threading.Thread(target=reader)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert sequences_of(shared) == sequences_of(serial)


def test_one_engine_observed_from_several_threads_stays_consistent():
    n_bits = 300
    engine = bc.Engine(n_bits, record=True)
    goal = bc.Goal(np.eye(n_bits, dtype=bool)[0])
    errors = []

    def observer(seed):
        rng = np.random.default_rng(seed)
        try:
            for _ in range(300):
                engine.observe(rng.random(n_bits) < 0.1, goal)
                engine.plan_table(goal)
                if engine.following is None:
                    table = engine.plan_table(goal, include_failures=False)
                    if table["id"].size:
                        try:
                            engine.follow(int(table["id"][0]), int(table["steps_to_goal"][0]))
                        except (KeyError, ValueError):
                            pass  # another thread changed the state or dropped the plan meanwhile
        except Exception as error:  # noqa: BLE001
            errors.append(error)

    run_in_threads(observer, [(seed,) for seed in range(4)])
    assert errors == []
    # Whatever the interleaving, the engine is whole: it saves, loads and saves the same bytes.
    data = engine.to_bytes()
    assert bc.Engine.from_bytes(data).to_bytes() == data


def test_one_engine_and_statistics_shared_by_learning_threads_stay_consistent():
    # learn_from_goal_history takes the statistics' and the engine's locks together, with the
    # GIL released; threads observing, counting and learning at once must neither deadlock nor
    # see a half-changed object.
    n_bits = 100
    engine, stats = bc.Engine(n_bits, max_length=6, capacity=200), bc.BitStatistics(n_bits)
    goal = bc.Goal(np.eye(n_bits, dtype=bool)[0])
    errors, added = [], []

    def learner(seed):
        rng = np.random.default_rng(seed)
        try:
            total = 0
            for _ in range(300):
                state = rng.random(n_bits) < 0.1
                stats.observe(state)
                engine.observe(state, goal)
                total += stats.learn_from_goal_history(engine, True, True, min_frequency=0.05)
                stats.get_state()
            added.append(total)
        except Exception as error:  # noqa: BLE001
            errors.append(error)

    run_in_threads(learner, [(seed,) for seed in range(4)])
    assert errors == []
    assert sum(added) > 0 and stats.states == 1200
    data = engine.to_bytes()
    assert bc.Engine.from_bytes(data).to_bytes() == data


class PausingPlanner(bc.Planner):
    """A Planner that, once armed, stops inside choose() until released (a step in progress)."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.armed = False
        self.inside = threading.Event()
        self.release = threading.Event()

    def choose(self, engine, state, goal, commands, rng):
        if self.armed:
            self.inside.set()
            assert self.release.wait(10)
        return super().choose(engine, state, goal, commands, rng)


def test_an_agent_is_not_saved_half_way_through_a_step_of_another_thread():
    # A save from one thread while another steps the agent used to mix the states of two
    # steps (the reviewer's case: the goal replay's kept states one count off), so the file
    # did not load. The Agent's lock makes the save wait for the step.
    world = Grid(size=3)
    planner = PausingPlanner()
    agent = bc.Agent.for_world(world, seed=0, planner=planner)
    state = world.reset()
    for _ in range(50):
        state = world.step(agent.step(state))
    planner.armed = True
    stepping = threading.Thread(target=agent.step, args=(state,))
    stepping.start()
    assert planner.inside.wait(10)
    saved = []
    saving = threading.Thread(target=lambda: saved.append(agent.to_bytes()))
    saving.start()
    saving.join(0.3)
    waited = saving.is_alive()  # still waiting for the step to end
    planner.release.set()
    stepping.join()
    saving.join()
    assert waited
    loaded = bc.Agent.from_bytes(saved[0], planner=bc.Planner)
    assert loaded.steps == agent.steps == 51
