"""The floor: random exploration that never learns."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ._actions import _command_set

__all__ = ["RandomAgent"]


class RandomAgent:
    """Picks one of the commands uniformly at random each step; learns nothing.

    With the default command set (the no-op plus each single command bit, as the S-Learning
    Planner explores) this is the S-Learning agent's exploration with learning switched off.
    """

    def __init__(self, command_mask: np.ndarray, seed: Optional[int] = None,
                 commands: Optional[np.ndarray] = None):
        self.commands = _command_set(command_mask, commands)
        self.rng = np.random.default_rng(seed)

    def step(self, state: np.ndarray) -> np.ndarray:
        """A command drawn uniformly from the action set (``state`` is ignored)."""
        return self.commands[self.rng.integers(len(self.commands))].copy()

    def reset(self) -> None:
        """Nothing to forget (kept so every controller can be reset the same way)."""
