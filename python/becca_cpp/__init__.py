"""becca_cpp: S-Learning (Rohrer), a sequence-based learner for robot learning, memory and control.

The S-Learning Engine and the simulated arm world are C++ (the compiled module ``_core``);
the Agent, the Planner, the experiment loop and the baselines are Python on top of them.

The submodules (``bc.arm``, ``bc.baselines``, ``bc.agent``, ``bc.figures``, ``bc.experiments``, ``bc.gym``,
...) are reachable as attributes after ``import becca_cpp``; each is imported on first use,
so ``import becca_cpp`` stays light (``bc.gym`` needs the optional gymnasium).
"""

import importlib as _importlib
import logging as _logging

from ._core import __version__

# Diagnostics go to the "becca_cpp" logger (e.g. becca_cpp.loop); as a library it adds no
# output of its own: an application configures logging, or sees nothing.
_logging.getLogger(__name__).addHandler(_logging.NullHandler())

# S-Learning Engine (C++): states, goals, the sequence library, the learning rules.
from ._core import Chain, Engine, Goal, Plan, SequenceInfo, SequenceLibrary
# Their parameters (validated in C++) and limits: states of 1..MAX_BITS bits, sequences of
# 2..MAX_SEQUENCE_LENGTH states.
from ._core import MAX_BITS, MAX_SEQUENCE_LENGTH, ChainLimits, LearningParams, RecordingParams

# Learned projection (C++, beyond the paper): bit statistics of the state stream.
from ._core import BitStatistics, CoActivation, PlanNarrowing

# World (C++): the simulated arm and the reaching task.
from ._core import SUBTASK_A, SUBTASK_B, ArmBatch, ArmParams, ArmWorld, JointRange, SimulationError

# Agent, Planner and the BECCA loop (Python).
from .agent import Agent
from .commands import single_bit_commands
from .loop import RunRecord, goals_per_block, run
from .planner import Decision, ExplorationSchedule, Planner
from .world import World

__all__ = [
    "__version__",
    "Chain", "Engine", "Goal", "Plan", "SequenceInfo", "SequenceLibrary", "BitStatistics", "CoActivation", "PlanNarrowing",
    "MAX_BITS", "MAX_SEQUENCE_LENGTH", "ChainLimits", "LearningParams", "RecordingParams",
    "SUBTASK_A", "SUBTASK_B", "ArmBatch", "ArmParams", "ArmWorld", "JointRange", "SimulationError",
    "Agent", "single_bit_commands", "RunRecord", "goals_per_block", "run",
    "Decision", "ExplorationSchedule", "Planner", "World",
]

# Submodules imported on first attribute access (PEP 562), so documented names such as
# bc.baselines.OracleAgent work after a plain `import becca_cpp`.
_SUBMODULES = ("agent", "arm", "baselines", "cli", "commands", "experiments", "figures", "gym",
               "loop", "planner", "world")

# Submodules that moved before the first release: their old names fail with the new one.
_MOVED = {"drawing": "becca_cpp.arm.drawing"}


# Names of optional submodules, reachable from the top (bc.SLearner needs gymnasium).
_LAZY = {"SLearner": "gym"}


def __getattr__(name):
    if name in _LAZY:
        return getattr(_importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    if name in _SUBMODULES:
        return _importlib.import_module(f"{__name__}.{name}")
    if name in _MOVED:
        raise ImportError(f"{__name__}.{name} moved to {_MOVED[name]}", name=f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_SUBMODULES) | set(_LAZY))
