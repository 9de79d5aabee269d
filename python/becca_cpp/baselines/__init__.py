"""Baselines for the reaching experiment: what S-Learning is measured against.

Each baseline is a controller with ``step(state) -> command`` (like the Agent), so the loop and
``becca reach`` run all of them the same way, on the same world, with the same commands:

- :class:`RandomAgent`: exploration only (motor babbling that never learns). The floor.
- :class:`QLearningAgent`: tabular Q-learning on the same bit state, same commands, reward 1
  when the goal is reached. The paper's contrast (Sec. IV): a static TD learner has to relearn
  when the task changes, where S-Learning should transfer.
- :class:`OracleAgent`: the equilibrium planner, a planner that cheats -- it reads the world's
  equilibrium and the target, and issues the fewest commands whose equilibrium puts the hand at
  the target. Not a ceiling: it assumes the arm settles at its equilibrium, and learners that use
  the movement's transient beat it.
- :class:`CeilingAgent`: the ceiling -- the fewest movements to each target, found by searching
  command sequences on a copy of the arm from the state it is in (docs/results.md, "The ceiling").


The package holds one module per baseline (random_agent, qlearning, oracle, ceiling); the arm's
geometry the oracle plans with is :mod:`becca_cpp.arm`.
"""

from __future__ import annotations

from ._actions import _command_set  # noqa: F401 (shared by the baselines)
from .ceiling import CeilingAgent
from .oracle import OracleAgent
from .qlearning import QLearningAgent, _as_schedule, _goal_test  # noqa: F401
from .random_agent import RandomAgent

__all__ = ["RandomAgent", "QLearningAgent", "OracleAgent", "CeilingAgent"]

# Names that moved before the first release: they fail with the new place.
_MOVED = {"ArmKinematics": "becca_cpp.arm", "arm_kinematics": "becca_cpp.arm"}


def __getattr__(name):
    if name in _MOVED:
        raise ImportError(f"{__name__}.{name} moved to {_MOVED[name]}.{name}", name=__name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


