"""becca_cpp: S-Learning (Rohrer), a sequence-based learner for robot learning, memory and control.

The S-Learning Engine and the simulated arm world are C++ (the compiled module ``_core``);
the Agent, the Planner, the experiment loop and the baselines are Python on top of them.
"""

from ._core import __version__

# --- S-Learning Engine (C++): states, goals, the sequence library, learning rules ---
# (section owned by the engine; keep one name per line)
from ._core import Goal
from ._core import SequenceLibrary
from ._core import Engine
from ._core import Plan
from ._core import SequenceInfo

# --- World (C++): the simulated arm and the reaching task ---
# (section owned by the world; keep one name per line)
from ._core import ArmWorld
from ._core import ArmParams
from ._core import JointRange
from ._core import SUBTASK_A
from ._core import SUBTASK_B
from ._core import SimulationError

# --- Agent, Planner and the BECCA loop (Python) ---
# (section owned by the Python layer; keep one name per line)
from .world import World
from .commands import single_bit_commands
from .planner import ExplorationSchedule
from .planner import Planner
from .agent import Agent
from .loop import RunRecord
from .loop import goals_per_block
from .loop import run
