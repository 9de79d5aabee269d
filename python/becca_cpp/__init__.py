"""becca_cpp: S-Learning (Rohrer), a sequence-based learner for robot learning, memory and control.

The S-Learning Engine and the simulated arm world are C++ (the compiled module ``_core``);
the Agent, the Planner, the experiment loop and the baselines are Python on top of them.
"""

from ._core import __version__

# S-Learning Engine (C++): states, goals, the sequence library, the learning rules.
from ._core import Chain, Engine, Goal, Plan, SequenceInfo, SequenceLibrary

# Learned projection (C++, beyond the paper): bit statistics of the state stream.
from ._core import BitStatistics

# World (C++): the simulated arm and the reaching task.
from ._core import SUBTASK_A, SUBTASK_B, ArmParams, ArmWorld, JointRange, SimulationError

# Agent, Planner and the BECCA loop (Python).
from .agent import Agent
from .commands import single_bit_commands
from .loop import RunRecord, goals_per_block, run
from .planner import ExplorationSchedule, Planner
from .world import World

__all__ = [
    "__version__",
    "Chain", "Engine", "Goal", "Plan", "SequenceInfo", "SequenceLibrary", "BitStatistics",
    "SUBTASK_A", "SUBTASK_B", "ArmParams", "ArmWorld", "JointRange", "SimulationError",
    "Agent", "single_bit_commands", "RunRecord", "goals_per_block", "run",
    "ExplorationSchedule", "Planner", "World",
]
