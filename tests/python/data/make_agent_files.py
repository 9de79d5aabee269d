"""Wrote tests/python/data/agent_*.bca with the code at main fd435a9 (run from tests/python; kept as the record of how they were made)."""
import json
import sys

import numpy as np

import becca_cpp as bc

sys.path.insert(0, "helpers")
from corridor import Corridor
from grid import Grid

out = {}
def make(name, world, agent, n_before, n_after, seed):
    state = world.reset(seed=seed)
    for _ in range(n_before):
        state = world.step(agent.step(state))
    agent.save(f"data/agent_{name}.bca")
    np.save(f"data/agent_{name}_state.npy", state)
    commands, decisions, events = [], [], []
    for _ in range(n_after):
        c = agent.step(state)
        commands.append(np.flatnonzero(c).tolist())
        decisions.append(agent.last_decision)
        events.append(agent.last_event)
        state = world.step(c)
    out[name] = {"commands": commands, "decisions": decisions, "events": events,
                 "library": len(agent.engine.library)}

w = Corridor(5)
make("paper", w, bc.Agent.for_world(w, seed=0, preset="paper"), 400, 200, 0)
w = Corridor(5)
make("learned", w, bc.Agent.for_world(w, seed=1), 400, 200, 0)
w = Grid(size=4)
make("chains", w, bc.Agent.for_world(w, seed=2, preset="paper", record=True, chains=True, max_length=3,
                                      planner=bc.Planner, exploration=0.1, discount=0.9), 600, 200, 0)
w = Corridor(5)
make("planner_object", w, bc.Agent(w.n_bits, w.command_mask, w.goal_mask(), seed=3,
                                   planner=bc.Planner(exploration=0.2, min_score=0.1), max_length=4), 300, 200, 0)
json.dump(out, open("data/agent_files_continuation.json", "w"), indent=None)
