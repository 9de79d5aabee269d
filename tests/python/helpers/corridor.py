"""The 1-D corridor World of the Agent / Planner / loop tests.

The World itself is the package's (``becca_cpp.worlds.BareCorridor``, also the world of the
sweep's ``corridor`` experiment), so the tests exercise the class that worker processes import.
Here: the babbling-only baseline the tests compare against.
"""

import numpy as np

from becca_cpp.worlds import BareCorridor as Corridor

LEFT, RIGHT = Corridor.LEFT, Corridor.RIGHT

__all__ = ["LEFT", "RIGHT", "Corridor", "UniformRandomController"]


class UniformRandomController:
    """Picks uniformly among the no-op, left and right: the babbling-only baseline."""

    def __init__(self, world, seed):
        self.rng = np.random.default_rng(seed)
        self.commands = [world.command(), world.command(LEFT), world.command(RIGHT)]

    def step(self, state):
        return self.commands[self.rng.integers(len(self.commands))]
