"""Preset names: the renamed preset is refused with its new name; old agent files still load."""
import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _agent_file
from becca_cpp.agent import PRESETS, RENAMED_PRESETS, ReferenceAgent


def test_old_preset_name_is_refused_with_the_new_one():
    arm = bc.ArmWorld(seed=0)
    with pytest.raises(ValueError, match="'best' is now called 'named_views'"):
        bc.Agent.for_world(arm, seed=0, preset="best")
    assert set(RENAMED_PRESETS.values()) <= set(PRESETS)
    assert not set(RENAMED_PRESETS) & set(PRESETS)


def test_agent_file_with_the_old_preset_name_loads(tmp_path):
    arm = bc.ArmWorld(seed=0)
    agent = bc.Agent.for_world(arm, seed=3, preset="named_views")
    state = arm.reset(seed=0)
    for _ in range(50):
        state = arm.step(agent.step(state))
    # An agent file written before the rename (version 1; the reference path still writes that
    # version): the same agent's file with the old name in its state.
    reference = ReferenceAgent.from_bytes(agent.to_bytes())
    description, engine_bytes = _agent_file.unpack(reference.to_bytes())
    assert description["state"]["__dict__"]["preset"] == "named_views"
    description["state"]["__dict__"]["preset"] = "best"
    old = tmp_path / "old.becca"
    old.write_bytes(_agent_file.pack(description, engine_bytes))
    loaded = bc.Agent.load(old)
    assert loaded.preset == "named_views"
    twin = bc.Agent.from_bytes(agent.to_bytes())
    for _ in range(50):
        a, b = loaded.step(state), twin.step(state)
        assert np.array_equal(a, b)
        state = arm.step(a)
