"""The default agent's memory bound (docs/agent.md, "Memory bound")."""

import becca_cpp as bc
from becca_cpp.agent import PRESETS


def test_the_default_agent_bounds_its_library_on_every_world():
    world = bc.ArmWorld(seed=0)
    agent = bc.Agent.for_world(world, seed=0)
    assert agent.preset == "learned"
    assert agent.engine.params["capacity"] == PRESETS["learned"]["capacity"] == 50_000


def test_the_named_views_preset_bounds_its_library():
    world = bc.ArmWorld(seed=0)
    agent = bc.Agent.for_world(world, seed=0, preset="named_views")
    assert agent.engine.params["capacity"] == PRESETS["named_views"]["capacity"] == 10_000


def test_the_papers_agent_keeps_an_unlimited_library():
    world = bc.ArmWorld(seed=0)
    assert bc.Agent.for_world(world, seed=0, preset="paper").engine.params["capacity"] == 0
    assert bc.Agent(world.n_bits, world.command_mask, world.goal_mask()).engine.params["capacity"] == 0


def test_an_explicit_capacity_overrides_the_presets():
    world = bc.ArmWorld(seed=0)
    assert bc.Agent.for_world(world, seed=0, capacity=0).engine.params["capacity"] == 0
