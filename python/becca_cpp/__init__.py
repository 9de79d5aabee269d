"""becca_cpp: S-Learning (Rohrer), a sequence-based learner for robot learning, memory and control.

The S-Learning Engine and the simulated arm world are C++ (the compiled module ``_core``);
the Agent, the Planner, the experiment loop and the baselines are Python on top of them.
"""

from ._core import __version__

# --- S-Learning Engine (C++): states, goals, the sequence library, learning rules ---
# (section owned by the engine; keep one name per line)

# --- World (C++): the simulated arm and the reaching task ---
# (section owned by the world; keep one name per line)

# --- Agent, Planner and the BECCA loop (Python) ---
# (section owned by the Python layer; keep one name per line)
